//! What a figure's legend gained or lost, and which of the render's warnings about an
//! artifact appeared or went away, from the lists the manifests keep (renders before the
//! manifest's `legend` field have none, and get no legend note).

use crate::publish::manifest::Artifact;

/// `legend: − "…"; + "…"` for the entries only the baseline or only the new figure has
/// (counted, so a label drawn twice and then once is one removed), or `None` when either
/// manifest has no legend list (an older render, or not a figure) or both hold the same
/// entries.
pub fn change(a: Option<&Artifact>, b: Option<&Artifact>) -> Option<String> {
    let old = a?.legend.as_deref()?;
    let new = b?.legend.as_deref()?;
    listed("legend", old, new)
}

/// `warnings: + "…"; − "…"` for the render's warnings about the artifact that only the new
/// render gave (+, appeared) or only the baseline's (−, went away), or `None` when both
/// gave the same. A warning is often why a figure changed: a rotation that left the view
/// takes its curve and its legend entry with it.
pub fn warnings(a: Option<&Artifact>, b: Option<&Artifact>) -> Option<String> {
    listed("warnings", &a?.warnings, &b?.warnings)
}

/// `name: − "…"; + "…"` for the items only `old` or only `new` holds, counted.
fn listed(name: &str, old: &[String], new: &[String]) -> Option<String> {
    let removed = missing_from(old, new);
    let added = missing_from(new, old);
    if removed.is_empty() && added.is_empty() {
        return None;
    }
    let quoted = |sign: char, labels: &[&String]| {
        labels
            .iter()
            .map(|l| format!("{sign} \"{l}\""))
            .collect::<Vec<_>>()
    };
    let mut words = quoted('−', &removed);
    words.extend(quoted('+', &added));
    Some(format!("{name}: {}", words.join("; ")))
}

/// The entries of `one`, in order, that `other` does not have as many times. Counted by
/// label, so 60 000 labels a side take milliseconds (a search per label took 30 s).
fn missing_from<'a>(one: &'a [String], other: &[String]) -> Vec<&'a String> {
    let mut left: std::collections::HashMap<&str, usize> = std::collections::HashMap::new();
    for label in other {
        *left.entry(label).or_default() += 1;
    }
    one.iter()
        .filter(|label| match left.get_mut(label.as_str()) {
            Some(n) if *n > 0 => {
                *n -= 1;
                false
            }
            _ => true,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figure(legend: Option<&[&str]>) -> Artifact {
        let mut artifact = Artifact::file(
            "s.toml".into(),
            "phase".to_string().into(),
            "s/phase.png".into(),
            b"x",
        );
        artifact.legend = legend.map(|l| l.iter().map(|s| s.to_string()).collect());
        artifact
    }

    #[test]
    fn entries_gained_and_lost_are_named_in_order() {
        let a = figure(Some(&[
            "trajectory",
            "steady rotation (T = 0.28 s)",
            "saddle",
        ]));
        let b = figure(Some(&["trajectory", "saddle", "stable focus"]));
        assert_eq!(
            change(Some(&a), Some(&b)).as_deref(),
            Some("legend: − \"steady rotation (T = 0.28 s)\"; + \"stable focus\"")
        );
        // The same entries in another order, or no list on one side: nothing to say.
        let c = figure(Some(&[
            "saddle",
            "trajectory",
            "steady rotation (T = 0.28 s)",
        ]));
        assert_eq!(change(Some(&a), Some(&c)), None);
        assert_eq!(change(Some(&figure(None)), Some(&b)), None);
        assert_eq!(change(Some(&a), None), None);
        // A label drawn twice, then once (two panels, one of them changed).
        let d = figure(Some(&["going up", "going up"]));
        let e = figure(Some(&["going up"]));
        assert_eq!(
            change(Some(&d), Some(&e)).as_deref(),
            Some("legend: − \"going up\"")
        );
        // A legend gone altogether: every entry it had.
        let f = figure(Some(&[]));
        assert_eq!(
            change(Some(&d), Some(&f)).as_deref(),
            Some("legend: − \"going up\"; − \"going up\"")
        );
    }
}
