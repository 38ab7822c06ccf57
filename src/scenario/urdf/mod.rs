//! `arm = "robot.urdf"`: the links and joints of a planar serial chain read from a URDF
//! file (with `urdf-rs`), written into the scenario's `[[joints]]` tables before it is
//! checked, so that the arm is checked, kept (`scenario.toml`) and diffed as if written by
//! hand.
//!
//! What the file must be: one chain of links from its root, each link the parent of at most
//! one joint; its moving joints revolute or continuous, with parallel axes that are
//! horizontal (the arm moves in the vertical plane normal to them: gravity is URDF's −z);
//! fixed joints anywhere (a fixed link's mass joins the moving link it hangs from) and at
//! least one after the last moving joint (a tool or tip frame) to end the last link.
//!
//! The plane's frame: it is seen with the root's x axis to the right (its y axis when the
//! joints turn about x) and z up; n, along the joints' axes, points at the viewer (the plane's
//! x axis is up × n), so that a positive turn about n is counter-clockwise, as armsim draws
//! angles. Link k runs from joint k to joint k + 1 (the
//! tip for the last): its length is that distance in the plane and its direction at the zero
//! pose is the absolute angle φₖ. A joint whose axis is −n turns the other way (sₖ = −1), so
//! armsim's joint coordinate is qₖ = φₖ − φₖ₋₁ + sₖ q_urdf,k (φ₀ = 0), and `<limit>` becomes
//! the `limits` of that coordinate. Each link's `<inertial>` parts (its own and its fixed
//! links') are summed: the mass, the centre of mass (which must lie on the link's line in the
//! plane; an offset along n does not matter), and the inertia about an axis parallel to n
//! through it, nᵀ R I Rᵀ n plus each part's m d² (parallel axes). `<dynamics damping>` is the
//! joint's viscous `damping` (N·m·s/rad) and `friction` its `coulomb` torque (N·m). The tip
//! `mass` is 0 (a payload is a fixed link with mass), and a joint's `angle` defaults to its
//! link's direction at the URDF's zero pose.

use std::collections::HashMap;

use nalgebra::{Matrix3, Rotation3, Vector3};
use urdf_rs::{JointType, Pose};

mod text;
pub(crate) use text::expand;

/// One moving joint of the chain and the link it turns, in armsim's fields.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct UrdfJoint {
    /// The joint's name in the file.
    pub name: String,
    /// m.
    pub length: f64,
    /// kg: the link and the fixed links hanging from it.
    pub link_mass: f64,
    /// m along the link from the joint.
    pub com: f64,
    /// kg·m² about the centre of mass, about an axis normal to the plane.
    pub inertia: f64,
    /// Of armsim's joint coordinate, rad; `None` for a continuous joint.
    pub limits: Option<[f64; 2]>,
    /// N·m·s/rad.
    pub damping: f64,
    /// N·m.
    pub coulomb: f64,
    /// The link's absolute angle at the URDF's zero pose, rad.
    pub angle: f64,
}

/// How far off a line (relative to the link's length) and how far from parallel an axis
/// may be, for numbers written with a few decimals.
const TOLERANCE: f64 = 1e-6;

/// A rigid transform: rotation and translation, the root's frame from a link's.
#[derive(Clone, Copy)]
struct Frame {
    rotation: Rotation3<f64>,
    position: Vector3<f64>,
}

impl Frame {
    /// This frame followed by `pose` (a joint's or an inertial's `<origin>`).
    fn then(&self, pose: &Pose) -> Frame {
        let [roll, pitch, yaw] = pose.rpy.0;
        let local = Rotation3::from_euler_angles(roll, pitch, yaw);
        Frame {
            rotation: self.rotation * local,
            position: self.position + self.rotation * Vector3::from(pose.xyz.0),
        }
    }
}

