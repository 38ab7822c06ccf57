//! Every branch of every separatrix in view (issue 19, part 8), against manifolds
//! integrated here: θ'' = (τ − m g L cos θ)/(m L²) − B θ' from the scenario's TOML, the
//! saddle and its eigenvectors derived by hand, a fixed-step RK4 from the saddle along them
//! (backward in time for the stable manifolds), every copy θs + 2πk. Each point of them in
//! view must lie on a curve the program draws, and each point the program draws in view
//! on one of them; and the rendered basin map must have dashed ink along the lower edge of
//! the "θ* − 2π" band, which it once lacked.

use crate::common;

use std::f64::consts::TAU;
use std::path::Path;

use armsim::analysis::phase::portrait_at;
use armsim::analysis::separatrix::{Separatrix, in_view};
use armsim::scenario::{OutputKind, Scenario};

/// θ'' = c − k cos θ − β θ', read from a scenario's TOML text (one joint).
#[derive(Clone, Copy)]
struct Arm {
    c: f64,
    k: f64,
    beta: f64,
}

fn number(table: &toml::Table, key: &str, default: f64) -> f64 {
    match table.get(key) {
        Some(toml::Value::Float(x)) => *x,
        Some(toml::Value::Integer(n)) => *n as f64,
        None => default,
        Some(other) => panic!("{key} = {other}"),
    }
}

fn arm_of(text: &str) -> Arm {
    let table: toml::Table = text.parse().unwrap();
    let gravity = number(&table, "gravity", 9.81);
    let joint = table["joints"].as_array().unwrap()[0].as_table().unwrap();
    let (length, mass) = (number(joint, "length", 1.0), number(joint, "mass", 1.0));
    let (friction, torque) = (number(joint, "friction", 0.0), number(joint, "torque", 0.0));
    Arm {
        c: torque / (mass * length * length),
        k: gravity / length,
        beta: friction,
    }
}

fn field(arm: Arm, (theta, omega): (f64, f64)) -> (f64, f64) {
    (omega, arm.c - arm.k * theta.cos() - arm.beta * omega)
}

fn rk4(arm: Arm, y: (f64, f64), dt: f64) -> (f64, f64) {
    let at = |y: (f64, f64), d: (f64, f64), h: f64| (y.0 + h * d.0, y.1 + h * d.1);
    let k1 = field(arm, y);
    let k2 = field(arm, at(y, k1, 0.5 * dt));
    let k3 = field(arm, at(y, k2, 0.5 * dt));
    let k4 = field(arm, at(y, k3, dt));
    (
        y.0 + dt / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0),
        y.1 + dt / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1),
    )
}

type View = ((f64, f64), (f64, f64));
/// A point of the plane, (θ, θ̇).
type Point = (f64, f64);
/// A polyline and whether it is of a stable manifold.
type Curve = (bool, Vec<Point>);
type Segment = (Point, Point);

/// The four branches of the saddle in (0, π) for `horizon` s, and at least 150 s (or until
/// |θ̇| passes 500 rad/s): long enough for an unstable branch to have come round to the
/// steady rotation it turns into, whatever the run's length.
/// An unstable branch is followed for `reach` rad from the saddle at most (the program
/// draws one turn, 2π).
fn branches(arm: Arm, horizon: f64, reach: f64) -> Vec<Curve> {
    let horizon = horizon.max(150.0);
    // Equilibria: cos θ = c / k; the saddle is where ∂θ''/∂θ = k sin θ > 0.
    let saddle = (arm.c / arm.k).acos();
    // Linearized: θ'' = a (θ − θs) − β θ', eigenvalues of [[0, 1], [a, −β]] and
    // eigenvectors (1, λ).
    let a = arm.k * saddle.sin();
    let root = (arm.beta * arm.beta + 4.0 * a).sqrt();
    let dt = 1e-3;
    let mut found = Vec::new();
    for (stable, lambda) in [
        (false, 0.5 * (-arm.beta + root)),
        (true, 0.5 * (-arm.beta - root)),
    ] {
        for side in [1.0, -1.0] {
            let epsilon = 1e-7 * side;
            let mut y = (saddle + epsilon, epsilon * lambda);
            let mut points = vec![(saddle, 0.0), y];
            let step = if stable { -dt } else { dt };
            let mut t = 0.0;
            while t < horizon && y.1.abs() < 500.0 && (stable || (y.0 - saddle).abs() < reach) {
                y = rk4(arm, y, step);
                t += dt;
                points.push(y);
            }
            found.push((stable, points));
        }
    }
    found
}

