# SPDX-License-Identifier: MIT
"""Sect. 6.7, adaptation to module loss: the gait-table quadrupedal (accelerated learning, Table 1's
gait-table settings: alpha 0.1, 1 - epsilon 0.96, T 7 s, five rows of set-points -60..60 degrees)
learns for 1000 iterations; then its lower limb m4 (`leg_fl`, label "lost") disconnects itself
(its learner opens its latch on the supervisor's 'D' and learns no more) and drops off, and the
seven others learn 1000 iterations more. Fig. 17: the mean velocity over 10 trials; Fig. 18 and the
text: the share of the 35 gait-table entries whose greedy set-point changed between iteration 1000
and 2000 (paper: 27 of 35, 77%, in a typical trial). A random-set-point robot that loses the same
module is the baseline ("a drastic drop in velocity to the level of a randomly moving robot").

After the loss the reward follows the centre of mass of the seven modules still in the robot: the
lost module is no longer part of it (docs/decisions.md).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..learning import report
from .gait_table import PERIOD, SETPOINTS, TABLE
from ..learning.trial import TrialSpec

NAME = "module-loss"
TITLE = "Sect. 6.7: gait-table learning with module loss (Figs. 17, 18)"
SECTION = ("6.7", "module loss")  # (section of the paper, title) in `ussr reproduce`
ROBOT = "quadruped-limb-loss"
ITERATIONS = 1000  # before the loss, and again after it
FULL = {"trials": 10, "minutes": 2 * ITERATIONS * PERIOD / 60}
QUICK = {"trials": 1, "minutes": 2 * 30 * PERIOD / 60}
STRATEGIES = ("accelerated", "random")
RANDOM_TRIALS = 3
WINDOW = 100  # iterations averaged for the velocity before the loss, after it and at the end
PAPER = {"changed": "27 of 35 (77%)"}


def loss_time(minutes: float) -> float:
    """The loss comes halfway, at the end of an iteration [s]."""
    return round(minutes * 60 / 2 / PERIOD) * PERIOD


def specs(trials: int, minutes: float, seed: int, quick: bool = False) -> list[TrialSpec]:
    # the random baseline only shows the level a loss drops to: RANDOM_TRIALS of it are enough
    return [
        TrialSpec(
            NAME,
            ROBOT,
            strategy=s,
            seed=seed + k,
            minutes=minutes,
            period=PERIOD,
            alpha=0.1,
            epsilon=0.04,
            mode="table",
            extra=TABLE,
            lose_at=loss_time(minutes),
        )
        for k in range(trials)
        for s in STRATEGIES
        if s == "accelerated" or k < RANDOM_TRIALS
    ]


def greedy_table(cols, iteration: int) -> dict[tuple[int, int], int]:
    """{(module, row): greedy set-point index} as of `iteration`: each entry's last log line at or
    before it (the highest Q, the lowest index among equals, as the learner picks)."""
    latest = {}
    for it, m, r, q in zip(cols["iteration"], cols["module"], cols["row"], cols["q"]):
        if m >= 0 and q and it <= iteration and it >= latest.get((m, r), (-1, None))[0]:
            latest[(m, r)] = (it, q)
    return {key: int(np.argmax(q)) for key, (_, q) in latest.items()}


def remaining(cols, k_loss: int) -> set[int]:
    """The modules that still learn after the loss (they log iterations after k_loss)."""
    return {m for it, m in zip(cols["iteration"], cols["module"]) if m >= 0 and it > k_loss}


def table_markdown(before: dict, after: dict, names: dict[int, str], k_before: int, k_after: int) -> str:
    """Fig. 18 as text: rows of the table down, modules across, set-points in degrees; entries that
    changed in bold; the lost module's column (before only) in brackets."""
    modules = sorted({m for m, _ in before})
    rows = sorted({r for _, r in before})
    head = ["row"] + [names.get(m, str(m)) for m in modules]
    lines = []
    for label, table in (
        (f"before the loss (iteration {k_before})", before),
        (f"at the end (iteration {k_after})", after),
    ):
        body = []
        for r in rows:
            cells = [str(r)]
            for m in modules:
                if (m, r) not in table:
                    cells.append(f"[{SETPOINTS[before[(m, r)]]}]" if table is after else "-")
                    continue
                v = str(SETPOINTS[table[(m, r)]])
                changed = table is after and before.get((m, r)) != table[(m, r)]
                cells.append(f"**{v}**" if changed else v)
            body.append(cells)
        lines.append(f"{label}:\n\n" + report.markdown_table(body, head))
    return "\n".join(lines)


