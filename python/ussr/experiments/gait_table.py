# SPDX-License-Identifier: MIT
"""Sect. 6.4, gait-table learning with joint-limited ATRON modules: accelerated learning of gait
tables on four robots against randomly moving ones (Fig. 11, 10 trials each; the paper's
millipede-3: 13.3 cm/s learned, 9.9 cm/s random; "All the 40 experimental trials converged to good
performing gaits").

Table 1: alpha 0.1, 1 - epsilon 0.96, T 7 s. The gait table of Sect. 5.2: five rows per T, each
entry one of the set-points -60, -30, 0, 30, 60 degrees about the robot's initial pose. Those are
also the learner's ATRON defaults; the trials pass them all the same, so each trial's stored spec
names its table and a change of default cannot change the experiment (the argument string is then
115 of its 127 bytes). The random baseline ("1 - epsilon = 0", Sect. 5.1) is the learner's random
strategy: each entry a uniform set-point every iteration.

The final velocity is the mean reward over the last 10 minutes (minutes 50 to 60; the last sixth
of shorter trials), Fig. 11 the mean over trials of each trial's velocity per minute, error bars
sample std. A trial has converged to a good gait when

1. it settled: after the initialisation phase (5 iterations, each entry tries each set-point once)
   its reward, smoothed over 10 iterations, reaches 90 percent of its own final velocity and stays
   there for 3 minutes (at most the final window), as Sect. 6.3's "stayed unchanged for several
   minutes"; the first time it does so is its convergence time (staying to the end would put it
   in the trial's last minutes: a learned gait's smoothed reward still dips 10 to 20 percent now
   and then, as 4 percent of its 35 to 75 table entries explore each iteration); and
2. the gait is good: its final velocity is above the random trials of its robot, their mean plus
   two sample std (the mean alone with one random trial).

(1) compares a trial with itself, so random trials meet it as well (the report shows how many);
(2) is what makes the gait good. The report applies both to the random trials too, as the control.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..learning import report
from ..learning.trial import TrialSpec

NAME = "gait-table"
TITLE = "Sect. 6.4: gait-table learning with joint-limited ATRON modules (Fig. 11)"
SECTION = ("6.4", "gait tables on joint-limited ATRON robots")  # (section of the paper, title) in `ussr reproduce`
FULL = {"trials": 10, "minutes": 60.0}
QUICK = {"trials": 1, "minutes": 3.0}
ROBOTS = ("snake-7", "millipede-2", "millipede-3", "quadruped-limited")
STRATEGIES = ("accelerated", "random")
PERIOD = 7.0
ROWS = 5
SETPOINTS = (-60, -30, 0, 30, 60)  # degrees about the initial pose (Sect. 5.2)
TABLE = f"rows={ROWS} setpoints={','.join(map(str, SETPOINTS))}"
TAIL = 600.0  # final window [s], at most a sixth of the trial
SMOOTH = 10  # iterations, as Sect. 6.2
LEVEL = 0.9
STAY = 180.0  # [s], as Sect. 6.3
PAPER = {"millipede-3": {"accelerated": 13.3, "random": 9.9}, "converged": "40 of 40"}


def specs(trials: int, minutes: float, seed: int, quick: bool = False) -> list[TrialSpec]:
    # seed-major order: a run stopped early still has the same number of trials of every setting
    return [
        TrialSpec(
            NAME,
            robot,
            strategy=s,
            seed=seed + k,
            minutes=minutes,
            period=PERIOD,
            alpha=0.1,
            epsilon=0.04,
            mode="table",
            extra=TABLE,
        )
        for k in range(trials)
        for robot in ROBOTS
        for s in STRATEGIES
    ]


def per_minute(traces, minutes: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(end of each minute, mean and sample std over trials of each trial's mean velocity in it [m/s])."""
    edges = np.arange(0, minutes + 1e-9, 1.0)
    v = np.array(
        [[r[(t / 60 > a) & (t / 60 <= b)].mean() for a, b in zip(edges[:-1], edges[1:])] for t, r, *_ in traces]
    )
    sd = np.std(v, axis=0, ddof=1) if len(v) > 1 else np.full(v.shape[1], np.nan)
    return edges[1:], v.mean(axis=0), sd


