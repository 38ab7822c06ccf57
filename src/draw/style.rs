//! Colours and sizes of every figure. The GIF palette is built from these, so a colour
//! drawn here is one the encoder has.

use plotters::style::RGBColor;

/// Points per logical pixel: 72 pt to the inch at 100 px to the inch (the PDF's scale,
/// `encode::pdf::POINTS_PER_PIXEL`).
pub const POINTS_PER_PIXEL: f64 = 0.72;

pub const BACKGROUND: RGBColor = RGBColor(255, 255, 255);
/// Fine grid lines.
pub(crate) const GRID: RGBColor = RGBColor(230, 230, 230);
/// Axes, ticks and all text.
pub const INK: RGBColor = RGBColor(34, 34, 34);
/// The arm's links and joints: the first colour of the figures' cycle ([`SERIES`]).
pub const ARM: RGBColor = SERIES[0];
/// The point masses: the cycle's vermillion, apart from the blue links under every
/// colour-vision deficiency.
pub const MASS: RGBColor = SERIES[1];
/// The trail of the last mass: Okabe & Ito's bluish green ([`SERIES`]), apart from the
/// blue links and the red masses under every colour-vision deficiency, and darker on white
/// (3.3:1) than their orange (2.0:1), which a hairline needs.
pub const TRAIL: RGBColor = RGBColor(0, 158, 115);
/// Other runs drawn behind the arm (another model, another start).
pub const GHOST: RGBColor = RGBColor(170, 182, 200);
/// The note naming the faint arms (readable on white).
pub(crate) const GHOST_TEXT: RGBColor = RGBColor(88, 99, 116);
/// The fixed base.
pub const BASE: RGBColor = RGBColor(34, 34, 34);
/// Steady rotation orbits on phase planes (apart from the trajectories' colours).
pub const ORBIT: RGBColor = RGBColor(170, 0, 120);
/// Unstable manifolds of saddles.
pub const MANIFOLD: RGBColor = RGBColor(110, 110, 110);
/// Markers of equilibria on phase planes.
pub(crate) const EQUILIBRIUM: RGBColor = RGBColor(0, 0, 0);

/// One colour per trajectory or joint: Okabe & Ito's colour-blind-safe cycle (2008),
/// without its yellow (1.1:1 against white), ordered so that neighbouring joints differ in
/// hue (blue, vermillion, bluish green, reddish purple, orange, black, sky blue), with its
/// orange and sky blue darkened to [`MIN_LINE_CONTRAST`] on white (theirs are 2.2:1 and
/// 2.3:1, which print washes out). The orange is darkened to an ochre well below the
/// vermillion's lightness, so that the two stay apart for deuteranopes (for whom both are
/// one hue). Its colours stay apart under protanopia, deuteranopia and tritanopia and in
/// greyscale print better than matplotlib's tab10 (whose green and red fall onto one olive
/// for deuteranopes); it was chosen over tableau-colorblind10, of whose ten colours four
/// are greys or pale tints that vanish on white or merge with the grid and the manifolds.
pub const SERIES: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(140, 95, 0),
    RGBColor(0, 0, 0),
    RGBColor(40, 140, 200),
];

/// The least contrast ratio of a line's colour on white: WCAG 2.1's 3:1 for graphics
/// (success criterion 1.4.11, non-text contrast).
pub const MIN_LINE_CONTRAST: f64 = 3.0;

