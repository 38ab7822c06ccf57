//! What a figure is made of, independent of any format: filled and stroked paths and runs
//! of glyphs, in order, in logical pixels (f64, +y down). A PNG, a GIF frame, an SVG and a
//! PDF of one figure are all made from the same `Scene`, so they are the same picture.
//!
//! Logical pixels are the figure's `size`; an output's `scale` multiplies them only when
//! the scene is turned into pixels or page units, so every length scales together.

use crate::geometry::Rect;

/// A colour with straight (not premultiplied) alpha.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Color {
    pub r: u8,
    pub g: u8,
    pub b: u8,
    /// Opacity, 0 to 1.
    pub a: f64,
}

impl Color {
    pub const fn rgb(r: u8, g: u8, b: u8) -> Self {
        Self { r, g, b, a: 1.0 }
    }

    /// The same colour at opacity `a` (0 to 1).
    pub fn alpha(self, a: f64) -> Self {
        Self { a, ..self }
    }

    /// `#rrggbb`.
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.r, self.g, self.b)
    }

    /// This colour painted over `base` at its opacity, as an opaque colour.
    pub fn over(self, base: Color) -> Color {
        let mix = |top: u8, bottom: u8| {
            (f64::from(top) * self.a + f64::from(bottom) * (1.0 - self.a)).round() as u8
        };
        Color::rgb(
            mix(self.r, base.r),
            mix(self.g, base.g),
            mix(self.b, base.b),
        )
    }
}

impl From<plotters::style::RGBColor> for Color {
    fn from(c: plotters::style::RGBColor) -> Self {
        Color::rgb(c.0, c.1, c.2)
    }
}

/// A point in logical px.
pub type Point = (f64, f64);

/// One piece of a path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Segment {
    Move(Point),
    Line(Point),
    /// Control point, end.
    Quad(Point, Point),
    /// Two control points, end.
    Cubic(Point, Point, Point),
    Close,
}

/// A path of lines and Bézier curves.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Path {
    pub(crate) segments: Vec<Segment>,
}

/// Cubic Bézier handle length of a quarter circle, as a fraction of the radius.
const KAPPA: f64 = 0.552_284_749_830_793_4;

impl Path {
    pub fn new() -> Self {
        Self::default()
    }

    /// A polyline through `points` (nothing for fewer than two).
    pub fn polyline(points: impl IntoIterator<Item = Point>) -> Self {
        let mut path = Self::new();
        for (i, p) in points.into_iter().enumerate() {
            if i == 0 {
                path.move_to(p);
            } else {
                path.line_to(p);
            }
        }
        if path.segments.len() < 2 {
            path.segments.clear();
        }
        path
    }

    /// A closed polygon through `points`.
    pub fn polygon(points: impl IntoIterator<Item = Point>) -> Self {
        let mut path = Self::polyline(points);
        if !path.segments.is_empty() {
            path.close();
        }
        path
    }

    /// A circle of `radius` px about `centre`, as four cubic arcs.
    pub fn circle((x, y): Point, radius: f64) -> Self {
        let k = KAPPA * radius;
        let r = radius;
        let mut path = Self::new();
        path.move_to((x + r, y));
        path.cubic_to((x + r, y + k), (x + k, y + r), (x, y + r));
        path.cubic_to((x - k, y + r), (x - r, y + k), (x - r, y));
        path.cubic_to((x - r, y - k), (x - k, y - r), (x, y - r));
        path.cubic_to((x + k, y - r), (x + r, y - k), (x + r, y));
        path.close();
        path
    }

    /// An axis-aligned rectangle from its left, top, right and bottom, px.
    pub fn rect(left: f64, top: f64, right: f64, bottom: f64) -> Self {
        Self::polygon([(left, top), (right, top), (right, bottom), (left, bottom)])
    }

    pub(crate) fn move_to(&mut self, p: Point) {
        self.segments.push(Segment::Move(p));
    }

