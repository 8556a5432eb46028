# SPDX-License-Identifier: MIT
"""Sect. 6.3, the simulated column of Table 3: accelerated learning on the two-wheeler and the
8-module quadruped (every module learning), mean convergence time (paper, simulation: 225 s and
701 s).

Convergence here is the first time the reward, smoothed over 5 iterations, reaches 90 percent of
the trial's final level (its mean over the last quarter of the trial): the paper's best-known
gaits of these robots are not given in its text, and 3^8 fixed controllers of the quadruped are
too many to search. See docs/REPRODUCTION.md.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from . import report
from .trial import TrialSpec

NAME = "physical"
TITLE = "Sect. 6.3: accelerated learning on the two-wheeler and the quadruped (simulated column of Table 3)"
FULL = {"trials": 10, "minutes": 30.0}
QUICK = {"trials": 2, "minutes": 8.0}
ROBOTS = ("two-wheeler", "quadruped")
PAPER = {"two-wheeler": 225.0, "quadruped": 701.0}
PERIOD = 7.0
SMOOTH = 5
LEVEL = 0.9


def specs(trials: int, minutes: float, seed: int, quick: bool = False) -> list[TrialSpec]:
    return [TrialSpec(NAME, robot, strategy="accelerated", seed=seed + k, minutes=minutes, period=PERIOD,
                      alpha=0.1, epsilon=0.2) for robot in ROBOTS for k in range(trials)]


def convergence(t: np.ndarray, r: np.ndarray) -> tuple[float, float]:
    """(time [s] the smoothed reward first reaches LEVEL of the final level, final level [m/s])."""
    final = float(r[int(len(r) * 0.75):].mean())
    smooth = np.convolve(r, np.ones(SMOOTH) / SMOOTH, mode="valid")
    hit = np.nonzero(smooth >= LEVEL * final)[0]
    return (float(t[hit[0] + SMOOTH - 1]) if len(hit) else float("nan")), final


def analyse(out: Path, paths: list[Path], minutes: float, command: str) -> dict:
    rows, summary = [], {}
    for robot in ROBOTS:
        conv, final = [], []
        for p in paths:
            if not p.name.startswith(robot + "-"):
                continue
            t, r = report.reward_trace(report.load_trial(p)[0])
            c, f = convergence(t, r)
            conv.append(c), final.append(f)
        c = np.array(conv)
        rows.append([robot, len(c), f"{np.nanmean(c):.0f} +- {np.nanstd(c):.0f}" if len(c) else "-",
                     f"{PAPER[robot]:.0f}", f"{np.mean(final) * 100:.2f}" if final else "-"])
        summary[robot] = {"convergence_s": float(np.nanmean(c)) if len(c) else None,
                          "final_velocity": float(np.mean(final)) if final else None}
    text = report.header(TITLE, command)
    text += (f"Convergence: the reward smoothed over {SMOOTH} iterations first reaches {LEVEL:.0%} of the "
             f"trial's final level (mean of its last quarter).\n\n")
    text += report.markdown_table(rows, ["robot", "trials", "convergence [s] (ours)", "paper, simulation [s]",
                                         "final velocity [cm/s]"])
    (out / "report.md").write_text(text)
    return summary
