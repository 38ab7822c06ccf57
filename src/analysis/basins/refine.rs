//! A basin map at the pixels of a picture: where the centre of every pixel of a grid ends,
//! found adaptively, and where pixels on a region's edge are split between regions.
//!
//! Classifying every pixel of a 600 × 450 map would be nine times the work of a 200 × 150
//! grid, and most of it spent inside regions whose fate is plain. Instead:
//!
//! 1. a coarse lattice of pixel centres, every [`COARSE`] pixels (and the last row and
//!    column), is classified;
//! 2. each lattice cell whose four corners do not all end alike is split in four (its
//!    edges' midpoints and its centre classified), and so on down to cells one pixel
//!    across; a cell whose corners agree is guessed to end as they do inside;
//! 3. wherever a classified pixel ends otherwise than a guessed neighbour (a boundary that
//!    slipped between two corners), that neighbour is classified too, and so outward
//!    until no classified pixel borders a guess it contradicts;
//! 4. every pixel a neighbour of which ends otherwise is an edge pixel: its four corners
//!    are classified too (each shared by up to four edge pixels), for its coverage.
//!
//! Every start goes through [`Classifier::fate`], in parallel batches, so a pixel's fate
//! is what a basin map cell at its centre would have. Regions thinner than the coarse
//! lattice's spacing that touch no other boundary can be missed; the shipped maps' regions
//! are many times wider.

use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;

use crate::deadline::Cancel;
use crate::geometry::Rect;
use crate::ode::SolverError;
use crate::scenario::{Basins, Scenario};
use crate::trajectory::RunError;

use super::{Attractor, Classifier};

/// Spacing of the first lattice, px (a power of two: its cells halve down to one pixel).
pub const COARSE: u32 = 8;

/// Device pixels over a view of (θ, θ̇): `size` columns × rows, column 0 at the left, row
/// 0 at the top (as images are). Pixel (i, j) covers θ from `theta.0 + i·dθ` to
/// `theta.0 + (i + 1)·dθ`, dθ = (theta.1 − theta.0)/columns, and θ̇ likewise from
/// `omega.0` (the top edge's θ̇) down.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelGrid {
    pub size: (u32, u32),
    /// θ at the left edge of column 0 and at the right edge of the last, rad.
    pub theta: (f64, f64),
    /// θ̇ at the top edge of row 0 and at the bottom edge of the last, rad/s.
    pub omega: (f64, f64),
}

impl PixelGrid {
    /// The whole device pixels that cover `plot` (left, top, right, bottom, device px, not
    /// necessarily whole) where θ from `theta.0` to `theta.1` runs left to right and θ̇
    /// from `omega.0` to `omega.1` bottom to top; `None` for an empty plot.
    pub fn covering(rect: Rect, theta: (f64, f64), omega: (f64, f64)) -> Option<Self> {
        let (l, t, r, b) = rect.sides();
        if !(r - l > 0.0 && b - t > 0.0) {
            return None;
        }
        // Within rounding of a pixel edge is on it.
        let (low, high) = (|v: f64| (v + 1e-6).floor(), |v: f64| (v - 1e-6).ceil());
        let (x0, x1, y0, y1) = (low(l), high(r), low(t), high(b));
        let x = |px: f64| theta.0 + (px - l) / (r - l) * (theta.1 - theta.0);
        let y = |px: f64| omega.1 - (px - t) / (b - t) * (omega.1 - omega.0);
        Some(Self {
            size: ((x1 - x0).max(1.0) as u32, (y1 - y0).max(1.0) as u32),
            theta: (x(x0), x(x1)),
            omega: (y(y0), y(y1)),
        })
    }

    /// (θ, θ̇) at `(x, y)` in pixels from the grid's top-left corner.
    pub fn at(&self, (x, y): (f64, f64)) -> (f64, f64) {
        let (columns, rows) = (f64::from(self.size.0), f64::from(self.size.1));
        (
            self.theta.0 + x / columns * (self.theta.1 - self.theta.0),
            self.omega.0 + y / rows * (self.omega.1 - self.omega.0),
        )
    }

    /// The centre of pixel (i, j).
    pub fn centre(&self, i: u32, j: u32) -> (f64, f64) {
        self.at((f64::from(i) + 0.5, f64::from(j) + 0.5))
    }