    pub(crate) fn line_to(&mut self, p: Point) {
        self.segments.push(Segment::Line(p));
    }

    pub(crate) fn quad_to(&mut self, c: Point, p: Point) {
        self.segments.push(Segment::Quad(c, p));
    }

    pub(crate) fn cubic_to(&mut self, c1: Point, c2: Point, p: Point) {
        self.segments.push(Segment::Cubic(c1, c2, p));
    }

    pub fn close(&mut self) {
        self.segments.push(Segment::Close);
    }

    pub fn is_empty(&self) -> bool {
        self.segments.is_empty()
    }

    /// Every point the path names (ends and control points): its hull holds the path.
    pub fn points(&self) -> impl Iterator<Item = Point> + '_ {
        self.segments.iter().flat_map(|s| {
            let (a, b, c) = match *s {
                Segment::Move(p) | Segment::Line(p) => (Some(p), None, None),
                Segment::Quad(c, p) => (Some(c), Some(p), None),
                Segment::Cubic(c1, c2, p) => (Some(c1), Some(c2), Some(p)),
                Segment::Close => (None, None, None),
            };
            a.into_iter().chain(b).chain(c)
        })
    }
}

/// How a path's ends are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cap {
    Butt,
    Round,
    /// Extends half the width past each end (covers whole pixels on pixel-centred lines).
    Square,
}

/// How a path is stroked. Joins are always round: no miter spikes at sharp turns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stroke {
    /// Line width, logical px.
    pub width: f64,
    pub cap: Cap,
    /// Dash and gap lengths, logical px (none: solid).
    pub dash: Option<(f64, f64)>,
}

impl Stroke {
    /// A solid line of `width` px with round ends.
    pub fn round(width: f64) -> Self {
        Self {
            width,
            cap: Cap::Round,
            dash: None,
        }
    }
}

/// Which of the two shipped faces of DejaVu Sans a glyph comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub enum Font {
    /// DejaVu Sans (Book): words, digits, units, operators, π.
    #[default]
    Upright,
    /// DejaVu Sans Oblique: math symbols (θ, τ, t, E, …), as matplotlib's mathtext sets
    /// `$…$` with its default `dejavusans` font set.
    Oblique,
}

/// A glyph of the shipped font at a place on the baseline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlacedGlyph {
    /// Glyph index in `font`.
    pub id: u16,
    /// The face the glyph is from.
    pub font: Font,
    /// Offset of the glyph's origin from the run's origin along the baseline and down, px.
    pub offset: Point,
    /// Byte offset in the run's `text` of the first character this glyph was shaped from
    /// (glyphs of one cluster share it), so a PDF can map glyphs back to text.
    pub cluster: u32,
}

/// Shaped text: glyphs of the shipped fonts laid out from an origin on the baseline.
#[derive(Debug, Clone, PartialEq)]
pub struct TextRun {
    /// The plain text the glyphs were shaped from, markup removed (for PDF text extraction
    /// and SVG labels).
    pub text: String,
    pub glyphs: Vec<PlacedGlyph>,
    /// Baseline origin, px.
    pub origin: Point,
    /// Em size, px.
    pub size: f64,
    /// Rotation about the origin, in quarter turns counter-clockwise on screen (1: reads
    /// upwards, as a y-axis label).
    pub quarter_turns: u8,
    pub color: Color,
}

impl TextRun {
    /// The affine map (a, b, c, d, e, f) from a glyph's font units (y up) to logical px:
    /// x' = a x + c y + e, y' = b x + d y + f.
    pub(crate) fn glyph_transform(&self, glyph: &PlacedGlyph, units_per_em: f64) -> [f64; 6] {
        let s = self.size / units_per_em;
        let (ox, oy) = self.origin;
        let (gx, gy) = glyph.offset;
        // Unrotated: x' = ox + gx + s x, y' = oy + gy − s y; then a rotation about the origin.
        let (cos, sin) = match self.quarter_turns % 4 {
            0 => (1.0, 0.0),
            1 => (0.0, -1.0),
            2 => (-1.0, 0.0),
            _ => (0.0, 1.0),
        };
        // Screen rotation by the angle whose (cos, sin) these are, with +y down.
        let rotate = |x: f64, y: f64| (cos * x - sin * y, sin * x + cos * y);
        let (ax, ay) = rotate(s, 0.0);
        let (cx, cy) = rotate(0.0, -s);
        let (ex, ey) = rotate(gx, gy);
        [ax, ay, cx, cy, ox + ex, oy + ey]
    }
}

