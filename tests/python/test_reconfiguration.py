# SPDX-License-Identifier: MIT
"""Self-reconfiguration by the modules' own controllers (reconfig.h through the learner), module faults,
trial events (Sect. 6.6), and the shape comparison that checks a reconfiguration's result."""

from pathlib import Path

import numpy as np
import pytest

from ussr import shape
from ussr.experiments import TrialSpec, reconfiguration
from ussr.learning.trial import event_targets
from ussr.robots import load
from ussr.sim import Simulation

HOLD = "strategy=normal alpha=0 epsilon=0 q0=1,0,0"  # HomeStop for ever: only the script moves joints


def crawler(args: str):
    model = load("crawler")
    modules = list(model.modules)
    for m in modules:
        m.controller, m.controller_args = "learner", args
    model.modules = modules
    return model


def notes(sim, text):
    return [e for e in sim.logs if e.text == text]


def test_the_crawler_reconfigures_into_the_quadrupedal_by_its_own_controllers():
    model = crawler(f"{HOLD} reconf={reconfiguration.script()} reconf_at=1000")
    with Simulation(model, seed=1) as sim:
        before = shape.compare(sim, "crawler-quadruped")
        assert not before.matches() and len(before.extra) == 3  # the three latches to leg_br
        sim.run(90.0)
        done = notes(sim, "learner: reconfigured")
        assert sorted(e.module for e in done) == list(range(8))  # every module heard the last step
        diff = shape.compare(sim, "crawler-quadruped")
        assert diff.matches(tolerance=0.005), str(diff)
        assert not shape.compare(sim, "crawler").matches()
        assert sim.faults == []
        # the steps came in the script's order: the turn (hip_back, the last) only after the latches opened
        assert np.degrees(sim.module("hip_back").joint_angle) == pytest.approx(-90, abs=2)


def test_the_reconfiguration_waits_for_its_start():
    with Simulation(crawler(f"{HOLD} reconf={reconfiguration.script()}"), seed=1) as sim:
        sim.run(20.0)  # no 'C' and no reconf_at: nothing happens
        assert shape.compare(sim, "crawler").matches()
        sim.broadcast(b"C")
        sim.run(80.0)
        assert len(notes(sim, "learner: reconfigured")) == 8
        assert shape.compare(sim, "crawler-quadruped").matches(tolerance=0.005)


@pytest.mark.parametrize("script", ["0x4", "0o3", "0o4,", "a", "0t400", "0o4;1o4", ",".join(["0o4"] * 33)])
def test_a_malformed_script_is_reported_and_ignored(script):
    with Simulation(crawler(f"{HOLD} reconf={script} reconf_at=500"), seed=1) as sim:
        sim.run(10.0)
        assert len(notes(sim, "learner: bad reconf script (ATRON only), ignored")) == 8
        assert shape.compare(sim, "crawler").matches()


def test_a_step_that_cannot_be_done_fails_and_the_others_go_on():
    # hip_front's connector 2 faces nothing: its latch never closes; after the step timeout every
    # module is told it is over and learns on
    with Simulation(crawler(f"{HOLD} reconf=0c2,1t-90 reconf_at=500"), seed=1) as sim:
        sim.run(130.0)
        assert [e.module for e in notes(sim, "learner: reconfiguration failed")] == [0]
        assert len(notes(sim, "learner: reconfigured")) == 7
        assert any("reconf: step timed out" in e.text for e in sim.logs)
        assert np.degrees(sim.module("hip_back").joint_angle) == pytest.approx(0, abs=2)  # step 1 never ran


