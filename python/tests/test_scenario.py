"""armsim.load and Scenario: errors as `armsim check` says them, runs as arrays, frames,
renders and overrides."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import armsim

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"

PENDULUM = """
duration = 4
fps = 25
[[joints]]
length = 1.0
mass = 1.0
friction = 0.0
angle = 0.3
"""


def test_every_bad_file_raises_the_message_check_gives():
    """tests/bad/*.toml each start with `# expect: <field>: <message>`."""
    checked = 0
    for path in sorted((ROOT / "tests" / "bad").glob("*.toml")):
        first = path.read_bytes().split(b"\n")[0].decode("utf-8", "replace")
        if not first.startswith("# expect: "):
            # Not text at all (binary_junk.toml): refused as such.
            with pytest.raises(armsim.ScenarioError, match="UTF-8"):
                armsim.load(path)
            continue
        expected = first[len("# expect: ") :]
        with pytest.raises(armsim.ScenarioError) as raised:
            armsim.load(path)
        lines = str(raised.value).splitlines()
        assert any(line.startswith(f"{path}: {expected}") for line in lines), (path, lines)
        checked += 1
    assert checked > 20


def test_text_and_files_load_alike():
    from_text = armsim.load(PENDULUM)
    assert from_text.joint_count == 1 and from_text.duration == 4
    with pytest.raises(armsim.ScenarioError, match=r"^<string>: joints\[0\]\.lenght"):
        armsim.load(PENDULUM.replace("length", "lenght"))
    with pytest.raises(armsim.ScenarioError, match="cannot read"):
        armsim.load("no/such/file.toml")


def test_warnings_become_python_warnings():
    with pytest.warns(armsim.ScenarioWarning, match="angle"):
        armsim.load(PENDULUM.replace("angle = 0.3", "angle = 90"))


def test_a_run_is_arrays_and_the_summary():
    scenario = armsim.load(PENDULUM)
    run = scenario.simulate()
    frames = 4 * 25 + 1
    assert run.t.shape == (frames,) and np.allclose(run.t, np.arange(frames) / 25)
    assert run.theta.shape == (frames, 1) and run.omega.shape == (frames, 1)
    assert run.theta[0, 0] == 0.3 and run.omega[0, 0] == 0.0
    summary = run.summary
    assert summary["frames"] == frames
    assert summary["joints"][0]["final_angle"] == run.theta[-1, 0]
    assert summary["energy"]["initial"] == pytest.approx(run.energy[0], rel=1e-12)
    # Frictionless: the energy stays, and it is m g L sin θ0 at rest.
    assert np.allclose(run.energy, 9.81 * math.sin(0.3), rtol=1e-6)
    # A free pendulum from 0.3 rad below... above horizontal swings symmetrically about −π/2:
    # its lowest point is −π/2 and its turning points ±(π/2 + 0.3) about it.
    assert run.theta.min() == pytest.approx(-math.pi - 0.3, abs=2e-3)
    # Times of one's own, the same states.
    again = scenario.simulate(t=run.t[::10])
    assert again.summary is None
    assert np.allclose(again.theta, run.theta[::10], atol=1e-9)
    with pytest.raises(ValueError, match="decrease"):
        scenario.simulate(t=[1.0, 0.5])


def test_the_summary_is_the_cli_summary(tmp_path):
    scenario = armsim.load(SCENARIOS / "damped_driven.toml")
    run = scenario.simulate()
    entries = scenario.render(tmp_path)
    written = json.loads((tmp_path / "damped_driven" / "summary.json").read_text())
    # The same run; the file names the scenario as given to render.
    assert Path(written.pop("scenario")).resolve() == Path(run.summary.pop("scenario")).resolve()
    assert run.summary == written
    kinds = {e["kind"] for e in entries}
    assert "summary" in kinds and (tmp_path / "manifest.json").exists()


def test_a_frame_is_rgba_of_the_asked_size():
    scenario = armsim.load(PENDULUM)
    frame = scenario.frame(1.0, size=(320, 200))
    assert frame.shape == (200, 320, 4) and frame.dtype == np.uint8
    assert (frame[..., 3] == 255).all()
    assert not np.array_equal(frame, scenario.frame(2.0, size=(320, 200)))
    with pytest.raises(armsim.SimulationError, match="px a side"):
        scenario.frame(1.0, size=(0, 10))


def test_a_scenario_from_text_renders_into_a_folder_of_its_own_name(tmp_path):
    scenario = armsim.load(PENDULUM.replace("duration = 4", "duration = 0.2"))
    entries = scenario.render(tmp_path)
    assert {e["path"].split("/")[0] for e in entries} == {"scenario"}
    swept = scenario.with_(**{"joints[0].angle": 0.5}).render(tmp_path, name="angle_0.5")
    assert {e["path"].split("/")[0] for e in swept} == {"angle_0.5"}
    assert repr(scenario.simulate()).startswith("<armsim.Run 6 samples")


def test_jupyter_shows_an_animation_or_a_still():
    html = armsim.load(PENDULUM.replace("duration = 4", "duration = 0.4"))._repr_html_()
    assert html.startswith('<img src="data:image/gif;base64,')
    still = armsim.load(
        PENDULUM + '[[outputs]]\nkind = "phase"\nfile = "p.png"\nsize = [200, 150]\n'
    )
    assert still.png().startswith(b"\x89PNG")
    assert "image/png" in still._repr_html_()


def test_with_changes_a_copy_as_the_file_would():
    base = armsim.load(SCENARIOS / "damped_driven.toml")
    changed = base.with_(**{"joints[0].torque": 40.0, "duration": 12})
    edited = armsim.load(
        base.text.replace("torque = 50.0", "torque = 40.0").replace("duration = 20.0", "duration = 12")
    )
    assert changed.duration == 12 and base.duration == 20
    a, b = changed.simulate(), edited.simulate()
    assert np.array_equal(a.theta, b.theta)
    with pytest.raises(armsim.ScenarioError, match="torqe"):
        base.with_(**{"joints[0].torqe": 1})
