# SPDX-License-Identifier: MIT
"""Sect. 6.5, gait-table learning on M-TRAN robots: the mini walker (4 modules, 8 DOF), the
caterpillar (6, 12 DOF) and the walker (8, 16 DOF) learn gait tables (one per actuator, five rows of
set-points -30, 0, 30 degrees about the initial pose; Table 1: alpha 0.0333, 1 - epsilon 0.96,
T 1.5 s) in two-hour trials, against random set-points. Fig. 13: the mean velocity over the trials
in which the robot did not fall over. The paper's fall rates: mini walker 23%, caterpillar 8%,
walker 47% ("censored away in the presented results, which is based on 10 completed trials per
robot").

A trial has fallen over when the robot's tilt (the median over its modules of how far each has
turned from its starting up direction) stays above FALL_DEG for FALL_HOLD seconds: an M-TRAN gait
turns modules by up to 30 degrees per joint, a robot on its side is at 90 (docs/decisions.md).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..learning import report
from ..learning.trial import TrialSpec

NAME = "mtran-gait-table"
TITLE = "Sect. 6.5: gait-table learning on M-TRAN robots (Fig. 13, fall rates)"
SECTION = ("6.5", "gait tables on M-TRAN robots")  # (section of the paper, title) in `ussr reproduce`
ROBOTS = ("mtran-mini-walker", "mtran-caterpillar", "mtran-walker")
STRATEGIES = ("accelerated", "random")
FULL = {"trials": 13, "minutes": 120.0}
QUICK = {"trials": 1, "minutes": 3.0}
RANDOM_TRIALS = 5  # the random baseline's trials per robot (a level to compare with)
PERIOD = 1.5
FALL_DEG = 60.0  # tilt [deg] above which the robot lies on its side or worse
FALL_HOLD = 15.0  # [s] it must stay there (10 iterations): a stumble is not a fall
TAIL = 600.0  # final window [s], at most a sixth of the trial
PAPER = {"fall": {"mtran-mini-walker": 23, "mtran-caterpillar": 8, "mtran-walker": 47}}


def specs(trials: int, minutes: float, seed: int, quick: bool = False) -> list[TrialSpec]:
    # the learner's M-TRAN defaults are the paper's table (5 rows, -30/0/30 degrees); seed-major order
    return [
        TrialSpec(
            NAME,
            robot,
            strategy=s,
            seed=seed + k,
            minutes=minutes,
            period=PERIOD,
            alpha=0.0333,
            epsilon=0.04,
            mode="table",
        )
        for k in range(trials)
        for robot in ROBOTS
        for s in STRATEGIES
        if s == "accelerated" or k < (trials if quick else RANDOM_TRIALS)
    ]


def fall_time(t: np.ndarray, tilt: np.ndarray) -> float | None:
    """When the robot fell over [s]: the start of the first stretch of FALL_HOLD seconds or more with
    the tilt above FALL_DEG (None: it did not)."""
    hold = max(1, math.ceil(FALL_HOLD / PERIOD))
    run = 0
    for i, over in enumerate(tilt > FALL_DEG):
        run = run + 1 if over else 0
        if run >= hold:
            return float(t[i - hold + 1])
    return None


def trace(cols) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(time [s], reward [m/s], tilt [deg]) per iteration."""
    rows = sorted(
        (it, t, r, a)
        for it, t, r, a, m in zip(cols["iteration"], cols["time"], cols["reward"], cols["tilt"], cols["module"])
        if m == -1
    )
    return (
        np.array([x[1] for x in rows]),
        np.array([x[2] for x in rows]),
        np.array([np.nan if x[3] is None else x[3] for x in rows]),
    )


def analyse(out: Path, paths: list[Path], minutes: float, command: str) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data = {}  # (robot, strategy) -> [(t, r, fell at, seed)]
    for p in paths:
        cols, meta = report.load_trial(p)
        t, r, tilt = trace(cols)
        data.setdefault((meta["robot"], meta["strategy"]), []).append((t, r, fall_time(t, tilt), meta["seed"]))
    tail = min(TAIL, minutes * 60 / 6)
    rows, summary = [], {}
    for robot in ROBOTS:
        summary[robot] = {}
        for s in STRATEGIES:
            trials = sorted(data.get((robot, s), []), key=lambda x: x[3])
            fell = [x for x in trials if x[2] is not None]
            done = [x for x in trials if x[2] is None]
            final = [float(r[t > minutes * 60 - tail].mean()) for t, r, *_ in done]
            rate = 100 * len(fell) / len(trials) if trials else float("nan")
            paper = PAPER["fall"][robot] if s == "accelerated" else None
            rows.append(
                [
                    robot,
                    s,
                    len(trials),
                    f"{len(fell)} ({rate:.0f}%)" if trials else "-",
                    "-" if paper is None else f"{paper}%",
                    report.mean_std([x[2] / 60 for x in fell]),
                    len(done),
                    report.mean_std(final, 2, 100.0),
                ]
            )
            summary[robot][s] = {
                "trials": len(trials),
                "fell": len(fell),
                "final": float(np.mean(final)) if final else None,
            }
    figs = out / "figures"
    figs.mkdir(exist_ok=True)
    fig, axes = plt.subplots(1, 3, figsize=(13, 4), sharex=True)
    for robot, ax in zip(ROBOTS, axes):
        for i, s in enumerate(STRATEGIES):
            done = [(t, r) for t, r, fell, _ in data.get((robot, s), []) if fell is None]
            if not done:
                continue
            m, mean = report.per_minute(done, minutes)
            sd = (
                np.std([[r[(t / 60 > a - 1) & (t / 60 <= a)].mean() for a in m] for t, r in done], axis=0, ddof=1)
                if len(done) > 1
                else None
            )
            step = max(1, len(m) // 12)
            ax.errorbar(
                m,
                mean * 100,
                yerr=None if sd is None else sd * 100,
                capsize=2,
                errorevery=(i * step // 2, step),
                label=f"{s} (n = {len(done)})",
            )
        ax.set_title(robot)
        ax.set_xlabel("time [min]")
        ax.set_ylim(bottom=0)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    axes[0].set_ylabel("velocity [cm/s]")
    fig.suptitle("M-TRAN gait-table learning against random set-points, trials that did not fall over (Fig. 13)")
    fig.tight_layout()
    fig.savefig(figs / "fig13_mtran.png", dpi=120)
    plt.close(fig)
    text = report.header(TITLE, command, paths)
    text += (
        f"Accelerated learning of M-TRAN gait tables (one per actuator, 5 rows, set-points -30, 0, 30 degrees; "
        f"alpha 0.0333, epsilon 0.04, T {PERIOD:g} s) against random set-points, {minutes:g}-minute trials. "
        f"Fell over: the robot's tilt stayed above {FALL_DEG:g} degrees for {FALL_HOLD:g} s; such trials are "
        f"left out of the velocities and of the figure, as in the paper. Final velocity: the mean over the "
        f"last {tail / 60:g} minutes of the trials that did not fall, mean +- sample std.\n\n"
    )
    text += report.markdown_table(
        rows,
        ["robot", "strategy", "trials", "fell over", "paper", "fell at [min]", "completed", "final velocity [cm/s]"],
    )
    text += "\nFigure: figures/fig13_mtran.png\n"
    (out / "report.md").write_text(text)
    return summary
