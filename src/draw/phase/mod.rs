//! Phase planes as in the paper's Figures 1–5: arrows of one length coloured by the field's
//! magnitude with a colour bar saying so, one colour per trajectory with its start in the
//! legend, the equilibria marked, and a note when the plane is a slice of a larger state.

use super::axes::{self, AxesSpec, Frame};
use super::canvas::Canvas;
use super::colourbar::ColourBar;
use super::legend::{self, Entry, Ink, Placed, Placer, Rule, Swatch};
use super::scene::{Cap, Color, Path, Point, Stroke};
use super::style::{self, Theme};
use super::ticks;
use super::{DrawError, dotted};
use crate::analysis::phase::PhasePortrait;
use crate::analysis::separatrix::Separatrix;

mod arrows;

use crate::geometry::Rect;
use crate::scenario::Legend;
use arrows::draw_arrows;

/// How a phase plane is drawn besides its data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PhaseLook<'a> {
    pub title: Option<&'a str>,
    pub legend: Legend,
    /// Angles in degrees on the axes (the data stay in radians).
    pub degrees: bool,
    /// θ ticks in radians at π fractions where they help (`angle_ticks = "pi"`).
    pub pi_ticks: bool,
}

/// The angle unit's name and its size per radian.
pub fn angle_unit(degrees: bool) -> (&'static str, f64) {
    if degrees {
        ("deg", 180.0 / std::f64::consts::PI)
    } else {
        ("rad", 1.0)
    }
}

/// A phase plane's layout: the axes and the legend beside them, and the colour bar and
/// its left edge.
struct PhaseLayout {
    placed: Placed,
    bar: Option<(ColourBar, f64)>,
}

/// Draws `portrait` filling a canvas of `size` logical px.
pub(crate) fn draw_phase(
    canvas: &Canvas,
    portrait: &PhasePortrait,
    look: &PhaseLook<'_>,
) -> Result<(), DrawError> {
    let theme = canvas.theme();
    let magnitudes: Vec<f64> = portrait
        .arrows
        .iter()
        .map(|a| a.d_theta.hypot(a.d_omega))
        .collect();
    let range = finite_range(&magnitudes);
    let (x_title, y_title) = axis_titles(look.degrees);
    let axes_spec = axes_spec(portrait, look, &x_title, &y_title);
    let entries = legend_entries(portrait, &theme, look.degrees);
    let placer = Placer {
        entries: &entries,
        place: look.legend,
        rule: Rule::Weighed,
        theme,
        width: canvas.size().0,
    };
    let layout = lay_out(
        canvas,
        portrait,
        look,
        &axes_spec,
        &placer,
        &magnitudes,
        range,
    );
    let Some(frame) = layout.placed.frames.first() else {
        return Ok(());
    };
    frame.draw_under(canvas, &theme)?;
    draw_plot(canvas, portrait, frame, &magnitudes, range, &theme);
    frame.draw_spines(canvas, &theme);
    if let Some((bar, left)) = &layout.bar {
        bar.draw(canvas, frame, *left, &theme);
    }
    if let Some((at, columns)) = layout.placed.at {
        legend::draw_legend_in(canvas, &entries, at, &layout.placed.theme, columns);
    }
    Ok(())
}

/// The axis titles, x and y, in the angle unit shown.
fn axis_titles(degrees: bool) -> (String, String) {
    let (unit, _) = angle_unit(degrees);
    (
        format!("$θ$ ({unit})"),
        format!("{} ({unit}/s)", dotted("θ")),
    )
}

/// The axes of `portrait`'s plane titled `x_title` and `y_title`.
fn axes_spec<'a>(
    portrait: &PhasePortrait,
    look: &PhaseLook<'_>,
    x_title: &'a str,
    y_title: &'a str,
) -> AxesSpec<'a> {
    let (_, factor) = angle_unit(look.degrees);
    AxesSpec {
        x_range: portrait.spec.theta,
        y_range: portrait.spec.omega,
        x_title: Some(x_title),
        y_title,
        x_tick_labels: true,
        units: (factor, factor),
        angles: (look.pi_ticks && !look.degrees, false),
    }
}

