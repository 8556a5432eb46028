# SPDX-License-Identifier: MIT
"""The robot library: every bundled robot loads, has the paper's module count, is connected and stands;
the action-based ATRON robots move; the parametric millipede; the crawler's reconfiguration plan."""

import json
import math

import numpy as np
import pytest

import ussr
from conftest import one_robot, run_cli
from ussr.generators import millipede_pairs_xml

# Module count of every bundled robot, from the paper (Christensen, Schultz, Stoy 2013) and docs/robots.md.
# A new bundled robot must be added here.
PAPER_MODULES = {
    # action-based ATRON robots, Sect. 6.2, Fig. 7 (3 to 12 modules)
    "two-wheeler": 3,
    "snake": 4,
    "bipedal": 6,
    "tripedal": 7,
    "quadrupedal": 8,
    "crawler": 8,  # also Sect. 6.6, Fig. 14 (8 modules)
    "walker": 12,
    # Sect. 6.1: the 8-module quadrupedal with four active legs
    "quadruped": 8,
    # Sect. 6.6: the crawler after its self-reconfiguration
    "crawler-quadruped": 8,
    # gait-table robots of joint-limited ATRON modules, Sect. 6.4 and 6.7
    "snake-7": 7,
    "millipede-2": 10,
    "millipede-3": 15,
    "quadruped-limited": 8,
    "quadruped-limb-loss": 8,
    # M-TRAN III robots, Sect. 6.5 (Fig. 12 is not in the text; tests/python/test_mtran.py)
    "mtran-mini-walker": 4,
    "mtran-caterpillar": 6,
    "mtran-walker": 8,
    # not the paper's: USSR's eight-to-car self-reconfiguration (7 modules), before and after
    "eight": 7,
    "eight-car": 7,
    # terrain demonstrations (issue 22), not robots of the paper: the quadruped and the snake
    "quadruped-slope": 8,
    "snake-steps": 4,
}

# For each action-based robot, one combination of continuous rotations (fraction of the top speed) that
# moves it; every other module holds its start angle. docs/robots.md records the distances.
MOVES = {
    "two-wheeler": {"wheel_left": 1, "wheel_right": -1},
    "snake": {"s0": -1, "s1": -1, "s2": -1, "s3": 1},
    "bipedal": {"hip_left": 1, "hip_right": -1},
    "tripedal": {"hip_fl": 1, "hip_fr": -1, "hip_back": 1},
    "quadrupedal": {"leg_fl": -1, "leg_fr": 1, "leg_bl": -1, "leg_br": 1},
    "crawler": {"leg_fl": -1, "leg_fr": 1, "leg_bl": 1},
    "walker": {"hip_bl": 1, "hip_br": -1, "hip_fl": 1, "hip_fr": -1},
}

ATRON_RADIUS = 0.055


def elevations(sim: ussr.Simulation) -> np.ndarray:
    """Angle above the horizontal of the three local axes of every part [deg], parts x 3."""
    w, x, y, z = np.asarray(sim.part_quaternions).T
    # third row of each rotation matrix: the world z components of the local x, y, z axes
    row = np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], axis=1)
    return np.degrees(np.arcsin(np.clip(row, -1, 1)))


def idle(sim: ussr.Simulation) -> ussr.Simulation:
    for i in range(len(sim.modules)):
        sim.world.set_behaviour(i, "")  # hold the start angle (bundled snake.xml sweeps by default)
    return sim


def check_stands(sim: ussr.Simulation, seconds: float) -> None:
    """Idle for `seconds`: no part tilts by more than 20 degrees, the centre of mass stays within 3 cm,
    no two modules move by more than 2 cm relative to each other, and no module sinks into the ground
    or the terrain."""
    idle(sim)
    sim.run(0.2)  # settle onto the ground
    tilt0, com0 = elevations(sim), sim.center_of_mass.copy()
    pos0 = sim.module_positions.copy()
    atron = np.array([m.type.split()[0] == "ATRON" for m in sim.model.modules])
    lowest = np.inf
    for _ in range(int(round(seconds / 0.5))):
        sim.run(0.5)
        # an ATRON centre's height above the ground or the terrain under it
        under = [max(0.0, ussr.terrain_height(sim.model.terrain, x, y)) for x, y, _ in sim.module_positions[atron]]
        lowest = min(lowest, (sim.module_positions[atron, 2] - under).min() if atron.any() else np.inf)
        assert (sim.part_positions[:, 2] > 0).all(), "a part is below the ground"
    pos1 = sim.module_positions
    tilt = np.abs(elevations(sim) - tilt0).max()
    drift = np.linalg.norm(sim.center_of_mass - com0)
    d0 = np.linalg.norm(pos0[:, None] - pos0[None], axis=2)
    d1 = np.linalg.norm(pos1[:, None] - pos1[None], axis=2)
    apart = np.abs(d1 - d0).max()
    assert tilt < 20, f"a part tilted by {tilt:.1f} degrees"
    assert drift < 0.03, f"the centre of mass moved {drift * 100:.1f} cm"
    assert apart < 0.02, f"two modules moved {apart * 100:.1f} cm relative to each other"
    assert lowest > ATRON_RADIUS - 0.006, f"an ATRON module centre sank to {lowest * 1000:.1f} mm"


