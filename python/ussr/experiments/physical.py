# SPDX-License-Identifier: MIT
"""Sect. 6.3, the simulated column of Table 3: accelerated learning on the two-wheeler and the
8-module quadruped (every module learning), mean convergence time (paper, simulation: 225 s and
701 s).

A trial has converged, as the paper's physical trials, when it "had converged to a near optimal
gait ... and stayed unchanged for several minutes" (STAY), counted from the end of the
initialisation phase. The two-wheeler's near optimal gaits drive forward or backward: its preferred
controller is one of the fixed controllers whose velocity in a systematic search of all 3^3 is
within 90 percent of the best. For the quadruped, 3^8 fixed controllers are too many to search, so
its best-known gait is found as in Sect. 6.2: the reward, smoothed over 10 iterations, is at 90
percent of the best final level (mean over the last quarter) of any of its trials. The report also
gives the first time each criterion is met, without the stay. See docs/REPRODUCTION.md.
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path
from typing import Optional

import numpy as np

from ..learning import report
from .morphology import LEVEL, SMOOTH  # the best-known-gait criterion of Sect. 6.2
from ..learning.trial import TrialSpec

WHEELER = ("driver", "wheel_left", "wheel_right")
SEARCH = {"trials": 3, "iterations": 3}

NAME = "physical"
TITLE = "Sect. 6.3: accelerated learning on the two-wheeler and the quadruped (simulated column of Table 3)"
SECTION = (
    "6.3",
    "simulated column of Table 3 (two-wheeler, quadruped)",
)  # (section of the paper, title) in `ussr reproduce`
FULL = {"trials": 10, "minutes": 60.0}  # the paper ran its physical trials until they converged
QUICK = {"trials": 2, "minutes": 8.0}
ROBOTS = ("two-wheeler", "quadruped")
PAPER = {"two-wheeler": 225.0, "quadruped": 701.0}
# Table 3: convergence times [s] of the paper's five trials on physical robots
PAPER_PHYSICAL = {"two-wheeler": (28, 35, 567, 28, 798), "quadruped": (1680, 1232, 448, 700, 336)}
PERIOD = 7.0
# How long [s] a converged trial must stay at the gait ("stayed unchanged for several minutes"; None:
# to the end of the trial). The paper ran each physical trial until then and no longer, so staying
# to the end of a 60-minute trial would ask more than it did; and each of its ten physical trials
# went on for at least 222 s after its convergence time (Table 3: two-wheeler trial 5, 798 s of
# 1020 s), so "several minutes" there was at most that: we take 3 minutes (26 iterations of 7 s).
STAY = 180.0


def specs(trials: int, minutes: float, seed: int, quick: bool = False) -> list[TrialSpec]:
    search = [
        TrialSpec(
            NAME,
            "two-wheeler",
            strategy="fixed",
            seed=seed + k,
            minutes=SEARCH["iterations"] * PERIOD / 60.0,
            period=PERIOD,
            fixed=tuple(zip(WHEELER, c)),
            tags=(("c", "".join(map(str, c))),),
        )
        for c in itertools.product(range(3), repeat=3)
        for k in range(SEARCH["trials"])
    ]
    return search + [
        TrialSpec(
            NAME, robot, strategy="accelerated", seed=seed + k, minutes=minutes, period=PERIOD, alpha=0.1, epsilon=0.2
        )
        for robot in ROBOTS
        for k in range(trials)
    ]


def wheeler_optima(paths: list[Path]) -> tuple[set, dict]:
    """The two-wheeler's fixed controllers within LEVEL of the best one, and every one's velocity."""
    from .quadruped import landscape

    land = landscape([p for p in paths if p.name.startswith("two-wheeler-fixed-")])
    best = max(land.values()) if land else 0.0
    return {c for c, v in land.items() if v >= LEVEL * best}, land


def final_level(r: np.ndarray) -> float:
    """A trial's final velocity [m/s]: its mean reward over the last quarter."""
    return float(r[int(len(r) * 0.75) :].mean())


def convergence(robot: str, cols, meta: dict, optima: set, level: float, stay: Optional[float]) -> Optional[float]:
    """Time [s] at which a trial reached its best-known gait after the initialisation phase and then
    stayed there for `stay` seconds (None: to the end of the trial; 0: the first time); None if never.
    The two-wheeler's gait is its preferred controller among `optima`; the quadruped's, its reward
    smoothed over SMOOTH iterations at `level`."""
    start = report.init_iterations(meta)
    if robot == "two-wheeler":
        names = {n: m for m, n in zip(cols["module"], cols["name"]) if m >= 0}
        return report.settle_time(report.preferred(cols, [names[n] for n in WHEELER]), optima, PERIOD, stay, start)
    t, r = report.reward_trace(cols)
    hold = None if stay is None else max(1, math.ceil(stay / PERIOD))
    return report.time_to_reach(t, r, level, SMOOTH, start, hold)