/// Lays the plane out and begins the chart: when space is short the title goes first,
/// then the slice note, then the legend's text size (the colour bar stays beside the
/// axes unless it would take half the width); draws the title and the note kept and says
/// what was left out.
fn lay_out(
    canvas: &Canvas,
    portrait: &PhasePortrait,
    look: &PhaseLook<'_>,
    axes_spec: &AxesSpec<'_>,
    placer: &Placer<'_>,
    magnitudes: &[f64],
    (low, high): (f64, f64),
) -> PhaseLayout {
    let (width, height) = canvas.size();
    let theme = canvas.theme();
    // The plot's ink for "best": drawn once on a scratch canvas per plot rectangle tried.
    let ink_of = |_: usize, frame: &Frame| {
        let probe = Canvas::sized((width, height), theme);
        let split = draw_plot(&probe, portrait, frame, magnitudes, (low, high), &theme);
        let items = probe.take().items;
        let mut ink = Ink::new(frame.plot, &theme);
        ink.add(&items[..split], false);
        ink.add(&items[split..], true);
        ink
    };
    let frames = |outer: Rect| vec![Frame::layout(outer, axes_spec, &theme, None)];
    let bar_under = |top: f64| {
        Some(ColourBar::new(low, high, &theme, height - top - theme.pad))
            .filter(|bar| bar.width < 0.5 * (width - 2.0 * theme.pad))
    };
    let titled = axes::below_title(canvas, look.title);
    let top_with_note = |top: f64| match &portrait.slice {
        Some(note) => axes::heading_room(canvas, note, theme.font, top, &theme),
        None => top,
    };
    // The headings in the order they give way: the title, then the slice note.
    let top_of = |dropped: &[bool]| match dropped {
        [_, true] => theme.pad,
        [true, false] => top_with_note(theme.pad),
        _ => top_with_note(titled),
    };
    let plan = |dropped: &[bool], sizes: &[Theme]| {
        let top = top_of(dropped);
        let bar_width = bar_under(top).as_ref().map_or(0.0, |bar| bar.width);
        let room = Rect::new(theme.pad, top, width - theme.pad, height - theme.pad);
        placer.place(room, bar_width, sizes, &frames, &ink_of)
    };
    let present = [look.title.is_some(), portrait.slice.is_some()];
    let (placed, dropped) = legend::give_way(&present, &legend::sizes(&theme), plan);
    let bar = bar_under(top_of(&dropped));
    let top = axes::begin_chart(canvas, look.title, dropped[0]);
    if let Some(note) = &portrait.slice {
        if dropped[1] {
            canvas.leave_out("slice note");
        } else {
            axes::heading_or(
                canvas,
                note,
                theme.font,
                style::GHOST_TEXT.into(),
                top,
                &theme,
                "slice note",
            );
        }
    }
    if bar.is_none() {
        canvas.leave_out("colour bar");
    }
    if placed.left_out {
        canvas.leave_out("legend");
    }
    let bar = bar.zip(placed.frames.first()).map(|(bar, frame)| {
        let left = frame.outer.right + 2.0 * theme.gap;
        (bar, left)
    });
    PhaseLayout { placed, bar }
}

/// Everything inside the plot, clipped to it: the arrows, then manifolds and rotations,
/// the trajectories over them (so that no dashed line hides data), held stretches and
/// the equilibria on top. Returns how many items the arrows took (the
/// field is the plot's background, the rest its data).
fn draw_plot(
    canvas: &Canvas,
    portrait: &PhasePortrait,
    frame: &Frame,
    magnitudes: &[f64],
    (low, high): (f64, f64),
    theme: &Theme,
) -> usize {
    canvas.clip(Some(frame.plot));
    draw_arrows(canvas, portrait, frame, magnitudes, (low, high));
    let split = canvas.len();
    draw_separatrices(canvas, &portrait.separatrices, frame, theme);
    for (_, turn) in &portrait.rotations {
        for copy in orbit_copies(turn, portrait.spec.theta) {
            let pixels: Vec<Point> = copy.iter().map(|&p| frame.to_px(p)).collect();
            canvas.stroke(
                Path::polyline(simplify(&pixels, 0.05)),
                style::ORBIT.into(),
                Stroke {
                    width: 0.9 * theme.line,
                    cap: Cap::Butt,
                    dash: Some((3.0 * theme.line, 2.0 * theme.line)),
                },
            );
        }
    }
    for (i, curve) in portrait.curves.iter().enumerate() {
        let pixels: Vec<Point> = curve.points.iter().map(|&p| frame.to_px(p)).collect();
        canvas.stroke(
            Path::polyline(simplify(&pixels, 0.05)),
            style::series_color(i).into(),
            Stroke {
                dash: trajectory_dash(i, theme),
                ..Stroke::round(theme.line)
            },
        );
    }
    for &(from, to) in &portrait.held {
        canvas.stroke(
            Path::polyline([frame.to_px((from, 0.0)), frame.to_px((to, 0.0))]),
            style::EQUILIBRIUM.into(),
            Stroke {
                width: 2.5 * theme.line,
                cap: Cap::Butt,
                dash: None,
            },
        );
    }
    for equilibrium in &portrait.equilibria {
        let at = frame.to_px((equilibrium.theta, 0.0));
        draw_equilibrium(canvas, at, equilibrium.stable, theme);
    }
    canvas.clip(None);
    split
}

