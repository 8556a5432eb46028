# SPDX-License-Identifier: MIT
"""Cost of recording: the same runs with and without ``record=`` (25 frames per simulated second).

Usage: python benchmarks/bench_record.py [--seconds S] [--repeats R]

Two workloads, each run R times with and without recording, interleaved, for S simulated seconds:
the quadruped with built-in spin behaviours (no controller processes) and a two-wheeler learning
trial (3 learner processes and the reward supervisor, as in the experiments; its physics is the
cheapest per step, so recording costs the most there in proportion). Printed: the median wall time
and the simulator process's CPU time per physics step (CPU time does not count the controller
processes, and other load on the machine disturbs it less), the ratios recorded / plain, the file
size per simulated minute, and whether both runs end in the same state.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import tempfile
import time

import ussr
from quadruped_models import quadruped
from ussr.learning.trial import RewardSupervisor, TrialSpec, build_model

WORKLOADS = ("quadruped, built-in spin", "two-wheeler learning trial")


def timed_run(workload: str, seconds: float, record: str | None) -> tuple[float, float, str, int]:
    if workload == WORKLOADS[0]:
        model, setup = quadruped("behaviour"), None
    else:
        spec = TrialSpec(experiment="bench", robot="two-wheeler", seed=1, minutes=seconds / 60)
        model, setup = build_model(spec), spec
    with ussr.Simulation(model, seed=1, record=record) as sim:
        if setup is not None:
            sim.every(setup.period, RewardSupervisor(sim, setup.period, setup.reward))
        t0, c0 = time.perf_counter(), time.process_time()
        sim.run(seconds)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        steps = sim.world.stats().steps
        assert not sim.faults, sim.faults
        state = f"{sim.state_hash():016x}"
    size = os.path.getsize(record) if record else 0
    return wall / steps * 1e6, cpu / steps * 1e6, state, size


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=60.0, help="simulated seconds per run")
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()

    us = {(w, r): [] for w in WORKLOADS for r in (False, True)}
    cpu = {(w, r): [] for w in WORKLOADS for r in (False, True)}
    states = {(w, r): set() for w in WORKLOADS for r in (False, True)}
    size = {}
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.repeats):
            for w in WORKLOADS:
                for rec in (False, True):
                    path = os.path.join(tmp, "run.rec") if rec else None
                    t, c, state, n = timed_run(w, args.seconds, path)
                    us[(w, rec)].append(t)
                    cpu[(w, rec)].append(c)
                    states[(w, rec)].add(state)
                    if rec:
                        size[w] = n
    print(
        f"{args.seconds:g} s simulated x {args.repeats} repeats (median), 25 frames per simulated second, "
        f"{platform.node()} {platform.machine()} python {platform.python_version()}"
    )
    print(f"{'':<28} {'wall us/step':^26} {'CPU us/step':^26}")
    print(
        f"{'workload':<28} {'plain':>8} {'recorded':>9} {'ratio':>7} {'plain':>8} {'recorded':>9} {'ratio':>7} "
        f"{'kB/sim min':>11}  same end state"
    )
    for w in WORKLOADS:
        row = []
        for d in (us, cpu):
            plain, recorded = statistics.median(d[(w, False)]), statistics.median(d[(w, True)])
            row.append(f"{plain:8.1f} {recorded:9.1f} {recorded / plain:7.3f}")
        same = len(states[(w, False)] | states[(w, True)]) == 1
        print(f"{w:<28} {' '.join(row)} {size[w] / 1024 * 60 / args.seconds:11.0f}  {'yes' if same else 'NO'}")


if __name__ == "__main__":
    main()