def analyse(out: Path, paths: list[Path], minutes: float, command: str) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from scipy import stats

    rows, summary = [], {}
    optima, land = wheeler_optima(paths)
    fig, axes = plt.subplots(1, len(ROBOTS), figsize=(10, 3.5))
    for robot, ax in zip(ROBOTS, axes):
        trials = {p: report.load_trial(p) for p in paths if p.name.startswith(robot + "-accelerated-")}
        traces = {p: report.reward_trace(cols) for p, (cols, _) in trials.items()}
        final = [final_level(r) for _, r in traces.values()]
        best = max(final, default=0.0)

        def converged(stay, robot=robot, best=best, trials=trials):
            times = [convergence(robot, cols, meta, optima, LEVEL * best, stay) for cols, meta in trials.values()]
            return np.array([tc for tc in times if tc is not None]), len(times)

        (done, n), (f, _) = converged(STAY), converged(0.0)
        # the paper compares simulated and physical convergence times with a t-test (P = 0.36, 0.29)
        p_phys = float(stats.ttest_ind(done, PAPER_PHYSICAL[robot]).pvalue) if len(done) > 1 else float("nan")
        rows.append(
            [
                robot,
                n,
                f"{len(done)}/{n}",
                report.mean_std(done, 0),
                f"{np.median(done):.0f}" if len(done) else "-",
                f"{len(f)}/{n}, " + report.mean_std(f, 0),
                f"{PAPER[robot]:.0f}",
                f"{np.mean(PAPER_PHYSICAL[robot]):.0f}",
                "-" if np.isnan(p_phys) else f"{p_phys:.2g}",
                f"{np.mean(final) * 100:.2f}" if final else "-",
            ]
        )
        summary[robot] = {
            "convergence_s": float(done.mean()) if len(done) else None,
            "converged": f"{len(done)}/{n}",
            "p_vs_physical": p_phys,
            "final_velocity": float(np.mean(final)) if final else None,
        }
        if traces:
            m, v = report.per_minute(list(traces.values()), minutes)
            ax.plot(m, v * 100)
        ax.set_title(f"{robot} (simulation, {len(traces)} trials)")
        ax.set_xlabel("time [min]")
        ax.set_ylabel("velocity [cm/s]")
        ax.set_ylim(bottom=0)
    fig.suptitle("Accelerated learning, mean velocity per minute (Fig. 9, simulated curves)")
    fig.tight_layout()
    (out / "figures").mkdir(exist_ok=True)
    fig.savefig(out / "figures" / "fig9_velocity.png", dpi=120)
    plt.close(fig)
    text = report.header(TITLE, command, paths)
    stay = "to the end of the trial" if STAY is None else f"for {STAY:g} s"
    text += (
        f"A trial has converged when it reaches the best-known gait and stays there {stay}, as the paper's "
        'physical trials ("converged to a near optimal gait ... and stayed unchanged for several minutes"), '
        "counted from the end of the initialisation phase. Two-wheeler: its preferred controller (driver, left "
        "wheel, right wheel; 0 HomeStop, 1 RightRotate, 2 LeftRotate) is one of "
        + ", ".join(
            f"{''.join(map(str, c))} ({land[c] * 100:.2f} cm/s)" for c in sorted(optima, key=land.get, reverse=True)
        )
        + ", the fixed controllers within 90% of the best of the 27 (search: 3 trials each). Quadruped: "
    )
    text += (
        f"the reward smoothed over {SMOOTH} iterations is at {LEVEL:.0%} of the best final level "
        f"(mean of the last quarter) of any of its trials, the best-known gait as in Sect. 6.2. "
        '"First reached" is the first time the criterion is met, without the stay. '
        "Means and sample std are over the trials that converged; P is Student's t-test of ours against the "
        "paper's five physical trials (Table 3).\n\n"
    )
    text += report.markdown_table(
        rows,
        [
            "robot",
            "trials",
            "converged",
            "convergence [s] (ours)",
            "median [s]",
            "first reached [s]",
            "paper, simulation [s]",
            "paper, physical [s]",
            "P (ours vs physical)",
            "final velocity [cm/s]",
        ],
    )
    text += "\nFigure: figures/fig9_velocity.png\n"
    (out / "report.md").write_text(text)
    return summary
