#!/usr/bin/env python3
"""Reference dynamics of planar URDF arms, from Pinocchio reading the URDF files itself.

Writes random planar chains as URDF files into tests/data/urdf/ (chain_*.urdf), and for
them and scenarios/planar_three_link.urdf the file tests/data/pinocchio_urdf.txt, which
tests/it/urdf.rs reads (no Python needed there). Run from the repository root with
Pinocchio installed (PyPI package `pin`):

    python3 -m venv /tmp/pin && /tmp/pin/bin/pip install pin
    /tmp/pin/bin/python tools/pinocchio_urdf.py

The random chains exercise what a URDF may do and armsim must follow: joint axes along
+-n (a sign flip per joint), frames turned about the axis and about the joint's own axis,
offsets along the axis, full 3-D inertia tensors in turned inertial frames, fixed links
with mass in the middle of a link and at the tip, damping in <dynamics>.

Everything armsim is compared with comes from Pinocchio's model of the file
(pin.buildModelFromXML): forward kinematics, velocities and accelerations of the joint
frames, aba. Only the view is defined here, as the README states it (independently of
armsim's code): the plane is normal to the first joint's axis n, seen with the root's x axis
to the right (its y axis when the joints turn about x) and z up, n towards the viewer; the
plane's x axis is e_x = z x n. armsim's theta_k is the absolute angle in that view of the
segment from joint k to joint k+1 (to the tip frame for the last), its omega_k and
theta''_k the angular velocity and acceleration of link k about n, its torque tau_k acts on
its joint coordinate, positive counter-clockwise: s_k tau_k with s_k = sign(axis_k . n).

Line format (after '#' comments), whitespace-separated:
  file n  theta_1..n  omega_1..n  tau_1..n  thetaddot_1..n  length_1..n  lower_1..n  upper_1..n
file is relative to the repository root; limits are of armsim's joint coordinate
q_k = theta_k - theta_(k-1) at Pinocchio's lower and upper position limits (nan for a
continuous joint); tau is armsim's (counter-clockwise), and Pinocchio's torque on its own
coordinate, s_k tau_k, minus its damping times velocity, minus its friction times the
velocity's sign, is what aba is given. Units: m, rad, rad/s, N m, rad/s^2.
"""

from __future__ import annotations

import math
import pathlib

import numpy as np
import pinocchio as pin

ROOT = pathlib.Path(__file__).resolve().parent.parent
CHAINS = 14
STATES = 4
SEED = 26


def rotation(axis, angle):
    return pin.AngleAxis(angle, np.asarray(axis, float) / np.linalg.norm(axis)).matrix()


def view(n):
    """The viewing normal (n or -n) and the plane's axes e_x, e_up."""
    up = np.array([0.0, 0.0, 1.0])
    across = np.cross(up, n)
    across /= np.linalg.norm(across)
    if across[0] < -1e-6 or (abs(across[0]) <= 1e-6 and across[1] < 0):
        n, across = -n, -across
    return n, across, up


def origin(parent_rotation, parent_position, rotation_, position):
    """<origin> of a frame (rotation_, position) in the frame (parent_rotation, parent_position)."""
    local_r = parent_rotation.T @ rotation_
    local_p = parent_rotation.T @ (position - parent_position)
    rpy = pin.rpy.matrixToRpy(local_r)
    return f'xyz="{" ".join(repr(float(x)) for x in local_p)}" rpy="{" ".join(repr(float(x)) for x in rpy)}"'


def inertial(rng, frame_r, frame_p, centre, mass, point=False):
    """An <inertial> at `centre` (world) in the frame (frame_r, frame_p), turned at random."""
    turn = rotation(rng.normal(size=3), rng.uniform(0, math.pi)) if not point else np.eye(3)
    r = frame_r @ turn
    if point:
        moments = [1e-6, 1e-6, 1e-6]
    else:
        a, b = rng.uniform(0.001, 0.05, size=2) * mass
        moments = [a, b, rng.uniform(abs(a - b), a + b)]
    return (
        f'    <inertial>\n      <origin {origin(frame_r, frame_p, r, centre)}/>\n'
        f'      <mass value="{float(mass)!r}"/>\n'
        f'      <inertia ixx="{float(moments[0])!r}" ixy="0" ixz="0" iyy="{float(moments[1])!r}" iyz="0" izz="{float(moments[2])!r}"/>\n'
        "    </inertial>\n"
    )


