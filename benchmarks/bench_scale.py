# SPDX-License-Identifier: MIT
"""Build time and cost per module per step from 8 to 10,000 modules (issue 16).

Usage: python benchmarks/bench_scale.py [--modules 8,80,800,8000,10000] [--seconds 1]

A world of N modules is N/8 copies of the bundled quadruped (legs spinning by built-in behaviour),
1 m apart on a grid, so its islands stay the size of one robot: the cost per module per step should
then be flat. Build is the description's validation plus World construction (shapes, latches
inferred, bodies merged); the run steps 1 s of simulated time after a 0.2 s warm-up.
"""

from __future__ import annotations

import argparse
import math
import platform
import time

import numpy as np

from quadruped_models import quadruped
from ussr import _core


def swarm(n_modules: int) -> _core.Model:
    model = quadruped("behaviour")
    robots = max(1, n_modules // len(model.modules))
    side = math.ceil(math.sqrt(robots))
    mods = []
    for r in range(robots):
        offset = np.array([1.0 * (r % side), 1.0 * (r // side), 0.0])
        for m in quadruped("behaviour").modules:  # fresh ModuleDefs for every copy
            m.name = f"{m.name}_{r}"
            m.pose = _core.Pose(np.asarray(m.pose.pos) + offset, m.pose.rot)
            mods.append(m)
    model.modules = mods
    return model


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--modules", default="8,80,800,8000,10000")
    ap.add_argument("--seconds", type=float, default=1.0)
    args = ap.parse_args()
    print(f"{platform.node()} {platform.machine()} python {platform.python_version()}, build {_core.build_id}")
    print("| modules | build [s] | us per step | us per module per step | x real time | islands | collision | solver |")
    print("|---|---|---|---|---|---|---|---|")
    for n in (int(x) for x in args.modules.split(",")):
        model = swarm(n)
        t0 = time.perf_counter()
        _core.validate(model)
        world = _core.World(model, 1)
        build = time.perf_counter() - t0
        world.step(int(round(0.2 / world.dt)))
        steps = int(round(args.seconds / world.dt))
        before = world.timings()
        t0 = time.perf_counter()
        world.step(steps)
        wall = time.perf_counter() - t0
        after = world.timings()
        us = wall / steps * 1e6
        col = (after.collision - before.collision) / (after.total - before.total)
        sol = (after.solver - before.solver) / (after.total - before.total)
        st = world.stats()
        print(
            f"| {len(model.modules)} | {build:.2f} | {us:.0f} | {us / len(model.modules):.2f} | "
            f"{world.dt * 1e6 / us:.2f} | {st.islands_direct + st.islands_iterative} | {col:.0%} | {sol:.0%} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
