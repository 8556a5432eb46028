# SPDX-License-Identifier: MIT
"""Wall time of a learning trial (learners, supervisor, logging: everything), split by stage.

Usage: python benchmarks/bench_trial.py [--robot quadruped] [--minutes 2] [--repeats 3] [--setting NAME ...]

Each setting runs the same accelerated-learning trial (seed 1) for --minutes of simulated time;
the settings are interleaved and repeated, and the median is printed as wall seconds per simulated
hour with the split of Simulation.profile(), so ratios come from one run on one machine.
"""

from __future__ import annotations

import argparse
import platform
import statistics

from ussr import _core
from ussr.learning.trial import RewardSupervisor, TrialSpec, build_model
from ussr.sim import PROFILE_STAGES, Simulation

# world settings (and "family.key" module parameters) to compare: {} is the calibrated default
SETTINGS = {
    "default": {},
    "dt 5 ms": dict(dt=0.005),
    "QuickStep 15, dt 5 ms (before issue 15)": dict(
        dt=0.005, direct_max_rows=0, solver_iterations=15, iterations_per_row=0.0
    ),
    # a module parameter (docs/decisions.md, ATRON holding): held joints make their halves one body
    "rigid hold": {"atron.rigid_hold": True},
}


def one_trial(robot: str, minutes: float, world: dict) -> dict:
    spec = TrialSpec(experiment="bench", robot=robot, strategy="accelerated", seed=1, minutes=minutes)
    model = build_model(spec)
    for key, value in world.items():
        if "." in key:
            model.params.set(key, value)
        else:
            setattr(model.world, key, value)
    with Simulation(model, seed=spec.seed) as sim:
        sim.every(spec.period, RewardSupervisor(sim, spec.period))
        sim.run(minutes * 60.0)
        p = sim.profile()
        p["rows"] = sim.world.stats().max_island_rows
        p["contacts"] = sim.world.stats().contacts_total / max(sim.world.stats().steps, 1)
    return p


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robot", default="quadruped")
    ap.add_argument("--minutes", type=float, default=2.0)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--setting", action="append", choices=list(SETTINGS), help="settings to run (default: all)")
    args = ap.parse_args()
    names = args.setting or list(SETTINGS)
    runs: dict[str, list[dict]] = {n: [] for n in names}
    for _ in range(args.repeats):
        for n in names:
            runs[n].append(one_trial(args.robot, args.minutes, SETTINGS[n]))
    print(
        f"{args.robot}, accelerated learning, seed 1, {args.minutes:g} simulated min x {args.repeats} repeats "
        f"(interleaved, median); {platform.node()} {platform.machine()} python {platform.python_version()}, "
        f"build {_core.build_id}"
    )
    print("| setting | wall s per simulated hour | us/step | " + " | ".join(PROFILE_STAGES) + " | contacts/step |")
    print("|---|---|---|" + "---|" * len(PROFILE_STAGES) + "---|")
    base = None
    for n in names:
        per_hour = statistics.median(r["wall"] * 3600.0 / r["simulated"] for r in runs[n])
        us = statistics.median(r["wall"] / r["steps"] * 1e6 for r in runs[n])
        split = [statistics.median(r[k] / r["wall"] for r in runs[n]) for k in PROFILE_STAGES]
        base = base or per_hour
        contacts = statistics.median(r["contacts"] for r in runs[n])
        print(
            f"| {n} | {per_hour:.1f} ({per_hour / base:.2f}x) | {us:.1f} | "
            + " | ".join(f"{s:.1%}" for s in split)
            + f" | {contacts:.2f} |"
        )


if __name__ == "__main__":
    main()
