# SPDX-License-Identifier: MIT
"""Sect. 6.8, scalability: ATRON millipedes of 4 to 36 legs (10 to 90 modules, `ussr-run millipede
--legs N`) learn with the accelerated action-based strategy (Table 1: alpha 0.1, 1 - epsilon 0.8,
T 7 s), 10 two-hour trials per size.

Convergence as the paper defines it: the time at which 85% of the leg modules (the hips) have
learned to contribute to the movement, i.e. each hip's preferred action (highest Q) turns it the way
its side must turn for the robot's direction of travel. In the generated millipede a left hip turning
positively (LeftRotate) and a right hip negatively (RightRotate) walk it towards +x, the opposite
pair towards -x; HomeStop contributes to neither. The direction of travel is the one more hips
contribute to. Divergence: after converging, the contributing share falls below DIVERGED ("a major
drop in number of leg modules contributing"). Fig. 20: convergence time against modules with a
least-squares line beside the paper's Eq. 6 (52 s x modules + 182 s), and the share of trials that
diverged.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import numpy as np

from ..learning import report
from ..learning.trial import LEFT_ROTATE, RIGHT_ROTATE, TrialSpec
from ..generators import MILLIPEDE_LEGS, MODULES_PER_PAIR

NAME = "scalability"
TITLE = "Sect. 6.8: scalability, millipedes of 4 to 36 legs (Fig. 20)"
SECTION = ("6.8", "scalability: millipedes of 4 to 36 legs")  # (section of the paper, title) in `ussr reproduce`
FULL = {"trials": 10, "minutes": 120.0}
QUICK = {"trials": 1, "minutes": 3.0}
QUICK_LEGS = (4, 8)
PERIOD = 7.0
CONVERGED = 0.85  # share of hips contributing
DIVERGED = 0.5  # share below which a converged robot has diverged
PAPER = {"slope_s": 52.0, "intercept_s": 182.0}


def modules(legs: int) -> int:
    return legs // 2 * MODULES_PER_PAIR


def specs(trials: int, minutes: float, seed: int, quick: bool = False) -> list[TrialSpec]:
    legs = QUICK_LEGS if quick else MILLIPEDE_LEGS
    # seed-major: a run stopped early has as many trials of each size; small robots first
    return [
        TrialSpec(
            NAME,
            "millipede",
            strategy="accelerated",
            seed=seed + k,
            minutes=minutes,
            period=PERIOD,
            alpha=0.1,
            epsilon=0.2,
            robot_params=(("legs", n),),
        )
        for k in range(trials)
        for n in legs
    ]


def contributing(cols) -> dict[int, float]:
    """Iteration -> share of hips whose preferred action drives the robot in its direction of travel."""
    hips = {m: ("left" in lab) for m, lab in zip(cols["module"], cols["labels"]) if m >= 0 and " hip " in f" {lab} "}
    share = {}
    for it, pref in report.preferred(cols, sorted(hips)).items():
        forward = sum(a == (LEFT_ROTATE if left else RIGHT_ROTATE) for a, left in zip(pref, hips.values()))
        backward = sum(a == (RIGHT_ROTATE if left else LEFT_ROTATE) for a, left in zip(pref, hips.values()))
        share[it] = max(forward, backward) / len(hips)
    return share


def converge_and_diverge(share: dict[int, float]) -> tuple[Optional[float], int]:
    """(convergence time [s] or None, number of divergences after it)."""
    t_conv, diverged, up = None, 0, False
    for it, s in sorted(share.items()):
        if not up and s >= CONVERGED:
            up = True
            t_conv = it * PERIOD if t_conv is None else t_conv
        elif up and s < DIVERGED:
            up, diverged = False, diverged + 1
    return t_conv, diverged


def analyse(out: Path, paths: list[Path], minutes: float, command: str) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    per = {}  # legs -> [(convergence time or None, divergences, final velocity)]
    for p in paths:
        cols, meta = report.load_trial(p)
        legs = dict(meta["robot_params"])["legs"]
        t, r = report.reward_trace(cols)
        final = float(r[t > minutes * 60 * 5 / 6].mean()) if len(r) else float("nan")
        per.setdefault(legs, []).append((*converge_and_diverge(contributing(cols)), final))
    rows, xs, ys = [], [], []
    for legs in sorted(per):
        trials = per[legs]
        conv = [c for c, _, _ in trials if c is not None]
        div = [d for _, d, _ in trials]
        xs += [modules(legs)] * len(conv)
        ys += conv
        eq6 = PAPER["slope_s"] * modules(legs) + PAPER["intercept_s"]
        rows.append(
            [
                legs,
                modules(legs),
                len(trials),
                f"{len(conv)}/{len(trials)}",
                report.mean_std(conv, 0),
                f"{eq6:.0f}",
                f"{sum(d > 0 for d in div)}/{len(trials)}",
                report.mean_std([f for *_, f in trials], 2, 100.0),
            ]
        )
    fit = np.polyfit(xs, ys, 1) if len(set(xs)) > 1 else None
    figs = out / "figures"
    figs.mkdir(exist_ok=True)
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
    n = np.array(sorted({modules(k) for k in per}))
    a.plot(xs, ys, "o", alpha=0.5, label="trials")
    a.plot(n, PAPER["slope_s"] * n + PAPER["intercept_s"], "k--", label="paper, Eq. 6: 52 s x modules + 182 s")
    if fit is not None:
        a.plot(n, np.polyval(fit, n), label=f"ours: {fit[0]:.0f} s x modules + {fit[1]:.0f} s")
    a.set_xlabel("modules")
    a.set_ylabel("convergence time [s]")
    a.legend(fontsize=8)
    a.set_title("(a) convergence time")
    b.bar([modules(k) for k in sorted(per)], [np.mean([d > 0 for _, d, _ in per[k]]) for k in sorted(per)], width=3)
    b.set_xlabel("modules")
    b.set_ylabel("share of trials that diverged")
    b.set_ylim(0, 1)
    b.set_title("(b) divergence")
    fig.tight_layout()
    fig.savefig(figs / "fig20_scalability.png", dpi=120)
    plt.close(fig)
    text = report.header(TITLE, command, paths)
    text += (
        f"Accelerated action-based learning (alpha 0.1, epsilon 0.2, T {PERIOD:g} s) on generated millipedes, "
        f"{minutes:g}-minute trials. Converged: {CONVERGED:.0%} of the hips prefer the action that drives the "
        f"robot in its direction of travel; diverged: afterwards fewer than {DIVERGED:.0%} do.\n\n"
    )
    text += report.markdown_table(
        rows,
        [
            "legs",
            "modules",
            "trials",
            "converged",
            "convergence [s]",
            "paper Eq. 6 [s]",
            "diverged",
            "final velocity [cm/s]",
        ],
    )
    if fit is not None:
        text += (
            f"\nLeast-squares fit: convergence time = {fit[0]:.0f} s x modules + {fit[1]:.0f} s (paper: 52 and 182).\n"
        )
    text += "\nFigure: figures/fig20_scalability.png\n"
    (out / "report.md").write_text(text)
    return {
        "fit": None if fit is None else [float(fit[0]), float(fit[1])],
        "sizes": {str(k): {"trials": len(v), "converged": sum(c is not None for c, _, _ in v)} for k, v in per.items()},
    }