/// The dash of trajectory `i`: solid through the first round of colours, then the next
/// line style each round.
fn trajectory_dash(i: usize, theme: &Theme) -> Option<(f64, f64)> {
    style::line_dash(i / style::SERIES.len(), theme.line)
}

fn legend_entries(portrait: &PhasePortrait, theme: &Theme, degrees: bool) -> Vec<Entry> {
    let (_, factor) = angle_unit(degrees);
    let sign = if degrees { "°" } else { "" };
    // Radians as fractions of π where exact, degrees to 4 significant digits.
    let value = |v: f64| {
        if degrees {
            ticks::significant(factor * v)
        } else {
            ticks::radians(v)
        }
    };
    // Only what is in view gets an entry.
    let (theta, omega) = (portrait.spec.theta, portrait.spec.omega);
    let in_view = |&(x, y): &(f64, f64)| {
        x >= theta.0.min(theta.1)
            && x <= theta.0.max(theta.1)
            && y >= omega.0.min(omega.1)
            && y <= omega.0.max(omega.1)
    };
    let mut entries: Vec<Entry> = portrait
        .curves
        .iter()
        .enumerate()
        .filter(|(_, curve)| curve.points.iter().any(in_view))
        .map(|(i, curve)| Entry {
            swatch: Swatch::Line(
                style::series_color(i).into(),
                theme.line,
                trajectory_dash(i, theme),
            ),
            label: format!(
                "$θ$₀ = {}{sign}, {}₀ = {}{}",
                value(curve.start.0),
                dotted("θ"),
                value(curve.start.1),
                if degrees { "°/s" } else { "" }
            ),
        })
        .collect();
    for (rotation, turn) in &portrait.rotations {
        let seen = orbit_copies(turn, theta)
            .iter()
            .any(|copy| copy.iter().any(in_view));
        if !seen {
            continue;
        }
        entries.push(Entry {
            swatch: Swatch::Line(
                style::ORBIT.into(),
                0.9 * theme.line,
                Some((3.0 * theme.line, 2.0 * theme.line)),
            ),
            label: format!(
                "steady rotation, $T$ = {} s",
                ticks::significant(rotation.period)
            ),
        });
    }
    let shown: Vec<Separatrix> = portrait
        .separatrices
        .iter()
        .filter(|s| s.points.iter().any(in_view))
        .cloned()
        .collect();
    entries.extend(separatrix_entries(&shown, theme));
    let held = portrait.held.iter().any(|&(from, to)| {
        in_view(&(from.clamp(theta.0, theta.1), 0.0))
            && from.max(to) >= theta.0
            && from.min(to) <= theta.1
    });
    if held {
        entries.push(Entry {
            swatch: Swatch::Line(style::EQUILIBRIUM.into(), 2.5 * theme.line, None),
            label: "held by static friction".into(),
        });
    }
    let equilibria = |stable: bool| {
        portrait
            .equilibria
            .iter()
            .any(|e| e.stable == stable && in_view(&(e.theta, 0.0)))
    };
    if equilibria(true) {
        entries.push(Entry {
            swatch: Swatch::Disc(style::EQUILIBRIUM.into()),
            label: "stable equilibrium".into(),
        });
    }
    if equilibria(false) {
        entries.push(Entry {
            swatch: Swatch::Ring(style::EQUILIBRIUM.into()),
            label: "unstable equilibrium".into(),
        });
    }
    entries
}

/// An equilibrium's marker at `at` px: matplotlib's default `markersize`, 6 pt across
/// over its edge, with a 1 pt edge (matplotlib centres the edge on the 6 pt circle, 7 pt
/// across in all; here the edge lies inside it, so that the marks cover less of the
/// trajectories around them): filled where stable, a ring where not.
pub(crate) fn draw_equilibrium(canvas: &Canvas, at: Point, stable: bool, theme: &Theme) {
    if stable {
        canvas.fill(Path::circle(at, theme.marker), style::EQUILIBRIUM.into());
    } else {
        canvas.fill(Path::circle(at, theme.marker), style::BACKGROUND.into());
        canvas.stroke(
            Path::circle(at, theme.marker - 0.5 * theme.edge),
            style::EQUILIBRIUM.into(),
            Stroke::round(theme.edge),
        );
    }
}

