//! Basin maps: every start of a grid coloured by where it ends (the well it rests in, the
//! direction it turns, or unsettled), the separatrices that bound the basins, and chosen
//! trajectories on top.

use super::axes::{self, AxesSpec, Frame};
use super::canvas::Canvas;
use super::legend::{self, Entry, Ink, Placed, Placer, Rule, Swatch};
use super::phase::{angle_unit, draw_equilibrium, draw_separatrices, separatrix_entries, simplify};
use super::scene::{Color, Path, Point, Stroke};
use super::style::{self, Theme};
use super::{DrawError, dotted};
use crate::analysis::basins::{Attractor, BasinMap, RefinedMap};
use crate::analysis::phase::PhaseCurve;
use crate::analysis::separatrix::Separatrix;
use crate::geometry::Rect;
use crate::scenario::Legend;

/// How a basin map is drawn besides its data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BasinLook<'a> {
    pub title: Option<&'a str>,
    pub legend: Legend,
    /// Angles in degrees on the axes.
    pub degrees: bool,
    /// θ ticks in radians at π fractions where they help (`angle_ticks = "pi"`).
    pub pi_ticks: bool,
}

/// Pale fills: wells in blues (hues 200° to 230°, told apart by lightness), the forward
/// rotation in yellow (58°), the backward one in teal (156°), unsettled grey. Under
/// deuteranopia yellow, teal and blue stay apart. The trajectories take only the colours
/// of [`style::SERIES`] at least [`MIN_HUE_DISTANCE`] from every one of these hues
/// ([`trajectory_colors`]), so none is drawn in the hue of the region under it.
const WELLS: [Color; 5] = [
    Color::rgb(166, 206, 227),
    Color::rgb(198, 204, 238),
    Color::rgb(206, 226, 240),
    Color::rgb(150, 190, 225),
    Color::rgb(180, 200, 230),
];
const FORWARD: Color = Color::rgb(238, 236, 156);
const BACKWARD: Color = Color::rgb(178, 223, 205);
const UNSETTLED: Color = Color::rgb(200, 200, 200);

/// How much wider than a trajectory its white casing is, in units of the marker edge
/// (1 pt at matplotlib's sizes).
const HALO_PT: f64 = 1.0;

/// The least angle (degrees) between the hue of a trajectory and that of any region.
pub const MIN_HUE_DISTANCE: f64 = 30.0;

/// The colours trajectories take on basin maps, in turn: those of the series cycle whose
/// hue is far from every region's. No grey or black: a black line reads as the black
/// dashed basin boundary.
pub fn trajectory_colors() -> Vec<Color> {
    let regions: Vec<f64> = WELLS
        .iter()
        .chain([&FORWARD, &BACKWARD, &UNSETTLED])
        .filter_map(|c| style::hue((c.r, c.g, c.b)))
        .collect();
    style::SERIES
        .iter()
        .filter(|c| match style::hue((c.0, c.1, c.2)) {
            Some(h) => regions
                .iter()
                .all(|&r| style::hue_distance(h, r) >= MIN_HUE_DISTANCE),
            None => false,
        })
        .map(|&c| Color::from(c))
        .collect()
}

/// The colour and dash of trajectory `i` of `colors`: a colour's second use is dashed.
fn trajectory_look(i: usize, colors: &[Color], width: f64) -> (Color, Option<(f64, f64)>) {
    (
        colors[i % colors.len()],
        style::line_dash(i / colors.len(), width),
    )
}

/// The fill of an attractor.
pub fn attractor_color(attractor: Attractor) -> Color {
    match attractor {
        Attractor::Rest(k) => WELLS[k.rem_euclid(WELLS.len() as i64) as usize],
        Attractor::Rotating(s) if s > 0 => FORWARD,
        Attractor::Rotating(_) => BACKWARD,
        Attractor::Unsettled => UNSETTLED,
    }
}

