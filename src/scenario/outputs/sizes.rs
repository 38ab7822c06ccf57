//! An output's size: `size` (logical px) and `scale`, or `width` and `height` with units
//! (`"89mm"`, `"3.5in"`, `"252pt"`, `"8.9cm"`) and `dpi`; and `font_size` in pt.
//!
//! One logical pixel is 1/100 in (matplotlib's default 100 dpi; the PDF's 0.72 pt), so a
//! physical size is a logical size of `inches × 100` px, `dpi` is `scale × 100`, and a
//! figure given in units is exactly as large as asked: the PDF page in pt, the PNG
//! `inches × dpi` px.

use super::{FieldError, IMAGE_SIDE, MAX_PIXEL_SIDE, RawOutput, SCALE};

/// Logical pixels per inch.
pub(super) const PX_PER_INCH: f64 = 100.0;
/// Smallest and largest `dpi`.
pub(super) const DPI: (f64, f64) = (50.0, 1200.0);
/// Smallest and largest `font_size`, pt.
pub(super) const FONT_SIZE: (f64, f64) = (4.0, 72.0);

/// What the size fields of one output give.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Sizes {
    /// Logical px, rounded (`size` as given, or the physical size in px).
    pub size: (u32, u32),
    pub scale: f64,
    /// Logical px, exact, when `width` and `height` gave the size.
    pub physical: Option<(f64, f64)>,
    pub font_size: Option<f64>,
}

/// Inches of a length such as `"89mm"`, `"3.5in"`, `"252pt"` or `"8.9cm"`.
pub(super) fn parse_length(value: &toml::Value) -> Result<f64, String> {
    const UNITS: &str = "give a unit: \"89mm\", \"8.9cm\", \"3.5in\" or \"252pt\"";
    let text = match value {
        toml::Value::String(text) => text.trim(),
        toml::Value::Integer(_) | toml::Value::Float(_) => {
            return Err(format!("is a bare number ({value}); {UNITS}"));
        }
        other => {
            return Err(format!(
                "must be a length such as \"89mm\" (got a {})",
                other.type_str()
            ));
        }
    };
    let split = text
        .find(|c: char| c.is_ascii_alphabetic())
        .unwrap_or(text.len());
    let (number, unit) = (text[..split].trim(), text[split..].trim());
    let per_inch = match unit {
        "mm" => 25.4,
        "cm" => 2.54,
        "in" => 1.0,
        "pt" => 72.0,
        "" => return Err(format!("\"{text}\" has no unit; {UNITS}")),
        _ => {
            return Err(format!(
                "\"{unit}\" is not a unit; {UNITS} (got \"{text}\")"
            ));
        }
    };
    let length: f64 = number
        .parse()
        .ok()
        .filter(|x: &f64| x.is_finite())
        .ok_or_else(|| format!("must be a number and a unit such as \"89mm\" (got \"{text}\")"))?;
    if length <= 0.0 {
        return Err(format!("must be positive (got \"{text}\")"));
    }
    Ok(length / per_inch)
}

