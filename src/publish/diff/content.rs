//! What an artifact is, decided once per path for `diff`: the decoded kind that chooses
//! how its two files are compared (by value, by line, pixel by pixel, frame by frame, or
//! by bytes) and what the report shows of them.

use super::animation;
use crate::publish::manifest::ArtifactKind;

/// What the files at one path are, and so how `diff` compares them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Content {
    /// A JSON file (a run's summary, a data file): compared value by value.
    Json,
    /// The copy of the scenario a render kept: compared line by line.
    ScenarioText,
    /// A still PNG: compared pixel by pixel.
    Still,
    /// A GIF or an APNG: compared frame by frame (a still PNG against an APNG is one
    /// frame).
    Animation(animation::Kind),
    /// An MP4: its decoded H.264 frames, with an allowance for the two codings' error.
    Video,
    /// An SVG or a PDF: byte-equal or changed; an SVG is shown as it is in the report.
    Vector(Vector),
    /// A CSV table: byte-equal or changed.
    Table,
    /// Anything else: byte-equal or changed.
    Other,
}

/// The vector formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Vector {
    Svg,
    Pdf,
}

impl Content {
    /// The content at `path`, from its manifest entries' kinds (`None` on the side that
    /// lacks it), its extension and, for a PNG, its files' bytes (an APNG has an `acTL`
    /// chunk).
    pub fn of(path: &str, kinds: [Option<&ArtifactKind>; 2], bytes: [Option<&[u8]>; 2]) -> Self {
        let lower = path.to_ascii_lowercase();
        let extension = lower
            .rsplit_once('.')
            .map_or("", |(_, extension)| extension);
        let scenario = kinds
            .into_iter()
            .flatten()
            .all(|kind| *kind == ArtifactKind::Scenario);
        match extension {
            "json" => Content::Json,
            _ if scenario => Content::ScenarioText,
            "mp4" => Content::Video,
            "gif" => Content::Animation(animation::Kind::Gif),
            "png" if bytes.into_iter().flatten().any(super::raster::is_apng) => {
                Content::Animation(animation::Kind::Png)
            }
            "png" => Content::Still,
            "svg" => Content::Vector(Vector::Svg),
            "pdf" => Content::Vector(Vector::Pdf),
            "csv" => Content::Table,
            _ => Content::Other,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_extension_decides_in_any_case_and_an_apng_is_an_animation() {
        let frame = ArtifactKind::Output("frame");
        let of = |path: &str| Content::of(path, [Some(&frame), None], [None, None]);
        assert_eq!(of("s/ARM.mp4"), Content::Video);
        assert_eq!(of("s/arm.GIF"), Content::Animation(animation::Kind::Gif));
        assert_eq!(of("s/a.png"), Content::Still);
        assert_eq!(of("s/summary.json"), Content::Json);
        assert_eq!(of("s/a.svg"), Content::Vector(Vector::Svg));
        assert_eq!(of("s/a.csv"), Content::Table);
        assert_eq!(of("s/README"), Content::Other);
        assert_eq!(of("s/a.pdf"), Content::Vector(Vector::Pdf));
        let apng = b"\x89PNG\r\n\x1a\n\0\0\0\x08acTL\0\0\0\x02\0\0\0\0\0\0\0\0".as_slice();
        assert_eq!(
            Content::of(
                "s/a.png",
                [None, Some(&frame)],
                [Some(b"x".as_slice()), Some(apng)]
            ),
            Content::Animation(animation::Kind::Png)
        );
        let scenario = [Some(&ArtifactKind::Scenario), Some(&ArtifactKind::Scenario)];
        assert_eq!(
            Content::of("a/scenario.toml", scenario, [None, None]),
            Content::ScenarioText
        );
    }
}
