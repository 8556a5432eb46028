# SPDX-License-Identifier: MIT
"""Determinism: same description and seed give bit-identical states, in one process and across processes."""

import json
import subprocess
import sys

import ussr
from conftest import DATA

SCENE = str(DATA / "quadruped_behaviour.xml")  # physics only: built-in behaviours, no controllers
STEPS = 2000


def final_hash(seed: int = 1) -> int:
    sim = ussr.Simulation(SCENE, seed=seed)
    sim.step(STEPS)
    return sim.state_hash()


def test_two_runs_in_one_process_are_identical():
    assert final_hash() == final_hash()


def test_interleaved_worlds_do_not_disturb_each_other():
    a, b = ussr.Simulation(SCENE, seed=1), ussr.Simulation(SCENE, seed=1)
    for _ in range(STEPS // 100):
        a.step(100)
        b.step(100)
    assert a.state_hash() == b.state_hash() == final_hash()


def test_another_process_gives_the_same_state():
    code = f"import ussr; s = ussr.Simulation({SCENE!r}, seed=1); s.step({STEPS}); print(s.state_hash())"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert int(out) == final_hash()


def test_golden_hash_of_a_fixed_scene():
    golden = json.loads((DATA / "golden_hashes.json").read_text())
    assert f"{final_hash():016x}" == golden["quadruped_seed1_2000_steps"], (
        "the quadruped's trajectory changed; if the change is intended, update tests/data/golden_hashes.json")
