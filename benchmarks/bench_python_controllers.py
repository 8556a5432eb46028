# SPDX-License-Identifier: MIT
"""Cost of Python controllers: the two-wheeler's car controller in C (bundled) and in Python
(docs/examples/car.py), every controller waking at every physics step (wake_ms=1), so each step is
one turn per module.

Usage: python benchmarks/bench_python_controllers.py [--seconds S]

For each language: a run of 0.01 s (start-up: process, interpreter, HELLO) and one of S simulated
seconds, each in a fresh Simulation. Printed: turns per second of wall time (physics included), the
controllers' CPU time per turn beyond start-up (from the reaped processes' rusage) and their
start-up CPU time per process; the state hashes show the C and Python runs are the same run.
"""

from __future__ import annotations

import argparse
import platform
import resource
import sys
import tempfile
import time
from pathlib import Path

import ussr

ROOT = Path(__file__).resolve().parents[1]
MODULES = (
    ("driver", 'cell="0 0 0"', "speed=0"),
    ("wl", 'type="ATRON rubberRing" cell="1 1 0" orientation="NS"', "speed=1"),
    ("wr", 'type="ATRON rubberRing" cell="1 -1 0" orientation="SN"', "speed=-1"),
)


def scene(program: str, folder: Path) -> str:
    mods = "".join(
        f'<module name="{n}" {where} controller="{program} {args} wake_ms=1"/>' for n, where, args in MODULES
    )
    path = folder / f"bench_{Path(program).stem}.xml"
    path.write_text(f'<ussr version="1"><world ground="concrete"/><robot>{mods}</robot></ussr>')
    return str(path)


def run(path: str, seconds: float):
    """(turns, wall seconds of run(), controllers' CPU seconds including start-up, state hash)."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    sim = ussr.Simulation(path, seed=1)
    t0 = time.perf_counter()
    sim.run(seconds)
    wall = time.perf_counter() - t0
    turns = round(seconds / sim.dt) * len(MODULES)
    h = sim.state_hash()
    sim.close()  # reaps the controllers, so their CPU time is counted
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime + r1.ru_stime) - (r0.ru_utime + r0.ru_stime)
    return turns, wall, cpu, h


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=100.0)
    a = ap.parse_args()
    print(f"# {platform.node()} {platform.machine()} Python {sys.version.split()[0]}, {a.seconds:g} s simulated")
    with tempfile.TemporaryDirectory() as tmp:
        for lang, program in (("C", "car"), ("Python", str(ROOT / "docs" / "examples" / "car.py"))):
            path = scene(program, Path(tmp))
            t0, _, cpu0, _ = run(path, 0.01)
            turns, wall, cpu, h = run(path, a.seconds)
            per_turn = (cpu - cpu0) / (turns - t0) * 1e6
            print(
                f"{lang:7s} {turns / wall:8.0f} turns/s   {per_turn:6.1f} us CPU/turn   "
                f"start-up {cpu0 / len(MODULES):.3f} s CPU/process   hash {h:016x}"
            )


if __name__ == "__main__":
    main()