/// Coordinates with the view's sides 1 long.
fn unit(view: View, (theta, omega): (f64, f64)) -> (f64, f64) {
    let ((t0, t1), (w0, w1)) = view;
    ((theta - t0) / (t1 - t0), (omega - w0) / (w1 - w0))
}

fn inside(view: View, p: (f64, f64)) -> bool {
    let ((t0, t1), (w0, w1)) = view;
    p.0 >= t0 && p.0 <= t1 && p.1 >= w0 && p.1 <= w1
}

/// The pieces in view of every copy θ + 2πk of every branch, each with whether it is
/// stable.
fn independent(arm: Arm, view: View, horizon: f64, reach: f64) -> Vec<Curve> {
    let found = branches(arm, horizon, reach);
    let ((t0, t1), _) = view;
    let mut copies = Vec::new();
    for (stable, points) in found {
        let low = points.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
        let high = points.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
        let from = ((t0 - high) / TAU).floor() as i64;
        let to = ((t1 - low) / TAU).ceil() as i64;
        for k in from..=to {
            // The runs of the copy inside the view, with a neighbour beyond either end.
            let mut run: Vec<(f64, f64)> = Vec::new();
            let mut before: Option<(f64, f64)> = None;
            for &(theta, omega) in &points {
                let p = (theta + TAU * k as f64, omega);
                if inside(view, p) {
                    if run.is_empty()
                        && let Some(q) = before
                    {
                        run.push(q);
                    }
                    run.push(p);
                } else if !run.is_empty() {
                    run.push(p);
                    copies.push((stable, std::mem::take(&mut run)));
                }
                before = Some(p);
            }
            if !run.is_empty() {
                copies.push((stable, run));
            }
        }
    }
    copies
}

/// Segments bucketed on a grid of the unit square, for nearest-distance queries.
struct Index {
    cells: usize,
    buckets: Vec<Vec<Segment>>,
}

impl Index {
    fn new(curves: &[Vec<(f64, f64)>]) -> Self {
        let cells = 100;
        let mut buckets = vec![Vec::new(); cells * cells];
        for curve in curves {
            for pair in curve.windows(2) {
                let (a, b) = (pair[0], pair[1]);
                let cell = |v: f64| ((v * cells as f64).floor().max(-1.0) as i64).min(cells as i64);
                let (x0, x1) = (cell(a.0.min(b.0)), cell(a.0.max(b.0)));
                let (y0, y1) = (cell(a.1.min(b.1)), cell(a.1.max(b.1)));
                for x in x0.max(0)..=x1.min(cells as i64 - 1) {
                    for y in y0.max(0)..=y1.min(cells as i64 - 1) {
                        buckets[y as usize * cells + x as usize].push((a, b));
                    }
                }
            }
        }
        Self { cells, buckets }
    }

    /// Whether a segment lies within `tolerance` (less than a cell) of `p`.
    fn near(&self, p: (f64, f64), tolerance: f64) -> bool {
        let n = self.cells as i64;
        let (cx, cy) = (
            ((p.0 * n as f64) as i64).clamp(0, n - 1),
            ((p.1 * n as f64) as i64).clamp(0, n - 1),
        );
        ((cx - 1).max(0)..=(cx + 1).min(n - 1)).any(|x| {
            ((cy - 1).max(0)..=(cy + 1).min(n - 1)).any(|y| {
                self.buckets[(y * n + x) as usize]
                    .iter()
                    .any(|&(a, b)| segment_distance(p, a, b) <= tolerance)
            })
        })
    }

    /// Distance from `p` (in the unit square) to the nearest segment within one cell.
    fn distance(&self, p: (f64, f64)) -> f64 {
        let n = self.cells as i64;
        let (cx, cy) = (
            ((p.0 * n as f64) as i64).clamp(0, n - 1),
            ((p.1 * n as f64) as i64).clamp(0, n - 1),
        );
        let mut best = f64::INFINITY;
        for x in (cx - 1).max(0)..=(cx + 1).min(n - 1) {
            for y in (cy - 1).max(0)..=(cy + 1).min(n - 1) {
                for &(a, b) in &self.buckets[(y * n + x) as usize] {
                    best = best.min(segment_distance(p, a, b));
                }
            }
        }
        best
    }
}

