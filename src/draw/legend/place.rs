//! Where a legend goes, the one rule every drawer follows. Inside the axes, matplotlib's
//! `loc="best"`: of its ten candidate spots the one whose box covers the least ink
//! ([`Ink`]), ties in its order; a corner the user names is taken even over data. Where
//! even the best spot would hide data, or `Outside` is asked, the legend goes outside
//! ([`plan_outside`]: below the axes in columns, or right of them), the plan leaving the
//! plot the most area. When space is short, the figure gives way in one order
//! ([`give_way`]): its headings first (the title, then what the drawer adds), then the
//! legend's text size ([`smaller`]), never an axis label.

use super::super::axes::{self, Frame};
use super::super::canvas::Canvas;
use super::super::scene::Point;
use super::super::style::{self, Theme};
use super::{Entry, Ink, columns_within, legend_size, legend_size_in, rows};
use crate::geometry::Rect;
use crate::scenario::Legend;

/// The top-left corners of matplotlib's candidate spots for a box of `size` in `plot`,
/// in its order (`loc` codes 1 to 10), `inset` px from the frame.
fn candidates(plot: Rect, size: (f64, f64), inset: f64) -> [Point; 10] {
    let (l, t, r, b) = plot.sides();
    let (left, right, centre_x) = (l + inset, r - inset - size.0, 0.5 * (l + r - size.0));
    let (top, bottom, centre_y) = (t + inset, b - inset - size.1, 0.5 * (t + b - size.1));
    [
        (right, top),         // upper right
        (left, top),          // upper left
        (left, bottom),       // lower left
        (right, bottom),      // lower right
        (right, centre_y),    // right
        (left, centre_y),     // center left
        (right, centre_y),    // center right
        (centre_x, bottom),   // lower center
        (centre_x, top),      // upper center
        (centre_x, centre_y), // center
    ]
}

/// Where a legend goes inside the axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Inside {
    /// Its top-left corner, px.
    At(Point),
    /// Outside: it does not fit in the plot, or (for `Best`) every spot would hide data.
    Outside,
    /// No legend asked for.
    None,
}

/// Where a legend of `size` goes in `plot` at `place`: for `Best`, matplotlib's spot of
/// least ink in `ink` (data first, then background), unless that still hides data.
pub fn place_inside(
    plot: Rect,
    size: (f64, f64),
    place: Legend,
    ink: &Ink,
    theme: &Theme,
) -> Inside {
    let inset = 0.5 * theme.font;
    let (l, t, r, b) = plot.sides();
    if place == Legend::None {
        return Inside::None;
    }
    if size.0 > r - l - 2.0 * inset || size.1 > b - t - 2.0 * inset {
        return Inside::Outside;
    }
    let spots = candidates(plot, size, inset);
    let fixed = match place {
        Legend::UpperRight => Some(spots[0]),
        Legend::UpperLeft => Some(spots[1]),
        Legend::LowerLeft => Some(spots[2]),
        Legend::LowerRight => Some(spots[3]),
        Legend::Outside => return Inside::Outside,
        Legend::Best | Legend::None => None,
    };
    if let Some(at) = fixed {
        return Inside::At(at);
    }
    let margin = 0.25 * theme.font;
    let badness = |(x, y): Point| {
        ink.count(Rect::new(
            x - margin,
            y - margin,
            x + size.0 + margin,
            y + size.1 + margin,
        ))
    };
    let scored = spots.map(badness);
    // `min_by_key` keeps the first of equals: ties go in matplotlib's order.
    let best = (0..spots.len()).min_by_key(|&k| scored[k]).unwrap_or(0);
    if scored[best].0 == 0 {
        Inside::At(spots[best])
    } else {
        Inside::Outside
    }
}

/// Where an outside legend goes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outside {
    /// Below the axes, centred under them, in this many columns; takes `height` px.
    Below { columns: usize, height: f64 },
    /// Right of the axes (and of a colour bar); takes `width` px.
    Right { width: f64 },
}