def analyse(out: Path, paths: list[Path], minutes: float, command: str) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from scipy import stats

    data = {}  # (robot, strategy) -> list of (t, r, iterations of the initialisation phase)
    for p in paths:
        cols, meta = report.load_trial(p)
        data.setdefault((meta["robot"], meta["strategy"]), []).append(
            (*report.reward_trace(cols), report.init_iterations(meta, len(SETPOINTS)))
        )
    tail = min(TAIL, minutes * 60 / 6)
    hold = max(1, math.ceil(min(STAY, tail) / PERIOD))

    def final(t, r) -> float:
        return float(r[t > minutes * 60 - tail].mean())

    rows, summary, converged = [], {}, []
    for robot in ROBOTS:
        v = {s: [final(t, r) for t, r, _ in data.get((robot, s), [])] for s in STRATEGIES}
        rnd = v["random"]
        good = np.mean(rnd) + 2 * np.nan_to_num(report.sample_std(rnd)) if rnd else np.nan
        a = v["accelerated"]
        p = float(stats.ttest_ind(a, rnd).pvalue) if len(a) > 1 and len(rnd) > 1 else float("nan")
        summary[robot] = {"p": None if np.isnan(p) else p}
        for s in STRATEGIES:
            settled, done = [], []
            for (t, r, start), f in zip(data.get((robot, s), []), v[s]):
                tc = report.time_to_reach(t, r, LEVEL * f, SMOOTH, start, hold)
                settled.append(tc is not None)
                if tc is not None and f > good:
                    done.append(tc / 60)
            if s == "accelerated":
                converged.append((len(done), len(v[s])))
            paper = PAPER.get(robot, {}).get(s)
            rows.append(
                [
                    robot,
                    s,
                    len(v[s]),
                    report.mean_std(v[s], 2, 100.0),
                    "-" if paper is None else f"{paper:.1f}",
                    "-" if np.isnan(p) or s == "random" else f"{p:.2g}",
                    "-" if np.isnan(good) else f"{good * 100:.2f}",
                    f"{sum(settled)}/{len(settled)}",
                    f"{len(done)}/{len(v[s])}",
                    report.mean_std(done),
                ]
            )
            summary[robot][s] = float(np.mean(v[s])) if v[s] else None
            summary[robot][f"{s}_converged"] = f"{len(done)}/{len(v[s])}"
    figs = out / "figures"
    figs.mkdir(exist_ok=True)
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    for robot, ax in zip(ROBOTS, axes.flat):
        for i, s in enumerate(STRATEGIES):
            traces = data.get((robot, s), [])
            if not traces:
                continue
            m, mean, sd = per_minute(traces, minutes)
            step = max(1, len(m) // 12)
            ax.errorbar(
                m,
                mean * 100,
                yerr=None if np.all(np.isnan(sd)) else sd * 100,
                capsize=2,
                errorevery=(i * step // 2, step),
                label=f"{s} (n = {len(traces)})",
            )
        ref = PAPER.get(robot)  # in the title: drawn at the paper's scale, ours would be flat lines
        ax.set_title(robot + (f" (paper: {ref['accelerated']:g} learned, {ref['random']:g} random)" if ref else ""))
        ax.set_ylim(bottom=0)
        ax.set_ylabel("velocity [cm/s]")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    for ax in axes[1]:
        ax.set_xlabel("time [min]")
    fig.suptitle("Gait-table learning against random set-points, mean +- sample std per minute (Fig. 11)")
    fig.tight_layout()
    fig.savefig(figs / "fig11_gait_table.png", dpi=120)
    plt.close(fig)
    n, of = sum(d for d, _ in converged), sum(k for _, k in converged)
    share = f"{n} of {of} ({100 * n / of:.0f}%)" if of else "-"
    text = report.header(TITLE, command, paths)
    text += (
        f"Accelerated learning of gait tables ({ROWS} rows, set-points {', '.join(map(str, SETPOINTS))} "
        f"degrees; alpha 0.1, epsilon 0.04, T {PERIOD:g} s) against random set-points. Final velocity: the "
        f"mean over the last {tail / 60:g} minutes of {minutes:g}-minute trials, mean +- sample std over "
        "trials; P: Student's t-test of learned against random final velocities. Settled: after the "
        f"initialisation phase the reward, smoothed over {SMOOTH} iterations, reaches {LEVEL:.0%} of the "
        f"trial's own final velocity and stays there for {hold} iterations ({hold * PERIOD:g} s). Converged: "
        "settled, and a good gait: the final velocity is above the random trials' mean + 2 sample std "
        "(the bar); the convergence time is when it settled.\n\n"
    )
    text += report.markdown_table(
        rows,
        [
            "robot",
            "strategy",
            "trials",
            "final velocity [cm/s]",
            "paper [cm/s]",
            "P (vs random)",
            "bar [cm/s]",
            "settled",
            "converged",
            "convergence [min]",
        ],
    )
    text += (
        f"\nLearning trials that converged to a good gait: {share} (paper: {PAPER['converged']}).\n"
        "\nFigure: figures/fig11_gait_table.png\n"
    )
    (out / "report.md").write_text(text)
    summary["converged"] = share
    return summary
