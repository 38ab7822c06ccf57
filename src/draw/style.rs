//! Colours and sizes of every figure. The GIF palette is built from these, so a colour
//! drawn here is one the encoder has.

use plotters::style::RGBColor;

pub const BACKGROUND: RGBColor = RGBColor(255, 255, 255);
/// Fine grid lines.
pub const GRID: RGBColor = RGBColor(230, 230, 230);
/// Axes, ticks and all text.
pub const INK: RGBColor = RGBColor(34, 34, 34);
/// The arm's links and joints (matplotlib's first colour).
pub const ARM: RGBColor = RGBColor(31, 119, 180);
/// The point masses.
pub const MASS: RGBColor = RGBColor(214, 39, 40);
/// The trail of the last mass.
pub const TRAIL: RGBColor = RGBColor(255, 127, 14);
/// Other runs drawn behind the arm (another model, another start).
pub const GHOST: RGBColor = RGBColor(170, 182, 200);
/// The fixed base.
pub const BASE: RGBColor = RGBColor(34, 34, 34);
/// Markers of equilibria on phase planes.
pub const EQUILIBRIUM: RGBColor = RGBColor(0, 0, 0);

/// One colour per trajectory or joint (matplotlib's tab10 without the arm's blue first).
pub const SERIES: [RGBColor; 9] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
];

/// The colour of series `i`.
pub fn series_color(i: usize) -> RGBColor {
    SERIES[i % SERIES.len()]
}

/// Arrow colours by relative magnitude, low to high (viridis at 8 stops).
pub const MAGNITUDE: [RGBColor; 8] = [
    RGBColor(68, 1, 84),
    RGBColor(70, 50, 126),
    RGBColor(54, 92, 141),
    RGBColor(39, 127, 142),
    RGBColor(31, 161, 135),
    RGBColor(74, 193, 109),
    RGBColor(160, 218, 57),
    RGBColor(253, 231, 37),
];

/// Text size of titles, px.
pub const TITLE_SIZE: f64 = 20.0;
/// Text size of captions, labels and legends, px.
pub const LABEL_SIZE: f64 = 15.0;
/// Width of the arm's links, px.
pub const LINK_WIDTH: u32 = 3;
/// Radius of the dots at joints and masses, px.
pub const DOT_RADIUS: u32 = 6;