def test_a_faulty_module_stops_off_home_until_it_is_reactivated():
    model = load("quadruped")
    modules = list(model.modules)
    for m in modules:
        m.controller, m.controller_args = "learner", "strategy=normal alpha=0 epsilon=0 q0=1,0,0 fault_deg=90"
    model.modules = modules
    with Simulation(model, seed=1) as sim:
        leg = [m.name for m in sim.modules].index("leg_fl")
        sim.run(2.0)
        sim.send_to(leg, b"F")
        sim.run(5.0)
        assert np.degrees(sim.module("leg_fl").joint_angle) == pytest.approx(90, abs=3)
        assert len(notes(sim, "learner: fault")) == 1
        sim.broadcast(b"R" + bytes(6))  # a reward: the faulty module ignores it and holds
        sim.run(5.0)
        assert np.degrees(sim.module("leg_fl").joint_angle) == pytest.approx(90, abs=3)
        sim.send_to(leg, b"A")
        sim.run(5.0)  # reactivated, it takes up its action again: HomeStop
        assert len(notes(sim, "learner: reactivated")) == 1
        assert np.degrees(sim.module("leg_fl").joint_angle) == pytest.approx(0, abs=3)


def test_trial_events_name_known_kinds_and_modules():
    model = load("crawler")
    assert event_targets(model, "reconfigure", "") == list(range(8))
    assert event_targets(model, "fault", "leg_fl") == [4]
    assert event_targets(model, "fault", "back") == [1, 6, 7]  # by label
    with pytest.raises(ValueError, match="unknown trial event 'explode'"):
        event_targets(model, "explode", "")
    with pytest.raises(ValueError, match="no module is named or labelled 'tail'"):
        event_targets(model, "fault", "tail")


def test_the_experiment_places_its_events_at_iteration_ends():
    specs = reconfiguration.specs(1, reconfiguration.FULL["minutes"], seed=1)
    assert [s.strategy for s in specs] == ["accelerated", "random"]
    assert specs[0].events == (
        (1750.0, "reconfigure", ""),
        (3500.0, "fault", "leg_fl"),
        (5250.0, "reactivate", "leg_fl"),
    )
    assert specs[0].extra == "reconf=0o4,7o4,7o6,1t-90"
    assert TrialSpec(**{**specs[0].__dict__}).key == specs[0].key


def test_comparing_with_another_robot_is_an_error():
    with Simulation("crawler", controllers=False) as sim:
        with pytest.raises(ValueError, match="are not the target's"):
            shape.compare(sim, "snake-7")


def test_the_eight_reconfigures_into_the_car_and_drives_away():
    """USSR's eight-to-car, with gravity, by the modules' own eight2car controllers (eight.xml)."""
    with Simulation("eight", seed=1) as sim:
        assert not shape.compare(sim, "eight-car").matches()
        sim.run(170.0)
        assert len(notes(sim, "eight2car: car")) == 7
        diff = shape.compare(sim, "eight-car")
        assert diff.matches(tolerance=0.005), str(diff)
        start = np.asarray(sim.center_of_mass)[:2].copy()
        sim.run(20.0)
        assert np.linalg.norm(np.asarray(sim.center_of_mass)[:2] - start) > 0.2  # the wheels drive: > 1 cm/s
        assert sim.faults == []


def test_the_car_descriptions_latches_are_those_the_script_predicts():
    """The eight's latches, minus those the script opens, plus those it closes."""
    import re

    def latches(name):
        with Simulation(name, controllers=False) as sim:
            names = [m.name for m in sim.modules]
            return {
                frozenset(((names[c.module_a], c.connector_a), (names[c.module_b], c.connector_b)))
                for c in sim.world.connections()
            }

    eight = latches("eight")
    source = (Path(__file__).parents[2] / "cpp/controllers/bundled/eight2car.c").read_text()
    script = re.search(r'"((?:\d[ocr]-?\d,?)+)"', source)[1]
    opened = {(f"m{m}", int(c)) for m, op, c in re.findall(r"(\d)([ocr])(-?\d)", script) if op == "o"}
    closed = [(f"m{m}", int(c)) for m, op, c in re.findall(r"(\d)([ocr])(-?\d)", script) if op == "c"]
    car = latches("eight-car")
    kept = {pair for pair in eight if not pair & opened}
    assert kept <= car
    # every latch the car has beyond those is closed by the script, by its male side, and not opened after
    assert {next(iter(pair & set(closed))) for pair in car - kept} == set(closed) - {("m4", 6)}
    assert len(car) == 6