/// A part of a moving link: a link's `<inertial>` in the root's frame.
struct Part {
    link: String,
    mass: f64,
    centre: Vector3<f64>,
    /// About the centre of mass, in the root's axes, kg·m².
    inertia: Matrix3<f64>,
}

/// A moving joint as found along the chain.
struct Moving<'a> {
    joint: &'a urdf_rs::Joint,
    position: Vector3<f64>,
    axis: Vector3<f64>,
    /// The link it turns and the fixed links hanging from it.
    parts: Vec<Part>,
    /// Whether some link of it has a mesh (its mass may be missing for that).
    mesh: bool,
}

/// The chain of the URDF `text`.
pub(crate) fn read(text: &str) -> Result<Vec<UrdfJoint>, String> {
    let robot = urdf_rs::read_from_string(text).map_err(|e| {
        format!(
            "is not a URDF robot: {}",
            crate::message::one_line(&e.to_string())
        )
    })?;
    let links: HashMap<&str, &urdf_rs::Link> =
        robot.links.iter().map(|l| (l.name.as_str(), l)).collect();
    let mut children: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
    for joint in &robot.joints {
        children.entry(&joint.parent.link).or_default().push(joint);
    }
    let roots: Vec<&str> = robot
        .links
        .iter()
        .map(|l| l.name.as_str())
        .filter(|name| !robot.joints.iter().any(|j| j.child.link == *name))
        .collect();
    let root = match roots.as_slice() {
        [root] => *root,
        [] => return Err("has no root link (its joints form a loop)".into()),
        many => {
            return Err(format!(
                "has {} root links ({}): armsim takes one serial chain",
                many.len(),
                names(many.iter().copied())
            ));
        }
    };
    let (moving, tip) = walk(root, &links, &children)?;
    plane(&moving, tip)
}

/// `names` as "`a`, `b`".
fn names<'a>(names: impl Iterator<Item = &'a str>) -> String {
    names
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The moving joints from `root` out, and the tip: the frame of the last fixed joint after
/// the last moving one.
fn walk<'a>(
    root: &str,
    links: &HashMap<&str, &'a urdf_rs::Link>,
    children: &HashMap<&str, Vec<&'a urdf_rs::Joint>>,
) -> Result<(Vec<Moving<'a>>, Option<Vector3<f64>>), String> {
    let mut moving: Vec<Moving<'a>> = Vec::new();
    let mut tip = None;
    let mut frame = Frame {
        rotation: Rotation3::identity(),
        position: Vector3::zeros(),
    };
    let mut link = root;
    // Each step takes one joint; more steps than links would be a loop.
    for _ in 0..=links.len() {
        let joint = match children.get(link).map(Vec::as_slice) {
            None | Some([]) => return Ok((moving, tip)),
            Some([joint]) => *joint,
            Some(many) => {
                return Err(format!(
                    "link `{link}` is the parent of {} joints ({}): armsim takes one serial \
                     chain, without branches",
                    many.len(),
                    names(many.iter().map(|j| j.name.as_str()))
                ));
            }
        };
        frame = frame.then(&joint.origin);
        match &joint.joint_type {
            JointType::Revolute | JointType::Continuous => {
                let axis = frame.rotation * Vector3::from(joint.axis.xyz.0);
                if !above(axis.norm(), 0.0) {
                    return Err(format!("joint `{}` has no axis (0 0 0)", joint.name));
                }
                moving.push(Moving {
                    joint,
                    position: frame.position,
                    axis: axis.normalize(),
                    parts: Vec::new(),
                    mesh: false,
                });
                tip = None;
            }
            JointType::Fixed => {
                if !moving.is_empty() {
                    tip = Some(frame.position);
                }
            }
            other => {
                return Err(format!(
                    "joint `{}` is {}: armsim's arms turn at revolute (or continuous) joints, \
                     with fixed ones between",
                    joint.name,
                    format!("{other:?}").to_lowercase()
                ));
            }
        }
        let child = joint.child.link.as_str();
        let Some(&child_link) = links.get(child) else {
            return Err(format!(
                "joint `{}` names the child link `{child}`, which is not in the file",
                joint.name
            ));
        };
        if let Some(body) = moving.last_mut() {
            let inertial = &child_link.inertial;
            let at = frame.then(&inertial.origin);
            let i = &inertial.inertia;
            let local = Matrix3::new(
                i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
            );
            let rotation = at.rotation.matrix();
            body.parts.push(Part {
                link: child.to_string(),
                mass: inertial.mass.value,
                centre: at.position,
                inertia: rotation * local * rotation.transpose(),
            });
            body.mesh |= child_link
                .visual
                .iter()
                .map(|v| &v.geometry)
                .chain(child_link.collision.iter().map(|c| &c.geometry))
                .any(|g| matches!(g, urdf_rs::Geometry::Mesh { .. }));
        }
        link = child;
    }
    Err("has a loop of joints".into())
}