def analyse(out: Path, paths: list[Path], minutes: float, command: str) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    lose = loss_time(minutes)
    k_loss = int(round(lose / PERIOD))
    k_end = int(round(minutes * 60 / PERIOD))
    window = max(1, min(WINDOW, k_loss // 5))
    data = {s: [] for s in STRATEGIES}  # strategy -> [(rewards per iteration, cols, meta)]
    for p in paths:
        cols, meta = report.load_trial(p)
        t, r = report.reward_trace(cols)
        data[meta["strategy"]].append((r, cols, meta))

    def mean_over(r, a, b):  # iterations a+1..b (1-based)
        return float(np.mean(r[a:b])) if b > a else float("nan")

    rows, summary = [], {}
    for s in STRATEGIES:
        before = [mean_over(r, k_loss - window, k_loss) for r, *_ in data[s]]
        drop = [mean_over(r, k_loss, k_loss + window) for r, *_ in data[s]]
        end = [mean_over(r, k_end - window, k_end) for r, *_ in data[s]]
        rows.append(
            [
                s,
                len(data[s]),
                report.mean_std(before, 2, 100.0),
                report.mean_std(drop, 2, 100.0),
                report.mean_std(end, 2, 100.0),
            ]
        )
        summary[s] = {"before": before, "after_loss": drop, "end": end}
    # the share of gait-table entries that changed, for each learning trial
    changed, typical = [], None
    for _, cols, meta in data["accelerated"]:
        # the table as the loss comes (after the reward of iteration k_loss), and the last one logged
        # (the reward at the very end arrives after the run)
        last = max(it for it, m in zip(cols["iteration"], cols["module"]) if m >= 0)
        before, after = greedy_table(cols, k_loss), greedy_table(cols, last)
        after = {key: v for key, v in after.items() if key[0] in remaining(cols, k_loss)}
        kept = [key for key in after if key in before]
        if not kept:
            continue
        n = sum(before[key] != after[key] for key in kept)
        changed.append((n, len(kept)))
        if typical is None:
            names = dict(zip(cols["module"], cols["name"]))
            typical = (meta, table_markdown(before, after, names, k_loss, last), n, len(kept))
    summary["changed"] = [n / of for n, of in changed]
    # Fig. 17: the mean velocity over trials, in bins of 20 iterations
    figs = out / "figures"
    figs.mkdir(exist_ok=True)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    bin_ = max(1, min(20, k_end // 50))
    for s in STRATEGIES:
        report.plot_binned(ax, [r for r, *_ in data[s]], k_end, bin_, s)
    ax.axvline(k_loss, color="k", ls="--", lw=1)
    ax.text(k_loss, ax.get_ylim()[1] * 0.95, " m4 lost", va="top")
    ax.set_xlabel("iteration")
    ax.set_ylabel("velocity [cm/s]")
    ax.set_ylim(bottom=0)
    ax.set_title(f"Module loss at iteration {k_loss}: mean +- sample std over trials, bins of {bin_} (Fig. 17)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(figs / "fig17_module_loss.png", dpi=120)
    plt.close(fig)

    text = report.header(TITLE, command, paths)
    text += (
        f"The gait-table quadrupedal ({ROBOT}) learns for {k_loss} iterations of {PERIOD:g} s; then module "
        f"m4 (leg_fl) detaches itself and drops off, and the seven others learn {k_end - k_loss} iterations "
        f"more. Velocity: mean reward over {window} iterations before the loss, the {window} right after it and "
        "the last {window}, mean +- sample std over trials.\n\n".replace("{window}", str(window))
    )
    text += report.markdown_table(
        rows, ["strategy", "trials", "before the loss [cm/s]", "right after [cm/s]", "at the end [cm/s]"]
    )
    if changed:
        shares = [n / of for n, of in changed]
        spread = f" +- {100 * report.sample_std(shares):.0f}%" if len(shares) > 1 else ""
        text += (
            f"\nGait-table entries of the remaining modules whose greedy set-point changed from the loss to "
            f"the end: {100 * np.mean(shares):.0f}%{spread} over {len(shares)} trials (from "
            f"{min(n for n, _ in changed)} to {max(n for n, _ in changed)} of {changed[0][1]}; paper, one "
            f"typical trial: {PAPER['changed']}).\n"
        )
    if typical is not None:
        meta, md, n, of = typical
        text += (
            f"\nFig. 18 as a table, trial seed {meta['seed']}: {n} of {of} entries changed (bold); the lost "
            "module's column after the loss in brackets (it no longer learns). Set-points in degrees about "
            "the initial pose.\n\n" + md
        )
    text += "\nFigure: figures/fig17_module_loss.png\n"
    (out / "report.md").write_text(text)
    return summary
