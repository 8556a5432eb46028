# SPDX-License-Identifier: MIT
"""Environment steps per second of ussr.gym (docs/gym.md): one UssrEnv in this process, the same
physics stepped without the environment (its overhead), and a vector of worker processes.

Usage: python benchmarks/bench_gym.py [--robot NAME] [--steps N] [--repeats R] [--workers W]

Every configuration is measured R times, interleaved, and the median printed: wall time, and CPU
time of every process involved (this one and, for the vector, its workers, counted once they are
reaped), which other load on the machine disturbs less. Each step is one control period
(frame_skip 10: 0.1 s of simulated time) with random actions in [-1, 1].
"""

from __future__ import annotations

import argparse
import platform
import resource
import statistics
import time

import numpy as np

import ussr.gym


def cpu() -> float:
    """CPU seconds used so far by this process and its reaped children."""
    me, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def bare(robot: str, steps: int) -> tuple:
    """Wall seconds per step of the joint commands and the physics alone: no checks, observation or reward."""
    env = ussr.gym.UssrEnv(robot, episode_steps=steps)
    env.reset(seed=1)
    sim = env.sim
    actions = np.random.default_rng(0).uniform(-1, 1, (steps, env.action_space.shape[0]))
    t0, c0 = time.perf_counter(), cpu()
    for a in actions:
        env._command(a.tolist())
        sim.step(env.frame_skip)
    out = ((time.perf_counter() - t0) / steps, (cpu() - c0) / steps)
    env.close()
    return out


def single(robot: str, steps: int) -> tuple:
    env = ussr.gym.UssrEnv(robot, episode_steps=steps)
    env.reset(seed=1)
    actions = np.random.default_rng(0).uniform(-1, 1, (steps, env.action_space.shape[0])).astype(np.float32)
    t0, c0 = time.perf_counter(), cpu()
    for a in actions:
        env.step(a)
    out = ((time.perf_counter() - t0) / steps, (cpu() - c0) / steps)
    env.close()
    return out


def vector(robot: str, steps: int, workers: int) -> tuple:
    """Wall seconds per environment step of all workers together (wall time / (steps x workers)), and
    CPU seconds per environment step of this process and the workers (their start-up included)."""
    c0 = cpu()
    envs = ussr.gym.make_vec(robot, workers, episode_steps=steps)
    envs.reset(seed=1)
    n = envs.single_action_space.shape[0]
    actions = np.random.default_rng(0).uniform(-1, 1, (steps, workers, n)).astype(np.float32)
    t0 = time.perf_counter()
    for a in actions:
        envs.step(a)
    wall = (time.perf_counter() - t0) / (steps * workers)
    envs.close()  # joins the workers: their CPU time is counted from here
    return wall, (cpu() - c0) / (steps * workers)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robot", default="two-wheeler")
    ap.add_argument("--steps", type=int, default=1000, help="environment steps per measurement (default 1000)")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    runs = {
        "joint commands and physics only": lambda: bare(args.robot, args.steps),
        "UssrEnv, one process": lambda: single(args.robot, args.steps),
    }
    if args.workers:
        name = f"make_vec, {args.workers} worker processes (per environment)"
        runs[name] = lambda: vector(args.robot, args.steps, args.workers)
    times = {k: [] for k in runs}
    for _ in range(args.repeats):
        for k, fn in runs.items():
            times[k].append(fn())
    print(
        f"# {args.robot}, {args.steps} steps x {args.repeats} repeats (median), {platform.machine()}, "
        f"Python {platform.python_version()}, ussr {ussr.__version__}"
    )
    print("| configuration | wall us per env step | env steps per second | CPU us per env step |")
    print("|---|---|---|---|")
    for k, v in times.items():
        wall, cpu_s = statistics.median(w for w, _ in v), statistics.median(c for _, c in v)
        print(f"| {k} | {wall * 1e6:.0f} | {1 / wall:,.0f} | {cpu_s * 1e6:.0f} |")


if __name__ == "__main__":
    main()
