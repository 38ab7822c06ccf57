"""An independent classification of the pixel centres of a refined basin map, for
tests/it/basins_refined.rs (which reads the file this writes; it needs no Python).

The arm of the test's scenario, the under-powered one of the paper's Figures 3-5:
    theta'' = (tau - m g L cos theta) / (m L^2) - B theta',
    tau = 4 N m, m = 1 kg, L = 1 m, g = 9.81 m/s^2 (armsim's default), B = 0.2 1/s.
Every pixel of the plot of the test's 240 x 180 PNG (no legend, no title) is started at its
centre and integrated with scipy's DOP853 to the horizon, 80 s, all starts at once as one
vectorized system, at two tolerances. Each is judged by its final state alone: at rest
(|theta'| < 0.05 rad/s) in well k = round((theta - theta*) / 2 pi), theta* = -arccos(tau /
m g L), or rotating (theta' > 1 rad/s); a start whose two runs disagree, or that fits
neither, is '?'. Nothing here comes from armsim but the layout: RECT, the plot's rectangle
in device px, and the convention that pixel (x, y) covers [x, x + 1] x [y, y + 1], its
centre at (x + 1/2, y + 1/2), theta growing rightwards and theta' upwards across RECT.

Run it (numpy and scipy) from the repository's root when the test says the layout changed,
with RECT set to the rectangle the test found:
    python3 tests/data/basins_reference.py > tests/data/basins_reference.txt
"""

import math

import numpy as np
from scipy.integrate import solve_ivp

TAU, MASS, LENGTH, GRAVITY, FRICTION = 4.0, 1.0, 1.0, 9.81, 0.2
HORIZON = 80.0
THETA, OMEGA = (-4.0, 3.0), (-10.0, 10.0)
# The plot's rectangle (left, top, right, bottom), device px: at scale 1 the spines of
# the test's PNG, drawn one pixel wide on the plot's edges, cover the columns and rows
# 46 and 235, 9 and 142.
RECT = (46.5, 9.5, 235.5, 142.5)


def pixels():
    """The device pixels that cover RECT, and their centres' (theta, theta')."""
    l, t, r, b = RECT
    x0, x1 = math.floor(l), math.ceil(r)
    y0, y1 = math.floor(t), math.ceil(b)
    xs = np.arange(x0, x1) + 0.5
    ys = np.arange(y0, y1) + 0.5
    theta = THETA[0] + (xs - l) / (r - l) * (THETA[1] - THETA[0])
    omega = OMEGA[1] - (ys - t) / (b - t) * (OMEGA[1] - OMEGA[0])
    th, om = np.meshgrid(theta, omega)
    return (x0, y0, x1 - x0, y1 - y0), th.ravel(), om.ravel()


def final_states(theta, omega, rtol):
    n = theta.size
    inertia = MASS * LENGTH**2

    def rhs(_, y):
        th, om = y[:n], y[n:]
        return np.concatenate(
            [om, (TAU - MASS * GRAVITY * LENGTH * np.cos(th)) / inertia - FRICTION * om]
        )

    solution = solve_ivp(
        rhs,
        (0.0, HORIZON),
        np.concatenate([theta, omega]),
        method="DOP853",
        rtol=rtol,
        atol=rtol,
        t_eval=[HORIZON],
    )
    assert solution.success, solution.message
    y = solution.y[:, -1]
    return y[:n], y[n:]


def labels(theta, omega):
    rest = -math.acos(TAU / (MASS * GRAVITY * LENGTH))
    out = []
    for th, om in zip(theta, omega):
        if abs(om) < 0.05:
            out.append("rest:%d" % round((th - rest) / (2 * math.pi)))
        elif om > 1.0:
            out.append("rotating:+")
        elif om < -1.0:
            out.append("rotating:-")
        else:
            out.append("?")
    return out


def main():
    (x0, y0, columns, rows), theta, omega = pixels()
    first = labels(*final_states(theta, omega, 1e-9))
    second = labels(*final_states(theta, omega, 1e-11))
    fates = [a if a == b else "?" for a, b in zip(first, second)]
    kinds = sorted(set(f for f in fates if f != "?"))
    keys = {kind: "0123456789abcdefghijklmnopqrstuvwxyz"[i] for i, kind in enumerate(kinds)}
    keys["?"] = "?"
    print("# Written by tests/data/basins_reference.py (see it); read by tests/it/basins_refined.rs.")
    print("rect %s %s %s %s" % RECT)
    print("view %s %s %s %s" % (*THETA, *OMEGA))
    print("pixels %d %d %d %d" % (x0, y0, columns, rows))
    for kind in kinds + ["?"]:
        print("key %s %s" % (keys[kind], kind))
    for j in range(rows):
        print("row " + "".join(keys[f] for f in fates[j * columns : (j + 1) * columns]))


if __name__ == "__main__":
    main()
