//! A `figure` output: other stills of the scenario as the lettered panels of one figure.
//!
//! The figure's area below its title is cut into a grid of `layout` cells on whole device
//! pixels. Each panel's data is prepared by its kind's room for its cell (at the cell's
//! device pixels: whatever is sampled by pixel is fine enough for the panel, which is drawn
//! no larger), drawn in the figure's sizes without its own title, and placed into the
//! figure's one scene, so a PDF or SVG stays vector with real text. Panels of one row are
//! then shrunk so that their plots share top and bottom edges, and panels of one column
//! so that their plots share left and right edges (as matplotlib's constrained layout lines
//! them up); a letter (a), (b) … stands in each cell's top-left corner, above its plot.

use crate::draw::style;
use crate::draw::text::{self, Align, Baseline};
use crate::geometry::Rect;
use crate::scenario::{Composed, Output};

use super::figure::{Drawn, Figure};
use super::still::{Prepared, Still, still_of};
use super::{Drawing, RenderError, Sheet};

/// One panel's figure data, prepared by its kind's room.
type Panel = Box<dyn Prepared>;

impl Still for Composed {
    /// A composed figure is not a panel (the scenario's check lets only other stills be).
    fn prepare(
        &self,
        drawing: &Drawing<'_>,
        output: &Output,
        _sheet: &Sheet,
        _title: Option<String>,
    ) -> Result<Panel, RenderError> {
        Err(drawing.failure(output, "a panel must be a still"))
    }

    fn draw(&self, drawing: &Drawing<'_>, output: &Output) -> Result<Figure, RenderError> {
        draw(drawing, output, self)
    }
}

/// How far a panel's sheet stands in from its cell's (below its letter), px: left, top,
/// right, bottom.
type Insets = [f64; 4];

/// Rounds of lining the plots up (a plot's distance from its sheet's edges hardly changes
/// when the sheet shrinks by a few px; a second round takes up what does).
const ROUNDS: usize = 3;

/// The letter of the `k`-th panel: (a) … (z).
pub fn letter(k: usize) -> String {
    format!("({})", char::from(b'a' + (k % 26) as u8))
}

/// The grid of a composed figure's cells, on whole device pixels.
struct Grid {
    /// Each panel's cell below its letter: left, top, right, bottom, px.
    cells: Vec<Rect>,
    /// The height of the letters' band above each cell, px (0 without letters).
    band: f64,
    rows: usize,
    columns: usize,
    scale: f64,
    theme: style::Theme,
}

impl Grid {
    /// The cells of `spec`'s panels on `sheet` below `top` px.
    fn new(sheet: &Sheet, top: f64, spec: &Composed) -> Self {
        let (width, height) = sheet.extent;
        let (rows, columns) = (spec.layout.0 as usize, spec.layout.1 as usize);
        let mut grid = Grid {
            cells: Vec::new(),
            band: 0.0,
            rows,
            columns,
            scale: sheet.scale,
            theme: sheet.theme,
        };
        let edges = |from: f64, to: f64, count: usize| -> Vec<f64> {
            (0..=count)
                .map(|i| {
                    if i == count {
                        to
                    } else {
                        grid.snap(from + (to - from) * i as f64 / count as f64)
                    }
                })
                .collect()
        };
        let xs = edges(0.0, width, columns);
        let ys = edges(top, height, rows);
        // Room for the letters above the plots: a line and a gap.
        let band = if spec.letters {
            grid.snap(text::line_height(grid.theme.font) + grid.theme.gap)
        } else {
            0.0
        };
        grid.cells = (0..spec.panels.len())
            .map(|k| {
                let (r, c) = (k / columns, k % columns);
                Rect::new(xs[c], ys[r] + band, xs[c + 1], ys[r + 1])
            })
            .collect();
        grid.band = band;
        grid
    }

    /// `v` px on whole device pixels, so that every panel's pixels fall as they would alone.
    fn snap(&self, v: f64) -> f64 {
        crate::geometry::on_device_pixel(v, self.scale)
    }

