//! What an output kind is to the scenario: one [`Kind`] value in its own module, listed
//! once in [`super::KINDS`]. Its name is read from `kind = "…"`, the fields it owns are
//! refused on the other kinds, its extensions pick the format, and its check turns the raw
//! table into its [`OutputKind`].

use std::fmt;

use serde::Deserializer;
use serde::de::{self, DeserializeSeed, EnumAccess, VariantAccess, Visitor};

use super::{Context, FieldError, Format, KINDS, OUTPUT_KINDS, OutputKind, RawOutput};

/// Checks a kind's fields of `raw` (every output's own fields are checked apart), given
/// the format its file's extension picked.
pub(super) type Check =
    fn(&RawOutput, &Context<'_>, &dyn Fn(&str) -> String, Format) -> Result<OutputKind, FieldError>;

/// One output kind.
pub(super) struct Kind {
    /// As scenario files and manifests write it (`kind = "basins"`).
    pub name: &'static str,
    /// The fields of `[[outputs]]` that belong to this kind (and maybe others), as scenario
    /// files write them; set on an output of another kind, they are refused.
    pub fields: &'static [&'static str],
    /// The extensions its file may have, lower case without the dot, and the format each
    /// names.
    pub formats: &'static [(&'static str, Format)],
    pub check: Check,
}

/// A still's extensions: every kind but the animation.
pub(super) const STILL_FORMATS: &[(&str, Format)] = &[
    ("png", Format::Png),
    ("svg", Format::Svg),
    ("pdf", Format::Pdf),
];

/// Reads `kind = "…"` as one of [`KINDS`], as serde reads an enum of unit variants: a name
/// not among them is serde's "unknown variant" error listing [`OUTPUT_KINDS`].
pub(super) fn deserialize<'de, D: Deserializer<'de>>(
    deserializer: D,
) -> Result<&'static Kind, D::Error> {
    deserializer.deserialize_enum("RawKind", &OUTPUT_KINDS, KindVisitor)
}

struct KindVisitor;

impl<'de> Visitor<'de> for KindVisitor {
    type Value = &'static Kind;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        // The words serde's derive gave when the kinds were an enum `RawKind`.
        f.write_str("enum RawKind")
    }

    fn visit_enum<A: EnumAccess<'de>>(self, data: A) -> Result<Self::Value, A::Error> {
        let (kind, variant) = data.variant_seed(KindName)?;
        variant.unit_variant()?;
        Ok(kind)
    }
}

/// A kind's name, as the variant of the enum serde reads.
struct KindName;

impl<'de> DeserializeSeed<'de> for KindName {
    type Value = &'static Kind;

    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<Self::Value, D::Error> {
        deserializer.deserialize_identifier(self)
    }
}

impl<'de> Visitor<'de> for KindName {
    type Value = &'static Kind;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("variant identifier")
    }

    fn visit_str<E: de::Error>(self, name: &str) -> Result<Self::Value, E> {
        KINDS
            .iter()
            .copied()
            .find(|kind| kind.name == name)
            .ok_or_else(|| E::unknown_variant(name, &OUTPUT_KINDS))
    }
}

/// The fields that belong to some kinds only, whether `raw` sets each, in the order they
/// are checked (the first set on a kind that does not own it is the one told).
fn kind_fields(raw: &RawOutput) -> [(&'static str, bool); 34] {
    [
        ("trail", raw.trail.is_some()),
        ("trail_seconds", raw.trail_seconds.is_some()),
        ("trail_fade", raw.trail_fade.is_some()),
        ("show_target", raw.show_target.is_some()),
        ("speed", raw.speed.is_some()),
        ("every", raw.every.is_some()),
        ("times", raw.times.is_some()),
        ("fade", raw.fade.is_some()),
        ("color", raw.color.is_some()),
        ("joint", raw.joint.is_some()),
        ("theta", raw.theta.is_some()),
        ("omega", raw.omega.is_some()),
        ("arrows", raw.arrows.is_some()),
        ("trajectories", raw.trajectories.is_some()),
        ("t", raw.t.is_some()),
        ("joints", raw.joints.is_some()),
        ("angle_unit", raw.angle_unit.is_some()),
        ("angle_ticks", raw.angle_ticks.is_some()),
        ("panels", raw.panels.is_some()),
        ("layout", raw.layout.is_some()),
        ("letters", raw.letters.is_some()),
        ("legend", raw.legend.is_some()),
        ("caption", raw.caption.is_some()),
        ("resolution", raw.resolution.is_some()),
        ("horizon", raw.horizon.is_some()),
        ("data", raw.data.is_some()),
        ("parameter", raw.parameter.is_some()),
        ("values", raw.values.is_some()),
        ("steps", raw.steps.is_some()),
        ("direction", raw.direction.is_some()),
        ("window", raw.window.is_some()),
        ("start", raw.start.is_some()),
        ("quality", raw.quality.is_some()),
        ("separatrices", raw.separatrices.is_some()),
    ]
}

/// Fields whose owners "belongs to kind = …" has always named in another order than
/// [`KINDS`] lists them (the same kinds; a test holds them to the registry).
const TOLD_OWNERS: [(&str, &[&str]); 3] = [
    ("t", &["frame", "timeseries", "strobe"]),
    (
        "angle_unit",
        &["phase", "basins", "timeseries", "animation", "frame"],
    ),
    ("angle_ticks", &["phase", "basins", "timeseries"]),
];

/// The kinds that own `field`, in the order "belongs to kind = …" names them.
fn owners(field: &str) -> Vec<&'static str> {
    if let Some((_, names)) = TOLD_OWNERS.iter().find(|(name, _)| *name == field) {
        return names.to_vec();
    }
    KINDS
        .iter()
        .filter(|kind| kind.fields.contains(&field))
        .map(|kind| kind.name)
        .collect()
}

