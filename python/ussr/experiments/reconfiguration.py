# SPDX-License-Identifier: MIT
"""Sect. 6.6, self-reconfiguration and a module fault during learning (Figs. 14, 15): the crawler
learns (action mode, accelerated, alpha 0.1, epsilon 0.2, T 7 s); at iteration 250 it reconfigures
itself into the quadrupedal, the learning goes on without a reset; at iteration 500 a leg module
(leg_fl) stops off home (a quarter turn) and learns no more; at iteration 750 it is reactivated; the
trial ends at iteration 1000. Ten trials, and ten of random actions with the same events as the
baseline (the paper's bottom line).

The reconfiguration is the modules' own: the supervisor's 'C' starts it, every learner holds the
same script (reconfig.h) and does its own steps, in order, sequenced by a step counter its
neighbours pass on over IR: hip_front opens its latch to leg_br, leg_br opens its two latches to the
front legs, hip_back turns its joint a quarter turn with leg_br and leg_bl on the ground, which makes
the crawler's back legs the quadrupedal's (crawler.xml; the result is crawler-quadruped.xml). The
modules learn nothing meanwhile. Fig. 15: the mean velocity over trials; the report: the velocity
before and after each event and how long the reconfiguration took.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..robots import load
from ..learning import report
from ..learning.trial import TrialSpec

NAME = "reconfiguration"
TITLE = "Sect. 6.6: self-reconfiguration and module fault during learning (Figs. 14, 15)"
SECTION = (
    "6.6",
    "self-reconfiguration and module fault during learning",
)  # (section of the paper, title) in `ussr reproduce`
ROBOT = "crawler"
PERIOD = 7.0
PHASE = 250  # iterations between the events (paper: 250)
FULL = {"trials": 10, "minutes": 4 * PHASE * PERIOD / 60}
QUICK = {"trials": 1, "minutes": 4 * 30 * PERIOD / 60}
STRATEGIES = ("accelerated", "random")
FAULTY = "leg_fl"  # the leg module that fails at the second event and is reactivated at the third
# the crawler into the quadrupedal: (module, op, argument); ops of reconfig.h: o open latch, t turn to [deg]
SCRIPT = (("hip_front", "o", 4), ("leg_br", "o", 4), ("leg_br", "o", 6), ("hip_back", "t", -90))
EVENT_LABELS = ("reconfiguration", "module fault", "reactivation")
WINDOW = 25  # iterations averaged before and after each event
PAPER = {"trials": 10, "phase": PHASE}


def script(robot: str = ROBOT, steps=SCRIPT) -> str:
    """The steps as the learners' reconf argument, module names turned into module indices."""
    index = {m.name: i for i, m in enumerate(load(robot).modules)}
    return ",".join(f"{index[name]}{op}{arg}" for name, op, arg in steps)


def event_times(minutes: float) -> list[float]:
    """The three events at a quarter, half and three quarters of the trial, at iteration ends [s]."""
    k = round(minutes * 60 / PERIOD)
    return [round(k * q / 4) * PERIOD for q in (1, 2, 3)]


def specs(trials: int, minutes: float, seed: int, quick: bool = False) -> list[TrialSpec]:
    t = event_times(minutes)
    events = ((t[0], "reconfigure", ""), (t[1], "fault", FAULTY), (t[2], "reactivate", FAULTY))
    return [
        TrialSpec(
            NAME,
            ROBOT,
            strategy=s,
            seed=seed + k,
            minutes=minutes,
            period=PERIOD,
            alpha=0.1,
            epsilon=0.2,
            extra=f"reconf={script()}",
            events=events,
        )
        for k in range(trials)
        for s in STRATEGIES
    ]


def reconfiguration_time(meta: dict, start: float, modules: int) -> float:
    """Seconds from the start of the reconfiguration until the last module reported it done (NaN if
    one did not, or reported a failure)."""
    done = [t for t, _, text in meta.get("notes", []) if text == "learner: reconfigured"]
    return max(done) - start if len(done) == modules else float("nan")