    /// The sheet of panel `k` standing `insets` in from its cell.
    fn sheet(&self, k: usize, insets: &Insets) -> Sheet {
        let (l, t, r, b) = self.cells[k].sides();
        Sheet {
            extent: (
                (r - l - insets[0] - insets[2]).max(1.0),
                (b - t - insets[1] - insets[3]).max(1.0),
            ),
            scale: self.scale,
            theme: self.theme,
        }
    }
}

/// Composes the panels of `spec` into `output`'s figure.
pub fn draw(
    drawing: &Drawing<'_>,
    output: &Output,
    spec: &Composed,
) -> Result<Figure, RenderError> {
    let sheet = Sheet::of(output);
    let theme = sheet.theme;
    let canvas = sheet.canvas();
    canvas.clear(style::BACKGROUND.into());
    let top = match &output.title {
        Some(title) => {
            let below = crate::draw::axes::heading_or(
                &canvas,
                &text::literal(title),
                theme.title,
                style::INK.into(),
                theme.pad,
                &theme,
                "title",
            );
            // The cells' own padding stands below the title, on a whole device pixel.
            crate::geometry::on_device_pixel((below - theme.pad).max(0.0), sheet.scale)
        }
        None => 0.0,
    };
    let mut left_out: Vec<String> = canvas.left_out().iter().map(|s| s.to_string()).collect();
    let grid = Grid::new(&sheet, top, spec);
    let (insets, drawn) = lay_out(drawing, output, spec, &grid)?;
    let mut scene = canvas.take();
    for (k, panel) in drawn.into_iter().enumerate() {
        let file = drawing.scenario.outputs[spec.panels[k]].file.display();
        left_out.extend(
            panel
                .left_out
                .iter()
                .map(|what| format!("{what} of {file}")),
        );
        let (l, t, _, _) = grid.cells[k].sides();
        scene.place(panel.scene, (l + insets[k][0], t + insets[k][1]));
    }
    if spec.letters {
        for (k, cell) in grid.cells.iter().enumerate() {
            let (l, t, _, _) = cell.sides();
            let shaped = text::shape(&letter(k), theme.font);
            scene
                .items
                .push(crate::draw::scene::Item::Text(shaped.place(
                    (l + theme.pad, t - grid.band + theme.pad),
                    Align::Start,
                    Baseline::Top,
                    0,
                    style::INK.into(),
                )));
        }
    }
    drawing.warn_left_out(output, &left_out);
    Ok(Figure::new(drawing, output, scene, output.title.as_deref()))
}

/// Each panel prepared for its cell and drawn where it finally stands: the insets that
/// line the plots up, and the drawn panels.
fn lay_out(
    drawing: &Drawing<'_>,
    output: &Output,
    spec: &Composed,
    grid: &Grid,
) -> Result<(Vec<Insets>, Vec<Drawn>), RenderError> {
    let unset: Insets = [0.0; 4];
    let mut prepared = Vec::with_capacity(spec.panels.len());
    for (k, &index) in spec.panels.iter().enumerate() {
        let panel = &drawing.scenario.outputs[index];
        prepared.push(prepare(drawing, panel, &grid.sheet(k, &unset))?);
    }
    let draw = |prepared: &[Panel], k: usize, insets: &Insets| {
        draw_panel(drawing, output, spec, grid, &prepared[k], k, insets)
    };
    let count = grid.cells.len();
    let mut insets: Vec<Insets> = vec![unset; count];
    let mut drawn: Vec<Drawn> = (0..count)
        .map(|k| draw(&prepared, k, &insets[k]))
        .collect::<Result<_, _>>()?;
    for _ in 0..ROUNDS {
        let wanted = lined_up(
            &grid.cells,
            &insets,
            &drawn,
            (grid.rows, grid.columns),
            |v| grid.snap(v),
        );
        if wanted == insets {
            break;
        }
        for k in 0..count {
            if wanted[k] != insets[k] {
                insets[k] = wanted[k];
                drawn[k] = draw(&prepared, k, &insets[k])?;
            }
        }
    }
    // Basin maps refined at the device pixels of their plots where they finally stand
    // (the layout does not depend on the refinement, so lining up could use the cells).
    for k in 0..count {
        let panel = &drawing.scenario.outputs[spec.panels[k]];
        if prepared[k].finish(drawing, panel, &grid.sheet(k, &insets[k]))? {
            drawn[k] = draw(&prepared, k, &insets[k])?;
        }
    }
    Ok((insets, drawn))
}