/// How the legend names an attractor: wells by their offset from θ*, the joint's stable
/// equilibrium ("θ* − 4π"), and `star`, θ*'s value in the legend's unit, where given.
fn attractor_name(attractor: Attractor, degrees: bool, star: Option<f64>) -> String {
    let angle = |v: f64| {
        if degrees {
            format!("{}°", super::ticks::significant(v.to_degrees()))
        } else {
            super::ticks::radians(v)
        }
    };
    let value = |name: String| match star {
        Some(star) if degrees => format!("{name}, $θ$* = {}", angle(star)),
        Some(star) => format!("{name}, $θ$* = {} rad", angle(star)),
        None => name,
    };
    match attractor {
        Attractor::Rest(0) => match star {
            Some(star) if degrees => format!("rest in the well at $θ$* = {}", angle(star)),
            Some(star) => format!("rest in the well at $θ$* = {} rad", angle(star)),
            None => "rest in the well at $θ$*".into(),
        },
        Attractor::Rest(k) => value(format!(
            "rest in the well at $θ$* {} {}",
            if k < 0 { "\u{2212}" } else { "+" },
            angle(2.0 * std::f64::consts::PI * k.unsigned_abs() as f64)
        )),
        Attractor::Rotating(s) if s > 0 => "steady rotation, $θ̇$ > 0".into(),
        Attractor::Rotating(_) => "steady rotation, $θ̇$ < 0".into(),
        Attractor::Unsettled => "unsettled within the horizon".into(),
    }
}

/// Where the parts of a basin map go on its canvas, and what its legend says.
struct Layout {
    /// The axes and the legend beside them.
    placed: Placed,
    title_dropped: bool,
    entries: Vec<Entry>,
    /// The commonest fate of the map's cells.
    common: Attractor,
}

/// The plot's rectangle (left, top, right, bottom, logical px) where [`draw_basins`] draws
/// `map` with `curves` and `separatrices` on `canvas`: what a picture of the map at
/// device pixels has to cover.
pub fn plot_rect(
    canvas: &Canvas,
    map: &BasinMap,
    curves: &[PhaseCurve],
    separatrices: &[Separatrix],
    look: &BasinLook<'_>,
) -> Rect {
    let layout = lay_out(canvas, map, curves, separatrices, look);
    layout
        .placed
        .frames
        .first()
        .map_or(Rect::default(), |frame| frame.plot)
}

fn lay_out(
    canvas: &Canvas,
    map: &BasinMap,
    curves: &[PhaseCurve],
    separatrices: &[Separatrix],
    look: &BasinLook<'_>,
) -> Layout {
    let (width, height) = canvas.size();
    let theme = canvas.theme();
    let spec = &map.spec;
    let theta_dot = dotted("θ");
    let (unit, factor) = angle_unit(look.degrees);
    let y_title = format!("{theta_dot}₀ ({unit}/s)");
    let x_title = format!("$θ$₀ ({unit})");
    let axes_spec = AxesSpec {
        x_range: spec.theta,
        y_range: spec.omega,
        x_title: Some(&x_title),
        y_title: &y_title,
        x_tick_labels: true,
        units: (factor, factor),
        angles: (look.pi_ticks && !look.degrees, false),
    };
    let (entries, common) = legend_entries(map, curves, separatrices, look, &theme);
    // The map fills the plot: the legend goes beside it where there is room, else below
    // it in columns, else it is left out and said so.
    let placer = Placer {
        entries: &entries,
        place: look.legend,
        rule: Rule::BesideFirst,
        theme,
        width,
    };
    let frames = |outer: Rect| vec![Frame::layout(outer, &axes_spec, &theme, None)];
    let no_ink = |_: usize, frame: &Frame| Ink::new(frame.plot, &theme);
    // The title gives way first, then the legend's text gets smaller, as a matplotlib
    // user would set its fontsize.
    let (placed, title_dropped) =
        legend::under_title(canvas, look.title, (width, height), |room, sizes| {
            placer.place(room, 0.0, sizes, &frames, &no_ink)
        });
    Layout {
        placed,
        title_dropped,
        entries,
        common,
    }
}

