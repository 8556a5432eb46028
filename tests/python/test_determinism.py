# SPDX-License-Identifier: MIT
"""Determinism: same description and seed give bit-identical states, in one process and across processes."""

import json
import subprocess
import sys

import pytest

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


#: golden scenes: (description, steps, with controller processes); the hashes are in golden_hashes.json
GOLDEN = {
    "quadruped_seed1_2000_steps": (SCENE, STEPS, False),
    "mtran_row_seed1_2000_steps": (str(DATA / "mtran_behaviour.xml"), STEPS, False),
    "quadruped_walkers_seed1_2000_steps": ("quadruped.xml", STEPS, True),  # the bundled walker processes
}


def golden_hash(name: str) -> str:
    scene, steps, controllers = GOLDEN[name]
    with ussr.Simulation(scene, seed=1, controllers=controllers) as sim:
        sim.step(steps)
        return f"{sim.state_hash():016x}"


@pytest.mark.parametrize("name", sorted(GOLDEN))
def test_golden_hash_of_a_fixed_scene(name):
    golden = json.loads((DATA / "golden_hashes.json").read_text())
    assert golden_hash(name) == golden[name], (
        f"the trajectory of {name} changed; if the change is intended, rerun "
        "`python tests/python/test_determinism.py --record` and say why in the commit"
    )


if __name__ == "__main__" and sys.argv[1:] == ["--record"]:
    (DATA / "golden_hashes.json").write_text(json.dumps({n: golden_hash(n) for n in sorted(GOLDEN)}, indent=1) + "\n")
