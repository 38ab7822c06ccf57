//! `kind = "phase"`: θ' against θ for one joint, a vector field with trajectories; and the
//! fields a phase plane shares with a basin map ([`check_plane`]).

use super::constant::Constant;
use super::kind::{Kind, STILL_FORMATS};
use super::{Context, FieldError, OutputKind, RawOutput, check_joint};
use crate::scenario::warning::Quantity;

/// Most arrows along one side of a phase-plane grid.
pub(crate) const MAX_ARROWS: u32 = 200;
/// The most turns (2π each) a phase plane's or basin map's θ range may span: every
/// well, saddle and manifold repeats once a turn, and even at the widest figure
/// ([`super::MAX_PIXEL_SIDE`] px) more would put them under 2 px apart. Work grows with the
/// turns in view (the copies of each manifold, the equilibria drawn), so a range past
/// this (θ = [−1e300, 1e300], say) is refused rather than left to run out of memory.
pub(crate) const MAX_VIEW_TURNS: f64 = 10_000.0;
/// Most trajectories on one phase plane.
pub(crate) const MAX_TRAJECTORIES: usize = 20;

#[derive(Debug, Clone, PartialEq)]
pub struct Phase {
    /// Index of the joint whose plane is drawn (0-based; `joint = 1` in the file is 0).
    pub joint: usize,
    /// θ range, rad.
    pub theta: (f64, f64),
    /// θ' range, rad/s.
    pub omega: (f64, f64),
    /// Arrow grid, columns × rows.
    pub arrows: (u32, u32),
    /// Initial (θ, θ') of each trajectory drawn, rad and rad/s.
    pub trajectories: Vec<(f64, f64)>,
    /// Draw the stable and unstable manifolds of the saddles in view (one-joint arms).
    pub separatrices: bool,
}

/// What a phase plane and a basin map share: the joint, the view, the arrow grid, the
/// trajectories drawn and whether separatrices are.
pub(super) struct Plane {
    pub joint: usize,
    pub theta: (f64, f64),
    pub omega: (f64, f64),
    pub arrows: (u32, u32),
    pub trajectories: Vec<(f64, f64)>,
    pub separatrices: bool,
}

/// `kind = "phase"`.
pub(super) const KIND: Kind = Kind {
    name: "phase",
    fields: &[
        "joint",
        "theta",
        "omega",
        "arrows",
        "trajectories",
        "angle_unit",
        "angle_ticks",
        "legend",
        "separatrices",
    ],
    formats: STILL_FORMATS,
    check: |raw, context, field, _| check(raw, context, field),
};

/// Checks the fields of a phase plane.
pub(super) fn check(
    raw: &RawOutput,
    context: &Context,
    field: &dyn Fn(&str) -> String,
) -> Result<OutputKind, FieldError> {
    let Plane {
        joint,
        theta,
        omega,
        arrows,
        trajectories,
        separatrices,
    } = check_plane(raw, context, field)?;
    Ok(OutputKind::Phase(Phase {
        joint,
        theta,
        omega,
        arrows,
        trajectories,
        separatrices,
    }))
}

/// Checks the fields a phase plane and a basin map share.
pub(super) fn check_plane(
    raw: &RawOutput,
    context: &Context,
    field: &dyn Fn(&str) -> String,
) -> Result<Plane, FieldError> {
    let fail = |name: &str, message: String| Err((field(name), message));
    let finite_range = |name: &str, [low, high]: [f64; 2]| -> Result<(f64, f64), FieldError> {
        if low.is_finite() && high.is_finite() && low < high {
            Ok((low, high))
        } else {
            Err((
                field(name),
                format!("must be [low, high] with low < high, both finite (got [{low}, {high}])"),
            ))
        }
    };
    let joint = raw.joint.unwrap_or(1);
    check_joint(joint, context.joints).map_err(|m| (field("joint"), m))?;
    let joint = joint as usize - 1;
    let ends = |name: &str, given: &Option<[Constant; 2]>, default: [f64; 2]| match given {
        None => Ok::<[f64; 2], FieldError>(default),
        Some([low, high]) => Ok([
            low.value().map_err(|m| (field(&format!("{name}[0]")), m))?,
            high.value()
                .map_err(|m| (field(&format!("{name}[1]")), m))?,
        ]),
    };
    // A view may span turns (an arm over the top); its plain ends warn only far past one.
    for (name, quantity, given) in [
        ("theta", Quantity::ViewAngle, &raw.theta),
        ("omega", Quantity::Rate, &raw.omega),
    ] {
        for (k, end) in given.iter().flatten().enumerate() {
            context
                .notes
                .constant(&field(&format!("{name}[{k}]")), quantity, Some(end));
        }
    }
    let theta = finite_range(
        "theta",
        ends(
            "theta",
            &raw.theta,
            [-2.0 * std::f64::consts::PI, 2.0 * std::f64::consts::PI],
        )?,
    )?;
    let turns = (theta.1 - theta.0) / std::f64::consts::TAU;
    if turns > MAX_VIEW_TURNS {
        return fail(
            "theta",
            format!(
                "spans {} turns ({} rad); a plane shows at most {MAX_VIEW_TURNS:.0} turns",
                crate::numbers::significant(turns),
                crate::numbers::significant(theta.1 - theta.0),
            ),
        );
    }
    let omega = finite_range("omega", ends("omega", &raw.omega, [-10.0, 10.0])?)?;
    let arrows = match raw.arrows {
        None => (30, 20),
        Some([columns, rows]) => {
            if !(1..=MAX_ARROWS).contains(&columns) || !(1..=MAX_ARROWS).contains(&rows) {
                return fail(
                    "arrows",
                    format!("must be 1 to {MAX_ARROWS} each (got [{columns}, {rows}])"),
                );
            }
            (columns, rows)
        }
    };
    let trajectories = match &raw.trajectories {
        None => vec![context.initial[joint]],
        Some(list) => {
            if list.len() > MAX_TRAJECTORIES {
                return fail(
                    "trajectories",
                    format!(
                        "has {} entries, more than the {MAX_TRAJECTORIES} allowed",
                        list.len()
                    ),
                );
            }
            let mut checked = Vec::with_capacity(list.len());
            for (k, start) in list.iter().enumerate() {
                let value = |name: &str, c: &Constant| {
                    let quantity = if name == "angle" {
                        Quantity::Angle
                    } else {
                        Quantity::Rate
                    };
                    let at = field(&format!("trajectories[{k}].{name}"));
                    context.notes.constant(&at, quantity, Some(c));
                    c.value()
                        .map_err(|m| (field(&format!("trajectories[{k}].{name}")), m))
                };
                checked.push((
                    value("angle", &start.angle)?,
                    value("velocity", &start.velocity)?,
                ));
            }
            checked
        }
    };
    // Separatrices are traced without the joints' stops: none for an arm with stops.
    if context.stops && raw.separatrices == Some(true) {
        return fail(
            "separatrices",
            "are traced without the joints' stops (limits); leave them out for an arm with stops"
                .into(),
        );
    }
    let separatrices = raw.separatrices.unwrap_or(!context.stops);
    Ok(Plane {
        joint,
        theta,
        omega,
        arrows,
        trajectories,
        separatrices,
    })
}
