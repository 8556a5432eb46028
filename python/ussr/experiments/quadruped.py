# SPDX-License-Identifier: MIT
"""Sect. 6.1: the 8-module quadruped with four active legs (body modules disabled at home).

1. The fitness landscape: every one of the 3^4 fixed leg controllers, velocity averaged over
   trials (Fig. 5b).
2. Normal against accelerated learning from a stopped start (Q[HomeStop] = 0.1, the rest 0):
   reward traces (Fig. 5c, 5d), velocity over time (Fig. 6), convergence time to one of the best
   controllers of the search (paper: accelerated 19 min, normal 32 min, P = 0.0023), and the
   controller transitions until an optimum is reached, brief ones censored away as in the paper
   (Table 2). Standard deviations are sample ones (n - 1).
"""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import Optional

import numpy as np

from ..learning import report
from ..learning.trial import ACTION_NAMES, TrialSpec

NAME = "quadruped"
TITLE = "Sect. 6.1: a typical ATRON robot (quadruped, four active legs)"
SECTION = (
    "6.1",
    "a typical ATRON robot: normal against accelerated learning",
)  # (section of the paper, title) in `ussr reproduce`
FULL = {"trials": 10, "minutes": 60.0, "search_trials": 10, "search_iterations": 3}
QUICK = {"trials": 2, "minutes": 5.0, "search_trials": 1, "search_iterations": 2}
LEGS = ("leg_fl", "leg_fr", "leg_bl", "leg_br")
STRATEGIES = ("normal", "accelerated")
OPTIMA = 4  # the paper's landscape has four optimal controllers (the robot's symmetry axes)
BRIEF = 2  # Table 2 leaves out controllers preferred for this many iterations or fewer
PERIOD = 7.0
PAPER = {"accelerated": 19.0, "normal": 32.0, "p": 0.0023}
# Table 2 of the paper: transitions per trial (mean, std), then % of 1-, 2-, 3- and 4-step transitions
PAPER_TABLE2 = {"normal": (4.4, 1.17, 87, 13, 0, 0), "accelerated": (4.0, 0.94, 90, 6, 4, 0)}


def _code(c) -> str:
    return "".join(str(a) for a in c)


def specs(trials: int, minutes: float, seed: int, quick: bool = False) -> list[TrialSpec]:
    cfg = QUICK if quick else FULL
    # the long learning trials first, so they overlap the many short search trials
    out = [
        TrialSpec(
            NAME,
            "quadruped",
            strategy=s,
            seed=seed + k,
            minutes=minutes,
            period=PERIOD,
            alpha=0.1,
            epsilon=0.2,
            q0=(0.1, 0.0, 0.0),
            disabled_labels=("body",),
        )
        for s in STRATEGIES
        for k in range(trials)
    ]
    for c in itertools.product(range(3), repeat=4):
        for k in range(cfg["search_trials"]):
            out.append(
                TrialSpec(
                    NAME,
                    "quadruped",
                    strategy="fixed",
                    seed=seed + k,
                    minutes=cfg["search_iterations"] * PERIOD / 60.0,
                    period=PERIOD,
                    disabled_labels=("body",),
                    fixed=tuple(zip(LEGS, c)),
                    tags=(("c", _code(c)),),
                )
            )
    return out


def landscape(paths: list[Path]) -> dict[tuple, float]:
    """Mean velocity [m/s] of each fixed controller (its first iteration, the start-up, left out)."""
    vel: dict[tuple, list[float]] = {}
    for p in paths:
        cols, meta = report.load_trial(p)
        if meta.get("strategy") != "fixed":
            continue
        code = dict(meta["tags"])["c"]
        t, r = report.reward_trace(cols)
        vel.setdefault(tuple(int(ch) for ch in code), []).append(float(r[1:].mean() if len(r) > 1 else r.mean()))
    return {c: float(np.mean(v)) for c, v in vel.items()}


def table2_steps(pref: dict[int, tuple], optimal: set) -> Optional[list[int]]:
    """Table 2: the step sizes of the transitions until the preferred controller first is an
    optimum, with brief controllers censored away as in the paper (so a brief visit to an optimum
    does not end the count either); None if it never reaches one."""
    kept = report.censor(pref, BRIEF)
    reached = next((it for it, c in kept.items() if c in optimal), None)
    return None if reached is None else report.transitions(kept, reached)