/// Where an outside legend may go for axes that fill `room` (px): below them in every
/// number of columns the width takes, most first (the plot keeps its width; fewer columns
/// take more rows), then right of them. The drawer lays the plot out beside each, keeps
/// those that leave it [`roomy`], and [`choose`]s among them.
pub fn plan_outside(entries: &[Entry], theme: &Theme, room: Rect) -> Vec<Outside> {
    let (l, t, r, b) = room.sides();
    let (width, height) = (r - l, b - t);
    let mut plans = Vec::new();
    if let Some(most) = columns_within(entries, theme, width) {
        let mut last_rows = 0;
        for n in (1..=most).rev() {
            // Only column counts that change the rows (5 entries in 4 or 3 columns both
            // fill 2 rows).
            let rows = rows(entries.len(), n);
            if rows == last_rows {
                continue;
            }
            last_rows = rows;
            let columns = entries.len().max(1).div_ceil(rows);
            let size = legend_size_in(entries, theme, columns);
            if size.1 + theme.gap <= 0.6 * height {
                plans.push(Outside::Below {
                    columns,
                    height: size.1 + theme.gap,
                });
            }
        }
    }
    let size = legend_size(entries, theme);
    if size.0 + theme.gap <= 0.6 * width && size.1 <= height {
        plans.push(Outside::Right {
            width: size.0 + theme.gap,
        });
    }
    plans
}

/// How much more plot area (as a factor) a legend set smaller must leave than one at a
/// larger size for the smaller to be taken: 15 %. Below that the larger text wins, as a
/// reader needs it more than a sliver of plot.
pub const CLEAR_GAIN: f64 = 1.15;

/// The outside layout to take among `candidates`, each (its legend size's rank: 0 for the
/// figure's text size, then [`smaller`]'s in turn; the plot area it leaves, px²; the
/// layout): the one leaving the largest plot area at the figure's text size, replaced by
/// the best at each smaller size in turn only where that leaves at least [`CLEAR_GAIN`]
/// times the area. Ties keep the first given.
pub fn choose<T>(candidates: Vec<(usize, f64, T)>) -> Option<T> {
    let ranks = candidates.iter().map(|c| c.0 + 1).max().unwrap_or(0);
    let mut best: Vec<Option<(f64, T)>> = (0..ranks).map(|_| None).collect();
    for (rank, area, layout) in candidates {
        let better = best[rank].as_ref().is_none_or(|(a, _)| area > *a);
        if better {
            best[rank] = Some((area, layout));
        }
    }
    let mut chosen: Option<(f64, T)> = None;
    for found in best.into_iter().flatten() {
        let take = chosen
            .as_ref()
            .is_none_or(|(area, _)| found.0 >= CLEAR_GAIN * area);
        if take {
            chosen = Some(found);
        }
    }
    chosen.map(|(_, layout)| layout)
}

/// Whether `place` is a corner the user named: drawn there even over data, as matplotlib
/// does, or left out where it is larger than the plot; never moved outside.
pub fn is_corner(place: Legend) -> bool {
    matches!(
        place,
        Legend::UpperLeft | Legend::UpperRight | Legend::LowerLeft | Legend::LowerRight
    )
}

/// The legend's sizes to try, in turn, when it fits nowhere at the figure's: its text at
/// matplotlib's "small" (5/6) and then at 3/4 of the figure's, a step that would fall under
/// 6 pt (the least most journals print) stopping at 6 pt instead, so that a 7 pt figure's
/// legend can still shrink once (issue 32: it skipped both steps, and a figure kept its
/// legend at 8 pt but lost it at 7). Only the text shrinks; swatches keep their line widths.
pub fn smaller(theme: &Theme) -> Vec<Theme> {
    const LEAST_PT: f64 = 6.0;
    let least = LEAST_PT / style::POINTS_PER_PIXEL;
    let mut sizes: Vec<Theme> = Vec::new();
    for scale in [5.0 / 6.0, 0.75] {
        let font = (scale * theme.font).max(least);
        let smaller_than_last = sizes.last().map_or(theme.font, |t| t.font) - font > 1e-9;
        if smaller_than_last {
            sizes.push(Theme { font, ..*theme });
        }
    }
    sizes
}