fn segment_distance(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let length = dx * dx + dy * dy;
    let s = if length > 0.0 {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / length).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p.0 - a.0 - s * dx).hypot(p.1 - a.1 - s * dy)
}

/// Checks the program's `drawn` manifolds against the independent ones both ways, kind by
/// kind, to `tolerance` in view units (a view side is 1).
fn compare(name: &str, arm: Arm, view: View, horizon: f64, drawn: &[Separatrix]) {
    let tolerance = 2e-3;
    // Unstable branches: every drawn point lies on a reference followed a little past two
    // turns (the last copy in view runs on to the view's edge within its second turn),
    // and every point of a reference stopped a little short of one turn is drawn.
    let reference = independent(arm, view, horizon, TAU - 0.2);
    let longer = independent(arm, view, horizon, 2.0 * TAU + 0.2);
    for stable in [true, false] {
        let ours: Vec<Vec<(f64, f64)>> = longer
            .iter()
            .filter(|(s, _)| *s == stable)
            .map(|(_, points)| points.iter().map(|&p| unit(view, p)).collect())
            .collect();
        let theirs: Vec<Vec<(f64, f64)>> = drawn
            .iter()
            .filter(|s| s.stable == stable)
            .map(|s| s.points.iter().map(|&p| unit(view, p)).collect())
            .collect();
        let (ours_index, theirs_index) = (Index::new(&ours), Index::new(&theirs));
        let kind = if stable { "stable" } else { "unstable" };
        // Points a quarter of the tolerance apart say no more than one: one of them each.
        let mut seen = std::collections::HashSet::new();
        let mut fresh = |p: (f64, f64)| {
            let (u, v) = unit(view, p);
            let cell = 0.25 * tolerance;
            seen.insert((stable, (u / cell) as i64, (v / cell) as i64))
        };
        // Every independent point in view lies on a drawn curve.
        let mut checked = 0;
        for (i, curve) in reference.iter().filter(|(s, _)| *s == stable).enumerate() {
            for &p in curve.1.iter().step_by(5) {
                if !inside(view, p) || !fresh(p) {
                    continue;
                }
                let near = theirs_index.near(unit(view, p), tolerance);
                let d = || theirs_index.distance(unit(view, p));
                assert!(
                    near,
                    "{name}: the {kind} manifold's point {p:?} (copy {i}) is {:.4} of the view \
                     from any drawn curve",
                    d()
                );
                checked += 1;
            }
        }
        assert!(checked > 0 || !stable, "{name}: no {kind} manifold in view");
        // Every drawn point in view lies on an independent curve.
        seen.clear();
        let mut fresh = |p: (f64, f64)| {
            let (u, v) = unit(view, p);
            let cell = 0.25 * tolerance;
            seen.insert((stable, (u / cell) as i64, (v / cell) as i64))
        };
        for separatrix in drawn.iter().filter(|s| s.stable == stable) {
            for &p in &separatrix.points {
                if !inside(view, p) || !fresh(p) {
                    continue;
                }
                let near = ours_index.near(unit(view, p), tolerance);
                let d = || ours_index.distance(unit(view, p));
                assert!(
                    near,
                    "{name}: the drawn {kind} point {p:?} (saddle {}) is {:.4} of the view \
                     from the independent manifolds",
                    separatrix.saddle,
                    d()
                );
            }
        }
    }
}

fn shipped(name: &str) -> (String, Scenario) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name);
    (std::fs::read_to_string(path).unwrap(), common::load(name))
}

#[test]
fn the_basin_map_has_every_branch_of_every_saddle_in_view() {
    let (text, scenario) = shipped("underpowered_basins.toml");
    let OutputKind::Basins(spec) = &scenario.outputs[0].kind else {
        panic!("the first output is the basin map");
    };
    let model = scenario.build_model();
    // What the basin map draws: the manifolds of its saddles' copies, in view.
    let drawn = in_view(
        model.as_ref(),
        &[],
        (spec.theta, spec.omega),
        (900.0, 600.0),
        spec.horizon,
        armsim::deadline::Cancel::never(),
    )
    .unwrap();
    compare(
        "underpowered_basins",
        arm_of(&text),
        (spec.theta, spec.omega),
        spec.horizon,
        &drawn,
    );
}