def chain(rng, index):
    """A random planar chain as URDF text."""
    count = int(rng.integers(1, 6))
    heading = rng.uniform(0, 2 * math.pi)
    n_world = np.array([math.cos(heading), math.sin(heading), 0.0])
    if index % 3 == 0:
        n_world = np.array([0.0, 1.0, 0.0]) * (1 if index % 2 else -1)
    n, ex, up = view(n_world)
    axes = [np.array(a, float) for a in ([1, 0, 0], [0, 1, 0], [0, 0, 1])]
    parts = ['<?xml version="1.0"?>', f'<robot name="chain_{index}">', '  <link name="base"/>']
    parent = ("base", np.eye(3), np.zeros(3))
    position = np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0, 1)])
    for k in range(count):
        local_axis = axes[int(rng.integers(0, 3))] * rng.choice([-1.0, 1.0])
        sign = rng.choice([-1.0, 1.0])
        # B takes the local axis to sign * n_world, then turns about n and about the axis.
        v = np.cross(local_axis, sign * n_world)
        c = float(np.dot(local_axis, sign * n_world))
        if np.linalg.norm(v) < 1e-12:
            b = np.eye(3) if c > 0 else rotation(np.cross(local_axis, [0.3, 0.5, 0.7]), math.pi)
        else:
            b = rotation(v, math.atan2(np.linalg.norm(v), c))
        r = rotation(n_world, rng.uniform(-math.pi, math.pi)) @ b @ rotation(local_axis, rng.uniform(-math.pi, math.pi))
        length = rng.uniform(0.2, 1.0)
        angle = rng.uniform(-math.pi, math.pi)
        direction = math.cos(angle) * ex + math.sin(angle) * up
        end = position + length * direction + rng.uniform(-0.1, 0.1) * n
        lower, upper = -rng.uniform(0.3, 3.0), rng.uniform(0.3, 3.0)
        damping = rng.uniform(0.0, 0.5)
        name = f"link{k + 1}"
        parts.append(
            f'  <joint name="joint{k + 1}" type="revolute">\n'
            f'    <parent link="{parent[0]}"/>\n    <child link="{name}"/>\n'
            f"    <origin {origin(parent[1], parent[2], r, position)}/>\n"
            f'    <axis xyz="{" ".join(repr(float(x)) for x in local_axis)}"/>\n'
            f'    <limit lower="{float(lower)!r}" upper="{float(upper)!r}" effort="10" velocity="10"/>\n'
            f'    <dynamics damping="{float(damping)!r}" friction="0"/>\n'
            "  </joint>"
        )
        mass = rng.uniform(0.2, 2.0)
        centre = position + rng.uniform(0.1, 0.9) * length * direction + rng.uniform(-0.05, 0.05) * n
        parts.append(f'  <link name="{name}">\n{inertial(rng, r, position, centre, mass)}  </link>')
        parent = (name, r, position)
        if rng.uniform() < 0.4:
            # A fixed link with mass part way along the link, in a frame of its own.
            mid_r = r @ rotation(rng.normal(size=3), rng.uniform(0, math.pi))
            mid_p = position + rng.uniform(0.2, 0.8) * length * direction + rng.uniform(-0.05, 0.05) * n
            mid_centre = position + rng.uniform(0.0, 1.0) * length * direction
            mid = f"mid{k + 1}"
            parts.append(
                f'  <joint name="fixed{k + 1}" type="fixed">\n    <parent link="{name}"/>\n'
                f'    <child link="{mid}"/>\n    <origin {origin(r, position, mid_r, mid_p)}/>\n  </joint>'
            )
            parts.append(f'  <link name="{mid}">\n{inertial(rng, mid_r, mid_p, mid_centre, rng.uniform(0.1, 1.0))}  </link>')
            parent = (mid, mid_r, mid_p)
        position = end
    tip_r = rotation(rng.normal(size=3), rng.uniform(0, math.pi))
    payload = rng.uniform(0.0, 0.5) if rng.uniform() < 0.5 else 0.0
    parts.append(
        f'  <joint name="tool" type="fixed">\n    <parent link="{parent[0]}"/>\n'
        f'    <child link="tip"/>\n    <origin {origin(parent[1], parent[2], tip_r, position)}/>\n  </joint>'
    )
    tip_inertial = inertial(rng, tip_r, position, position, payload, point=True) if payload else ""
    parts.append(f'  <link name="tip">\n{tip_inertial}  </link>')
    parts.append("</robot>\n")
    return "\n".join(parts)


