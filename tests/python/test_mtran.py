# SPDX-License-Identifier: MIT
"""The bundled M-TRAN III robots (paper Sect. 6.5): they load with their module counts, are fully
connected, and stand idle; plus the M-TRAN surface of the Python API."""

import json
import math

import numpy as np
import pytest

import ussr
from conftest import one_robot, run_cli

MTRAN_ROBOTS = {"mtran-mini-walker": 4, "mtran-caterpillar": 6, "mtran-walker": 8}


@pytest.mark.parametrize("name", sorted(MTRAN_ROBOTS))
def test_mtran_robot_loads_is_connected_and_stands_idle(name):
    with ussr.Simulation(name, controllers=False) as sim:
        assert len(sim.modules) == MTRAN_ROBOTS[name]
        assert all(sim.world.module_kind(i) == ussr.ModuleKind.mtran for i in range(len(sim.modules)))
        assert all(sim.world.num_joints(i) == 2 for i in range(len(sim.modules)))
        # a tree: one latch fewer than modules, joining them all
        assert len(sim.world.connections()) == len(sim.modules) - 1
        assert one_robot(sim)
        latches = sim.world.connections()
        com0, parts0 = sim.center_of_mass.copy(), sim.part_positions.copy()
        angles0 = sim.joint_angles.copy()
        assert sim.world.total_mass() == pytest.approx(0.42 * len(sim.modules))
        sim.run(10.0)
        assert np.linalg.norm(sim.center_of_mass - com0) < 0.005, "the robot moved while idle"
        assert np.abs(sim.part_positions - parts0).max() < 0.005, "a part moved while idle"
        assert np.abs(sim.joint_angles - angles0).max() < math.radians(0.5), "a joint moved while idle"
        assert (sim.part_positions[:, 2] > 0.02).all(), "a part sank towards the ground"
        assert len(sim.world.connections()) == len(latches), "a latch opened"
        assert sim.world.stats().ode_messages == 0


def test_mtran_module_from_python():
    model = ussr.Model()
    for i, cell in enumerate([(0, 0, 0), (2, 0, 0)]):
        m = ussr.ModuleDef()
        m.name, m.type = f"m{i}", "MTRAN"
        m.pose = ussr.Pose(
            ussr.mtran_cell_position(cell, "+x+y") + np.array([0, 0, 0.0335]), ussr.mtran_orientation("+x+y")
        )
        model.modules = [*model.modules, m]
    sim = ussr.Simulation(model)
    latches = [(c.module_a, c.connector_a, c.module_b, c.connector_b) for c in sim.world.connections()]
    assert latches == [(1, 0, 0, 3)]
    assert sim.world.total_mass() == pytest.approx(0.84)
    assert ussr.MTRAN_CELL == pytest.approx(0.065)
    assert len(ussr.mtran_orientation_names()) == 24
    np.testing.assert_allclose(ussr.mtran_orientation("ORI2"), ussr.mtran_orientation("+x+y"), atol=1e-12)
    # joint 1 of module 0, clamped to its range
    sim.world.rotate_to(0, math.radians(120), ussr.Direction.shortest, 1)
    sim.run(2.0)
    assert sim.world.joint_angle(0, 1) == pytest.approx(math.radians(90), abs=math.radians(0.3))
    with pytest.raises(ussr.DescriptionError, match="outside its range"):
        ussr.parse_description('<ussr><robot><module type="MTRAN" cell="0 0 0" joint_deg="0 95"/></robot></ussr>')


def test_the_host_speaks_the_mtran_family_and_sensor_block(tmp_path):
    from test_host_faults import start
    from wire import TICK

    xml = (
        '<ussr version="1"><world gravity="0"/><robot><module name="m" type="MTRAN" cell="0 0 0" '
        'controller="idle"/></robot></ussr>'
    )
    seen = {}

    def client(w):
        seen["welcome"] = w.welcome()
        t = w.tick()
        seen["first"] = (t["op"], len(t["block"]), t["tilt"])
        w.rotate_to(0.5, joint=1)
        w.sleep(1500)
        t = w.tick()
        assert t["op"] == TICK
        seen["later"] = dict(a0=t["angle"][0], a1=t["angle"][1], flags=t["flags"], tilt=t["tilt"])
        w.finish()

    sim, thread, errors = start(tmp_path, client, xml=xml)
    with sim:
        sim.run(2.0)
    thread.join(5)
    assert not errors
    wel = seen["welcome"]
    assert (wel["family"], wel["connectors"], wel["joints"]) == (2, 6, 2)
    assert seen["first"] == (TICK, 23, (0, 0, 90))  # lying flat: the link's z axis points up
    later = seen["later"]
    assert later["a1"] == pytest.approx(0.5, abs=0.01) and abs(later["a0"]) < 0.01
    assert later["flags"] == 0  # both joints still by 1.5 s
    assert not sim.faults


@pytest.mark.parametrize(
    "robot, metres", [("mtran-caterpillar", 0.8), ("mtran-walker", 0.8), ("mtran-mini-walker", 0.4)]
)
def test_the_bundled_mtran_robots_move_with_their_gait_controllers(robot, metres):
    r = run_cli("run", robot, "--json", "--quiet")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["controllers"] >= 4 and not s["controller_faults"]
    assert s["displacement"] > metres, s["displacement"]  # 20 s: about 1.1, 1.2 and 0.6 m


def test_the_gait_controller_refuses_a_bad_period_and_holds(tmp_path):
    xml = '<ussr><robot><module name="a" type="MTRAN" cell="0 0 0" controller="gait a0=30 period_ms=0"/></robot></ussr>'
    (tmp_path / "g.xml").write_text(xml)
    with ussr.Simulation(str(tmp_path / "g.xml")) as sim:
        sim.run(1.0)
        assert any("period_ms and steps must be positive" in e.text for e in sim.logs)
        assert sim.modules[0].joint_angles == pytest.approx([0, 0], abs=0.01)