#[test]
fn the_last_turning_branch_in_a_basin_map_runs_out_of_the_view() {
    let (_, scenario) = shipped("underpowered_basins.toml");
    let OutputKind::Basins(spec) = &scenario.outputs[0].kind else {
        panic!("the first output is the basin map");
    };
    let model = scenario.build_model();
    let drawn = in_view(
        model.as_ref(),
        &[],
        (spec.theta, spec.omega),
        (900.0, 600.0),
        spec.horizon,
        armsim::deadline::Cancel::never(),
    )
    .unwrap();
    // The unstable branch from the saddle one turn left of the view climbs over the well
    // and turns on: it must leave through the right edge, not stop in mid-air above the
    // saddle (where its first turn ends).
    let (t1, (w0, w1)) = (spec.theta.1, spec.omega);
    let running_out = drawn.iter().filter(|s| !s.stable).any(|s| {
        let high = s.points.iter().all(|&(_, w)| w > 2.0);
        let last = s.points.last().copied().unwrap_or((f64::NAN, f64::NAN));
        high && (last.0 >= t1 || last.1 <= w0 || last.1 >= w1)
    });
    let ends: Vec<_> = drawn
        .iter()
        .filter(|s| !s.stable)
        .filter_map(|s| s.points.last())
        .collect();
    assert!(running_out, "unstable branches end at {ends:?}");
}

#[test]
fn the_phase_planes_have_every_branch_of_every_saddle_in_view() {
    for (name, file) in [
        ("free_pendulum.toml", "fig1_phase.png"),
        ("underpowered.toml", "fig3_phase.png"),
        ("underpowered_positive.toml", "fig4_phase.png"),
        ("underpowered_negative.toml", "fig5_phase.png"),
    ] {
        let (text, scenario) = shipped(name);
        let (output, spec) = scenario
            .outputs
            .iter()
            .find_map(|o| match &o.kind {
                OutputKind::Phase(spec) if o.file == Path::new(file) => Some((o, spec)),
                _ => None,
            })
            .unwrap_or_else(|| panic!("{name} has {file}"));
        let pixels = (f64::from(output.size.0), f64::from(output.size.1));
        let portrait =
            portrait_at(&scenario, spec, pixels, armsim::deadline::Cancel::never()).unwrap();
        let horizon = scenario.frame_clock().end();
        compare(
            name,
            arm_of(&text),
            (spec.theta, spec.omega),
            horizon,
            &portrait.separatrices,
        );
    }
}

/// An RGB image read back from a PNG.
struct Image {
    width: usize,
    height: usize,
    rgb: Vec<[u8; 3]>,
}

impl Image {
    fn open(path: &Path) -> Self {
        let image = image::open(path).unwrap().to_rgb8();
        let (width, height) = (image.width() as usize, image.height() as usize);
        let rgb = image.pixels().map(|p| p.0).collect();
        Self { width, height, rgb }
    }

    fn at(&self, x: usize, y: usize) -> [u8; 3] {
        self.rgb[y * self.width + x]
    }
}

/// The plot rectangle of a basin map (filled to its frame): the longest run of not-white
/// pixels across a row a third of the way down, and down a column in that run.
fn plot_rect(image: &Image) -> (usize, usize, usize, usize) {
    let coloured = |p: [u8; 3]| p.iter().any(|&v| v < 240);
    let longest = |n: usize, pixel: &dyn Fn(usize) -> [u8; 3]| {
        let (mut best, mut start) = ((0, 0), None);
        for i in 0..=n {
            match (i < n && coloured(pixel(i)), start) {
                (true, None) => start = Some(i),
                (false, Some(s)) => {
                    if i - s > best.1 - best.0 {
                        best = (s, i);
                    }
                    start = None;
                }
                _ => {}
            }
        }
        best
    };
    let (l, r) = longest(image.width, &|x| image.at(x, image.height / 3));
    let (t, b) = longest(image.height, &|y| image.at(l + 3 * (r - l) / 8, y));
    // The frame's lines are drawn on the plot's edges.
    (l, t, r - 1, b - 1)
}