# ---- the bundled robots ----------------------------------------------------------------------------


def test_every_bundled_robot_has_a_paper_module_count():
    missing = sorted(set(ussr.bundled_robots()) - set(PAPER_MODULES))
    assert not missing, f"add the paper's module count of {missing} to PAPER_MODULES"
    gone = sorted(set(PAPER_MODULES) - set(ussr.bundled_robots()))
    assert not gone, f"bundled robots missing: {gone}"


@pytest.mark.parametrize("name", sorted(ussr.bundled_robots()))
def test_bundled_robot_loads_is_connected_and_stands(name):
    with ussr.Simulation(name, controllers=False) as sim:
        assert len(sim.modules) == PAPER_MODULES.get(name), "module count differs from the paper's"
        assert one_robot(sim), "the latched connections do not join all modules"
        check_stands(sim, 10.0)


def test_atron_robot_modules_have_labels():
    unlabelled = []
    for name in ussr.bundled_robots():
        modules = ussr.load(name).modules
        if all(m.type.startswith("ATRON") for m in modules):
            unlabelled += [f"{name}:{m.name}" for m in modules if not m.labels]
    assert not unlabelled, f"modules without labels: {unlabelled}"


@pytest.mark.parametrize("name", sorted(MOVES))
def test_action_based_robot_moves_with_rotating_modules(name):
    with ussr.Simulation(name, controllers=False) as sim:
        idle(sim)
        for module, speed in MOVES[name].items():
            sim.world.set_behaviour(sim.world.module_index(module), f"spin {speed}")
        com0 = sim.center_of_mass.copy()
        sim.run(20.0)
        moved = np.linalg.norm((sim.center_of_mass - com0)[:2])
        assert moved > 0.03, f"moved only {moved * 100:.1f} cm in 20 s"
        assert sim.center_of_mass[2] > com0[2] - 0.05, "collapsed"


def test_gait_table_robots_are_joint_limited_with_an_initial_pose():
    for name in ("snake-7", "millipede-2", "millipede-3", "quadruped-limited", "quadruped-limb-loss"):
        text = ussr.find_description(name).read_text()
        model = ussr.load(name)
        assert all(m.type == "ATRON limited" for m in model.modules), name
        assert text.count("joint_deg=") == len(model.modules), f"{name}: give every module's initial angle"


def test_bundled_millipedes_are_the_generators_shape():
    for pairs in (2, 3):
        model = ussr.load(f"millipede-{pairs}")
        generated = ussr.parse_description(millipede_pairs_xml(pairs))
        assert [m.name for m in model.modules] == [m.name for m in generated.modules]
        np.testing.assert_allclose([m.pose.pos for m in model.modules], [m.pose.pos for m in generated.modules])
        assert [m.labels for m in model.modules] == [m.labels for m in generated.modules]


def test_limb_loss_module_is_m4_a_lower_limb_with_one_latch():
    with ussr.Simulation("quadruped-limb-loss", controllers=False) as sim:
        lost = [m for m in sim.model.modules if "lost" in m.labels]
        assert [m.name for m in lost] == ["leg_fl"]
        i = sim.world.module_index("leg_fl")
        assert i == 4 and "m4" in lost[0].labels and "leg" in lost[0].labels
        latches = [c for c in sim.world.connections() if i in (c.module_a, c.module_b)]
        assert len(latches) == 1
        assert sim.modules[i].disconnect(4)
        sim.run(2.5)
        assert not any(i in (c.module_a, c.module_b) for c in sim.world.connections())
        assert len(sim.world.connections()) == 7  # the other seven modules stay one robot


