//! `kind = "basins"`: where each start (θ₀, θ̇₀) of one joint ends, as a map coloured by
//! attractor, with the trajectories and separatrices a phase plane of the view has.

use std::path::PathBuf;

use super::kind::{Kind, STILL_FORMATS};
use super::phase::check_plane;
use super::{Context, FieldError, OutputKind, RawOutput, check_data};

/// Most cells along one side of a basin map.
pub(crate) const MAX_RESOLUTION: u32 = 2000;

/// A basin map: for a grid of starts of one joint, where each run ends.
#[derive(Debug, Clone, PartialEq)]
pub struct Basins {
    /// Index of the joint (0-based).
    pub joint: usize,
    /// θ₀ range, rad.
    pub theta: (f64, f64),
    /// θ̇₀ range, rad/s.
    pub omega: (f64, f64),
    /// Cells, columns × rows; starts are cell centres, rows from the low end of `omega`.
    pub resolution: (u32, u32),
    /// How long a start may be followed, s.
    pub horizon: f64,
    /// Trajectories drawn on top, as on phase planes.
    pub trajectories: Vec<(f64, f64)>,
    /// A CSV file beside the figure with one row per start.
    pub data: Option<PathBuf>,
    /// Draw the stable and unstable manifolds of the saddles in view.
    pub separatrices: bool,
}

/// `kind = "basins"`.
pub(super) const KIND: Kind = Kind {
    name: "basins",
    fields: &[
        "joint",
        "theta",
        "omega",
        "trajectories",
        "angle_unit",
        "angle_ticks",
        "legend",
        "resolution",
        "horizon",
        "data",
        "separatrices",
    ],
    formats: STILL_FORMATS,
    check: |raw, context, field, _| check(raw, context, field),
};

/// Checks the fields of a basin map: a phase plane's, then its own.
pub(super) fn check(
    raw: &RawOutput,
    context: &Context,
    field: &dyn Fn(&str) -> String,
) -> Result<OutputKind, FieldError> {
    let fail = |name: &str, message: String| Err((field(name), message));
    if context.stops {
        return fail(
            "kind",
            "a basin map's starts are integrated without the joints' stops (limits), so an arm with stops has none yet".into(),
        );
    }
    let plane = check_plane(raw, context, field)?;
    let resolution = match raw.resolution {
        None => (200, 150),
        Some([columns, rows]) => {
            if !(1..=MAX_RESOLUTION).contains(&columns) || !(1..=MAX_RESOLUTION).contains(&rows) {
                return fail(
                    "resolution",
                    format!("must be 1 to {MAX_RESOLUTION} each (got [{columns}, {rows}])"),
                );
            }
            (columns, rows)
        }
    };
    let horizon = raw.horizon.unwrap_or(context.end_time);
    if !(horizon.is_finite() && horizon > 0.0) {
        return fail("horizon", format!("must be > 0 s (got {horizon})"));
    }
    let data = check_data(raw.data.as_deref()).map_err(|m| (field("data"), m))?;
    Ok(OutputKind::Basins(Basins {
        joint: plane.joint,
        theta: plane.theta,
        omega: plane.omega,
        resolution,
        horizon,
        // A phase plane draws the joint's own start by default; a basin map none, unless
        // asked (the map shows where every start goes).
        trajectories: if raw.trajectories.is_some() {
            plane.trajectories
        } else {
            Vec::new()
        },
        data,
        separatrices: plane.separatrices,
    }))
}
