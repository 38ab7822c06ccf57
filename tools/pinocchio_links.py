#!/usr/bin/env python3
"""Reference forward dynamics of planar chains with distributed links, from Pinocchio.

Writes tests/data/pinocchio_links.txt, which tests/it/links.rs reads (no Python needed there).
Run from the repository root with Pinocchio installed (PyPI package `pin`):

    python3 -m venv /tmp/pin && /tmp/pin/bin/pip install pin
    /tmp/pin/bin/python tools/pinocchio_links.py

Each chain is built as a Pinocchio model here, independently of armsim:
  * n revolute joints about z (JointModelRZ), joint 1 at the origin, joint i+1 placed at
    (L_i, 0, 0) in link i's frame, so link i lies along its frame's x axis;
  * link i is one body made of two inertias appended to joint i: the rod (mass mu_i, centre
    of mass at (c_i, 0, 0), rotational inertia I_i about z through that centre) and the tip
    payload, a point inertia (mass m_i at (L_i, 0, 0), zero rotational inertia);
  * gravity g along the plane's -y (model.gravity.linear = (0, -g, 0)); no friction or
    damping.

Angle convention: Pinocchio's q_i is joint i's relative angle, the angle of link i from
link i-1 (from the +x axis for link 1). armsim's state holds absolute angles
theta_i = q_1 + ... + q_i (from +x, counter-clockwise) and velocities likewise summed, while
its torques tau_i act at joint i between link i-1 and link i, which are Pinocchio's
generalised forces of these relative coordinates. The file holds q, qdot, tau and
Pinocchio's qddot = aba(q, qdot, tau) in relative coordinates; the Rust test converts.

Line format (one chain and state per line, whitespace-separated, after '#' comments):
  n g  L_1..L_n  m_1..m_n  mu_1..mu_n  c_1..c_n  I_1..I_n  q_1..q_n  qdot_1..qdot_n
  tau_1..tau_n  qddot_1..qddot_n
Units: m, kg, kg m^2, m/s^2, rad, rad/s, N m, rad/s^2.
"""

import numpy as np
import pinocchio as pin

CASES = 60
SEED = 31


def chain(lengths, tips, rods, centres, inertias, gravity):
    model = pin.Model()
    parent = 0
    placement = pin.SE3.Identity()
    for i, length in enumerate(lengths):
        joint = model.addJoint(parent, pin.JointModelRZ(), placement, f"joint{i + 1}")
        # The rod: only the inertia about z matters in the plane; a slender rod's about
        # y is the same and about its own axis x negligible (given a small value, so the
        # inertia is physical).
        rod = pin.Inertia(
            rods[i],
            np.array([centres[i], 0.0, 0.0]),
            np.diag([1e-6, inertias[i], inertias[i]]),
        )
        tip = pin.Inertia(tips[i], np.array([length, 0.0, 0.0]), np.zeros((3, 3)))
        model.appendBodyToJoint(joint, rod, pin.SE3.Identity())
        model.appendBodyToJoint(joint, tip, pin.SE3.Identity())
        parent = joint
        placement = pin.SE3(np.eye(3), np.array([length, 0.0, 0.0]))
    model.gravity.linear = np.array([0.0, -gravity, 0.0])
    return model


def main():
    random = np.random.default_rng(SEED)
    lines = [
        "# Planar chains with distributed links: Pinocchio "
        + pin.__version__
        + " forward dynamics (pin.aba), made by tools/pinocchio_links.py; see it for the format.",
    ]
    for case in range(CASES):
        n = int(random.integers(2, 6))
        lengths = random.uniform(0.2, 1.5, n)
        # Some payloads are 0 (a bare rod), the rest up to 2 kg.
        tips = np.where(random.uniform(size=n) < 0.3, 0.0, random.uniform(0.0, 2.0, n))
        rods = random.uniform(0.1, 3.0, n)
        centres = random.uniform(0.0, 1.0, n) * lengths
        # From a point mass at the centre (0) to twice a uniform rod's mu L^2 / 12.
        inertias = random.uniform(0.0, 2.0, n) * rods * lengths**2 / 12.0
        gravity = 9.81 if case % 4 else float(random.uniform(0.0, 20.0))
        q = random.uniform(-np.pi, np.pi, n)
        q_dot = random.uniform(-3.0, 3.0, n)
        tau = random.uniform(-10.0, 10.0, n)
        model = chain(lengths, tips, rods, centres, inertias, gravity)
        data = model.createData()
        q_ddot = pin.aba(model, data, q, q_dot, tau)
        numbers = [n, gravity, *lengths, *tips, *rods, *centres, *inertias, *q, *q_dot, *tau, *q_ddot]
        lines.append(" ".join(repr(float(x)) if i else str(x) for i, x in enumerate(numbers)))
    with open("tests/data/pinocchio_links.txt", "w") as out:
        out.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
