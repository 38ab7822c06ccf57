//! A plot's ink on a coarse grid, which matplotlib's `loc="best"` scores legend spots by.

use super::super::scene::{Item, Path, Point, Segment};
use super::super::style::Theme;

use crate::geometry::Rect;

/// What has been drawn in a plot, on a coarse grid of cells: which cells hold data (lines,
/// manifolds, markers, region edges) and which only the background field (arrows).
#[derive(Debug, Clone)]
pub struct Ink {
    plot: Rect,
    cell: f64,
    columns: usize,
    rows: usize,
    data: Vec<bool>,
    background: Vec<bool>,
}

impl Ink {
    /// An empty grid over `plot` (px) in cells of a quarter em.
    pub fn new(plot: Rect, theme: &Theme) -> Self {
        let cell = (0.25 * theme.font).max(0.5);
        let columns = ((plot.width() / cell).ceil().max(1.0) as usize).min(4096);
        let rows = ((plot.height() / cell).ceil().max(1.0) as usize).min(4096);
        Self {
            plot,
            cell,
            columns,
            rows,
            data: vec![false; columns * rows],
            background: vec![false; columns * rows],
        }
    }

    /// Marks the ink of `items` (strokes along their paths, small fills over their
    /// bounds; fills as large as a fifth of the plot are its background and left out),
    /// as data or as background.
    pub fn add(&mut self, items: &[Item], data: bool) {
        let area = self.plot.width() * self.plot.height();
        for item in items {
            match item {
                Item::Stroke { path, .. } => self.stroke(path, data),
                Item::Fill { path, .. } => {
                    let bbox = bounds(path);
                    if bbox.width() * bbox.height() < 0.2 * area {
                        self.fill_rect(bbox, data);
                    }
                }
                Item::Gradient { .. } | Item::Image { .. } | Item::Text(_) | Item::Clip(_) => {}
            }
        }
    }

    fn mark(&mut self, (x, y): Point, data: bool) {
        let (l, t, r, b) = self.plot.sides();
        if !(x >= l && x <= r && y >= t && y <= b) {
            return;
        }
        let i = (((x - l) / self.cell) as usize).min(self.columns - 1);
        let j = (((y - t) / self.cell) as usize).min(self.rows - 1);
        let grid = if data {
            &mut self.data
        } else {
            &mut self.background
        };
        grid[j * self.columns + i] = true;
    }

    fn fill_rect(&mut self, rect: Rect, data: bool) {
        let (x0, y0, x1, y1) = rect.sides();
        let step = 0.5 * self.cell;
        let mut y = y0;
        while y <= y1 + 1e-9 {
            let mut x = x0;
            while x <= x1 + 1e-9 {
                self.mark((x, y), data);
                x += step;
            }
            self.mark((x1, y), data);
            y += step;
        }
        self.mark((x1, y1), data);
    }

    fn line(&mut self, a: Point, b: Point, data: bool) {
        let length = (b.0 - a.0).hypot(b.1 - a.1);
        if !length.is_finite() {
            return;
        }
        let steps = ((length / (0.5 * self.cell)).ceil() as usize).clamp(1, 100_000);
        for k in 0..=steps {
            let f = k as f64 / steps as f64;
            self.mark((a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1)), data);
        }
    }

    fn stroke(&mut self, path: &Path, data: bool) {
        let mut at = (0.0, 0.0);
        let mut start = at;
        for segment in &path.segments {
            match *segment {
                Segment::Move(p) => {
                    at = p;
                    start = p;
                    self.mark(p, data);
                }
                Segment::Line(p) => {
                    self.line(at, p, data);
                    at = p;
                }
                Segment::Quad(c, p) => {
                    let mut previous = at;
                    for k in 1..=8 {
                        let u = f64::from(k) / 8.0;
                        let v = 1.0 - u;
                        let q = (
                            v * v * at.0 + 2.0 * u * v * c.0 + u * u * p.0,
                            v * v * at.1 + 2.0 * u * v * c.1 + u * u * p.1,
                        );
                        self.line(previous, q, data);
                        previous = q;
                    }
                    at = p;
                }
                Segment::Cubic(c1, c2, p) => {
                    let mut previous = at;
                    for k in 1..=8 {
                        let u = f64::from(k) / 8.0;
                        let v = 1.0 - u;
                        let q = (
                            v * v * v * at.0
                                + 3.0 * u * v * v * c1.0
                                + 3.0 * u * u * v * c2.0
                                + u * u * u * p.0,
                            v * v * v * at.1
                                + 3.0 * u * v * v * c1.1
                                + 3.0 * u * u * v * c2.1
                                + u * u * u * p.1,
                        );
                        self.line(previous, q, data);
                        previous = q;
                    }
                    at = p;
                }
                Segment::Close => {
                    self.line(at, start, data);
                    at = start;
                }
            }
        }
    }

    /// Cells of data and of background ink in `rect` (px).
    pub fn count(&self, rect: Rect) -> (usize, usize) {
        let (x0, y0, x1, y1) = rect.sides();
        let (l, t, _, _) = self.plot.sides();
        let clamp = |v: f64, n: usize| (v.max(0.0) as usize).min(n);
        let (i0, i1) = (
            clamp(((x0 - l) / self.cell).floor(), self.columns),
            clamp(((x1 - l) / self.cell).ceil(), self.columns),
        );
        let (j0, j1) = (
            clamp(((y0 - t) / self.cell).floor(), self.rows),
            clamp(((y1 - t) / self.cell).ceil(), self.rows),
        );
        let (mut data, mut background) = (0, 0);
        for j in j0..j1 {
            for i in i0..i1 {
                let k = j * self.columns + i;
                data += usize::from(self.data[k]);
                background += usize::from(self.background[k]);
            }
        }
        (data, background)
    }
}

/// A path's bounding box (left, top, right, bottom), px.
fn bounds(path: &Path) -> Rect {
    path.points().fold(
        Rect::new(
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ),
        |r, (x, y)| Rect::new(r.left.min(x), r.top.min(y), r.right.max(x), r.bottom.max(y)),
    )
}
