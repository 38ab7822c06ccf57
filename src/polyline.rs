//! Polylines thinned to what a picture can show: the Douglas–Peucker rule, by index, so
//! that any stage (analysis in data units, a drawer in pixels) keeps the samples it needs
//! and drops the bulk.

/// Which of `points` to keep so that every dropped point lies within `tolerance` of the
/// chord through its kept neighbours, distances measured after scaling x by `scale.0` and
/// y by `scale.1` (data units to pixels, say). The first and the last are always kept.
/// Iterative (no recursion depth to overflow), O(n log n) on smooth curves.
pub(crate) fn kept(points: &[(f64, f64)], tolerance: f64, scale: (f64, f64)) -> Vec<bool> {
    let mut keep = vec![false; points.len()];
    let Some(last) = points.len().checked_sub(1) else {
        return keep;
    };
    keep[0] = true;
    keep[last] = true;
    let at = |k: usize| (points[k].0 * scale.0, points[k].1 * scale.1);
    let mut stack = vec![(0usize, last)];
    while let Some((first, last)) = stack.pop() {
        if last <= first + 1 {
            continue;
        }
        let (a, b) = (at(first), at(last));
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let length = dx.hypot(dy);
        let (mut worst, mut worst_at) = (-1.0, first);
        for k in first + 1..last {
            let p = at(k);
            let distance = if length > 0.0 {
                ((p.0 - a.0) * dy - (p.1 - a.1) * dx).abs() / length
            } else {
                (p.0 - a.0).hypot(p.1 - a.1)
            };
            if distance > worst {
                (worst, worst_at) = (distance, k);
            }
        }
        if worst > tolerance {
            keep[worst_at] = true;
            stack.push((first, worst_at));
            stack.push((worst_at, last));
        }
    }
    keep
}

/// `points` thinned by [`kept`].
pub(crate) fn thinned(points: &[(f64, f64)], tolerance: f64, scale: (f64, f64)) -> Vec<(f64, f64)> {
    points
        .iter()
        .zip(kept(points, tolerance, scale))
        .filter(|(_, k)| *k)
        .map(|(p, _)| *p)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_keeps_its_ends_and_a_corner_its_corner() {
        let line: Vec<(f64, f64)> = (0..100)
            .map(|k| (f64::from(k), 2.0 * f64::from(k)))
            .collect();
        assert_eq!(
            thinned(&line, 0.05, (1.0, 1.0)),
            vec![(0.0, 0.0), (99.0, 198.0)]
        );
        let corner = [(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (2.0, 1.0), (2.0, 2.0)];
        assert_eq!(
            thinned(&corner, 0.05, (1.0, 1.0)),
            vec![(0.0, 0.0), (2.0, 0.0), (2.0, 2.0)]
        );
        assert!(thinned(&[], 0.1, (1.0, 1.0)).is_empty());
        assert_eq!(thinned(&[(1.0, 2.0)], 0.1, (1.0, 1.0)), vec![(1.0, 2.0)]);
    }

    #[test]
    fn distances_are_measured_after_scaling() {
        // A bump of 0.01 in y: dropped at scale 1, kept when y is stretched 100 times.
        let bump = [(0.0, 0.0), (1.0, 0.01), (2.0, 0.0)];
        assert_eq!(thinned(&bump, 0.05, (1.0, 1.0)).len(), 2);
        assert_eq!(thinned(&bump, 0.05, (1.0, 100.0)).len(), 3);
    }

    #[test]
    fn every_dropped_point_is_within_the_tolerance_of_the_kept_chord() {
        let spiral: Vec<(f64, f64)> = (0..20_000)
            .map(|k| {
                let t = f64::from(k) * 2e-3;
                let r = (-0.1 * t).exp();
                (r * (3.0 * t).cos(), r * (3.0 * t).sin())
            })
            .collect();
        let keep = kept(&spiral, 1e-3, (1.0, 1.0));
        let kept_at: Vec<usize> = (0..spiral.len()).filter(|&k| keep[k]).collect();
        assert!(kept_at.len() < spiral.len() / 5, "kept {}", kept_at.len());
        for pair in kept_at.windows(2) {
            let (a, b) = (spiral[pair[0]], spiral[pair[1]]);
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let length = dx.hypot(dy);
            for p in &spiral[pair[0] + 1..pair[1]] {
                let d = ((p.0 - a.0) * dy - (p.1 - a.1) * dx).abs() / length;
                assert!(d <= 1e-3, "dropped a point {d} from its chord");
            }
        }
    }
}
