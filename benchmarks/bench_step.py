# SPDX-License-Identifier: MIT
"""Per-step cost of ussr against a bare ODE loop on the same bodies, and the rigid/collision options.

Usage: python benchmarks/bench_step.py [--steps N] [--repeats R] [--robot FILE] [--legs N] [--solvers]

--solvers compares the solver settings instead (issue 15): QuickStep 15 (the old default), QuickStep 60,
the direct solver everywhere and today's default (direct up to direct_max_rows, QuickStep above).

Every configuration is measured R times, interleaved, and the median is printed, so the ratios
come from one run on one machine.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time

import ussr
from quadruped_models import quadruped
from ussr import _core

WARMUP_S = 2.0  # let the robot settle and its legs get going before timing


SOLVERS = {
    "QuickStep 15 (before)": dict(direct_max_rows=0, solver_iterations=15, iterations_per_row=0.0),
    "QuickStep 60": dict(direct_max_rows=0, solver_iterations=60, iterations_per_row=0.0),
    "direct everywhere": dict(direct_max_rows=_core.DIRECT_ALWAYS),
    "default (after)": {},
}


def build(robot: str, rigid: str = "merge", shape: str = "convex", legs: int = 0, **world) -> ussr.Simulation:
    # physics only: the quadruped's legs spin by built-in behaviour, no controller processes
    if robot == "quadruped":
        model = quadruped("behaviour")
    else:
        model = ussr.load(robot, legs=legs) if legs else ussr.load(robot)
    model.world.rigid = getattr(ussr.RigidMode, rigid)
    model.world.shape = getattr(ussr.CollisionShape, shape)
    for key, value in world.items():
        setattr(model.world, key, value)
    sim = ussr.Simulation(model, seed=1, controllers=False)
    sim.run(WARMUP_S)
    return sim


def ussr_us_per_step(sim: ussr.Simulation, steps: int) -> float:
    t0 = time.perf_counter()
    sim.step(steps)
    return (time.perf_counter() - t0) / steps * 1e6


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=4000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--robot", default="quadruped", help="description (default: the quadruped, legs spinning)")
    ap.add_argument("--legs", type=int, default=0, help="legs of a generated robot (millipede)")
    ap.add_argument("--solvers", action="store_true", help="compare the solver settings")
    args = ap.parse_args()
    if args.solvers:
        return compare_solvers(args)

    configs = [("merge", "convex"), ("fixed_joint", "convex"), ("merge", "mesh"), ("fixed_joint", "mesh")]
    samples: dict[str, list[float]] = {}
    for _ in range(args.repeats):
        for rigid, shape in configs:
            sim = build(args.robot, rigid, shape)
            samples.setdefault(f"ussr {rigid}/{shape}", []).append(ussr_us_per_step(sim, args.steps))
            if (rigid, shape) == ("merge", "convex"):
                # the same world's bodies, geoms and joints, stepped by a minimal ODE loop
                for same, label in ((True, "bare ODE merge/convex"), (False, "bare ODE, joint filter only")):
                    sim = build(args.robot, rigid, shape)
                    samples.setdefault(label, []).append(_core._bare_ode_us_per_step(sim.world, args.steps, same))
    med = {k: statistics.median(v) for k, v in samples.items()}
    dt = ussr.load("quadruped.xml" if args.robot == "quadruped" else args.robot).world.dt
    print(
        f"robot {args.robot}, dt {dt * 1000:.1f} ms, {args.steps} steps x {args.repeats} repeats (median), "
        f"{platform.node()} {platform.machine()} {platform.processor() or ''} python {platform.python_version()}"
    )
    print(f"{'configuration':<26} {'us/step':>9} {'real-time x':>12}")
    for k, v in med.items():
        print(f"{k:<26} {v:9.1f} {dt * 1e6 / v:12.0f}")
    base = med["ussr merge/convex"]
    print(f"ratio ussr / bare ODE (merge/convex): {base / med['bare ODE merge/convex']:.2f}")
    print(
        f"ratio ussr / bare ODE with only the joint-connected filter: {base / med['bare ODE, joint filter only']:.2f}"
    )
    print(f"ratio fixed_joint / merge (convex): {med['ussr fixed_joint/convex'] / base:.2f}")
    print(f"ratio mesh / convex (merge): {med['ussr merge/mesh'] / base:.2f}")


def compare_solvers(args) -> None:
    samples: dict[str, list[float]] = {}
    rows, dt = 0, 0.0
    for _ in range(args.repeats):
        for label, world in SOLVERS.items():
            sim = build(args.robot, legs=args.legs, **world)
            samples.setdefault(label, []).append(ussr_us_per_step(sim, args.steps))
            rows, dt = max(rows, sim.world.stats().max_island_rows), sim.dt
    med = {k: statistics.median(v) for k, v in samples.items()}
    print(
        f"robot {args.robot}{f' --legs {args.legs}' if args.legs else ''} ({rows} rows in its largest island), "
        f"dt {dt * 1000:g} ms, "
        f"{args.steps} steps x {args.repeats} repeats, interleaved (median), {platform.node()} {platform.machine()} "
        f"python {platform.python_version()}"
    )
    print(f"{'solver':<24} {'us/step':>9} {'real-time x':>12} {'/ before':>9}")
    for k, v in med.items():
        print(f"{k:<24} {v:9.1f} {dt * 1e6 / v:12.1f} {v / med['QuickStep 15 (before)']:9.2f}")


if __name__ == "__main__":
    main()