/// WCAG 2.1's contrast ratio of two sRGB colours (1 to 21).
pub fn contrast(a: (u8, u8, u8), b: (u8, u8, u8)) -> f64 {
    let linear = |c: u8| {
        let c = f64::from(c) / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    let luminance =
        |(r, g, b): (u8, u8, u8)| 0.2126 * linear(r) + 0.7152 * linear(g) + 0.0722 * linear(b);
    let (la, lb) = (luminance(a), luminance(b));
    (la.max(lb) + 0.05) / (la.min(lb) + 0.05)
}

/// The colour of series `i`.
pub fn series_color(i: usize) -> RGBColor {
    SERIES[i % SERIES.len()]
}

/// The colour of joint `i` in run `run` of a time series: the scenario's own run (0) in
/// the joint's colour, the runs beside it in that colour darkened by [`RUN_SHADE`] (a
/// second cue besides their line style; a pale tint would wash out in print).
pub fn run_color(i: usize, run: usize) -> RGBColor {
    let c = series_color(i);
    if run == 0 {
        return c;
    }
    let shade = |c: u8| (RUN_SHADE * f64::from(c)).round() as u8;
    RGBColor(shade(c.0), shade(c.1), shade(c.2))
}

/// How much of a joint's colour the runs beside the scenario's own keep (the rest is
/// black).
pub const RUN_SHADE: f64 = 0.7;

/// The dash of the `k`-th line style, for lines `width` px wide: solid, dashed, dotted,
/// long-dashed (a second cue besides colour between runs, and between trajectories that
/// share a colour). A dotted dash is short because round caps lengthen every dash by
/// the line's width.
pub(crate) fn line_dash(k: usize, width: f64) -> Option<(f64, f64)> {
    match k % 4 {
        0 => None,
        1 => Some((3.7 * width, 1.6 * width)),
        2 => Some((0.1 * width, 2.0 * width)),
        _ => Some((7.0 * width, 2.5 * width)),
    }
}

/// The hue of `c` in degrees, or `None` for a grey (channels within 16 of each other).
pub fn hue(c: (u8, u8, u8)) -> Option<f64> {
    let (r, g, b) = (f64::from(c.0), f64::from(c.1), f64::from(c.2));
    let max = r.max(g).max(b);
    let min = r.min(g).min(b);
    let chroma = max - min;
    if chroma < 16.0 {
        return None;
    }
    let h = if max == r {
        ((g - b) / chroma).rem_euclid(6.0)
    } else if max == g {
        (b - r) / chroma + 2.0
    } else {
        (r - g) / chroma + 4.0
    };
    Some(60.0 * h)
}

/// The angle between two hues, degrees (0 to 180).
pub fn hue_distance(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

/// The edge of legend boxes (matplotlib's 0.8 grey).
pub const LEGEND_EDGE: RGBColor = RGBColor(204, 204, 204);

/// How tall a video's digits are, as a fraction of its height.
pub const VIDEO_DIGITS: f64 = 0.025;

/// The height of DejaVu Sans's digits, in em (1493 of its 2048 units).
pub(crate) const DIGIT_HEIGHT: f64 = 1493.0 / 2048.0;

/// Sizes of everything drawn on one figure, logical px. They follow matplotlib's defaults
/// at 100 dpi (10 pt text, 1.5 pt lines) on a figure whose shorter side is 600 px, and grow
/// or shrink with the square root of that side, so that text stays readable on small
/// images and in proportion on large ones. An output's `scale` multiplies all of them.
/// A figure given a physical size (`width`, `height`) has matplotlib's sizes in pt instead
/// (those of the 600 px figure), whatever its size, and `font_size` sets the text in pt.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Theme {
    /// Em size of labels, tick labels, legends and captions.
    pub font: f64,
    /// Em size of titles.
    pub title: f64,
    /// Width of data lines: matplotlib's default 1.5 pt (1.51).
    pub line: f64,
    /// Width of the frame and ticks.
    pub axis: f64,
    /// Width of grid lines.
    pub grid: f64,
    /// Length of ticks.
    pub tick: f64,
    /// Room between neighbouring texts and between text and frame.
    pub gap: f64,
    /// Clear border around the figure: no ink within it.
    pub(crate) pad: f64,
    /// Radius of markers (equilibria, legend discs) over their edge: matplotlib's default
    /// `markersize`, 6 pt across.
    pub marker: f64,
    /// Width of a marker's edge (matplotlib's `markeredgewidth`, 1 pt).
    pub edge: f64,
    /// Width of the arm's links.
    pub link: f64,
    /// Radius of the dots at joints and masses.
    pub dot: f64,
}

impl Theme {
    /// The sizes for a figure of `size` logical px.
    pub(crate) fn for_size((width, height): (u32, u32)) -> Self {
        let fit = (f64::from(width.min(height)) / 600.0)
            .sqrt()
            .clamp(0.7, 2.0);
        Self::fitted(fit)
    }

    /// The sizes of a video of `size` logical px: text that scales with the frame, its
    /// digits [`VIDEO_DIGITS`] of the frame's height (at 1280 × 720, 18 px digits in a
    /// 24.7 px em), so that tick labels read on a projector; everything else grows with the
    /// text. Never smaller than a still's of that size.
    pub(crate) fn for_video(size: (u32, u32)) -> Self {
        let still_fit = Self::for_size(size).font / Self::fitted(1.0).font;
        let font = VIDEO_DIGITS * f64::from(size.1) / DIGIT_HEIGHT;
        Self::fitted((font / Self::fitted(1.0).font).max(still_fit))
    }

    /// The sizes of an output: of its logical `size` (px), or matplotlib's in pt when
    /// `physical`; text of `font_size` pt (titles 1.2 times larger, as matplotlib's
    /// "large") when given.
    pub(crate) fn for_output(size: (u32, u32), physical: bool, font_size: Option<f64>) -> Self {
        let mut theme = if physical {
            Self {
                font: 10.0 / POINTS_PER_PIXEL,
                title: 12.0 / POINTS_PER_PIXEL,
                ..Self::fitted(1.0)
            }
        } else {
            Self::for_size(size)
        };
        if let Some(pt) = font_size {
            theme.font = pt / POINTS_PER_PIXEL;
            theme.title = 1.2 * theme.font;
        }
        theme
    }

    fn fitted(fit: f64) -> Self {
        Self {
            font: 13.9 * fit,
            title: 16.7 * fit,
            line: 2.1 * fit,
            axis: 1.1 * fit,
            grid: 0.8 * fit,
            tick: 4.9 * fit,
            gap: 5.0 * fit,
            pad: (6.0 * fit).max(3.0),
            marker: 3.0 / POINTS_PER_PIXEL * fit,
            edge: 1.0 / POINTS_PER_PIXEL * fit,
            link: 3.0 * fit,
            dot: 6.0 * fit,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hues_of_the_primaries() {
        assert_eq!(hue((255, 0, 0)), Some(0.0));
        assert_eq!(hue((0, 255, 0)), Some(120.0));
        assert_eq!(hue((0, 0, 255)), Some(240.0));
        assert_eq!(hue((200, 200, 190)), None);
        assert_eq!(hue_distance(350.0, 10.0), 20.0);
        assert_eq!(run_color(0, 0), SERIES[0]);
        assert_eq!(run_color(0, 1), RGBColor(0, 80, 125));
    }

    #[test]
    fn physical_sizes_are_in_points() {
        let theme = Theme::for_output((350, 264), true, Some(8.0));
        assert!((theme.font * POINTS_PER_PIXEL - 8.0).abs() < 1e-12);
        assert!((theme.title * POINTS_PER_PIXEL - 9.6).abs() < 1e-12);
        assert_eq!(theme.line, Theme::for_size((600, 600)).line);
        // matplotlib's markers: 6 pt across with a 1 pt edge, lines 1.5 pt.
        assert!((theme.marker * POINTS_PER_PIXEL - 3.0).abs() < 1e-12);
        assert!((theme.edge * POINTS_PER_PIXEL - 1.0).abs() < 1e-12);
        assert!((theme.line * POINTS_PER_PIXEL - 1.5).abs() < 0.02);
        let default = Theme::for_output((1800, 1200), true, None);
        assert!((default.font * POINTS_PER_PIXEL - 10.0).abs() < 1e-12);
        // Without a physical size or a font size, as before.
        assert_eq!(
            Theme::for_output((350, 260), false, None),
            Theme::for_size((350, 260))
        );
    }
}
