//! The one canvas every figure is drawn on, and the plotters `DrawingBackend` over it.
//!
//! Plotters composes charts (axes, grid, ticks, tick labels) through the backend; data
//! (links, discs, trails, trajectories, lines, arrows) is drawn straight onto the canvas in
//! f64 logical pixels. Both end up, in drawing order, in one [`Scene`], which
//! [`crate::encode::raster`] turns into anti-aliased pixels with tiny-skia and
//! [`crate::encode::svg`] / [`crate::encode::pdf`] into vector files.
//!
//! Plotters' coordinates are whole numbers; so that its marks are not rounded to whole
//! pixels, the backend counts [`SUB`] units per logical pixel.

use std::cell::RefCell;
use std::rc::Rc;

use plotters::prelude::{DrawingArea, IntoDrawingArea};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
    FontTransform,
    text_anchor::{HPos, VPos},
};

use super::scene::{Cap, Color, Item, Path, Point, Scene, Stroke};
use super::style::Theme;
use super::text::{self, Align, Baseline};

use crate::geometry::Rect;

/// Plotters backend units per logical pixel.
pub const SUB: f64 = 16.0;

/// logical px → plotters units.
pub fn units(px: f64) -> i32 {
    (px * SUB).round() as i32
}

/// plotters units → logical px.
pub fn px(units: i32) -> f64 {
    f64::from(units) / SUB
}

/// A figure being drawn. Cloning gives another handle on the same drawing.
#[derive(Clone)]
pub struct Canvas {
    scene: Rc<RefCell<Scene>>,
    theme: Theme,
    /// What the drawers could not fit and left out ("legend", "colour bar"), in order.
    left_out: Rc<RefCell<Vec<&'static str>>>,
    /// The plots' rectangles (left, top, right, bottom), px, as their frames were drawn.
    plots: Rc<RefCell<Vec<Rect>>>,
}

impl Canvas {
    /// An empty canvas of `size` logical px, with the sizes of its size.
    pub fn new(size: (u32, u32)) -> Self {
        Self::sized(
            (f64::from(size.0), f64::from(size.1)),
            Theme::for_size(size),
        )
    }

    /// An empty canvas of `extent` logical px (not necessarily whole), drawn in `theme`'s
    /// sizes.
    pub fn sized(extent: (f64, f64), theme: Theme) -> Self {
        Self {
            scene: Rc::new(RefCell::new(Scene::new(extent.0, extent.1))),
            theme,
            left_out: Rc::default(),
            plots: Rc::default(),
        }
    }

    /// The sizes charts on it are drawn with.
    pub fn theme(&self) -> Theme {
        self.theme
    }

    /// The whole canvas as a plotters drawing area (in [`SUB`] units).
    pub fn area(&self) -> DrawingArea<Canvas, plotters::coord::Shift> {
        self.clone().into_drawing_area()
    }

    /// Logical size, px.
    pub fn size(&self) -> (f64, f64) {
        let scene = self.scene.borrow();
        (scene.width, scene.height)
    }

    /// What has been drawn so far.
    pub fn scene(&self) -> Scene {
        self.scene.borrow().clone()
    }

    /// The drawing, taken out (the canvas is left empty).
    pub fn take(&self) -> Scene {
        let mut scene = self.scene.borrow_mut();
        let empty = Scene::new(scene.width, scene.height);
        std::mem::replace(&mut *scene, empty)
    }

    /// Records that `what` ("legend", "colour bar", "title") did not fit and is not drawn;
    /// each is recorded once.
    pub fn leave_out(&self, what: &'static str) {
        let mut left_out = self.left_out.borrow_mut();
        if !left_out.contains(&what) {
            left_out.push(what);
        }
    }

