# SPDX-License-Identifier: MIT
"""Cost of controller processes: the quadruped with 8 controllers against the same motion without.

Usage: python benchmarks/bench_controllers.py [--seconds S] [--repeats R]

Three drives of the same leg motion (see quadruped_models.py) are run R times each, interleaved,
for S simulated seconds; the median wall time per physics step and the ratios to the run without
controllers are printed. Process start-up and hello are not timed; the state hashes show that the
three runs follow the same trajectory.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time

import ussr
from quadruped_models import quadruped

DRIVES = ("behaviour", "sleeping", "awake")


def timed_run(drive: str, seconds: float) -> tuple[float, str, int]:
    with ussr.Simulation(quadruped(drive), seed=1) as sim:
        t0 = time.perf_counter()
        sim.run(seconds)
        wall = time.perf_counter() - t0
        steps = sim.world.stats().steps
        turns = sum(sim.host.turns(m.index) for m in sim.modules) if sim.host is not None else 0
        assert not sim.faults, sim.faults
        return wall / steps * 1e6, f"{sim.state_hash():016x}", turns


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=60.0, help="simulated seconds per run")
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()

    samples: dict[str, list[float]] = {d: [] for d in DRIVES}
    hashes: dict[str, set[str]] = {d: set() for d in DRIVES}
    turns: dict[str, int] = {}
    for _ in range(args.repeats):
        for d in DRIVES:
            us, h, n = timed_run(d, args.seconds)
            samples[d].append(us)
            hashes[d].add(h)
            turns[d] = n
    med = {d: statistics.median(v) for d, v in samples.items()}
    print(
        f"quadruped, 8 modules, {args.seconds:g} s simulated x {args.repeats} repeats (median), "
        f"{platform.node()} {platform.machine()} python {platform.python_version()}"
    )
    print(f"{'drive':<34} {'us/step':>9} {'ratio':>7} {'turns':>8}  state hash")
    labels = {
        "behaviour": "no controllers (built-in spin)",
        "sleeping": "8 controllers sleeping 5 s",
        "awake": "8 controllers waking every 10 ms",
    }
    for d in DRIVES:
        print(
            f"{labels[d]:<34} {med[d]:9.1f} {med[d] / med['behaviour']:7.3f} {turns[d]:8d}  "
            f"{','.join(sorted(hashes[d]))}"
        )
    same = len(set().union(*hashes.values())) == 1
    print(f"same trajectory in all runs: {'yes' if same else 'NO'}")


if __name__ == "__main__":
    main()