/// Every size a legend may take, largest first: the figure's text size, then
/// [`smaller`]'s.
pub fn sizes(theme: &Theme) -> Vec<Theme> {
    std::iter::once(*theme).chain(smaller(theme)).collect()
}

/// Whether a plot keeps enough of `room` (px) beside an outside legend: 35 % of its width
/// and of its height, and no label left out.
pub fn roomy(plot: Rect, room: Rect) -> bool {
    plot.width() >= 0.35 * room.width() && plot.height() >= 0.35 * room.height()
}

/// The top-left corner of a legend `size` px below a plot of `plot` whose axes end at
/// `bottom` px, centred on the plot and kept inside `width`.
pub fn below(plot: Rect, bottom: f64, size: (f64, f64), width: f64, theme: &Theme) -> Point {
    let x = 0.5 * (plot.left + plot.right - size.0);
    (
        x.min(width - theme.pad - size.0).max(theme.pad),
        bottom + theme.gap,
    )
}

/// How a drawer's legend is placed once it is wanted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rule {
    /// Line plots (phase planes, sweeps, time series): inside where the scenario's
    /// [`Legend`] says (a named corner at the first size that fits, even over data; `Best`
    /// at the figure's text size where it hides no data), else outside: of every
    /// [`plan_outside`] at every size, the one [`choose`] takes by plot area.
    Weighed,
    /// Basin maps: the map's colours fill the whole plot, so the legend never goes
    /// inside, whatever [`Legend`] place is asked (only `None` counts). At each size in
    /// turn, the first that fits wins: right of the axes where the one-column legend is
    /// narrower than 45 % of the room and shorter than the plot beside it (the plot kept
    /// [`roomy`]), else below in the most columns the width takes, where that is lower
    /// than 40 % of the room's height (roomy, no axis label left out). No plan is weighed
    /// against another by area, and a named corner or `Outside` is not told apart from
    /// `Best`.
    BesideFirst,
}

/// A drawer's legend, as the placer sees it.
#[derive(Debug, Clone, Copy)]
pub struct Placer<'a> {
    pub entries: &'a [Entry],
    /// Where the scenario asks for the legend.
    pub place: Legend,
    pub rule: Rule,
    /// The figure's theme (its gaps and the legend's largest size).
    pub theme: Theme,
    /// The figure's width, px: a legend below the axes stays inside it.
    pub width: f64,
}

/// The axes laid out beside their legend.
#[derive(Debug, Clone, PartialEq)]
pub struct Placed {
    /// The frames, panels from the top.
    pub frames: Vec<Frame>,
    /// The legend's top-left corner (px) and columns, where it is drawn.
    pub at: Option<(Point, usize)>,
    /// A legend was wanted and fitted nowhere.
    pub left_out: bool,
    /// The legend's sizes: the figure's theme, or one of [`smaller`]'s.
    pub theme: Theme,
}

impl Placed {
    /// Whether the figure is short of room: a frame is cramped or the legend left out.
    pub fn short(&self) -> bool {
        self.left_out || self.frames.iter().any(Frame::cramped)
    }
}

/// How a drawer lays its axes out: the frames (panels from the top) filling an outer
/// rectangle, px.
pub type LayOut<'a> = &'a dyn Fn(Rect) -> Vec<Frame>;

/// The ink drawn in panel `k` laid out as a frame, for `Best`.
pub type InkOf<'a> = &'a dyn Fn(usize, &Frame) -> Ink;