/// One thing drawn.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    Fill {
        path: Path,
        color: Color,
    },
    Stroke {
        path: Path,
        color: Color,
        stroke: Stroke,
        /// A frame, tick or grid line: drawn on the device-pixel grid when rasterized, as
        /// matplotlib's Agg snaps them (see [`crate::encode::raster`]). Data never is.
        snap: bool,
    },
    /// A rectangle (left, top, right, bottom, px) filled with a vertical linear gradient
    /// through `stops` (fraction from the bottom edge, 0 to 1, and colour), as a colour
    /// bar: per pixel in a PNG, one shading in a PDF, a `linearGradient` in an SVG.
    Gradient {
        rect: Rect,
        stops: Vec<(f64, Color)>,
    },
    Text(TextRun),
    /// A picture of `width` × `height` pixels (RGB, 8 bits each, row by row from the top)
    /// stretched over the rectangle (left, top, right, bottom), px, each pixel a flat
    /// square: blitted pixel for pixel in a PNG whose device pixels it lines up with, an
    /// `<image>` that viewers do not smooth in an SVG, an image XObject in a PDF.
    Image {
        rect: Rect,
        width: u32,
        height: u32,
        rgb: Vec<u8>,
    },
    /// Items after this are clipped to the rectangle (left, top, right, bottom), px, or no
    /// longer clipped for `None`.
    Clip(Option<Rect>),
}

/// A figure: its logical size (px) and what is drawn on it, first to last.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Scene {
    pub width: f64,
    pub height: f64,
    pub items: Vec<Item>,
    /// What the figure is, in plain words (its title, or its file's stem), for a document
    /// title (the SVG's `<title>`); `None` for none.
    pub title: Option<String>,
    /// The labels of the legend entries drawn, plain text, in the order drawn (a composed
    /// figure's in the order of its panels), for the manifest.
    pub legend: Vec<String>,
}

impl Scene {
    pub fn new(width: f64, height: f64) -> Self {
        Self {
            width,
            height,
            items: Vec::new(),
            title: None,
            legend: Vec::new(),
        }
    }
}

impl Path {
    /// The same path moved by `(dx, dy)` px.
    pub fn moved(&self, (dx, dy): Point) -> Path {
        let m = |(x, y): Point| (x + dx, y + dy);
        Path {
            segments: self
                .segments
                .iter()
                .map(|s| match *s {
                    Segment::Move(p) => Segment::Move(m(p)),
                    Segment::Line(p) => Segment::Line(m(p)),
                    Segment::Quad(c, p) => Segment::Quad(m(c), m(p)),
                    Segment::Cubic(c1, c2, p) => Segment::Cubic(m(c1), m(c2), m(p)),
                    Segment::Close => Segment::Close,
                })
                .collect(),
        }
    }
}

/// The rectangle both hold; an empty one well off the page when they do not meet (a
/// zero-area clip would clip nothing in some encoders).
fn intersect(a: Rect, b: Rect) -> Rect {
    let both = a.intersection(&b);
    if both.right > both.left && both.bottom > both.top {
        both
    } else {
        Rect::new(-2.0, -2.0, -1.0, -1.0)
    }
}

impl Scene {
    /// The clip in force after the last item (`None`: nothing clipped).
    pub fn clip(&self) -> Option<Rect> {
        self.items
            .iter()
            .rev()
            .find_map(|item| match item {
                Item::Clip(rect) => Some(*rect),
                _ => None,
            })
            .flatten()
    }

