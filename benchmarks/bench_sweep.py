# SPDX-License-Identifier: MIT
"""Sweep throughput on the local Dask cluster: the same trials with 1 worker and with K workers,
side by side in one run, and the overhead of the backend against running the trials in a loop.

    python benchmarks/bench_sweep.py --trials 6 --minutes 1 --workers 2
"""

import argparse
import os
import tempfile
import time
from pathlib import Path

from ussr import sweeps
from ussr.experiments import TrialSpec, run_trial


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--trials", type=int, default=6)
    ap.add_argument("--minutes", type=float, default=1.0, help="simulated minutes per trial")
    ap.add_argument("--robot", default="two-wheeler")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    args = ap.parse_args()
    specs = [TrialSpec("bench", args.robot, seed=s, minutes=args.minutes) for s in range(args.trials)]

    t0 = time.perf_counter()
    for s in specs:
        run_trial(s)
    loop = time.perf_counter() - t0
    rows = [("plain loop, this process", loop)]
    for k in sorted({1, args.workers}):
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            paths, failed = sweeps.run(specs, Path(d), workers=k, progress=False)
            rows.append((f"Dask, {k} worker{'s' if k > 1 else ''} (incl. cluster start)", time.perf_counter() - t0))
            assert len(paths) == len(specs) and not failed
    print(f"{args.trials} trials of {args.minutes:g} simulated minutes, robot {args.robot}, {os.cpu_count()} cores")
    print(f"{'run':<42} {'wall [s]':>9} {'trials/min':>11} {'speed-up':>9}")
    for name, wall in rows:
        print(f"{name:<42} {wall:9.1f} {60 * args.trials / wall:11.2f} {loop / wall:9.2f}")


if __name__ == "__main__":
    main()