impl Placer<'_> {
    /// Whether a legend is drawn at all: entries to show and a place asked.
    pub fn wanted(&self) -> bool {
        !self.entries.is_empty() && self.place != Legend::None
    }

    /// The axes laid out in `room` (px) with the legend at one of `sizes` (largest
    /// first). `beside` is what stands right of the axes in the room before a legend there
    /// (a colour bar's width, px): the axes fill the room less that.
    pub fn place(
        &self,
        room: Rect,
        beside: f64,
        sizes: &[Theme],
        lay_out: LayOut<'_>,
        ink_of: InkOf<'_>,
    ) -> Placed {
        let frames = lay_out(Rect {
            right: room.right - beside,
            ..room
        });
        if !self.wanted() || sizes.is_empty() {
            return self.left_out(frames, self.wanted());
        }
        if frames.is_empty() {
            return self.left_out(frames, true);
        }
        match self.rule {
            Rule::Weighed => self.weighed(frames, room, beside, sizes, lay_out, ink_of),
            Rule::BesideFirst => self.beside_first(frames, room, sizes, lay_out),
        }
    }

    /// `frames` with no legend (`left_out`: one was wanted).
    fn left_out(&self, frames: Vec<Frame>, left_out: bool) -> Placed {
        Placed {
            frames,
            at: None,
            left_out,
            theme: self.theme,
        }
    }

    /// [`Rule::Weighed`]; `frames` fill the whole `room`.
    fn weighed(
        &self,
        frames: Vec<Frame>,
        room: Rect,
        beside: f64,
        sizes: &[Theme],
        lay_out: LayOut<'_>,
        ink_of: InkOf<'_>,
    ) -> Placed {
        let inside = |frames: Vec<Frame>, at: Point, theme: &Theme| Placed {
            frames,
            at: Some((at, 1)),
            left_out: false,
            theme: *theme,
        };
        // A corner asked for: in the top panel at the first size that fits, even over data.
        if is_corner(self.place) {
            let plot = frames[0].plot;
            let empty = Ink::new(plot, &self.theme);
            for lt in sizes {
                let size = legend_size(self.entries, lt);
                if let Inside::At(at) = place_inside(plot, size, self.place, &empty, lt) {
                    return inside(frames, at, lt);
                }
            }
            return self.left_out(frames, true);
        }
        // "best": the first panel from the top with a spot that hides no data.
        if self.place == Legend::Best {
            let lt = &sizes[0];
            let size = legend_size(self.entries, lt);
            let spot = frames.iter().enumerate().find_map(|(k, frame)| {
                match place_inside(frame.plot, size, self.place, &ink_of(k, frame), lt) {
                    Inside::At(at) => Some(at),
                    Inside::Outside | Inside::None => None,
                }
            });
            if let Some(at) = spot {
                return inside(frames, at, lt);
            }
        }
        // Outside: of every plan at every size, the one leaving the plots most area.
        let mut candidates = Vec::new();
        for (rank, lt) in sizes.iter().enumerate() {
            for plan in plan_outside(self.entries, lt, room) {
                let (frames, at, columns) = self.outside(plan, room, beside, lt, lay_out);
                // The panels together keep their share of the room, each its labels.
                let heights: f64 = frames.iter().map(|f| f.plot.height()).sum();
                let widest = frames.iter().map(|f| f.plot.width()).fold(0.0, f64::max);
                let stack = match frames.as_slice() {
                    [one] => one.plot,
                    _ => Rect::new(room.left, room.top, room.left + widest, room.top + heights),
                };
                if roomy(stack, room) && frames.iter().all(|f| f.left_out.is_empty()) {
                    candidates.push((rank, widest * heights, (frames, at, columns, *lt)));
                }
            }
        }
        match choose(candidates) {
            Some((frames, at, columns, theme)) => Placed {
                frames,
                at: Some((at, columns)),
                left_out: false,
                theme,
            },
            None => self.left_out(frames, true),
        }
    }

    /// The frames laid out in `room` beside a legend set at `lt` by `plan`, the legend's
    /// top-left corner and its columns.
    fn outside(
        &self,
        plan: Outside,
        room: Rect,
        beside: f64,
        lt: &Theme,
        lay_out: LayOut<'_>,
    ) -> (Vec<Frame>, Point, usize) {
        let outer = Rect {
            right: room.right - beside,
            ..room
        };
        match plan {
            Outside::Below {
                columns,
                height: taken,
            } => {
                let frames = lay_out(Rect {
                    bottom: outer.bottom - taken,
                    ..outer
                });
                let size = legend_size_in(self.entries, lt, columns);
                let (plot, last) = frames.last().map_or((outer, outer), |f| (f.plot, f.outer));
                let at = below(plot, last.bottom, size, self.width, lt);
                (frames, at, columns)
            }
            Outside::Right { width: taken } => {
                let frames = lay_out(Rect {
                    right: outer.right - taken,
                    ..outer
                });
                let (right, plot) = frames.first().map_or((outer, outer), |f| (f.outer, f.plot));
                // Right of a colour bar: the bar stays beside the plot it explains.
                let at = (right.right + beside + self.theme.gap, plot.top);
                (frames, at, 1)
            }
        }
    }

    /// [`Rule::BesideFirst`]; `frames` fill the whole `room`.
    fn beside_first(
        &self,
        frames: Vec<Frame>,
        room: Rect,
        sizes: &[Theme],
        lay_out: LayOut<'_>,
    ) -> Placed {
        let gap = self.theme.gap;
        let placed = |frames: Vec<Frame>, at: Point, columns: usize, theme: &Theme| Placed {
            frames,
            at: Some((at, columns)),
            left_out: false,
            theme: *theme,
        };
        for lt in sizes {
            let size = legend_size(self.entries, lt);
            if size.0 < 0.45 * room.width() {
                let beside = lay_out(Rect {
                    right: room.right - size.0 - gap,
                    ..room
                });
                if let Some(first) = beside.first() {
                    let (plot, outer) = (first.plot, first.outer);
                    if size.1 < plot.height() && roomy(plot, room) {
                        return placed(beside, (outer.right + gap, plot.top), 1, lt);
                    }
                }
            }
            if let Some(columns) = columns_within(self.entries, lt, room.width()) {
                let size = legend_size_in(self.entries, lt, columns);
                if size.1 + gap < 0.4 * room.height() {
                    let under = lay_out(Rect {
                        bottom: room.bottom - size.1 - gap,
                        ..room
                    });
                    if let Some(last) = under.last() {
                        let (plot, outer) = (last.plot, last.outer);
                        if roomy(plot, room) && under.iter().all(|f| f.left_out.is_empty()) {
                            let at = below(plot, outer.bottom, size, self.width, lt);
                            return placed(under, at, columns, lt);
                        }
                    }
                }
            }
        }
        self.left_out(frames, true)
    }
}

