#!/usr/bin/env python3
"""Reference impacts at joint stops of planar chains with distributed links, from Pinocchio.

Writes tests/data/pinocchio_stops.txt, which tests/it/stops.rs reads (no Python needed there).
Run from the repository root with Pinocchio installed (PyPI package `pin`):

    python3 -m venv /tmp/pin && /tmp/pin/bin/pip install pin
    /tmp/pin/bin/python tools/pinocchio_stops.py

The chains are built as in tools/pinocchio_links.py (its `chain`). A stop at joint i is the
constraint q_i = limit, whose Jacobian is the row e_i^T; Pinocchio's
impulseDynamics(model, data, q, v_before, J, r_coeff) gives the velocity after an impact
with restitution r_coeff, J v_after = -r_coeff J v_before.

Line format (one chain and impact per line, whitespace-separated, after '#' comments):
  n  L_1..L_n  m_1..m_n  mu_1..mu_n  c_1..c_n  I_1..I_n  q_1..q_n  qdot_1..qdot_n
  i  e  qdot_after_1..qdot_after_n
with i the stopped joint, counted from 0, and every q, qdot relative (as Pinocchio's).
"""

import numpy as np
import pinocchio as pin

from pinocchio_links import chain

CASES = 60
SEED = 47


def main():
    random = np.random.default_rng(SEED)
    lines = [
        "# Impacts at joint stops: Pinocchio "
        + pin.__version__
        + " pin.impulseDynamics, made by tools/pinocchio_stops.py; see it for the format.",
    ]
    for case in range(CASES):
        n = int(random.integers(2, 5))
        lengths = random.uniform(0.2, 1.5, n)
        tips = np.where(random.uniform(size=n) < 0.3, 0.0, random.uniform(0.0, 2.0, n))
        rods = random.uniform(0.1, 3.0, n)
        centres = random.uniform(0.0, 1.0, n) * lengths
        inertias = random.uniform(0.0, 2.0, n) * rods * lengths**2 / 12.0
        q = random.uniform(-np.pi, np.pi, n)
        q_dot = random.uniform(-3.0, 3.0, n)
        joint = int(random.integers(0, n))
        restitution = float(random.uniform(0.0, 1.0))
        model = chain(lengths, tips, rods, centres, inertias, 9.81)
        data = model.createData()
        jacobian = np.zeros((1, n))
        jacobian[0, joint] = 1.0
        after = pin.impulseDynamics(model, data, q, q_dot, jacobian, restitution, 0.0)
        numbers = [n, *lengths, *tips, *rods, *centres, *inertias, *q, *q_dot, joint, restitution, *after]
        lines.append(" ".join(repr(float(x)) if isinstance(x, float) or hasattr(x, "dtype") else str(x) for x in numbers))
    with open("tests/data/pinocchio_stops.txt", "w") as out:
        out.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
