# SPDX-License-Identifier: MIT
"""The two-wheeler learns to drive (Sect. 6.2-6.3): accelerated learning against random actions.

Quick mode (CI): 3 seeds of 8 simulated minutes each. Full mode: 10 trials of 30 minutes.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..learning import report
from ..learning.trial import TrialSpec

NAME = "two-wheeler"
TITLE = "Two-wheeler: accelerated learning against random actions"
SECTION = None  # not a section of the paper: not in `ussr reproduce`
FULL = {"trials": 10, "minutes": 30.0}
QUICK = {"trials": 3, "minutes": 8.0}
STRATEGIES = ("accelerated", "random")


def specs(trials: int, minutes: float, seed: int, quick: bool = False) -> list[TrialSpec]:
    return [
        TrialSpec(NAME, "two-wheeler", strategy=s, seed=seed + k, minutes=minutes, alpha=0.1, epsilon=0.2)
        for s in STRATEGIES
        for k in range(trials)
    ]


def final_velocity(path: Path, last_s: float) -> float:
    cols, _ = report.load_trial(path)
    t, r = report.reward_trace(cols)
    return float(r[t > t.max() - last_s].mean())


def analyse(out: Path, paths: list[Path], minutes: float, command: str) -> dict:
    last = min(120.0, minutes * 60 / 2)
    by = {s: [final_velocity(p, last) for p in paths if f"-{s}-" in p.name] for s in STRATEGIES}
    rows = [
        [s, len(v), f"{np.mean(v) * 100:.2f}" if v else "-", "-" if len(v) < 2 else f"{report.sample_std(v) * 100:.2f}"]
        for s, v in by.items()
    ]
    text = report.header(TITLE, command, paths)
    text += f"Mean velocity over the last {last:.0f} s of {minutes:g}-minute trials.\n\n"
    text += report.markdown_table(rows, ["strategy", "trials", "velocity [cm/s]", "std [cm/s]"])
    (out / "report.md").write_text(text)
    return {s: float(np.mean(v)) for s, v in by.items()}
