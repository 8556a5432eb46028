# SPDX-License-Identifier: MIT
"""Sect. 6.8, why large robots diverge (Fig. 21): the regressing controller on millipedes.

Every hip starts with the best-known controller (Fig. 19: a left hip turns LeftRotate, a right hip
RightRotate, which walks the generated millipede towards +x; spines and feet HomeStop); nothing
learns. Every SEGMENT seconds one more hip, in an order drawn from the trial's seed, reverses its
action (the learner's 'V' message), "which causes the robot to slow down its movement until it is
almost fully stopped": we stop when half the hips are reversed, since beyond that the robot would
speed up again backwards, and the reward (Eq. 5) is the displacement's length, not its sign; on
robots of more than 20 legs after MAX_REVERSALS, which the signal needs and which bounds the cost.

The paper shows one run each of a 6- and a 20-legged millipede. We run every size of the scalability
experiment as well, because the first segment is the best-known controller's velocity, which tells
whether the falling final velocity of the larger learning millipedes (Sect. 6.8 above) is in the
physics or in the learning. From the segments: the signal, the mean change in velocity when one
more hip reverses, against the noise, the sample std of the per-iteration reward within a segment
(the difference a hip must detect between its actions, against what it sees from one iteration to
the next).

What a learning hip sees is noisier still: the other modules explore. So each size also runs the
best-known controller with every module exploring as the learners of Sect. 6.8 do (a random action
with probability EXPLORE, the greedy one otherwise), without reversals, for EXPLORE_SEGMENTS
segments: its velocity is the best a converged learner can show while it keeps exploring, and its
std the noise against which a hip must detect its action's signal.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..generators import MILLIPEDE_LEGS, MODULES_PER_PAIR, millipede_cells
from ..learning import report
from ..learning.trial import HOME_STOP, LEFT_ROTATE, RIGHT_ROTATE, TrialSpec

NAME = "signal-to-noise"
TITLE = "Sect. 6.8: the regressing controller, signal against noise (Fig. 21)"
SECTION = ("6.8", "divergence: signal against noise (Fig. 21)")  # (section, title) in `ussr reproduce`
PERIOD = 7.0  # s, the learning iteration of Sect. 6.8 (the reward's window)
SEGMENT = 200.0  # s between reversals (the paper's)
# --minutes is the time between reversals; a trial lasts one segment more than it has reversals
FULL = {"trials": 3, "minutes": SEGMENT / 60}
QUICK = {"trials": 1, "minutes": 4 * PERIOD / 60}
LEGS = tuple(sorted({6, *MILLIPEDE_LEGS}))  # the paper's 6 and 20 legs and every size of Fig. 20
QUICK_LEGS = (4,)
FIGURE_LEGS = (6, 20)  # the paper's Fig. 21
SKIP = 1  # iterations left out at the start of a segment (the reversal's transient)
MAX_REVERSALS = 10  # half of the paper's 20-legged robot's hips
EXPLORE = 0.2  # 1 - epsilon 0.8, the learners' of Sect. 6.8
EXPLORE_SEGMENTS = 3


def segment_iterations(minutes: float) -> int:
    """Iterations per segment: the reversals come at the end of an iteration."""
    return max(2, round(minutes * 60 / PERIOD))


def fixed_actions(legs: int) -> tuple:
    """((module, action), ...): the best-known controller, every module fixed."""
    out = []
    for name, _, labels in millipede_cells(legs // 2):
        words = labels.split()
        if "hip" in words:
            out.append((name, LEFT_ROTATE if "left" in words else RIGHT_ROTATE))
        else:
            out.append((name, HOME_STOP))
    return tuple(out)


def reversal_order(legs: int, seed: int) -> list[str]:
    """The hips that reverse, in order: half of them (at most MAX_REVERSALS), drawn from the seed."""
    hips = [name for name, _, labels in millipede_cells(legs // 2) if "hip" in labels.split()]
    rng = np.random.default_rng(seed)
    return [hips[i] for i in rng.permutation(len(hips))[: min(legs // 2, MAX_REVERSALS)]]


def specs(trials: int, minutes: float, seed: int, quick: bool = False) -> list[TrialSpec]:
    n = segment_iterations(minutes)
    out = []
    for k in range(trials):
        for legs in QUICK_LEGS if quick else LEGS:
            order = reversal_order(legs, seed + k)
            events = tuple(((i + 1) * n * PERIOD, "reverse", hip) for i, hip in enumerate(order))
            common = dict(seed=seed + k, period=PERIOD, fixed=fixed_actions(legs), robot_params=(("legs", legs),))
            out.append(
                TrialSpec(
                    NAME,
                    "millipede",
                    strategy="fixed",
                    minutes=(len(order) + 1) * n * PERIOD / 60,
                    events=events,
                    **common,
                )
            )
            out.append(
                TrialSpec(
                    NAME,
                    "millipede",
                    strategy="exploring",
                    minutes=EXPLORE_SEGMENTS * n * PERIOD / 60,
                    fixed_epsilon=EXPLORE,
                    **common,
                )
            )
    return out


def segments(t: np.ndarray, r: np.ndarray, events: list[float]) -> list[np.ndarray]:
    """The per-iteration rewards between reversals, each without its first SKIP iterations.
    A reward at time t belongs to the iteration that ended at t."""
    edges = [0.0, *events, float("inf")]
    out = []
    for a, b in zip(edges, edges[1:]):
        seg = r[(t > a + 1e-6) & (t <= b + 1e-6)]
        out.append(seg[SKIP:])
    return [s for s in out if len(s)]


def trial_figures(segs: list[np.ndarray]) -> dict:
    """Best-known velocity, signal (mean change per reversal), noise (pooled within-segment std) and
    their ratio, all in m/s."""
    means = np.array([s.mean() for s in segs])
    noise = float(np.sqrt(np.mean([np.var(s, ddof=1) for s in segs if len(s) > 1])))
    signal = float(np.mean(-np.diff(means))) if len(means) > 1 else float("nan")
    return {
        "best": float(means[0]),
        "one_reversed": float(means[1]) if len(means) > 1 else float("nan"),
        "stopped": float(means[-1]),
        "signal": signal,
        "noise": noise,
        "snr": signal / noise if noise > 0 else float("nan"),
        "means": means.tolist(),
    }


def analyse(out: Path, paths: list[Path], minutes: float, command: str) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    per, traces, exploring = {}, {}, {}  # legs -> [trial figures]; (t, r, events) of its first trial; [(v, std)]
    for p in sorted(paths):
        cols, meta = report.load_trial(p)
        legs = dict(meta["robot_params"])["legs"]
        t, r = report.reward_trace(cols)
        if meta["strategy"] == "exploring":
            r = r[SKIP:]
            exploring.setdefault(legs, []).append((float(r.mean()), report.sample_std(r)))
            continue
        events = [float(at) for at, _, _ in meta["events"]]
        per.setdefault(legs, []).append(trial_figures(segments(t, r, events)))
        traces.setdefault(legs, (t, r, events))
    sizes = sorted(per)
    rows = []
    for legs in sizes:
        f, e = per[legs], exploring.get(legs, [])
        signal = np.mean([x["signal"] for x in f])
        rows.append(
            [
                legs,
                legs // 2 * MODULES_PER_PAIR,
                len(f),
                report.mean_std([x["best"] for x in f], 2, 100.0),
                report.mean_std([x["one_reversed"] for x in f], 2, 100.0),
                report.mean_std([x["stopped"] for x in f], 2, 100.0),
                report.mean_std([x["signal"] for x in f], 3, 100.0),
                report.mean_std([x["noise"] for x in f], 3, 100.0),
                report.mean_std([x["snr"] for x in f], 2),
                report.mean_std([v for v, _ in e], 2, 100.0),
                report.mean_std([s for _, s in e], 3, 100.0),
                f"{signal / np.mean([s for _, s in e]):.2f}" if e else "-",
            ]
        )
    figs = out / "figures"
    figs.mkdir(exist_ok=True)
    shown = [k for k in FIGURE_LEGS if k in traces] or sizes[:1]
    fig, axes = plt.subplots(1, len(shown) + 1, figsize=(5 * (len(shown) + 1), 3.8))
    for ax, legs in zip(axes, shown):
        t, r, events = traces[legs]
        ax.plot(t, 100 * r, lw=0.8)
        for at in events:
            ax.axvline(at, color="grey", lw=0.5, ls=":")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("velocity [cm/s]")
        ax.set_title(f"{legs} legs ({legs // 2 * MODULES_PER_PAIR} modules): a hip reverses at each line", fontsize=9)
    ax = axes[-1]
    n = [k // 2 * MODULES_PER_PAIR for k in sizes]
    ax.plot(n, [np.mean([x["snr"] for x in per[k]]) for k in sizes], "o-", label="noise: the physics")
    ex = [k for k in sizes if k in exploring]
    ax.plot(
        [k // 2 * MODULES_PER_PAIR for k in ex],
        [np.mean([x["signal"] for x in per[k]]) / np.mean([s for _, s in exploring[k]]) for k in ex],
        "s-",
        label=f"noise: every module exploring ({EXPLORE:g})",
    )
    ax.legend(fontsize=8)
    ax.set_xlabel("modules")
    ax.set_ylabel("signal / noise [-]")
    ax.set_yscale("log")  # the ratios span two decades
    ax.axhline(1.0, color="grey", lw=0.5)
    ax.set_title("velocity change per reversed hip / iteration noise", fontsize=9)
    fig.tight_layout()
    fig.savefig(figs / "fig21_signal_to_noise.png", dpi=120)
    plt.close(fig)

    text = report.header(TITLE, command, paths)
    text += (
        f"The best-known controller (every hip turning its side's way, nothing learning) on generated "
        f"millipedes; every {segment_iterations(minutes)} iterations of {PERIOD:g} s one more hip reverses, "
        f"until half of them (at most {MAX_REVERSALS}) have. Per trial: the velocity of the first segment "
        f"(best known), of the second (one hip reversed) and of the last, the signal (mean drop in velocity "
        f"per reversed hip), the noise (sample std of the per-iteration reward within a segment, pooled; "
        f"the first {SKIP} iteration of each segment left out) and their ratio; mean +- sample std over "
        f"trials. Exploring: the best-known controller with every module taking a random action with "
        f"probability {EXPLORE:g} (as the learners do), {EXPLORE_SEGMENTS * segment_iterations(minutes)} "
        f"iterations: its velocity, its per-iteration std, and the signal against that std.\n\n"
    )
    text += report.markdown_table(
        rows,
        [
            "legs",
            "modules",
            "trials",
            "best known [cm/s]",
            "one hip reversed [cm/s]",
            "last segment [cm/s]",
            "signal [cm/s]",
            "noise [cm/s]",
            "signal / noise",
            "exploring [cm/s]",
            "noise, exploring [cm/s]",
            "signal / noise, exploring",
        ],
    )
    text += "\nFigure: figures/fig21_signal_to_noise.png\n"
    (out / "report.md").write_text(text)
    summary = {
        str(k): {
            key: float(np.mean([x[key] for x in per[k]]))
            for key in ("best", "one_reversed", "stopped", "signal", "noise", "snr")
        }
        for k in sizes
    }
    for k, e in exploring.items():
        summary.setdefault(str(k), {}).update(
            exploring=float(np.mean([v for v, _ in e])), exploring_noise=float(np.mean([s for _, s in e]))
        )
    return summary