def test_crawler_reconfiguration_plan_gives_the_quadruped():
    """docs/robots.md: open three latches of leg_br, turn hip_back to -90 degrees. Without gravity, so only
    the geometry is tested; the result must be crawler-quadruped.xml, on quadrupedal.xml's cells."""
    text = (
        ussr.find_description("crawler")
        .read_text()
        .replace('<world ground="concrete"/>', '<world ground="concrete" gravity="0"/>')
    )
    with ussr.Simulation(ussr.parse_description(text, "crawler-no-gravity.xml"), controllers=False) as sim:
        for module, connector in (("hip_front", 4), ("leg_br", 4), ("leg_br", 6)):
            assert sim.module(module).disconnect(connector), (module, connector)
        sim.run(2.5)
        assert len(sim.world.connections()) == 8 and one_robot(sim)
        sim.module("hip_back").rotate_to(math.radians(-90))
        sim.run(6.0)
        assert sim.module("hip_back").joint_angle == pytest.approx(math.radians(-90), abs=0.01)
        after = sim.module_positions.copy()
        latches = {
            (sim.modules[c.module_a].name, c.connector_a, sim.modules[c.module_b].name, c.connector_b)
            for c in sim.world.connections()
        }
    with ussr.Simulation("crawler-quadruped", controllers=False) as target:
        want = target.module_positions.copy()
        want_latches = {
            (target.modules[c.module_a].name, c.connector_a, target.modules[c.module_b].name, c.connector_b)
            for c in target.world.connections()
        }
    pairs = lambda p: np.linalg.norm(p[:, None] - p[None], axis=2)  # noqa: E731
    np.testing.assert_allclose(pairs(after), pairs(want), atol=1e-4)
    assert latches == want_latches
    quadrupedal = ussr.load("quadrupedal")
    np.testing.assert_allclose(
        [m.pose.pos for m in ussr.load("crawler-quadruped").modules],
        [m.pose.pos for m in quadrupedal.modules],
        atol=1e-9,
    )


# ---- the parametric millipede (Sect. 6.8) ------------------------------------------------------------


@pytest.mark.parametrize("legs", [4, 20, 36])
def test_millipede_counts_connection_and_standing(legs):
    model = ussr.millipede(legs=legs)
    assert len(model.modules) == legs * 5 // 2  # five modules per leg pair
    assert sum("leg" in m.labels for m in model.modules) == legs
    with ussr.Simulation(model) as sim:
        assert one_robot(sim)
        check_stands(sim, 10.0 if legs < 36 else 4.0)  # 90 modules: the long case, shorter


def test_millipede_of_the_figure_has_40_modules_and_walks():
    assert len(ussr.millipede().modules) == 40  # Fig. 19: 8 leg pairs
    assert len(ussr.load("millipede", legs=8).modules) == 20
    with ussr.Simulation(ussr.millipede(legs=4)) as sim:
        for m in sim.modules:
            if "leg" in sim.model.modules[m.index].labels:
                m.rotate_continuous(1 if m.name.endswith("_l") else -1)
        x0 = sim.center_of_mass[0]
        sim.run(20.0)
        assert sim.center_of_mass[0] - x0 > 0.2  # towards +x, as millipede_cells documents


def test_a_long_millipede_keeps_its_gait_in_step():
    """The 40-module millipede (about 290 rows: QuickStep) walking its best-known gait, one full hip
    turn per 7 s period by walker processes: every period ends with every hip home and moves it as far.
    At 0.5 iterations per row the hips fell behind from period 8 and the robot jammed (decisions.md)."""
    model = ussr.millipede(legs=16)
    for m in model.modules:
        act = ("left" if m.name.endswith("_l") else "right") if m.name.startswith("hip_") else "home"
        m.controller, m.controller_args = "walker", f"action={act} period_ms=7000"
    hips = [m.name for m in model.modules if m.name.startswith("hip_")]
    steps = []
    with ussr.Simulation(model, seed=1) as sim:
        for _ in range(12):
            x0 = sim.center_of_mass[0]
            sim.run(7.0)
            steps.append(sim.center_of_mass[0] - x0)
            assert max(abs(math.degrees(sim.module(h).joint_angle)) for h in hips) < 2.0, len(steps)
    assert min(steps) > 0.95 * max(steps) and min(steps) > 0.3, steps  # about 39 cm per period


@pytest.mark.parametrize("legs", [0, 2, 7, 35, 38, 40, -4, 3.5, True, "8", None])
def test_millipede_bad_legs(legs):
    with pytest.raises(ValueError, match="millipede: legs must be"):
        ussr.millipede(legs=legs)


def test_generated_robot_parameters_are_checked():
    with pytest.raises(ValueError, match="applies only to the generated robots"):
        ussr.load("snake", legs=8)
    with pytest.raises(ValueError, match="unknown parameter"):
        ussr.load("millipede", arms=2)


def test_cli_runs_a_millipede():
    r = run_cli("run", "millipede", "--legs", "20", "--duration", "0.5", "--json")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["modules"] == 50 and s["description"] == "millipede(legs=20)"


@pytest.mark.parametrize(
    "args, words",
    [
        (("millipede", "--legs", "7"), "even number from 4 to 36"),
        (("millipede", "--legs", "40"), "even number from 4 to 36"),
        (("snake", "--legs", "8"), "applies only to the generated robots"),
    ],
)
def test_cli_bad_legs_is_one_line(args, words):
    r = run_cli("run", *args, "--duration", "0.1")
    assert r.returncode == 2 and r.stdout == ""
    err = r.stderr.strip()
    assert len(err.splitlines()) == 1 and words in err and "Traceback" not in err