    fn pixels(&self) -> usize {
        self.size.0 as usize * self.size.1 as usize
    }
}

/// A basin map at pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct RefinedMap {
    pub grid: PixelGrid,
    /// The attractors found, in order (indexed by `centres` and `edges`).
    pub attractors: Vec<Attractor>,
    /// For each pixel, row by row from the top, where its centre ends (an index into
    /// `attractors`): classified, or guessed inside a lattice cell whose corners agree.
    pub centres: Vec<u16>,
    /// The edge pixels, by index ascending.
    pub edges: Vec<Edge>,
    /// How many starts were classified.
    pub classified: u64,
}

impl RefinedMap {
    /// Where pixel `pixel`'s centre ends (`None` past the last pixel).
    pub fn centre(&self, pixel: usize) -> Option<Attractor> {
        let k = self.centres.get(pixel)?;
        self.attractors.get(usize::from(*k)).copied()
    }
}

/// A pixel a neighbour of which (of eight) ends otherwise, and where its corners end.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Edge {
    /// Its index, row by row from the top.
    pub pixel: u32,
    /// Where its centre ends (as in `centres`).
    pub centre: u16,
    /// Where its top-left, top-right, bottom-left and bottom-right corners end.
    pub corners: [u16; 4],
}

/// Not yet classified nor guessed.
const UNKNOWN: u16 = u16::MAX;

/// Where the pixels of `grid` end for the arm of `spec` (its joint and horizon), counting
/// the starts classified in `done`; `cancel` is read before each start, as for a map.
pub fn refine_counting(
    scenario: &Scenario,
    spec: &Basins,
    grid: &PixelGrid,
    cancel: Cancel,
    done: &AtomicU64,
) -> Result<RefinedMap, RunError> {
    let classifier = Classifier::new(scenario, spec.joint, cancel);
    let mut work = Work {
        grid: *grid,
        fate: vec![UNKNOWN; grid.pixels()],
        classified: vec![false; grid.pixels()],
        attractors: Vec::new(),
        count: 0,
    };
    let classify = |points: &[(f64, f64)]| -> Result<Vec<Attractor>, SolverError> {
        points
            .par_iter()
            .map(|&start| {
                cancel
                    .check()
                    .map_err(|_| SolverError::TimedOut { t: 0.0 })?;
                let fate = classifier.fate(start, spec.horizon)?;
                done.fetch_add(1, Ordering::Relaxed);
                Ok(fate.attractor)
            })
            .collect()
    };
    let edges = work.run(&classify).map_err(|reason| RunError {
        file: scenario.path.clone(),
        reason,
    })?;
    Ok(RefinedMap {
        grid: *grid,
        attractors: work.attractors,
        centres: work.fate,
        edges,
        classified: work.count,
    })
}

type Classify<'a> = dyn Fn(&[(f64, f64)]) -> Result<Vec<Attractor>, SolverError> + 'a;

/// The refinement's state: each pixel's fate index (or [`UNKNOWN`]) and whether it was
/// classified rather than guessed.
struct Work {
    grid: PixelGrid,
    fate: Vec<u16>,
    classified: Vec<bool>,
    attractors: Vec<Attractor>,
    count: u64,
}

/// A lattice cell: its corner pixels' columns (left, right) and rows (top, bottom), all
/// included.
type Cell = Rect<u32>;

impl Work {
    fn index(&self, i: u32, j: u32) -> usize {
        j as usize * self.grid.size.0 as usize + i as usize
    }

    fn intern(&mut self, attractor: Attractor) -> u16 {
        match self.attractors.iter().position(|&a| a == attractor) {
            Some(k) => k as u16,
            None => {
                // More kinds than an index holds (65 535 wells in view) share the last.
                if self.attractors.len() < usize::from(UNKNOWN) - 1 {
                    self.attractors.push(attractor);
                }
                (self.attractors.len() - 1) as u16
            }
        }
    }

