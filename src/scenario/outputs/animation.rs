//! `kind = "animation"`: the arm moving, as a GIF, an APNG (a `.png` file) or an MP4.

use super::kind::Kind;
use super::{Context, FieldError, Format, OutputKind, RawOutput};

/// GIF delays are whole centiseconds and viewers slow down frames shorter than 2 cs.
pub(crate) const MIN_FRAME_DELAY: f64 = 0.02;
/// Browsers show an APNG frame of 10 ms or less for 100 ms, as they do GIF frames: an APNG
/// frame lasts more (120 fps is 8.3 ms, so `every = 2` there; 60 fps plays).
pub(crate) const MIN_APNG_FRAME_DELAY: f64 = 0.0105;
/// The longest GIF frame, s: a delay is a 16-bit count of centiseconds.
pub(crate) const MAX_GIF_FRAME: f64 = 655.35;
/// The longest APNG frame, s: `delay_num / delay_den` with both 16-bit.
pub(crate) const MAX_APNG_FRAME: f64 = 65_535.0;
/// The longest MP4, s: durations are 32-bit counts of 90 kHz ticks where the frame rate
/// has no exact timescale.
pub(crate) const MAX_MP4_SECONDS: f64 = u32::MAX as f64 / 90_000.0;

#[derive(Debug, Clone, PartialEq)]
pub struct Animation {
    /// Draw the path of the last mass over the last `trail_seconds`.
    pub trail: bool,
    /// Length of the trail, simulated s.
    pub trail_seconds: f64,
    /// The trail fades with age toward the background (needs `trail`).
    pub trail_fade: bool,
    /// The controllers' target pose drawn faint under the arm.
    pub show_target: bool,
    /// Playback speed: simulated seconds per second of GIF.
    pub speed: f64,
    /// Every `every`-th frame of the run is drawn.
    pub every: u64,
    /// An MP4's quality, 0–100 (higher is better, larger files); `None` for a GIF.
    pub quality: Option<u8>,
}

/// `quality` when an MP4 gives none (H.264 quantizer 31).
pub const DEFAULT_QUALITY: u8 = 40;

/// The H.264 quantizer of an MP4's `quality` (0–100, higher is better): QP = 51 (100 − q)
/// / 100, rounded; the default 40 is QP 31. The coder sets it, and `diff` reads an MP4's
/// coding error from it.
pub fn quantizer(quality: u8) -> u8 {
    ((51 * u32::from(100 - quality.min(100)) + 50) / 100) as u8
}
/// Most frames a second an MP4 plays (`fps × speed / every`).
pub(crate) const MAX_MP4_RATE: f64 = 120.0;

/// `kind = "animation"`.
pub(super) const KIND: Kind = Kind {
    name: "animation",
    fields: &[
        "trail",
        "trail_seconds",
        "trail_fade",
        "show_target",
        "speed",
        "every",
        "angle_unit",
        "caption",
        "quality",
    ],
    formats: &[
        ("gif", Format::Gif),
        // A `.png` animation is an APNG.
        ("png", Format::Png),
        ("mp4", Format::Mp4),
    ],
    check,
};

