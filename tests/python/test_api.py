# SPDX-License-Identifier: MIT
"""The Pythonic surface: Simulation, module handles, numpy views, exceptions."""

import math

import numpy as np
import pytest

import ussr
from conftest import robot_xml


def test_exception_hierarchy():
    assert issubclass(ussr.DescriptionError, ussr.Error)
    assert issubclass(ussr.PhysicsError, ussr.Error)
    assert issubclass(ussr.Error, Exception)


def test_description_error_carries_file_and_line():
    with pytest.raises(ussr.DescriptionError) as info:
        ussr.parse_description("<ussr>\n<robot>\n<module cell='0 0 q'/>\n</robot></ussr>", "x.xml")
    assert info.value.file == "x.xml"
    assert info.value.line == 3
    assert "expected a number" in info.value.reason


def test_ode_error_becomes_python_exception():
    with pytest.raises(ussr.PhysicsError, match="Bad argument"):
        ussr._core._ode_error_self_test()


def test_simulation_steps_and_resets():
    sim = ussr.Simulation("two-wheeler.xml", seed=3)
    assert len(sim.modules) == 3
    assert sim.seed == 3
    sim.run(1.0)
    assert sim.time == pytest.approx(1.0)
    moved = sim.center_of_mass.copy()
    sim.reset()
    assert sim.time == 0.0
    assert not np.allclose(sim.center_of_mass, moved)


def test_state_arrays_are_read_only_views_refreshed_by_step():
    sim = ussr.Simulation("quadruped.xml")
    pos = sim.part_positions
    assert pos.shape == (16, 3)
    assert sim.part_quaternions.shape == (16, 4)
    assert sim.module_positions.shape == (8, 3)
    assert sim.joint_angles.shape == (8,)
    assert not pos.flags.writeable
    with pytest.raises(ValueError):
        pos[0, 0] = 1.0
    # the same memory, updated in place by step
    assert np.shares_memory(pos, sim.part_positions)
    before = pos.copy()
    sim.step(200)
    assert not np.array_equal(before, pos)
    np.testing.assert_allclose(sim.module_positions[0], sim.modules[0].position)
    # the view keeps its world alive
    view = ussr.Simulation("snake.xml").world.part_positions
    assert view.shape == (8, 3) and np.isfinite(view).all()


def test_module_handle_commands():
    sim = ussr.Simulation(ussr.parse_description(robot_xml('<module name="m" cell="0 0 0"/>', world='gravity="0"')))
    m = sim.module("m")
    m.rotate_to(math.pi / 2)
    assert m.is_rotating
    sim.run(2.5)
    assert not m.is_rotating
    assert m.joint_angle == pytest.approx(math.pi / 2, abs=0.01)
    m.rotate_continuous(-1)
    sim.run(0.5)
    assert m.joint_speed == pytest.approx(-2 * math.pi / 6, rel=0.02)
    m.stop()
    sim.run(0.5)
    assert abs(m.joint_speed) < 1e-3
    with pytest.raises(ValueError):
        m.rotate_to(0.0, direction="sideways")
    with pytest.raises(ValueError):
        m.rotate_continuous(2.0)
    with pytest.raises(IndexError):
        sim.module("nobody")
    with pytest.raises(IndexError):
        sim.world.joint_angle(5)


def test_tilt_of_a_level_module():
    sim = ussr.Simulation(
        ussr.parse_description(robot_xml('<module cell="1 0 1" orientation="DU"/>', robot='rest="ground"'))
    )
    sim.run(0.5)
    tx, ty, tz = sim.modules[0].tilt
    assert abs(tx) < 1 and abs(ty) < 1 and tz == pytest.approx(90, abs=1)


def test_model_built_in_python():
    model = ussr.Model()
    for i, cell in enumerate([(0, 0, 0), (1, 1, 0)]):
        m = ussr.ModuleDef()
        m.name = f"m{i}"
        m.pose = ussr.Pose(
            ussr.atron_cell_position(cell) + np.array([0, 0, 0.056]),
            ussr.atron_orientation(ussr.atron_cell_orientation(cell)),
        )
        model.modules = [*model.modules, m]
    sim = ussr.Simulation(model)
    assert len(sim.world.connections()) == 1
    bad = ussr.Model()
    with pytest.raises(ussr.DescriptionError, match="no modules"):
        ussr.validate(bad)


def test_type_stub_covers_the_extension():
    from pathlib import Path

    stub = (Path(ussr.__file__).parent / "_core.pyi").read_text()
    public = [n for n in dir(ussr._core) if not n.startswith("_")]
    missing = [n for n in public if f"'{n}'" not in stub]
    assert not missing, f"_core.pyi is stale (regenerate with pybind11-stubgen ussr._core): {missing}"