    /// Classifies the centres of `pixels` (each once; known ones are skipped).
    fn classify(
        &mut self,
        pixels: &[(u32, u32)],
        classify: &Classify<'_>,
    ) -> Result<Vec<usize>, SolverError> {
        let mut todo: Vec<usize> = Vec::new();
        for &(i, j) in pixels {
            let k = self.index(i, j);
            if !self.classified[k] {
                self.classified[k] = true;
                todo.push(k);
            }
        }
        let columns = self.grid.size.0 as usize;
        let starts: Vec<(f64, f64)> = todo
            .iter()
            .map(|&k| self.grid.centre((k % columns) as u32, (k / columns) as u32))
            .collect();
        let fates = classify(&starts)?;
        self.count += fates.len() as u64;
        for (&k, attractor) in todo.iter().zip(fates) {
            self.fate[k] = self.intern(attractor);
        }
        Ok(todo)
    }

    /// Steps 1 to 4 of the module's description; the edge pixels and their points.
    fn run(&mut self, classify: &Classify<'_>) -> Result<Vec<Edge>, SolverError> {
        let (columns, rows) = self.grid.size;
        let lines = |n: u32| -> Vec<u32> {
            let mut at: Vec<u32> = (0..n).step_by(COARSE as usize).collect();
            if at.last() != Some(&(n - 1)) {
                at.push(n - 1);
            }
            at
        };
        let (xs, ys) = (lines(columns), lines(rows));
        let lattice: Vec<(u32, u32)> = ys
            .iter()
            .flat_map(|&j| xs.iter().map(move |&i| (i, j)))
            .collect();
        self.classify(&lattice, classify)?;
        let mut cells: Vec<Cell> = ys
            .windows(2)
            .flat_map(|y| {
                xs.windows(2)
                    .map(move |x| Rect::new(x[0], y[0], x[1], y[1]))
            })
            .collect();
        // A single row or column of pixels has no cells: its lattice line is all there is.
        if xs.len() == 1 || ys.len() == 1 {
            cells.clear();
            let line: Vec<(u32, u32)> = (0..rows)
                .flat_map(|j| (0..columns).map(move |i| (i, j)))
                .collect();
            self.classify(&line, classify)?;
        }
        let mut uniform: Vec<Cell> = Vec::new();
        while !cells.is_empty() {
            let mut split = Vec::new();
            let mut points = Vec::new();
            for cell in &cells {
                let (x0, y0, x1, y1) = cell.sides();
                let corners = [(x0, y0), (x1, y0), (x0, y1), (x1, y1)]
                    .map(|(i, j)| self.fate[self.index(i, j)]);
                if corners.iter().all(|&c| c == corners[0]) {
                    uniform.push(Rect::new(x0, y0, x1, y1));
                    continue;
                }
                let (xm, ym) = ((x0 + x1) / 2, (y0 + y1) / 2);
                let xs: &[u32] = if x1 - x0 > 1 {
                    &[x0, xm, x1]
                } else {
                    &[x0, x1]
                };
                let ys: &[u32] = if y1 - y0 > 1 {
                    &[y0, ym, y1]
                } else {
                    &[y0, y1]
                };
                if xs.len() == 2 && ys.len() == 2 {
                    continue; // one pixel across: its corners are all classified
                }
                for &j in ys {
                    for &i in xs {
                        points.push((i, j));
                    }
                }
                for y in ys.windows(2) {
                    for x in xs.windows(2) {
                        split.push(Rect::new(x[0], y[0], x[1], y[1]));
                    }
                }
            }
            self.classify(&points, classify)?;
            cells = split;
        }
        // Guesses: the inside of a cell whose corners agree ends as they do.
        for cell in &uniform {
            let (x0, y0, x1, y1) = cell.sides();
            let guess = self.fate[self.index(x0, y0)];
            for j in y0..=y1 {
                for i in x0..=x1 {
                    let k = self.index(i, j);
                    if self.fate[k] == UNKNOWN {
                        self.fate[k] = guess;
                    }
                }
            }
        }
        self.flood(classify)?;
        self.edge_points(classify)
    }

    /// The pixels around (i, j), itself left out.
    fn around(&self, i: u32, j: u32) -> impl Iterator<Item = (u32, u32)> + use<> {
        let (columns, rows) = self.grid.size;
        (-1i64..=1)
            .flat_map(|dy| (-1i64..=1).map(move |dx| (dx, dy)))
            .filter(|&d| d != (0, 0))
            .filter_map(move |(dx, dy)| {
                let (x, y) = (i64::from(i) + dx, i64::from(j) + dy);
                (x >= 0 && y >= 0 && x < i64::from(columns) && y < i64::from(rows))
                    .then_some((x as u32, y as u32))
            })
    }