/// The legend's entries: the fates by how many starts end there, most first (with their
/// shares), the kinds of manifold in view, the trajectories; and the commonest fate.
fn legend_entries(
    map: &BasinMap,
    curves: &[PhaseCurve],
    separatrices: &[Separatrix],
    look: &BasinLook<'_>,
    theme: &Theme,
) -> (Vec<Entry>, Attractor) {
    let spec = &map.spec;
    let theta_dot = dotted("θ");
    // Attractors by how many starts end there, most first.
    let mut counts: Vec<(Attractor, usize)> = Vec::new();
    for fate in &map.fates {
        match counts.iter_mut().find(|(a, _)| *a == fate.attractor) {
            Some((_, n)) => *n += 1,
            None => counts.push((fate.attractor, 1)),
        }
    }
    counts.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    let total = map.fates.len().max(1) as f64;
    // θ*'s value goes with the first well listed.
    let first_well = counts
        .iter()
        .position(|(a, _)| matches!(a, Attractor::Rest(_)));
    let mut entries: Vec<Entry> = counts
        .iter()
        .enumerate()
        .map(|(i, &(attractor, n))| Entry {
            swatch: Swatch::Block(attractor_color(attractor)),
            label: format!(
                "{} ({})",
                attractor_name(
                    attractor,
                    look.degrees,
                    map.equilibrium.filter(|_| Some(i) == first_well)
                ),
                share(n as f64 / total)
            ),
        })
        .collect();
    // Only the kinds of manifold with a branch in view get an entry.
    let in_view = |&(x, y): &(f64, f64)| {
        x >= spec.theta.0 && x <= spec.theta.1 && y >= spec.omega.0 && y <= spec.omega.1
    };
    let shown: Vec<Separatrix> = separatrices
        .iter()
        .filter(|s| s.points.iter().any(in_view))
        .cloned()
        .collect();
    entries.extend(separatrix_entries(&shown, theme));
    let colors = trajectory_colors();
    for (i, curve) in curves.iter().enumerate() {
        let (color, dash) = trajectory_look(i, &colors, theme.line);
        entries.push(Entry {
            swatch: Swatch::Line(color, theme.line, dash),
            label: format!(
                "$θ$₀ = {}, {theta_dot}₀ = {}",
                super::ticks::radians(curve.start.0),
                super::ticks::radians(curve.start.1)
            ),
        });
    }
    // The commonest fate (counts are sorted, most first) fills the plot under the cells.
    let common = counts.first().map_or(Attractor::Unsettled, |(a, _)| *a);
    (entries, common)
}

/// Draws `map` with `curves` and `separatrices` over it, filling the canvas: as the
/// pixels of `refined` where given (a map of the pixels of [`plot_rect`] at the output's
/// device pixels), else as the map's cells.
pub fn draw_basins(
    canvas: &Canvas,
    map: &BasinMap,
    refined: Option<&RefinedMap>,
    curves: &[PhaseCurve],
    separatrices: &[Separatrix],
    look: &BasinLook<'_>,
) -> Result<(), DrawError> {
    let theme = canvas.theme();
    let spec = &map.spec;
    let Layout {
        placed,
        title_dropped,
        entries,
        common,
    } = lay_out(canvas, map, curves, separatrices, look);
    let Some(frame) = placed.frames.first() else {
        return Ok(());
    };
    let colors = trajectory_colors();
    axes::begin_chart(canvas, look.title, title_dropped);
    if placed.left_out {
        canvas.leave_out("legend");
    }
    frame.draw_under(canvas, &theme)?;
    canvas.clip(Some(frame.plot));
    match refined {
        Some(refined) => draw_pixels(canvas, refined, frame),
        None => draw_cells(canvas, map, frame, common),
    }
    // Each trajectory on a white casing a point wider than itself (under all of them), so
    // that it stands off the fills; the separatrices go over the casings, so that a
    // boundary a trajectory runs along or crosses stays unbroken, and under the lines.
    let paths: Vec<Path> = curves
        .iter()
        .map(|curve| {
            let pixels: Vec<Point> = curve.points.iter().map(|&p| frame.to_px(p)).collect();
            Path::polyline(simplify(&pixels, 0.05))
        })
        .collect();
    for (i, path) in paths.iter().enumerate() {
        let (_, dash) = trajectory_look(i, &colors, theme.line);
        canvas.stroke(
            path.clone(),
            style::BACKGROUND.into(),
            Stroke {
                dash,
                ..Stroke::round(theme.line + HALO_PT * theme.edge)
            },
        );
    }
    draw_separatrices(canvas, separatrices, frame, &theme);
    for (i, path) in paths.into_iter().enumerate() {
        let (color, dash) = trajectory_look(i, &colors, theme.line);
        canvas.stroke(
            path,
            color,
            Stroke {
                dash,
                ..Stroke::round(theme.line)
            },
        );
    }
    if let Some(theta) = map.equilibrium {
        let turns = ((spec.theta.0 - theta) / std::f64::consts::TAU).ceil() as i64;
        let mut k = turns;
        while theta + std::f64::consts::TAU * k as f64 <= spec.theta.1 {
            let at = frame.to_px((theta + std::f64::consts::TAU * k as f64, 0.0));
            draw_equilibrium(canvas, at, true, &theme);
            k += 1;
        }
    }
    for &saddle in &map.saddles {
        draw_equilibrium(canvas, frame.to_px((saddle, 0.0)), false, &theme);
    }
    canvas.clip(None);
    frame.draw_spines(canvas, &theme);
    if let Some((at, columns)) = placed.at {
        legend::draw_legend_in(canvas, &entries, at, &placed.theme, columns);
    }
    Ok(())
}

