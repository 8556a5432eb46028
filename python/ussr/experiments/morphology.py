# SPDX-License-Identifier: MIT
"""Sect. 6.2, morphology independence: the seven ATRON robots of Fig. 7 learn with the normal,
accelerated and random strategies (10 trials of 60 minutes each in the paper).

Fig. 8 is the mean velocity from minute 50 to 60 (here: the last sixth of each trial) with its
standard deviation. A trial "reaches the best-known gait" when its reward, smoothed over 10
iterations, comes within 90 percent of the best final velocity any trial of that robot reached
(the paper's best-known gaits are not in its text); the paper: 115 of 120 non-snake trials
(96 percent) within 60 minutes, in under 15 minutes on average. The random strategy is the
criterion's control: the report shows how often random actions "reach" the gait for several
smoothing windows.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..learning import report
from ..learning.trial import TrialSpec

NAME = "morphology"
TITLE = "Sect. 6.2: morphology independence (the seven robots of Fig. 7)"
SECTION = ("6.2", "morphology independence, seven ATRON robots")  # (section of the paper, title) in `ussr reproduce`
FULL = {"trials": 10, "minutes": 60.0}
QUICK = {"trials": 1, "minutes": 5.0}
ROBOTS = ("two-wheeler", "snake", "bipedal", "tripedal", "quadrupedal", "crawler", "walker")
STRATEGIES = ("normal", "accelerated", "random")
PERIOD = 7.0
SMOOTH = 10  # iterations (70 s): a shorter window lets streaks of random actions pass
WINDOWS = (5, 10, 20)  # smoothing windows of the criterion's sensitivity table
LEVEL = 0.9
PAPER = {"reached": "115 of 120 (96%)", "convergence_min": "< 15"}


def specs(trials: int, minutes: float, seed: int, quick: bool = False) -> list[TrialSpec]:
    # seed-major order: a run stopped early still has the same number of trials of every setting
    return [
        TrialSpec(NAME, robot, strategy=s, seed=seed + k, minutes=minutes, period=PERIOD, alpha=0.1, epsilon=0.2)
        for k in range(trials)
        for robot in ROBOTS
        for s in STRATEGIES
    ]


def analyse(out: Path, paths: list[Path], minutes: float, command: str) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data = {}  # (robot, strategy) -> list of (t, r)
    for p in paths:
        cols, meta = report.load_trial(p)
        data.setdefault((meta["robot"], meta["strategy"]), []).append(report.reward_trace(cols))
    tail = minutes * 60 * 5 / 6
    best = {
        robot: max(
            (float(r[t > tail].mean()) for s in STRATEGIES for t, r in data.get((robot, s), [])), default=float("nan")
        )
        for robot in ROBOTS
    }

    def reach_times(robot: str, s: str, window: int) -> list[float]:
        """Minutes until each trial reached the robot's best-known gait (NaN: never)."""
        hits = [report.time_to_reach(t, r, LEVEL * best[robot], window) for t, r in data.get((robot, s), [])]
        return [np.nan if h is None else h / 60 for h in hits]

    def share(window: int, strategies) -> tuple[int, int, list[float]]:
        """(trials that reached it, trials, their times) over the non-snake robots."""
        times = [h for robot in ROBOTS if robot != "snake" for s in strategies for h in reach_times(robot, s, window)]
        done = [h for h in times if not np.isnan(h)]
        return len(done), len(times), done

    rows, fig8 = [], {}
    for robot in ROBOTS:
        for s in STRATEGIES:
            v = [float(r[t > tail].mean()) for t, r in data.get((robot, s), [])]
            fig8[(robot, s)] = (np.mean(v) if v else np.nan, report.sample_std(v))  # std NaN: no error bar
            done = [h for h in reach_times(robot, s, SMOOTH) if not np.isnan(h)]
            rows.append(
                [robot, s, len(v), report.mean_std(v, 2, 100.0), f"{len(done)}/{len(v)}", report.mean_std(done)]
            )
    reached, total, conv_times = share(SMOOTH, ("normal", "accelerated"))
    figs = out / "figures"
    figs.mkdir(exist_ok=True)
    fig, ax = plt.subplots(figsize=(9, 4))
    width = 0.27
    for i, s in enumerate(STRATEGIES):
        m = [fig8[(r, s)][0] * 100 for r in ROBOTS]
        e = [fig8[(r, s)][1] * 100 for r in ROBOTS]
        ax.bar(np.arange(len(ROBOTS)) + (i - 1) * width, m, width, yerr=e, label=s, capsize=2)
    ax.set_xticks(range(len(ROBOTS)), ROBOTS, rotation=20)
    ax.set_ylabel("velocity [cm/s]")
    ax.set_title(f"Mean velocity over the last sixth of {minutes:g}-minute trials (Fig. 8)")
    top = np.nanmax([(fig8[k][0] + np.nan_to_num(fig8[k][1])) * 100 for k in fig8]) if fig8 else 1.0
    ax.set_ylim(0, 1.2 * top if np.isfinite(top) and top > 0 else 1.0)
    ax.legend(ncol=3, loc="upper center")
    fig.tight_layout()
    fig.savefig(figs / "fig8_velocity.png", dpi=120)
    plt.close(fig)
    text = report.header(TITLE, command, paths)
    text += report.markdown_table(
        rows,
        ["robot", "strategy", "trials", "velocity [cm/s] (Fig. 8)", "reached best-known", "time to reach it [min]"],
    )
    share_text = f"{reached} of {total} ({100 * reached / total:.0f}%)" if total else "-"
    mean_c = f"{np.mean(conv_times):.1f}" if conv_times else "-"
    text += (
        f"\nNon-snake trials (normal and accelerated) reaching the best-known gait: {share_text} "
        f"(paper: {PAPER['reached']}); mean time to reach it: {mean_c} min (paper: {PAPER['convergence_min']}).\n"
    )
    from scipy import stats

    rows = []
    for robot in ROBOTS:
        v = {s: [float(r[t > tail].mean()) for t, r in data.get((robot, s), [])] for s in ("normal", "accelerated")}
        if len(v["normal"]) > 1 and len(v["accelerated"]) > 1:
            rows.append(
                [
                    robot,
                    f"{(np.mean(v['accelerated']) - np.mean(v['normal'])) * 100:+.2f}",
                    f"{stats.ttest_ind(v['accelerated'], v['normal']).pvalue:.2g}",
                ]
            )
    text += (
        "\nAccelerated against normal learning, final velocity (Student's t-test; the paper shows the "
        "difference in Fig. 8 without a test):\n\n"
    )
    text += report.markdown_table(rows, ["robot", "accelerated - normal [cm/s]", "P"])
    rows = []
    for w in WINDOWS:
        (n, of, times), (nr, ofr, _) = share(w, ("normal", "accelerated")), share(w, ("random",))
        rows.append(
            [
                f"{w} ({w * PERIOD:g} s)" + (" (used)" if w == SMOOTH else ""),
                f"{n}/{of}",
                f"{np.mean(times):.1f}" if times else "-",
                f"{nr}/{ofr}",
            ]
        )
    text += (
        "\nThe criterion's sensitivity to its smoothing window (non-snake trials; random actions are the "
        "control: a good criterion lets few of them pass):\n\n"
    )
    text += report.markdown_table(
        rows, ["window [iterations]", "learning trials reaching it", "mean time [min]", "random trials reaching it"]
    )
    (out / "report.md").write_text(text)
    return {"reached": share_text, "mean_convergence_min": mean_c}