/// A field of another kind than `raw`'s is a mistake, not silently ignored.
pub(super) fn check_owners(
    raw: &RawOutput,
    field: &dyn Fn(&str) -> String,
) -> Result<(), FieldError> {
    for (name, set) in kind_fields(raw) {
        if set && !raw.kind.fields.contains(&name) {
            let names: Vec<String> = owners(name)
                .iter()
                .map(|owner| format!("\"{owner}\""))
                .collect();
            return Err((
                field(name),
                format!(
                    "belongs to kind = {}, not \"{}\"",
                    names.join(" or "),
                    raw.kind.name
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn raw(text: &str) -> Result<RawOutput, toml::de::Error> {
        toml::from_str(text)
    }

    #[test]
    fn every_kind_field_is_a_field_some_kind_owns() {
        let listed: Vec<&str> = kind_fields(&raw("kind = \"frame\"\nfile = \"a.png\"").unwrap())
            .iter()
            .map(|(name, _)| *name)
            .collect();
        for kind in KINDS {
            for name in kind.fields {
                assert!(listed.contains(name), "{}: {name}", kind.name);
            }
        }
        for name in &listed {
            assert!(!owners(name).is_empty(), "{name} has no kind");
        }
    }

    #[test]
    fn told_owners_are_the_registry_owners() {
        for (field, told) in TOLD_OWNERS {
            let mut told = told.to_vec();
            let mut owning: Vec<&str> = KINDS
                .iter()
                .filter(|kind| kind.fields.contains(&field))
                .map(|kind| kind.name)
                .collect();
            told.sort();
            owning.sort();
            assert_eq!(told, owning, "{field}");
        }
    }

    #[test]
    fn a_kind_is_read_by_its_name_and_others_are_unknown_variants() {
        for kind in KINDS {
            let text = format!("kind = \"{}\"\nfile = \"a.png\"", kind.name);
            assert_eq!(raw(&text).ok().map(|r| r.kind.name), Some(kind.name));
        }
        let message = raw("kind = \"movie\"\nfile = \"a.png\"")
            .err()
            .unwrap()
            .to_string();
        assert!(
            message.contains(
                "unknown variant `movie`, expected one of `animation`, `phase`, `timeseries`, \
                 `frame`, `basins`, `sweep`, `strobe`, `figure`"
            ),
            "{message}"
        );
    }

    #[test]
    fn a_field_of_another_kind_names_its_kinds() {
        let field = |name: &str| name.to_string();
        let told = |text: &str| check_owners(&raw(text).unwrap(), &field).err();
        assert_eq!(
            told("kind = \"phase\"\nfile = \"a.png\"\nangle_unit = \"deg\"\ntimes = [1]"),
            Some((
                "times".to_string(),
                "belongs to kind = \"strobe\", not \"phase\"".to_string()
            ))
        );
        assert_eq!(
            told("kind = \"figure\"\nfile = \"a.png\"\nangle_unit = \"deg\""),
            Some((
                "angle_unit".to_string(),
                "belongs to kind = \"phase\" or \"basins\" or \"timeseries\" or \"animation\" \
                 or \"frame\", not \"figure\""
                    .to_string()
            ))
        );
        assert_eq!(
            told("kind = \"sweep\"\nfile = \"a.png\"\nlegend = \"none\"\njoint = 1"),
            None
        );
    }
}