/// A share of starts: whole percent, one decimal below 1 %.
fn share(fraction: f64) -> String {
    let percent = 100.0 * fraction;
    if percent > 0.0 && percent < 0.95 {
        format!("{percent:.1} %")
    } else {
        format!("{percent:.0} %")
    }
}

/// The pixels of `refined` as one picture over the plot.
fn draw_pixels(canvas: &Canvas, refined: &RefinedMap, frame: &Frame) {
    let grid = &refined.grid;
    let (left, top) = frame.to_px((grid.theta.0, grid.omega.0));
    let (right, bottom) = frame.to_px((grid.theta.1, grid.omega.1));
    canvas.image(
        Rect::new(left, top, right, bottom),
        grid.size,
        picture(refined),
    );
}

/// The RGB pixels of `refined`, row by row from the top: a pixel inside a region in its
/// colour; an edge pixel mixed from where its centre (half) and its four corners (an
/// eighth each) end, a quincunx filter: its coverage, from points it shares with its
/// neighbours, and the colour nearest to its own still that of its centre's region.
pub fn picture(refined: &RefinedMap) -> Vec<u8> {
    let colors: Vec<[f64; 3]> = refined
        .attractors
        .iter()
        .map(|&a| {
            let c = attractor_color(a);
            [f64::from(c.r), f64::from(c.g), f64::from(c.b)]
        })
        .collect();
    let color = |k: u16| colors.get(usize::from(k)).copied().unwrap_or([255.0; 3]);
    let mut rgb: Vec<u8> = Vec::with_capacity(3 * refined.centres.len());
    for &k in &refined.centres {
        rgb.extend(color(k).map(|v| v as u8));
    }
    for edge in &refined.edges {
        let mut mix = color(edge.centre).map(|v| 0.5 * v);
        for &corner in &edge.corners {
            for (m, v) in mix.iter_mut().zip(color(corner)) {
                *m += 0.125 * v;
            }
        }
        let at = 3 * edge.pixel as usize;
        if let Some(out) = rgb.get_mut(at..at + 3) {
            for (o, m) in out.iter_mut().zip(mix) {
                *o = m.round().clamp(0.0, 255.0) as u8;
            }
        }
    }
    rgb
}

/// The cells, one rectangle per run of equal fates along a row.
fn draw_cells(canvas: &Canvas, map: &BasinMap, frame: &Frame, common: Attractor) {
    let (columns, rows) = map.spec.resolution;
    let (t0, t1) = map.spec.theta;
    let (w0, w1) = map.spec.omega;
    let x = |i: u32| t0 + (t1 - t0) * f64::from(i) / f64::from(columns);
    let y = |j: u32| w0 + (w1 - w0) * f64::from(j) / f64::from(rows);
    // `common` fills the whole plot first; only the other fates are drawn as cells.
    let (l, t, r, b) = frame.plot.sides();
    canvas.fill(Path::rect(l, t, r, b), attractor_color(common));
    for j in 0..rows {
        let row = &map.fates[(j * columns) as usize..((j + 1) * columns) as usize];
        let mut i = 0;
        while i < columns {
            let attractor = row[i as usize].attractor;
            let mut end = i + 1;
            while end < columns && row[end as usize].attractor == attractor {
                end += 1;
            }
            let (left, bottom) = frame.to_px((x(i), y(j)));
            let (right, top) = frame.to_px((x(end), y(j + 1)));
            // A pixel of overlap upwards and rightwards: the next cell's anti-aliased edge
            // then falls on this colour, not on white, and no seam shows.
            if attractor != common {
                canvas.fill(
                    Path::rect(left, top - 1.0, right + 1.0, bottom),
                    attractor_color(attractor),
                );
            }
            i = end;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trajectories_have_colours_of_their_own() {
        let colors = trajectory_colors();
        // Vermillion and reddish purple; never black (the basin boundaries' ink).
        assert_eq!(colors.len(), 2, "{colors:?}");
        assert!(colors.iter().all(|c| style::hue((c.r, c.g, c.b)).is_some()));
    }
}