/// Checks `size`, `scale`, `width`, `height`, `dpi` and `font_size` together.
pub(super) fn check(raw: &RawOutput, field: &dyn Fn(&str) -> String) -> Result<Sizes, FieldError> {
    let fail = |name: &str, message: String| Err((field(name), message));
    let physical = raw.width.is_some() || raw.height.is_some();
    if physical && raw.size.is_some() {
        let other = if raw.width.is_some() {
            "width"
        } else {
            "height"
        };
        return fail(
            "size",
            format!("give either size (logical px) or width and height, not both size and {other}"),
        );
    }
    if raw.dpi.is_some() && raw.scale.is_some() {
        return fail(
            "scale",
            "give either scale or dpi (dpi = 100 × scale), not both scale and dpi".into(),
        );
    }
    let scale = match raw.dpi {
        Some(dpi) => {
            if !(dpi.is_finite() && (DPI.0..=DPI.1).contains(&dpi)) {
                return fail("dpi", format!("must be {} to {} (got {dpi})", DPI.0, DPI.1));
            }
            dpi / PX_PER_INCH
        }
        None => {
            let scale = raw.scale.unwrap_or(1.0);
            if !(scale.is_finite() && (SCALE.0..=SCALE.1).contains(&scale)) {
                return fail(
                    "scale",
                    format!("must be {} to {} (got {scale})", SCALE.0, SCALE.1),
                );
            }
            scale
        }
    };
    let (size, extent) = if physical {
        let mut sides = [0.0; 2];
        for (side, name, value) in [(0, "width", &raw.width), (1, "height", &raw.height)] {
            let Some(value) = value else {
                let other = if side == 0 { "height" } else { "width" };
                return fail(name, format!("is needed with {other}"));
            };
            let inches = parse_length(value).map_err(|message| (field(name), message))?;
            let px = inches * PX_PER_INCH;
            let (low, high) = (f64::from(IMAGE_SIDE.0), f64::from(IMAGE_SIDE.1));
            if !(low..=high).contains(&px) {
                return fail(
                    name,
                    format!(
                        "must be {} to {} in ({} to {} mm; got {})",
                        low / PX_PER_INCH,
                        high / PX_PER_INCH,
                        low / PX_PER_INCH * 25.4,
                        high / PX_PER_INCH * 25.4,
                        value
                    ),
                );
            }
            sides[side] = px;
        }
        let rounded = crate::geometry::pixel_size((sides[0], sides[1]), 1.0);
        (rounded, (sides[0], sides[1]))
    } else {
        let size = match raw.size {
            None => (600, 600),
            Some([w, h]) => {
                for value in [w, h] {
                    if !(IMAGE_SIDE.0..=IMAGE_SIDE.1).contains(&value) {
                        return fail(
                            "size",
                            format!(
                                "sides must be {} to {} px (got [{w}, {h}])",
                                IMAGE_SIDE.0, IMAGE_SIDE.1
                            ),
                        );
                    }
                }
                (w, h)
            }
        };
        (size, (f64::from(size.0), f64::from(size.1)))
    };
    let longest = extent.0.max(extent.1);
    if longest * scale > MAX_PIXEL_SIDE {
        let message = if physical || raw.dpi.is_some() {
            format!(
                "{} × dpi must be at most {MAX_PIXEL_SIDE} px a side (got {} px)",
                if physical {
                    "width/height"
                } else {
                    "size / 100"
                },
                crate::geometry::pixel_side(longest, scale)
            )
        } else {
            format!(
                "size × scale must be at most {MAX_PIXEL_SIDE} px a side (got {} × {scale})",
                size.0.max(size.1)
            )
        };
        return fail(if raw.dpi.is_some() { "dpi" } else { "scale" }, message);
    }
    let font_size = match raw.font_size {
        None => None,
        Some(pt) => {
            if !(pt.is_finite() && (FONT_SIZE.0..=FONT_SIZE.1).contains(&pt)) {
                return fail(
                    "font_size",
                    format!("must be {} to {} pt (got {pt})", FONT_SIZE.0, FONT_SIZE.1),
                );
            }
            Some(pt)
        }
    };
    Ok(Sizes {
        size,
        scale,
        physical: physical.then_some(extent),
        font_size,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn length(text: &str) -> Result<f64, String> {
        parse_length(&toml::Value::String(text.into()))
    }

    #[test]
    fn lengths_take_units() {
        assert!((length("89mm").unwrap() - 89.0 / 25.4).abs() < 1e-12);
        assert!((length("3.5in").unwrap() - 3.5).abs() < 1e-12);
        assert!((length("252 pt").unwrap() - 3.5).abs() < 1e-12);
        assert!((length("8.9cm").unwrap() - 89.0 / 25.4).abs() < 1e-12);
        assert!(length("89").unwrap_err().contains("give a unit"));
        assert!(
            length("89 furlongs")
                .unwrap_err()
                .contains("\"furlongs\" is not a unit")
        );
        assert!(length("-3mm").unwrap_err().contains("positive"));
        assert!(length("mm").is_err());
        assert!(
            parse_length(&toml::Value::Integer(89))
                .unwrap_err()
                .contains("give a unit")
        );
    }
}