#[test]
fn the_rendered_basin_map_draws_the_lower_edge_of_the_lower_band() {
    let (text, _) = shipped("underpowered_basins.toml");
    let folder = tempfile::tempdir().unwrap();
    let input = folder.path().join("map.toml");
    std::fs::write(&input, &text).unwrap();
    common::render(&input, &folder.path().join("out"))
        .assert()
        .success();
    let image = Image::open(&folder.path().join("out/map/basins.png"));
    let (l, t, r, b) = plot_rect(&image);
    assert!(r - l > 400 && b - t > 300, "{:?}", (l, t, r, b));
    // The stable manifolds' ink: near-black and grey, darker than the unstable manifolds'
    // grey (110) and than any basin colour or trajectory.
    let ink = |x: usize, y: usize| {
        let p = image.at(x, y);
        let (lo, hi) = (*p.iter().min().unwrap(), *p.iter().max().unwrap());
        p.iter().map(|&v| u32::from(v)).sum::<u32>() < 300 && hi - lo < 60
    };
    let near_ink = |x: f64, y: f64| {
        let (x, y) = (x.round() as i64, y.round() as i64);
        (-2..=2).any(|dx| {
            (-2..=2).any(|dy| {
                let (x, y) = (x + dx, y + dy);
                x >= l as i64
                    && x < r as i64
                    && y >= t as i64
                    && y < b as i64
                    && ink(x as usize, y as usize)
            })
        })
    };
    let view: View = ((-4.0, 3.0), (-10.0, 10.0));
    let to_px = |(theta, omega): (f64, f64)| {
        let (u, v) = unit(view, (theta, omega));
        (l as f64 + u * (r - l) as f64, b as f64 - v * (b - t) as f64)
    };
    // The stable manifolds through the region the finding names, each on its own.
    let region = |(theta, omega): (f64, f64)| {
        (-3.8..=2.8).contains(&theta) && (-9.6..=-4.5).contains(&omega)
    };
    let arm = arm_of(&text);
    let mut curves = 0;
    for (stable, points) in independent(arm, view, 80.0, TAU) {
        let there: Vec<(f64, f64)> = points.iter().copied().filter(|&p| region(p)).collect();
        if !stable || there.len() < 200 {
            continue;
        }
        // Samples every ~2 px along the curve.
        let mut samples = Vec::new();
        let mut last: Option<(f64, f64)> = None;
        for &p in &there {
            let px = to_px(p);
            if last.is_none_or(|q| (px.0 - q.0).hypot(px.1 - q.1) >= 2.0) {
                samples.push(px);
                last = Some(px);
            }
        }
        let hits = samples.iter().filter(|&&(x, y)| near_ink(x, y)).count();
        let share = hits as f64 / samples.len() as f64;
        assert!(
            share > 0.6,
            "only {:.0} % of the stable manifold from {:?} to {:?} has dashed ink near it",
            100.0 * share,
            there[0],
            there[there.len() - 1]
        );
        curves += 1;
    }
    // The upper and the lower edge of the "θ* − 2π" band.
    assert!(curves >= 2, "{curves}");
}

/// The points the separatrices of the under-powered arm's basin map keep over a view of
/// `turns` turns drawn 900 × 600 px.
fn points_over(turns: f64) -> usize {
    let (_, scenario) = shipped("underpowered_basins.toml");
    let OutputKind::Basins(spec) = &scenario.outputs[0].kind else {
        panic!("the first output is the basin map");
    };
    let model = scenario.build_model();
    let half = 0.5 * turns * TAU;
    in_view(
        model.as_ref(),
        &[],
        ((-half, half), spec.omega),
        (900.0, 600.0),
        spec.horizon,
        armsim::deadline::Cancel::never(),
    )
    .unwrap()
    .iter()
    .map(|s| s.points.len())
    .sum()
}

#[test]
fn a_view_of_many_turns_keeps_what_can_be_drawn() {
    // Issue 29 item 1: θ = [−1e4, 1e4] kept every 2 ms sample of every copy of every
    // branch (6 GB). The copies' samples are thinned to what the picture resolves, so the
    // points kept per turn in view fall as the turns narrow instead of staying ~10⁵.
    let (few, many) = (points_over(4.0), points_over(1000.0));
    let (per_few, per_many) = (few as f64 / 4.0, many as f64 / 1000.0);
    assert!(per_few < 20_000.0, "{per_few} points a turn over 4 turns");
    assert!(
        per_many < 0.1 * per_few,
        "{per_many} points a turn over 1000 turns, {per_few} over 4"
    );
}