/// The chain in the plane normal to its axes: armsim's joints.
fn plane(moving: &[Moving<'_>], tip: Option<Vector3<f64>>) -> Result<Vec<UrdfJoint>, String> {
    let Some(first) = moving.first() else {
        return Err("has no revolute or continuous joint".into());
    };
    let normal = first.axis;
    let up = Vector3::z();
    if normal.dot(&up).abs() > TOLERANCE {
        return Err(format!(
            "joint `{}`'s axis is not horizontal ({}): armsim's arms move in a vertical plane, \
             gravity along −z",
            first.joint.name,
            triple(&normal)
        ));
    }
    // Seen from the side that puts the root's x axis to the right (its y axis, for joints
    // turning about x).
    let mut normal = normal;
    let mut across = up.cross(&normal).normalize();
    if across.x < -TOLERANCE || (across.x.abs() <= TOLERANCE && across.y < 0.0) {
        normal = -normal;
        across = -across;
    }
    let in_plane = |p: &Vector3<f64>| (p.dot(&across), p.dot(&up));
    let mut joints = Vec::with_capacity(moving.len());
    let mut before = 0.0;
    for (k, body) in moving.iter().enumerate() {
        let name = &body.joint.name;
        if body.axis.cross(&normal).norm() > TOLERANCE {
            return Err(format!(
                "joint `{name}`'s axis ({}) is not parallel to joint `{}`'s ({}): a planar arm's \
                 axes are",
                triple(&body.axis),
                first.joint.name,
                triple(&normal)
            ));
        }
        let sign = body.axis.dot(&normal).signum();
        let start = in_plane(&body.position);
        let end = match (moving.get(k + 1), tip) {
            (Some(next), _) => in_plane(&next.position),
            (None, Some(tip)) => in_plane(&tip),
            (None, None) => {
                return Err(format!(
                    "the last link `{}` has no fixed joint after it (a tool or tip frame) to \
                     give its length",
                    link_of(body)
                ));
            }
        };
        let (dx, dy) = (end.0 - start.0, end.1 - start.1);
        let length = dx.hypot(dy);
        if !above(length, 1e-9) {
            return Err(format!(
                "link `{}` has no length in the plane: joint `{name}` and the next frame are at \
                 one place",
                link_of(body)
            ));
        }
        let direction = (dx / length, dy / length);
        let angle = dy.atan2(dx);
        let (link_mass, com, inertia) = mass_of(body, start, direction, length, &in_plane)?;
        let limits = match body.joint.joint_type {
            JointType::Revolute => {
                let (lower, upper) = (body.joint.limit.lower, body.joint.limit.upper);
                if !above(upper, lower) {
                    return Err(format!(
                        "joint `{name}`'s <limit> has no range (lower {lower}, upper {upper})"
                    ));
                }
                let offset = angle - before;
                let ends = [offset + sign * lower, offset + sign * upper];
                Some([ends[0].min(ends[1]), ends[0].max(ends[1])])
            }
            _ => None,
        };
        let dynamics = body.joint.dynamics.as_ref();
        joints.push(UrdfJoint {
            name: name.clone(),
            length,
            link_mass,
            com,
            inertia,
            limits,
            damping: dynamics.map_or(0.0, |d| d.damping),
            coulomb: dynamics.map_or(0.0, |d| d.friction),
            angle,
        });
        before = angle;
    }
    Ok(joints)
}

/// Whether `x` is a number above `floor` (false for NaN).
fn above(x: f64, floor: f64) -> bool {
    x > floor
}

/// The link a moving joint turns (its child).
fn link_of<'a>(body: &Moving<'a>) -> &'a str {
    &body.joint.child.link
}