    /// Step 3: classifies guessed pixels next to pixels that end otherwise, outward,
    /// until every pair of neighbours that end differently is classified.
    fn flood(&mut self, classify: &Classify<'_>) -> Result<(), SolverError> {
        let columns = self.grid.size.0;
        // Every pixel at first, then those just classified.
        let mut frontier: Option<Vec<usize>> = None;
        loop {
            let mut next: Vec<(u32, u32)> = Vec::new();
            let mut queued = std::collections::HashSet::new();
            let all = 0..self.fate.len();
            let pixels: Box<dyn Iterator<Item = usize>> = match &frontier {
                None => Box::new(all),
                Some(just) => Box::new(just.iter().copied()),
            };
            for k in pixels {
                let (i, j) = ((k % columns as usize) as u32, (k / columns as usize) as u32);
                for (x, y) in self.around(i, j) {
                    let n = self.index(x, y);
                    if self.fate[n] != self.fate[k] {
                        for (p, (a, b)) in [(k, (i, j)), (n, (x, y))] {
                            if !self.classified[p] && queued.insert(p) {
                                next.push((a, b));
                            }
                        }
                    }
                }
            }
            if next.is_empty() {
                break;
            }
            next.sort_unstable_by_key(|&(i, j)| (j, i));
            frontier = Some(self.classify(&next, classify)?);
        }
        Ok(())
    }

    /// Step 4: the corners of every edge pixel (shared by up to four of them).
    fn edge_points(&mut self, classify: &Classify<'_>) -> Result<Vec<Edge>, SolverError> {
        let (columns, rows) = self.grid.size;
        let edge: Vec<usize> = (0..self.fate.len())
            .filter(|&k| {
                let (i, j) = ((k % columns as usize) as u32, (k / columns as usize) as u32);
                self.around(i, j)
                    .any(|(x, y)| self.fate[self.index(x, y)] != self.fate[k])
            })
            .collect();
        let corner = |x: u32, y: u32| y as usize * (columns as usize + 1) + x as usize;
        let corners_of = |k: usize| {
            let (i, j) = ((k % columns as usize) as u32, (k / columns as usize) as u32);
            [(i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1)]
        };
        let mut fate = vec![UNKNOWN; (columns as usize + 1) * (rows as usize + 1)];
        let mut todo: Vec<(u32, u32)> = Vec::new();
        for &k in &edge {
            for (x, y) in corners_of(k) {
                let c = corner(x, y);
                if fate[c] == UNKNOWN {
                    fate[c] = 0;
                    todo.push((x, y));
                }
            }
        }
        todo.sort_unstable_by_key(|&(x, y)| (y, x));
        let starts: Vec<(f64, f64)> = todo
            .iter()
            .map(|&(x, y)| self.grid.at((f64::from(x), f64::from(y))))
            .collect();
        let fates = classify(&starts)?;
        self.count += fates.len() as u64;
        for (&(x, y), attractor) in todo.iter().zip(fates) {
            fate[corner(x, y)] = self.intern(attractor);
        }
        Ok(edge
            .into_iter()
            .map(|k| Edge {
                pixel: k as u32,
                centre: self.fate[k],
                corners: corners_of(k).map(|(x, y)| fate[corner(x, y)]),
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_grid_covers_the_whole_pixels_of_its_plot() {
        let grid =
            PixelGrid::covering(Rect::new(10.5, 20.0, 110.5, 70.0), (0.0, 10.0), (-5.0, 5.0))
                .unwrap();
        assert_eq!(grid.size, (101, 50));
        // Column 0 starts half a pixel left of the plot: 0.05 rad before θ = 0.
        assert!((grid.theta.0 + 0.05).abs() < 1e-12 && (grid.theta.1 - 10.05).abs() < 1e-12);
        assert!((grid.omega.0 - 5.0).abs() < 1e-12 && (grid.omega.1 + 5.0).abs() < 1e-12);
        let (theta, omega) = grid.centre(0, 49);
        assert!((theta - 0.0).abs() < 1e-12 && (omega + 4.9).abs() < 1e-12);
        assert_eq!(
            PixelGrid::covering(Rect::new(5.0, 5.0, 5.0, 9.0), (0.0, 1.0), (0.0, 1.0)),
            None
        );
    }
}