    /// What has been left out so far ([`Self::leave_out`]).
    pub fn left_out(&self) -> Vec<&'static str> {
        self.left_out.borrow().clone()
    }

    /// Notes that a plot's frame is drawn round `rect` (left, top, right, bottom) px, so
    /// that panels of a composed figure can line their plots up.
    pub fn note_plot(&self, rect: Rect) {
        self.plots.borrow_mut().push(rect);
    }

    /// The plots' rectangles noted so far ([`Self::note_plot`]).
    pub fn plots(&self) -> Vec<Rect> {
        self.plots.borrow().clone()
    }

    /// Notes the labels of a legend's entries as drawn (markup), kept in plain text.
    pub(crate) fn note_legend<'a>(&self, labels: impl IntoIterator<Item = &'a str>) {
        let mut scene = self.scene.borrow_mut();
        scene
            .legend
            .extend(labels.into_iter().map(super::text::plain));
    }

    /// How many items have been drawn.
    pub fn len(&self) -> usize {
        self.scene.borrow().items.len()
    }

    /// Whether nothing has been drawn.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    pub fn push(&self, item: Item) {
        self.scene.borrow_mut().items.push(item);
    }

    pub fn fill(&self, path: Path, color: Color) {
        if !path.is_empty() && color.a > 0.0 {
            self.push(Item::Fill { path, color });
        }
    }

    pub fn stroke(&self, path: Path, color: Color, stroke: Stroke) {
        self.stroke_as(path, color, stroke, false);
    }

    /// [`Self::stroke`] for a frame, tick or grid line: put on the device-pixel grid when
    /// rasterized (data lines never are).
    pub(crate) fn stroke_snapped(&self, path: Path, color: Color, stroke: Stroke) {
        self.stroke_as(path, color, stroke, true);
    }

    fn stroke_as(&self, path: Path, color: Color, stroke: Stroke, snap: bool) {
        if !path.is_empty() && color.a > 0.0 && stroke.width > 0.0 {
            self.push(Item::Stroke {
                path,
                color,
                stroke,
                snap,
            });
        }
    }

    /// Fills the rectangle (left, top, right, bottom) px with a vertical gradient through
    /// `stops` (fraction from the bottom, colour).
    pub fn gradient(&self, rect: Rect, stops: Vec<(f64, Color)>) {
        if !stops.is_empty() && rect.right > rect.left && rect.bottom > rect.top {
            self.push(Item::Gradient { rect, stops });
        }
    }

    /// Draws a picture of `size` (width, height) pixels, RGB row by row from the top,
    /// over the rectangle (left, top, right, bottom) px.
    pub fn image(&self, rect: Rect, size: (u32, u32), rgb: Vec<u8>) {
        let (width, height) = size;
        if width > 0 && height > 0 && rgb.len() == 3 * width as usize * height as usize {
            self.push(Item::Image {
                rect,
                width,
                height,
                rgb,
            });
        }
    }

    /// Fills the whole canvas, and a pixel past its right and bottom edges: a physical
    /// size is rarely whole device pixels (89 × 66 mm at 300 dpi is 1051.2 × 779.5), and
    /// the last row and column of the PNG would otherwise be half background, half nothing.
    pub fn clear(&self, color: Color) {
        let (w, h) = self.size();
        self.fill(Path::rect(0.0, 0.0, w + 1.0, h + 1.0), color);
    }

    /// Clips what follows to (left, top, right, bottom) px, or stops clipping.
    pub fn clip(&self, rect: Option<Rect>) {
        self.push(Item::Clip(rect));
    }

    /// `text` at em `size` px with its `align` end and `baseline` at `anchor`, turned
    /// `quarter_turns` counter-clockwise; returns its width, px.
    pub fn text(
        &self,
        text: &str,
        anchor: Point,
        size: f64,
        color: Color,
        (align, baseline): (Align, Baseline),
        quarter_turns: u8,
    ) -> f64 {
        let shaped = text::shape(text, size);
        let width = shaped.width;
        if !shaped.glyphs.is_empty() {
            self.push(Item::Text(shaped.place(
                anchor,
                align,
                baseline,
                quarter_turns,
                color,
            )));
        }
        width
    }
}

/// Never happens: recording cannot fail.
#[derive(Debug, thiserror::Error)]
#[error("canvas error")]
pub struct CanvasError;

fn color(c: BackendColor) -> Color {
    Color::rgb(c.rgb.0, c.rgb.1, c.rgb.2).alpha(c.alpha)
}

/// A plotters coordinate in logical px.
fn to_px((x, y): BackendCoord) -> Point {
    (px(x), px(y))
}

impl DrawingBackend for Canvas {
    type ErrorType = CanvasError;

    fn get_size(&self) -> (u32, u32) {
        let (w, h) = self.size();
        (units(w) as u32, units(h) as u32)
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<CanvasError>> {
        Ok(())
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<CanvasError>> {
        Ok(())
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        c: BackendColor,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        let (x, y) = to_px(point);
        let half = 0.5 / SUB;
        self.fill(Path::rect(x - half, y - half, x + half, y + half), color(c));
        Ok(())
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        // Plotters draws only the axes' mesh here: grid lines, ticks, axis lines.
        self.stroke_snapped(
            Path::polyline([to_px(from), to_px(to)]),
            color(style.color()),
            Stroke {
                width: style.stroke_width() as f64 / SUB,
                cap: Cap::Square,
                dash: None,
            },
        );
        Ok(())
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        let (l, t) = to_px(upper_left);
        let (r, b) = to_px(bottom_right);
        let path = Path::rect(l, t, r, b);
        if fill {
            self.fill(path, color(style.color()));
        } else {
            self.stroke_snapped(
                path,
                color(style.color()),
                Stroke {
                    width: style.stroke_width() as f64 / SUB,
                    cap: Cap::Square,
                    dash: None,
                },
            );
        }
        Ok(())
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        // Mesh lines (grid, ticks); snapped only where straight and axis-aligned.
        self.stroke_snapped(
            Path::polyline(path.into_iter().map(to_px)),
            color(style.color()),
            Stroke::round(style.stroke_width() as f64 / SUB),
        );
        Ok(())
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        let path = Path::circle(to_px(center), f64::from(radius) / SUB);
        if fill {
            self.fill(path, color(style.color()));
        } else {
            self.stroke(
                path,
                color(style.color()),
                Stroke::round(style.stroke_width() as f64 / SUB),
            );
        }
        Ok(())
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.fill(
            Path::polygon(vert.into_iter().map(to_px)),
            color(style.color()),
        );
        Ok(())
    }

    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        let anchor = style.anchor();
        let align = match anchor.h_pos {
            HPos::Left => Align::Start,
            HPos::Center => Align::Centre,
            HPos::Right => Align::End,
        };
        let baseline = match anchor.v_pos {
            VPos::Top => Baseline::Top,
            VPos::Center => Baseline::Middle,
            VPos::Bottom => Baseline::Bottom,
        };
        // Plotters turns text clockwise (on screen) for Rotate90.
        let quarter_turns = match style.transform() {
            FontTransform::None => 0,
            FontTransform::Rotate90 => 3,
            FontTransform::Rotate180 => 2,
            FontTransform::Rotate270 => 1,
        };
        self.text(
            text,
            to_px(pos),
            style.size() / SUB,
            color(style.color()),
            (align, baseline),
            quarter_turns,
        );
        Ok(())
    }

    fn estimate_text_size<TStyle: BackendTextStyle>(
        &self,
        text: &str,
        style: &TStyle,
    ) -> Result<(u32, u32), DrawingErrorKind<CanvasError>> {
        let (w, h) = text::measure(text, style.size() / SUB);
        Ok((units(w).max(0) as u32, units(h).max(0) as u32))
    }
}
