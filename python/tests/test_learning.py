"""A policy learns on armsim/Reach-v0: the ARS example, shortened."""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))

import ars_reach  # noqa: E402


def test_augmented_random_search_improves_the_reach_return():
    curve = ars_reach.train(iterations=25, log=lambda line: None)
    # From the zero policy (about −95: the arm never moves) to a policy that reaches;
    # measured: −95 → −66 in 25 iterations, −58 in 200.
    assert curve[-1] > curve[0] + 15, curve