    /// Draws `other` over this scene with its top-left corner at `offset` px: every path,
    /// text origin, gradient, image and clip moved by it, all of it clipped to `other`'s own
    /// rectangle there (within the clip in force here), and that clip restored after.
    pub fn place(&mut self, other: Scene, offset: Point) {
        let (dx, dy) = offset;
        let outer = self.clip();
        let own = Rect::new(dx, dy, dx + other.width, dy + other.height);
        let within = |rect: Rect| {
            let inside = intersect(rect, own);
            match outer {
                Some(outer) => intersect(inside, outer),
                None => inside,
            }
        };
        self.items.push(Item::Clip(Some(within(own))));
        self.legend.extend(other.legend);
        for item in other.items {
            self.items.push(match item {
                Item::Fill { path, color } => Item::Fill {
                    path: path.moved(offset),
                    color,
                },
                Item::Stroke {
                    path,
                    color,
                    stroke,
                    snap,
                } => Item::Stroke {
                    path: path.moved(offset),
                    color,
                    stroke,
                    snap,
                },
                Item::Gradient { rect, stops } => Item::Gradient {
                    rect: rect.moved(dx, dy),
                    stops,
                },
                Item::Image {
                    rect,
                    width,
                    height,
                    rgb,
                } => Item::Image {
                    rect: rect.moved(dx, dy),
                    width,
                    height,
                    rgb,
                },
                Item::Text(mut run) => {
                    run.origin = (run.origin.0 + dx, run.origin.1 + dy);
                    Item::Text(run)
                }
                Item::Clip(rect) => Item::Clip(Some(within(rect.map_or(own, |r| r.moved(dx, dy))))),
            });
        }
        self.items.push(Item::Clip(outer));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect_item(l: f64, t: f64, r: f64, b: f64) -> Item {
        Item::Fill {
            path: Path::rect(l, t, r, b),
            color: Color::rgb(0, 0, 0),
        }
    }

    #[test]
    fn placing_moves_everything_and_restores_the_clip() {
        let mut panel = Scene::new(10.0, 20.0);
        panel.items.push(rect_item(1.0, 2.0, 3.0, 4.0));
        panel
            .items
            .push(Item::Clip(Some(Rect::new(-5.0, 5.0, 8.0, 30.0))));
        panel.items.push(Item::Gradient {
            rect: Rect::new(0.0, 0.0, 1.0, 1.0),
            stops: vec![(0.0, Color::rgb(1, 2, 3))],
        });
        panel.items.push(Item::Clip(None));
        let mut figure = Scene::new(100.0, 100.0);
        figure
            .items
            .push(Item::Clip(Some(Rect::new(0.0, 0.0, 50.0, 50.0))));
        figure.place(panel, (40.0, 10.0));
        let items = &figure.items;
        // Clipped to the panel's rectangle within the figure's clip.
        assert_eq!(
            items[1],
            Item::Clip(Some(Rect::new(40.0, 10.0, 50.0, 30.0)))
        );
        assert_eq!(items[2], rect_item(41.0, 12.0, 43.0, 14.0));
        // The panel's own clip moved and intersected.
        assert_eq!(
            items[3],
            Item::Clip(Some(Rect::new(40.0, 15.0, 48.0, 30.0)))
        );
        assert!(matches!(
            items[4],
            Item::Gradient { rect, .. } if rect == Rect::new(40.0, 10.0, 41.0, 11.0)
        ));
        // Its "no clip" is its rectangle, and the figure's clip is back after it.
        assert_eq!(
            items[5],
            Item::Clip(Some(Rect::new(40.0, 10.0, 50.0, 30.0)))
        );
        assert_eq!(items[6], Item::Clip(Some(Rect::new(0.0, 0.0, 50.0, 50.0))));
        assert_eq!(figure.clip(), Some(Rect::new(0.0, 0.0, 50.0, 50.0)));
    }
}