/// Lays a figure out giving way in the one order: while its axes are cramped or its
/// legend fits nowhere at the figure's text size, its optional headings (`present`, in
/// order: the title first, then what the drawer adds) are dropped one by one; then the
/// legend is laid out at every one of `sizes`. `plan(dropped, sizes)` lays the figure out
/// with the headings `dropped` left out. Gives the layout and which headings went.
pub fn give_way(
    present: &[bool],
    sizes: &[Theme],
    plan: impl Fn(&[bool], &[Theme]) -> Placed,
) -> (Placed, Vec<bool>) {
    let full = &sizes[..sizes.len().min(1)];
    let mut dropped = vec![false; present.len()];
    let mut layout = None;
    for (k, &here) in present.iter().enumerate() {
        let short = layout.get_or_insert_with(|| plan(&dropped, full)).short();
        if here && short {
            dropped[k] = true;
            // Laid out again only where a later heading may still go.
            layout = None;
        }
    }
    (plan(&dropped, sizes), dropped)
}

/// [`give_way`] for a chart of one room on a `width × height` page under an optional
/// `title`: `place(room, sizes)` lays it out in the room below the title, or in the whole
/// page once the title has given way. Gives the layout and whether the title went.
pub fn under_title(
    canvas: &Canvas,
    title: Option<&str>,
    (width, height): (f64, f64),
    place: impl Fn(Rect, &[Theme]) -> Placed,
) -> (Placed, bool) {
    let theme = canvas.theme();
    let titled = axes::below_title(canvas, title);
    let plan = |dropped: &[bool], sizes: &[Theme]| {
        let top = if dropped[0] { theme.pad } else { titled };
        place(
            Rect::new(theme.pad, top, width - theme.pad, height - theme.pad),
            sizes,
        )
    };
    let (placed, dropped) = give_way(&[title.is_some()], &super::sizes(&theme), plan);
    (placed, dropped[0])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw::scene::{Color, Item, Path, Stroke};

    fn theme() -> Theme {
        Theme::for_size((600, 400))
    }

    #[test]
    fn shrink_steps_stop_at_six_points() {
        let pt = |theme: &Theme| theme.font * style::POINTS_PER_PIXEL;
        let at = |points: f64| {
            let theme = Theme::for_output((350, 260), true, Some(points));
            smaller(&theme).iter().map(pt).collect::<Vec<f64>>()
        };
        let near = |got: Vec<f64>, want: &[f64]| {
            got.len() == want.len() && got.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-9)
        };
        // 10 pt: 5/6 and 3/4 of it; 8 pt: 6.67 and 6; 7 pt: 5.83 stops at 6, once; 6 pt:
        // nothing smaller.
        assert!(near(at(10.0), &[10.0 * 5.0 / 6.0, 7.5]), "{:?}", at(10.0));
        assert!(near(at(8.0), &[8.0 * 5.0 / 6.0, 6.0]), "{:?}", at(8.0));
        assert!(near(at(7.0), &[6.0]), "{:?}", at(7.0));
        assert!(at(6.0).is_empty(), "{:?}", at(6.0));
    }

    #[test]
    fn best_takes_matplotlibs_first_free_spot_and_counts_every_stroke() {
        let theme = theme();
        let plot = Rect::new(50.0, 20.0, 550.0, 370.0);
        let size = (100.0, 50.0);
        let mut ink = Ink::new(plot, &theme);
        // Nothing drawn: upper right, matplotlib's first.
        let Inside::At(first) = place_inside(plot, size, Legend::Best, &ink, &theme) else {
            panic!("no spot in an empty plot");
        };
        assert!(first.0 > 400.0 && first.1 < 40.0, "{first:?}");
        // A data line across the top: lower left (third) comes before lower right.
        let line = Item::Stroke {
            path: Path::polyline([(50.0, 60.0), (550.0, 60.0)]),
            color: Color::rgb(0, 0, 0),
            stroke: Stroke::round(1.0),
            snap: false,
        };
        ink.add(std::slice::from_ref(&line), true);
        let Inside::At(low) = place_inside(plot, size, Legend::Best, &ink, &theme) else {
            panic!("lower spots are free");
        };
        assert!(low.0 < 100.0 && low.1 > 300.0, "{low:?}");
        // Background ink (arrows) never sends a legend outside; data everywhere does.
        let mut field = Ink::new(plot, &theme);
        let mut full = Ink::new(plot, &theme);
        for k in 0..40 {
            let y = 20.0 + 9.0 * f64::from(k);
            let row = Item::Stroke {
                path: Path::polyline([(50.0, y), (550.0, y)]),
                color: Color::rgb(0, 0, 0),
                stroke: Stroke::round(1.0),
                snap: false,
            };
            field.add(std::slice::from_ref(&row), false);
            full.add(std::slice::from_ref(&row), true);
        }
        assert!(matches!(
            place_inside(plot, size, Legend::Best, &field, &theme),
            Inside::At(_)
        ));
        assert_eq!(
            place_inside(plot, size, Legend::Best, &full, &theme),
            Inside::Outside
        );
    }

    #[test]
    fn smaller_text_is_taken_only_where_it_gains_clearly() {
        // Full size leaves 100; 5/6 leaves 110 (not 15 % more); 3/4 leaves 130 (18 % more
        // than 110, so taken).
        assert_eq!(
            choose(vec![(0, 100.0, "a"), (0, 90.0, "b"), (1, 110.0, "c")]),
            Some("a")
        );
        assert_eq!(
            choose(vec![(0, 100.0, "a"), (1, 110.0, "c"), (2, 130.0, "d")]),
            Some("d")
        );
        assert_eq!(choose(vec![(1, 10.0, "c")]), Some("c"));
        assert_eq!(choose::<&str>(Vec::new()), None);
    }
}