def reference(rng, relative: str, text: str):
    """Lines of states of the URDF `text` (file `relative`)."""
    model = pin.buildModelFromXML(text)
    data = model.createData()
    joints = list(range(1, model.njoints))
    count = len(joints)
    tip = model.getFrameId("tip") if model.existFrame("tip") else model.getFrameId("gripper")
    frame = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED

    def world_axes(q):
        """Each joint's axis in the world: the angular part of its Jacobian column."""
        pin.computeJointJacobians(model, data, q)
        return [np.asarray(pin.getJointJacobian(model, data, j, frame)).reshape(6, -1)[3:, model.joints[j].idx_v] for j in joints]

    def configuration(angles):
        q = np.zeros(model.nq)
        for j, a in zip(joints, angles):
            i = model.joints[j].idx_q
            if model.joints[j].nq == 2:
                q[i : i + 2] = [math.cos(a), math.sin(a)]
            else:
                q[i] = a
        return q

    zero = configuration([0.0] * count)
    n, ex, up = view(world_axes(zero)[0])

    def planar(p):
        return np.array([p @ ex, p @ up])

    def directions(q):
        """The in-plane angles (atan2) of the segments joint k -> joint k+1 (the tip)."""
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        points = [planar(data.oMi[j].translation) for j in joints] + [planar(data.oMf[tip].translation)]
        return [math.atan2(*(b - a)[::-1]) for a, b in zip(points, points[1:])], points

    signs = np.array([math.copysign(1.0, axis @ n) for axis in world_axes(zero)])
    zero_angles, _ = directions(zero)
    lines = []
    for _ in range(STATES):
        angles = []
        for j in joints:
            i = model.joints[j].idx_q
            if model.joints[j].nq == 2:
                angles.append(rng.uniform(-math.pi, math.pi))
            else:
                angles.append(rng.uniform(model.lowerPositionLimit[i], model.upperPositionLimit[i]))
        q = configuration(angles)
        v = rng.uniform(0.2, 3.0, size=count) * rng.choice([-1.0, 1.0], size=count)
        tau = rng.uniform(-5, 5, size=count)
        effective = signs * tau - model.damping * v - model.friction * np.sign(v)
        a = pin.aba(model, data, q, v, effective)
        pin.forwardKinematics(model, data, q, v, a)
        omega = [pin.getVelocity(model, data, j, frame).angular @ n for j in joints]
        alpha = [pin.getAcceleration(model, data, j, frame).angular @ n for j in joints]
        # Absolute angles continuous from the zero pose (each joint turns all beyond it),
        # checked against the directions of the segments at the state.
        theta = [zero_angles[k] + float(np.dot(signs[: k + 1], angles[: k + 1])) for k in range(count)]
        seen, points = directions(q)
        for mine, found in zip(theta, seen):
            assert abs(math.remainder(mine - found, 2 * math.pi)) < 1e-9, (relative, mine, found)
        lengths = [float(np.linalg.norm(b - a)) for a, b in zip(points, points[1:])]
        lower, upper = [], []
        for k, j in enumerate(joints):
            if model.joints[j].nq == 2:
                lower.append(math.nan)
                upper.append(math.nan)
                continue
            i = model.joints[j].idx_q
            offset = zero_angles[k] - (zero_angles[k - 1] if k else 0.0)
            ends = [offset + signs[k] * model.lowerPositionLimit[i], offset + signs[k] * model.upperPositionLimit[i]]
            lower.append(min(ends))
            upper.append(max(ends))
        fields = [relative, str(count)] + [repr(float(x)) for x in [*theta, *omega, *tau, *alpha, *lengths, *lower, *upper]]
        lines.append(" ".join(fields))
    return lines


def main():
    rng = np.random.default_rng(SEED)
    folder = ROOT / "tests/data/urdf"
    folder.mkdir(parents=True, exist_ok=True)
    lines = [
        f"# Planar URDF arms: Pinocchio {pin.__version__} reading each file itself "
        "(kinematics, aba), made by tools/pinocchio_urdf.py; see it for the format."
    ]
    files = []
    for index in range(CHAINS):
        path = folder / f"chain_{index}.urdf"
        path.write_text(chain(rng, index))
        files.append(path)
    files.append(ROOT / "scenarios/planar_three_link.urdf")
    for path in files:
        lines += reference(rng, str(path.relative_to(ROOT)), path.read_text())
    (ROOT / "tests/data/pinocchio_urdf.txt").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