def test_the_stub_and_the_parameter_reference_follow_the_field_list():
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    r = subprocess.run(
        [sys.executable, "scripts/generate_parameters.py", "--check"], cwd=root, capture_output=True, text=True
    )
    assert r.returncode == 0, r.stderr


def test_a_world_key_set_on_the_params_is_the_world_the_simulation_gets():
    def height_after_1s(**world):
        model = ussr.parse_description('<ussr><robot><module name="a" position="0 0 0.3"/></robot></ussr>')
        for key, value in world.items():
            model.params.set(f"world.{key}", value)
        assert model.world.gravity == model.params.get("world.gravity")  # one copy, two names
        with ussr.Simulation(model, controllers=False) as sim:
            sim.run(1.0)
            return sim.module("a").position[2]

    assert height_after_1s() < 0.1  # falls
    assert height_after_1s(gravity=0.0) == pytest.approx(0.3, abs=1e-6)


def test_every_world_field_is_a_world_attribute_checked_where_it_is_written():
    fields = [f for f in ussr._core.parameter_fields() if f.key.startswith("world.")]
    assert {"world.dt", "world.contact_surface_layer", "world.partner_range"} <= {f.key for f in fields}
    model = ussr.parse_description(
        '<ussr><world contact_surface_layer="0.002"/><robot><module cell="0 0 0"/></robot></ussr>'
    )
    assert model.world.contact_surface_layer == 0.002
    with pytest.raises(
        ussr.DescriptionError, match=r"s\.xml:2: world\.contact_surface_layer must be in \[0, 0\.01\] m"
    ):
        ussr.parse_description(
            '<ussr>\n<world contact_surface_layer="1"/><robot><module cell="0 0 0"/></robot></ussr>', "s.xml"
        )
    with pytest.raises(ussr.DescriptionError, match="world.max_contacts must be an integer"):
        ussr.parse_description('<ussr><world max_contacts="2.5"/><robot><module cell="0 0 0"/></robot></ussr>')


def test_the_readme_snippet_drives_a_leg_from_python():
    with ussr.Simulation("quadruped.xml", seed=1, controllers=False) as sim:
        sim.module("leg_fl").rotate_to(1.57)
        sim.run(5.0)
        assert sim.module("leg_fl").joint_angle == pytest.approx(1.57, abs=0.01)


def test_a_command_that_the_modules_own_controller_overrides_warns():
    with ussr.Simulation("quadruped.xml", seed=1) as sim:
        with pytest.warns(ussr.ControllerOverrideWarning, match="module 'leg_fl' runs its own controller"):
            sim.module("leg_fl").rotate_to(1.57)


def test_every_joint_of_a_module_and_its_proximity_are_reachable():
    with ussr.Simulation("mtran-walker", seed=1, controllers=False) as sim:
        m = sim.modules[0]
        assert m.num_joints == 2 and len(m.joint_angles) == 2
        m.rotate_to(0.5, joint=1)
        sim.run(2.0)
        assert m.joint_angles[1] == pytest.approx(0.5, abs=0.02)
        with pytest.raises(IndexError):
            m.rotate_to(0.5, joint=2)
    with ussr.Simulation(
        ussr.parse_description(
            '<ussr><world gravity="0"/><robot><module name="a" cell="0 0 0"/><module name="b" cell="2 2 0"/>'
            "</robot></ussr>"
        ),
        controllers=False,
    ) as sim:
        a = sim.module("a")
        near = [a.proximity(c) for c in range(a.num_connectors)]
        assert -1.0 in near and any(0 <= d < 0.3 for d in near)  # some connectors look at b, others at nothing


def test_help_names_the_simulations_attributes():
    doc = ussr.Simulation.__doc__
    for name in ("modules", "world", "events", "host", "model"):
        assert f"{name}:" in doc


def test_center_of_mass_of_some_modules():
    with ussr.Simulation("quadruped", controllers=False) as sim:
        w = sim.world
        n = w.num_modules()
        assert np.allclose(w.center_of_mass(list(range(n))), w.center_of_mass(), atol=1e-12)
        # the robot without one module: the mass-weighted rest
        rest = np.asarray(w.center_of_mass(list(range(1, n))))
        one = np.asarray(w.center_of_mass([0]))
        assert np.allclose(((n - 1) * rest + one) / n, w.center_of_mass(), atol=1e-12)  # equal masses
        with pytest.raises(IndexError):
            w.center_of_mass([n])
