# SPDX-License-Identifier: MIT
"""Model tests of the ATRON against its calibration targets (hardware.md section 5)."""

import math

import pytest

import ussr
from conftest import robot_xml


def lift_chain(n_lifted: int) -> ussr.Simulation:
    """A root module pinned by its north half, with n modules held out horizontally on its south half."""
    cells = [(i, i, 0) for i in range(n_lifted + 1)]
    mods = "".join(f'<module name="m{i}" cell="{c[0]} {c[1]} {c[2]}"{" pin=" + chr(34) + "north" + chr(34) if i == 0 else ""}/>'
                   for i, c in enumerate(cells))
    return ussr.Simulation(ussr.parse_description(robot_xml(mods, robot='offset="0 0 1" rest="none"')))


def test_free_module_turns_360_degrees_in_6_s():
    sim = ussr.Simulation(ussr.parse_description(robot_xml('<module cell="0 0 0"/>', world='gravity="0"')))
    m = sim.modules[0]
    for k in range(1, 5):
        m.rotate_to(k * math.pi / 2)
        while m.is_rotating and sim.time < 10 * k:
            sim.step(1)
    assert sim.time == pytest.approx(6.0, abs=0.5)


def test_double_lift_succeeds_and_holds():
    sim = lift_chain(2)
    root = sim.modules[0]
    root.rotate_to(math.pi / 2)  # swings the chain from horizontal to vertical, upwards
    sim.run(4.0)
    assert root.joint_angle == pytest.approx(math.pi / 2, abs=math.radians(2))
    assert sim.modules[2].position[2] > sim.modules[0].position[2] + 0.1
    sim.run(10.0)  # hold for 10 s without sag
    assert root.joint_angle == pytest.approx(math.pi / 2, abs=math.radians(2))


def test_triple_lift_stalls():
    sim = lift_chain(3)
    root = sim.modules[0]
    root.rotate_to(math.pi / 2)
    sim.run(6.0)
    assert root.joint_angle < math.radians(45)


def test_connect_needs_a_female_partner_and_3_s():
    sim = ussr.Simulation(ussr.parse_description(robot_xml(
        '<module name="a" cell="0 0 0"/><module name="b" cell="1 1 0"/>', robot='infer_connections="false"')))
    a, b = sim.module("a"), sim.module("b")
    assert not a.connect(7)           # female never initiates
    assert b.connect(4)
    sim.run(2.9)
    assert b.connector_state(4) == ussr.ConnectorState.connecting
    sim.run(0.2)
    assert b.is_connected(4) and a.is_connected(7)
    assert b.disconnect(4)
    sim.run(2.1)
    assert not b.is_connected(4)
