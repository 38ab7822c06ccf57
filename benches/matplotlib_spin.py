"""The matplotlib pipeline armsim replaces, on the animation of `benches/render.rs`'s
`process` group: the 8 s spin of the paper's 1-joint arm (tau = 10 N m, m = 1 kg, L = 1 m,
B = 0.2 1/s, from rest at 0 rad), 30 fps (241 frames), 600 x 600 px, the arm with a 2 s
trail of its mass, written by matplotlib's FFMpegWriter (H.264, yuv420p, through the
system's ffmpeg) and by its PillowWriter (GIF).

Not part of armsim or its tests: run it by hand for the comparison in issue 21's note,

    python3 -m venv /tmp/mpl && /tmp/mpl/bin/pip install matplotlib scipy
    apt-get install ffmpeg   # FFMpegWriter needs it; armsim does not
    /tmp/mpl/bin/python benches/matplotlib_spin.py OUT_DIR mp4   # or gif

It prints the seconds from the first import to the file closed (the whole pipeline in one
process, as armsim's benchmark times its whole process) and the file's bytes.
"""

import sys
import time

START = time.perf_counter()

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.animation import FFMpegWriter, PillowWriter  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

G, M, L, B, TAU = 9.81, 1.0, 1.0, 0.2, 10.0
FPS, DURATION, TRAIL = 30, 8.0, 2.0


def rhs(_t, y):
    theta, omega = y
    return [omega, (TAU - M * G * L * np.cos(theta)) / (M * L * L) - B * omega]


def render(path, writer):
    t = np.arange(int(round(DURATION * FPS)) + 1) / FPS
    run = solve_ivp(rhs, (0.0, DURATION), [0.0, 0.0], method="DOP853", t_eval=t,
                    rtol=1e-10, atol=1e-10)
    x, y = L * np.cos(run.y[0]), L * np.sin(run.y[0])
    fig, ax = plt.subplots(figsize=(6, 6), dpi=100)
    ax.set_xlim(-1.2, 1.2)
    ax.set_ylim(-1.2, 1.2)
    ax.set_aspect("equal")
    ax.grid(True, alpha=0.3)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    trail, = ax.plot([], [], lw=1, color="tab:orange")
    rod, = ax.plot([], [], lw=3, color="tab:blue", marker="o", markevery=[1])
    caption = ax.text(0.02, 0.96, "", transform=ax.transAxes)
    keep = int(TRAIL * FPS)
    with writer.saving(fig, path, dpi=100):
        for i in range(len(t)):
            j = max(0, i - keep)
            trail.set_data(x[j:i + 1], y[j:i + 1])
            rod.set_data([0.0, x[i]], [0.0, y[i]])
            caption.set_text(f"t = {t[i]:.2f} s")
            writer.grab_frame()
    plt.close(fig)


def main():
    import os

    out = sys.argv[1] if len(sys.argv) > 1 else "."
    kind = sys.argv[2] if len(sys.argv) > 2 else "mp4"
    writer = {
        "mp4": lambda: FFMpegWriter(fps=FPS, codec="h264", extra_args=["-pix_fmt", "yuv420p"]),
        "gif": lambda: PillowWriter(fps=FPS),
    }[kind]()
    path = os.path.join(out, f"spin.{kind}")
    render(path, writer)
    print(f"{path}: {time.perf_counter() - START:.2f} s, {os.path.getsize(path)} bytes")


if __name__ == "__main__":
    main()