def leg_modules(cols) -> list[int]:
    names = {}
    for m, n in zip(cols["module"], cols["name"]):
        if m >= 0:
            names[n] = m
    return [names[n] for n in LEGS]


def analyse(out: Path, paths: list[Path], minutes: float, command: str) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from scipy import stats

    land = landscape(paths)
    ranked = sorted(land, key=land.get, reverse=True)
    optimal = set(ranked[:OPTIMA])
    learn = {s: [p for p in paths if f"-{s}-" in p.name] for s in STRATEGIES}
    conv, steps, traces = {}, {}, {}
    for s, ps in learn.items():
        conv[s], steps[s], traces[s] = [], [], []
        for p in ps:
            cols, _ = report.load_trial(p)
            pref = report.preferred(cols, leg_modules(cols))
            tc = report.convergence_time(pref, optimal, PERIOD)
            conv[s].append(np.nan if tc is None else tc / 60.0)
            st = table2_steps(pref, optimal)
            if st is not None:  # Table 2 is of the trials that reach an optimum
                steps[s].append(st)
            traces[s].append(report.reward_trace(cols))
    # ---- figures
    figs = out / "figures"
    figs.mkdir(exist_ok=True)
    if land:
        grid = np.full((9, 9), np.nan)
        for (fl, fr, bl, br), v in land.items():
            grid[bl * 3 + br, fl * 3 + fr] = v * 100
        fig, ax = plt.subplots(figsize=(6, 5))
        cs = ax.contourf(np.arange(9), np.arange(9), grid, levels=12, cmap="viridis")
        fig.colorbar(cs, ax=ax, label="velocity [cm/s]")
        ticks = [f"{ACTION_NAMES[a][0]}{ACTION_NAMES[b][0]}" for a in range(3) for b in range(3)]
        ax.set_xticks(range(9), ticks)
        ax.set_yticks(range(9), ticks)
        ax.set_xlabel("front legs (left, right): H home, R right, L left")
        ax.set_ylabel("back legs (left, right)")
        for c in optimal:
            ax.plot(c[0] * 3 + c[1], c[2] * 3 + c[3], "w*", ms=12)
        ax.set_title("Fitness landscape of the 81 leg controllers (Fig. 5b)")
        fig.tight_layout()
        fig.savefig(figs / "fig5b_landscape.png", dpi=120)
        plt.close(fig)
    for s, letter in (("normal", "c"), ("accelerated", "d")):
        if traces[s]:
            t, r = traces[s][0]
            fig, ax = plt.subplots(figsize=(7, 3))
            ax.plot(t / 60, r * 100, lw=0.8)
            for c in ranked[:1]:
                ax.axhline(land[c] * 100, color="k", ls="--", lw=0.8, label="best controller (search)")
            ax.set_xlabel("time [min]")
            ax.set_ylabel("reward [cm/s]")
            ax.set_title(f"{s.capitalize()} learning, one trial (Fig. 5{letter})")
            if ranked:
                ax.legend(loc="lower right")
            fig.tight_layout()
            fig.savefig(figs / f"fig5{letter}_{s}_trace.png", dpi=120)
            plt.close(fig)
    fig, ax = plt.subplots(figsize=(7, 4))
    for s in STRATEGIES:
        if not traces[s]:
            continue
        m, v = report.per_minute(traces[s], minutes)
        (line,) = ax.plot(m, v * 100, label=s)
        c = np.array(conv[s])
        c = c[~np.isnan(c)]
        if len(c):
            sd = report.sample_std(c)
            ax.errorbar(
                c.mean(),
                0.2 + 0.1 * STRATEGIES.index(s),
                xerr=None if np.isnan(sd) else sd,
                fmt="o",
                color=line.get_color(),
            )
    ax.set_xlabel("time [min]")
    ax.set_ylabel("velocity [cm/s] (mean of trials, per minute)")
    ax.set_title("Velocity over time; bars: convergence time mean +- std (Fig. 6)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(figs / "fig6_velocity.png", dpi=120)
    plt.close(fig)
    # ---- numbers
    # None where there is nothing to average or test (JSON has no NaN)
    mean_conv = {s: float(np.nanmean(v)) if len(v) and not np.all(np.isnan(v)) else None for s, v in conv.items()}
    a, n = np.array(conv["accelerated"]), np.array(conv["normal"])
    p = (
        float(stats.ttest_ind(a[~np.isnan(a)], n[~np.isnan(n)]).pvalue)
        if (np.sum(~np.isnan(a)) > 1 and np.sum(~np.isnan(n)) > 1)
        else None
    )
    p_text = f"P = {p:.4f}" if p is not None else "not computed (it needs two converged trials of each strategy)"
    text = report.header(TITLE, command, paths)
    text += (
        f"Search: {len(land)} fixed controllers; the {OPTIMA} best (their velocity) define convergence: "
        + ", ".join(f"{_code(c)} ({land[c] * 100:.2f} cm/s)" for c in ranked[:OPTIMA])
        + " (codes: front-left, front-right, back-left, back-right leg; 0 HomeStop, 1 RightRotate, "
        "2 LeftRotate).\n\n"
    )
    # the velocity over each trial's second half: the effect of acceleration even where trials are too
    # short to converge (the quick version)
    late = {
        s: [float(np.mean(r[t > minutes * 30.0])) for t, r in traces[s] if np.any(t > minutes * 30.0)]
        for s in STRATEGIES
    }
    rows = []
    for s in STRATEGIES:
        c = np.array(conv[s])
        done = int(np.sum(~np.isnan(c)))
        rows.append(
            [
                s,
                f"{len(c)}",
                f"{done}",
                report.mean_std(c[~np.isnan(c)]),
                f"{PAPER[s]:.0f}",
                report.mean_std(np.array(late[s]) * 100, 2) if late[s] else "-",
            ]
        )
    text += report.markdown_table(
        rows,
        [
            "strategy",
            "trials",
            "converged",
            "convergence [min] (ours)",
            "paper [min]",
            f"velocity, minutes {minutes / 2:g}-{minutes:g} [cm/s]",
        ],
    )
    text += f"\nStudent's t-test on the convergence times: {p_text} (paper: P = {PAPER['p']}).\n\n"
    rows = []
    for s in STRATEGIES:
        all_steps = [x for st in steps[s] for x in st]
        per_trial = [len(st) for st in steps[s]]
        sd = report.sample_std(per_trial)
        ours = f"{np.mean(per_trial):.1f} ({'-' if np.isnan(sd) else f'{sd:.2f}'})" if per_trial else "-"
        share = [f"{100.0 * np.mean([x == k for x in all_steps]):.0f}%" if all_steps else "-" for k in range(1, 5)]
        paper = PAPER_TABLE2[s]
        rows.append(
            [s, f"{len(per_trial)}", ours, f"{paper[0]:.1f} ({paper[1]:.2f})"]
            + [f"{o} / {theirs}%" for o, theirs in zip(share, paper[2:])]
        )
    text += (
        f"Table 2: changes of the preferred controller until it first is an optimum, per trial (mean, sample "
        f"std), and the share that change 1, 2, 3 or 4 legs at once (ours / paper). As in the paper, a "
        f"controller preferred for {BRIEF} iterations or fewer between two changes is left out (so a "
        f"transition through it counts once, from the one before to the one after); trials that never reach "
        f"an optimum are left out.\n\n"
    )
    text += report.markdown_table(
        rows, ["strategy", "trials", "transitions per trial (ours)", "paper", "1-step", "2-step", "3-step", "4-step"]
    )
    text += (
        "\nFigures: figures/fig5b_landscape.png, fig5c_normal_trace.png, fig5d_accelerated_trace.png, "
        "fig6_velocity.png\n"
    )
    (out / "report.md").write_text(text)
    return {
        "convergence_min": mean_conv,
        "p": p,
        **({} if p is not None else {"p_note": p_text}),
        "velocity_second_half": {s: float(np.mean(v)) if v else None for s, v in late.items()},
        "optimal": [_code(c) for c in ranked[:OPTIMA]],
        "best_velocity": land[ranked[0]] if ranked else None,
    }