/// A vector as URDF writes one.
fn triple(v: &Vector3<f64>) -> String {
    let n = crate::numbers::significant;
    format!("{} {} {}", n(v.x), n(v.y), n(v.z))
}

/// The mass of `body`'s parts, their centre's distance along the link from the joint at
/// `start` (direction `direction`, `length` long), and their inertia about that centre
/// normal to the plane.
fn mass_of(
    body: &Moving<'_>,
    start: (f64, f64),
    direction: (f64, f64),
    length: f64,
    in_plane: &dyn Fn(&Vector3<f64>) -> (f64, f64),
) -> Result<(f64, f64, f64), String> {
    let normal = body.axis;
    for part in &body.parts {
        let about = (normal.transpose() * part.inertia * normal)[0];
        if !(part.mass.is_finite() && part.mass >= 0.0) {
            return Err(format!(
                "link `{}`'s mass must be ≥ 0 kg (got {})",
                part.link, part.mass
            ));
        }
        if !(about.is_finite() && about >= -1e-12) {
            return Err(format!(
                "link `{}`'s <inertia> gives {about} kg·m² about the joints' axis: must be ≥ 0",
                part.link
            ));
        }
    }
    let mass: f64 = body.parts.iter().map(|p| p.mass).sum();
    if !above(mass, 0.0) {
        let mesh = if body.mesh {
            " (a mesh gives no mass: armsim reads masses from <inertial>)"
        } else {
            ""
        };
        return Err(format!(
            "link `{}`, turned by joint `{}`, has no mass{mesh}",
            link_of(body),
            body.joint.name
        ));
    }
    let centres: Vec<(f64, f64)> = body.parts.iter().map(|p| in_plane(&p.centre)).collect();
    let weighted = |pick: fn(&(f64, f64)) -> f64| {
        body.parts
            .iter()
            .zip(&centres)
            .map(|(p, c)| p.mass * pick(c))
            .sum::<f64>()
            / mass
    };
    let centre = (weighted(|c| c.0), weighted(|c| c.1));
    let (rx, ry) = (centre.0 - start.0, centre.1 - start.1);
    let along = rx * direction.0 + ry * direction.1;
    let off = direction.0 * ry - direction.1 * rx;
    let n = crate::numbers::significant;
    if off.abs() > TOLERANCE * length.max(1.0) {
        return Err(format!(
            "link `{}`'s centre of mass is {} m off the line from joint `{}` to the next: \
             armsim's links keep it on that line",
            link_of(body),
            n(off),
            body.joint.name
        ));
    }
    let slack = TOLERANCE * length;
    if !(-slack..=length + slack).contains(&along) {
        return Err(format!(
            "link `{}`'s centre of mass is {} m along it from joint `{}`, off the link (0 to \
             its length {} m)",
            link_of(body),
            n(along),
            body.joint.name,
            n(length)
        ));
    }
    let inertia: f64 = body
        .parts
        .iter()
        .zip(&centres)
        .map(|(p, c)| {
            let d2 = (c.0 - centre.0).powi(2) + (c.1 - centre.1).powi(2);
            (normal.transpose() * p.inertia * normal)[0] + p.mass * d2
        })
        .sum();
    Ok((mass, along.clamp(0.0, length), inertia.max(0.0)))
}