/// The stroke of stable manifolds (basin boundaries) and of unstable ones.
fn manifold_style(stable: bool, theme: &Theme) -> (Color, Stroke) {
    let (color, dash) = if stable {
        (style::INK, (2.0 * theme.line, 1.5 * theme.line))
    } else {
        (style::MANIFOLD, (0.8 * theme.line, 1.2 * theme.line))
    };
    (
        color.into(),
        Stroke {
            width: 0.8 * theme.line,
            cap: Cap::Butt,
            dash: Some(dash),
        },
    )
}

/// Draws stable and unstable manifolds, dashed.
pub(crate) fn draw_separatrices(
    canvas: &Canvas,
    separatrices: &[Separatrix],
    frame: &Frame,
    theme: &Theme,
) {
    for separatrix in separatrices {
        let pixels: Vec<Point> = separatrix.points.iter().map(|&p| frame.to_px(p)).collect();
        let (color, stroke) = manifold_style(separatrix.stable, theme);
        canvas.stroke(Path::polyline(simplify(&pixels, 0.05)), color, stroke);
    }
}

/// Legend entries for the kinds of manifold drawn.
pub(crate) fn separatrix_entries(separatrices: &[Separatrix], theme: &Theme) -> Vec<Entry> {
    let mut entries = Vec::new();
    for (stable, label) in [
        (true, "stable manifold (basin boundary)"),
        (false, "unstable manifold"),
    ] {
        if separatrices.iter().any(|s| s.stable == stable) {
            let (color, stroke) = manifold_style(stable, theme);
            entries.push(Entry {
                swatch: Swatch::Line(color, stroke.width, stroke.dash),
                label: label.into(),
            });
        }
    }
    entries
}

/// One turn of a rotation shifted by whole turns to cover the θ range `view` (rad).
fn orbit_copies(turn: &[(f64, f64)], view: (f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let (Some(first), Some(last)) = (turn.first(), turn.last()) else {
        return Vec::new();
    };
    let (low, high) = (first.0.min(last.0), first.0.max(last.0));
    let span = high - low;
    if !(span > 0.0 && span.is_finite()) {
        return Vec::new();
    }
    let from = ((view.0 - high) / span).floor() as i64;
    let to = ((view.1 - low) / span).ceil() as i64;
    (from..=to.min(from + 10_000))
        .map(|k| {
            let shift = k as f64 * span;
            turn.iter()
                .map(|&(theta, omega)| (theta + shift, omega))
                .collect()
        })
        .collect()
}

/// The smallest and largest finite values (0, 1 for none).
fn finite_range(values: &[f64]) -> (f64, f64) {
    let (low, high) = values
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    if low.is_finite() {
        (low, high)
    } else {
        (0.0, 1.0)
    }
}

/// `points` with those dropped that lie within `tolerance` px of the line through their
/// kept neighbours (Douglas–Peucker, [`crate::polyline`]): dense samples keep their shape
/// and lose their bulk.
pub(crate) fn simplify(points: &[Point], tolerance: f64) -> Vec<Point> {
    crate::polyline::thinned(points, tolerance, (1.0, 1.0))
}

#[cfg(test)]
mod tests {
    use super::super::colourbar::viridis;
    use super::*;

    #[test]
    fn simplifying_keeps_corners_and_drops_collinear_points() {
        let line: Vec<Point> = (0..100)
            .map(|k| (f64::from(k), 2.0 * f64::from(k)))
            .collect();
        assert_eq!(simplify(&line, 0.05), vec![(0.0, 0.0), (99.0, 198.0)]);
        let corner = [
            (0.0, 0.0),
            (5.0, 0.0),
            (10.0, 0.0),
            (10.0, 5.0),
            (10.0, 10.0),
        ];
        assert_eq!(
            simplify(&corner, 0.05),
            vec![(0.0, 0.0), (10.0, 0.0), (10.0, 10.0)]
        );
        // A circle keeps within the tolerance of every dropped sample.
        let circle: Vec<Point> = (0..=2000)
            .map(|k| {
                let a = f64::from(k) / 2000.0 * std::f64::consts::TAU;
                (100.0 * a.cos(), 100.0 * a.sin())
            })
            .collect();
        let kept = simplify(&circle, 0.05);
        assert!(kept.len() < 300 && kept.len() > 20, "{}", kept.len());
    }

    #[test]
    fn viridis_ends_are_matplotlibs() {
        assert_eq!(viridis(0.0), Color::rgb(68, 1, 84));
        assert_eq!(viridis(1.0), Color::rgb(253, 231, 37));
    }
}
