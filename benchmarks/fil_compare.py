# SPDX-License-Identifier: MIT
"""Firmware in the loop against the host build: the learner on the two-wheeler and the quadruped.

Usage: python benchmarks/fil_compare.py [--minutes M] [--seeds 1 2 3] [--robots two-wheeler quadruped]
                                        [--mode action|table]

For each robot and seed, one accelerated learning trial (the experiments' TrialSpec, action mode or
gait-table mode,
reward by radio every 7 s) runs twice with the same seed: every module's learner as a host process,
then as its ATmega128 firmware on simavr (``fil:learner``). Printed per run: whether the logs (each
iteration's action and Q values, with their simulated times) and the final state hash are equal, the
largest reward difference, the wall times, and the MCUs' figures from USSR_FIL_STATS (turns, the
longest turn in cycles and ms at 16 MHz, turns that overran a 5 ms physics step, the stack peak).
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import tempfile
import time

import ussr
from ussr.learning.trial import RewardSupervisor, TrialSpec, build_model
from ussr.firmware import read_stats

LOG = re.compile(r"it=(\d+) R=\S+(?: row=\d+)?(?: joint=\d+)? a=(\d+) q=(\S+)")


def actions(logs) -> list:
    return [(m, LOG.match(t).group(1, 2)) for m, _, t in logs if LOG.match(t)]


def trial(robot: str, seed: int, minutes: float, mode: str, fil: bool):
    spec = TrialSpec(experiment="fil", robot=robot, seed=seed, minutes=minutes, mode=mode)
    model = build_model(spec, firmware=fil)
    t0 = time.perf_counter()
    with ussr.Simulation(model, seed=seed) as sim:
        sup = RewardSupervisor(sim, spec.period, spec.reward)
        sim.every(spec.period, sup)
        sim.run(minutes * 60.0)
        assert not sim.faults, sim.faults
        logs = [(e.module, round(e.time, 4), e.text) for e in sim.logs]
        digest = f"{sim.state_hash():016x}"
    return logs, [r for _, _, r in sup.records], digest, time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", type=float, default=10.0, help="simulated minutes per trial")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--robots", nargs="+", default=["two-wheeler", "quadruped"])
    ap.add_argument("--mode", choices=["action", "table"], default="action", help="the learner's mode")
    args = ap.parse_args()
    print(f"# {platform.node()} {platform.machine()}, python {platform.python_version()}, ussr {ussr.__version__}")
    print(f"learner mode={args.mode}, {args.minutes:g} simulated minutes per trial")
    print(
        "| robot | seed | iterations | actions equal | logs equal | hash equal | max abs reward diff [m/s] "
        "| wall host / FIL [s] | MCU turns | longest turn [cycles, ms] | overruns | stack peak [B] |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for robot in args.robots:
        for seed in args.seeds:
            host = trial(robot, seed, args.minutes, args.mode, False)
            stats_dir = tempfile.mkdtemp(prefix="fil-stats-")
            os.environ["USSR_FIL_STATS"] = stats_dir
            fil = trial(robot, seed, args.minutes, args.mode, True)
            del os.environ["USSR_FIL_STATS"]
            stats = read_stats(stats_dir).values()
            diff = max((abs(a - b) for a, b in zip(host[1], fil[1])), default=0.0)
            longest = max(s["max_turn_cycles"] for s in stats)
            hz = next(iter(stats))["hz"]
            print(
                f"| {robot} | {seed} | {len(host[1])} | {actions(host[0]) == actions(fil[0])} "
                f"| {host[0] == fil[0]} "
                f"| {host[2] == fil[2]} | {diff:.3g} | {host[3]:.1f} / {fil[3]:.1f} "
                f"| {sum(s['turns'] for s in stats)} | {longest}, {longest * 1000 / hz:.2f} "
                f"| {sum(s['overruns'] for s in stats)} | {max(s['stack_peak'] for s in stats)} |",
                flush=True,
            )


if __name__ == "__main__":
    main()