def analyse(out: Path, paths: list[Path], minutes: float, command: str) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    times = event_times(minutes)
    ks = [int(round(t / PERIOD)) for t in times]
    k_end = int(round(minutes * 60 / PERIOD))
    window = max(1, min(WINDOW, ks[0] // 5))
    modules = len(load(ROBOT).modules)
    data = {s: [] for s in STRATEGIES}  # strategy -> [(rewards per iteration, meta)]
    for p in paths:
        cols, meta = report.load_trial(p)
        data[meta["strategy"]].append((report.reward_trace(cols)[1], meta))

    def mean_over(r, a, b):  # iterations a+1..b (1-based)
        return float(np.mean(r[a:b])) if len(r) >= b > a else float("nan")

    rows, summary = [], {}
    for s in STRATEGIES:
        cells = {}
        for label, k in zip(EVENT_LABELS, ks):
            cells[f"before {label}"] = [mean_over(r, k - window, k) for r, _ in data[s]]
            cells[f"after {label}"] = [mean_over(r, k, k + window) for r, _ in data[s]]
        cells["end"] = [mean_over(r, k_end - window, k_end) for r, _ in data[s]]
        took = [reconfiguration_time(m, times[0], modules) for _, m in data[s]]
        summary[s] = {**cells, "reconfiguration_s": took}
        ok = [x for x in took if np.isfinite(x)]
        rows.append(
            [s, len(data[s])]
            + [report.mean_std(v, 2, 100.0) for v in cells.values()]
            + [f"{len(ok)} of {len(took)}, {report.mean_std(ok, 0)} s" if ok else f"0 of {len(took)}"]
        )
    heads = [
        "strategy",
        "trials",
        "crawler, before the reconfiguration [cm/s]",
        "after it [cm/s]",
        "before the fault [cm/s]",
        "after it [cm/s]",
        "before the reactivation [cm/s]",
        "after it [cm/s]",
        "end [cm/s]",
        "reconfigured",
    ]

    # Fig. 15: the mean velocity over trials, in bins of 10 iterations
    figs = out / "figures"
    figs.mkdir(exist_ok=True)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    bin_ = max(1, min(10, k_end // 40))
    for s in STRATEGIES:
        report.plot_binned(ax, [r for r, _ in data[s]], k_end, bin_, s)
    for k, label in zip(ks, EVENT_LABELS):
        ax.axvline(k, color="k", ls="--", lw=1)
        ax.text(k, 0.98, f" {label}", va="top", transform=ax.get_xaxis_transform())
    ax.set_xlabel("iteration")
    ax.set_ylabel("velocity [cm/s]")
    ax.set_ylim(bottom=0)
    ax.set_title(f"Crawler -> quadrupedal, fault, reactivation: mean +- sample std, bins of {bin_} (Fig. 15)")
    ax.legend(loc="center right")
    fig.tight_layout()
    fig.savefig(figs / "fig15_reconfiguration.png", dpi=120)
    plt.close(fig)

    text = report.header(TITLE, command, paths)
    text += (
        f"The crawler learns for {ks[0]} iterations of {PERIOD:g} s, reconfigures itself into the "
        f"quadrupedal by its modules' own steps and learns on; at iteration {ks[1]} module {FAULTY} stops a "
        f"quarter turn off home and learns no more, at iteration {ks[2]} it is reactivated; the trial ends "
        f"at iteration {k_end}. Velocity: mean reward over the {window} iterations before and after each "
        f"event and the last {window}, mean +- sample std over trials. Reconfigured: "
        "the trials in which every module reported the reconfiguration done, and the time from its start "
        "until the last one did.\n\n"
    )
    text += report.markdown_table(rows, heads)
    text += (
        "\nThe paper (Fig. 15, 10 trials): the velocity drops after the reconfiguration and after the fault and "
        "recovers in both cases; after the reactivation there is no drop, and the robot learns to use the leg "
        "again. Its numbers are only in the figure.\n"
    )
    text += "\nFigure: figures/fig15_reconfiguration.png\n"
    (out / "report.md").write_text(text)
    return summary