/// Panel `k` of `output` drawn on its cell's sheet standing `insets` in.
fn draw_panel(
    drawing: &Drawing<'_>,
    output: &Output,
    spec: &Composed,
    grid: &Grid,
    prepared: &Panel,
    k: usize,
    insets: &Insets,
) -> Result<Drawn, RenderError> {
    let panel = &drawing.scenario.outputs[spec.panels[k]];
    let panel_sheet = grid.sheet(k, insets);
    // An arm's layout is its sheet's: laid out again on the panel's.
    let relaid = prepared.on(&panel_sheet);
    relaid
        .as_ref()
        .unwrap_or(prepared)
        .figure()
        .drawn_on(panel, &panel_sheet)
        .map_err(|e| drawing.failure(output, format!("panel {}: {e}", panel.file.display())))
}

/// The data of `panel`'s figure for `sheet`, untitled (its letter names it).
fn prepare(drawing: &Drawing<'_>, panel: &Output, sheet: &Sheet) -> Result<Panel, RenderError> {
    match still_of(&panel.kind) {
        Some(still) => still.prepare(drawing, panel, sheet, None),
        // The scenario's check lets only stills be panels.
        None => Err(drawing.failure(panel, "a panel must be a still")),
    }
}

/// The insets that line the plots up: in each row their tops and bottoms at the row's
/// lowest top and highest bottom, and, with more than one row, in each column their left
/// and right edges at the column's innermost. A panel without a plot keeps its insets.
fn lined_up(
    cells: &[Rect],
    insets: &[Insets],
    drawn: &[Drawn],
    (rows, columns): (usize, usize),
    snap: impl Fn(f64) -> f64,
) -> Vec<Insets> {
    // Each plot's (union's) distance from its cell's edges: left, top, right, bottom.
    let margins: Vec<Option<Insets>> = drawn
        .iter()
        .zip(cells)
        .zip(insets)
        .map(|((panel, cell), inset)| {
            let (l, t, r, b) = cell.sides();
            let (pl, pt, pr, pb) = panel
                .plots
                .iter()
                .copied()
                .reduce(|a, p| a.union(&p))?
                .sides();
            let (w, h) = (r - l - inset[0] - inset[2], b - t - inset[1] - inset[3]);
            Some([
                inset[0] + pl,
                inset[1] + pt,
                inset[2] + (w - pr),
                inset[3] + (h - pb),
            ])
        })
        .collect();
    let mut wanted = insets.to_vec();
    // Sides 1 and 3 (top, bottom) along rows; 0 and 2 (left, right) along columns.
    let groups: Vec<(Vec<usize>, [usize; 2])> = (0..rows)
        .map(|r| ((r * columns..(r + 1) * columns).collect(), [1, 3]))
        .chain(
            (0..columns)
                .filter(|_| rows > 1)
                .map(|c| ((0..rows).map(|r| r * columns + c).collect(), [0, 2])),
        )
        .collect();
    for (members, sides) in groups {
        let members: Vec<usize> = members
            .into_iter()
            .filter(|&k| k < cells.len() && margins[k].is_some())
            .collect();
        for side in sides {
            let target = members
                .iter()
                .filter_map(|&k| margins[k].map(|m| m[side]))
                .fold(f64::NEG_INFINITY, f64::max);
            for &k in &members {
                let Some(margin) = margins[k] else { continue };
                wanted[k][side] = snap(insets[k][side] + (target - margin[side]));
            }
        }
    }
    wanted
}