/// Checks the fields of an animation.
pub(super) fn check(
    raw: &RawOutput,
    context: &Context,
    field: &dyn Fn(&str) -> String,
    format: Format,
) -> Result<OutputKind, FieldError> {
    let fail = |name: &str, message: String| Err((field(name), message));
    let speed = raw.speed.unwrap_or(1.0);
    if !(speed.is_finite() && speed > 0.0) {
        return fail("speed", format!("must be > 0 (got {speed})"));
    }
    // A whole number of frames, as it has always been read (serde's words for the rest).
    let every = match &raw.every {
        None => 1,
        Some(toml::Value::Integer(n)) => u64::try_from(*n).map_err(|_| {
            (
                field("every"),
                format!("invalid value: integer `{n}`, expected u64"),
            )
        })?,
        Some(value) => {
            return fail(
                "every",
                format!("invalid type: {}, expected u64", value.type_str()),
            );
        }
    };
    if every == 0 {
        return fail("every", "must be >= 1 (got 0)".into());
    }
    let delay = every as f64 / context.fps / speed;
    if format == Format::Png && delay < MIN_APNG_FRAME_DELAY {
        let needed = (MIN_APNG_FRAME_DELAY * context.fps * speed).ceil();
        return fail(
            "every",
            format!(
                "frames would last {:.2} ms; browsers show APNG frames under 10.5 ms for 100 ms, so set every >= {needed}",
                1000.0 * delay
            ),
        );
    }
    if format == Format::Mp4 {
        if delay < 1.0 / MAX_MP4_RATE * (1.0 - 1e-12) {
            let needed = (context.fps * speed / MAX_MP4_RATE).ceil();
            return fail(
                "every",
                format!(
                    "the video would play {:.1} frames a second, more than {MAX_MP4_RATE}; set every >= {needed}",
                    1.0 / delay
                ),
            );
        }
    } else if format == Format::Gif && delay < MIN_FRAME_DELAY {
        let needed = (MIN_FRAME_DELAY * context.fps * speed).ceil();
        return fail(
            "every",
            format!(
                "frames would last {:.1} ms; GIF viewers slow down frames shorter than 20 ms, so set every >= {needed}",
                1000.0 * delay
            ),
        );
    }
    // The longest a frame can be stored: GIF counts 10 ms in 16 bits, APNG whole seconds in
    // 16 bits; MP4 counts 90 kHz ticks in 32 bits (the whole video, to be safe). A longer
    // frame was silently cut (speed = 1e-5: the manifest said 50 000 s, the frames 10 486 s).
    let (longest, played, stored) = match format {
        Format::Gif => (MAX_GIF_FRAME, delay, "a GIF frame lasts at most 655.35 s"),
        Format::Png => (MAX_APNG_FRAME, delay, "an APNG frame lasts at most 65535 s"),
        // Checked above: an animation is one of those three.
        Format::Mp4 | Format::Svg | Format::Pdf => (
            MAX_MP4_SECONDS,
            context.duration / speed,
            "an MP4 plays at most 47721 s (13.3 h)",
        ),
    };
    if played > longest {
        let needed = played / longest * speed;
        let what = if format == Format::Mp4 {
            "the video would play"
        } else {
            "frames would last"
        };
        return fail(
            "speed",
            format!(
                "{what} {} s; {stored}, so set speed >= {}",
                crate::numbers::significant(played),
                crate::numbers::up_to_significant(needed)
            ),
        );
    }
    let trail_seconds = raw.trail_seconds.unwrap_or(2.0);
    if !(trail_seconds.is_finite() && trail_seconds > 0.0) {
        return fail(
            "trail_seconds",
            format!("must be > 0 (got {trail_seconds})"),
        );
    }
    let trail = raw.trail.unwrap_or(false);
    let trail_fade = raw.trail_fade.unwrap_or(false);
    if trail_fade && !trail {
        return fail(
            "trail_fade",
            "fades the trail, so it needs trail = true".into(),
        );
    }
    let show_target = super::frame::check_show_target(raw, context, field)?;
    let quality = match (&raw.quality, format) {
        (None, Format::Mp4) => Some(DEFAULT_QUALITY),
        (None, _) => None,
        (Some(_), f) if f != Format::Mp4 => {
            return fail(
                "quality",
                "belongs to .mp4 animations, not a .gif or .png".into(),
            );
        }
        (Some(toml::Value::Integer(q)), _) if (0..=100).contains(q) => Some(*q as u8),
        (Some(value), _) => {
            return fail(
                "quality",
                format!("must be a whole number from 0 to 100 (got {value})"),
            );
        }
    };
    Ok(OutputKind::Animation(Animation {
        trail,
        trail_seconds,
        trail_fade,
        show_target,
        speed,
        every,
        quality,
    }))
}
