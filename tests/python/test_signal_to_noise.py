# SPDX-License-Identifier: MIT
"""Sect. 6.8's regressing controller (Fig. 21): the learner's reverse message, the experiment's
schedule, its analysis, and a quick run on real physics."""

import json

import numpy as np
import pytest

from conftest import run_cli
from ussr.experiments import EXPERIMENTS, signal_to_noise as snr
from ussr.learning.trial import HOME_STOP, LEFT_ROTATE, RIGHT_ROTATE, event_targets, learner_args
from ussr.robots import load
from ussr.sim import Simulation


def test_a_reversed_module_turns_the_other_way_and_keeps_its_new_preference():
    model = load("millipede", legs=4)
    modules = list(model.modules)
    for m in modules:
        q = "0,0,1" if m.name == "hip_0_l" else "1,0,0"  # LeftRotate for one hip, the rest HomeStop
        m.controller, m.controller_args = "learner", f"strategy=normal alpha=0 epsilon=0 q0={q}"
    model.modules = modules
    with Simulation(model, seed=1) as sim:
        hip = [m.name for m in sim.modules].index("hip_0_l")
        sim.run(1.0)
        a1 = sim.module("hip_0_l").joint_angle
        assert a1 > 0.2  # turning positively (LeftRotate)
        sim.send_to(hip, b"V")
        sim.run(1.5)
        assert sim.module("hip_0_l").joint_angle < a1 - 0.2  # now the other way
        assert [e.module for e in sim.logs if e.text == "learner: reversed"] == [hip]
        sim.broadcast(b"R" + bytes(6))  # a reward: the greedy pick is the reversed action
        sim.run(0.5)
        last = [e.text for e in sim.logs if e.module == hip and e.text.startswith("it=")][-1]
        assert " a=1 q=0.000000,1.000000,0.000000" in last, last


def test_the_schedule_reverses_half_the_hips_at_iteration_ends():
    assert EXPERIMENTS["signal-to-noise"] is snr
    full = snr.specs(**snr.FULL, seed=1)
    regressing = [s for s in full if s.strategy == "fixed"]
    assert [dict(s.robot_params)["legs"] for s in regressing[: len(snr.LEGS)]] == [4, 6, 8, 12, 16, 20, 24, 28, 32, 36]
    s = next(s for s in regressing if dict(s.robot_params)["legs"] == 20)
    n = snr.segment_iterations(snr.FULL["minutes"])
    assert n == 29  # 200 s of 7-s iterations
    assert [at for at, _, _ in s.events] == [(i + 1) * n * 7.0 for i in range(10)]
    assert s.minutes * 60 == pytest.approx(11 * n * 7.0)
    hips = [target for _, kind, target in s.events]
    assert all(kind == "reverse" for _, kind, _ in s.events) and len(set(hips)) == 10
    fixed = dict(s.fixed)
    assert len(fixed) == 50 and fixed["hip_3_l"] == LEFT_ROTATE and fixed["hip_3_r"] == RIGHT_ROTATE
    assert fixed["spine_3"] == fixed["foot_3_l"] == HOME_STOP
    # the order comes from the seed; every target is a module of that robot
    assert snr.reversal_order(20, 1) == hips and snr.reversal_order(20, 2) != hips
    model = load("millipede", legs=20)
    assert all(len(event_targets(model, "reverse", h)) == 1 for h in hips)
    big = next(x for x in regressing if dict(x.robot_params)["legs"] == 36)
    assert len(big.events) == snr.MAX_REVERSALS == 10  # not 18: enough for the signal, and cheaper
    # beside each, the same controller with every module exploring as Sect. 6.8's learners do
    e = next(x for x in full if x.strategy == "exploring" and x.robot_params == s.robot_params and x.seed == 1)
    assert e.fixed == s.fixed and not e.events and e.minutes * 60 == pytest.approx(3 * n * 7.0)
    assert learner_args(e, ["leg"], "hip_3_r") == "strategy=normal alpha=0 epsilon=0.2 q0=0,1,0"
    assert learner_args(s, ["leg"], "hip_3_r") == "strategy=normal alpha=0 epsilon=0 q0=0,1,0"


def test_segments_leave_out_each_transient_and_measure_signal_and_noise():
    t = np.arange(1, 13) * 7.0
    r = np.array([9, 4, 4.2, 3.8, 9, 2, 2.2, 1.8, 9, 0, 0.2, -0.2])  # the 9s: transients after each event
    segs = snr.segments(t, r, [28.0, 56.0])
    assert [len(s) for s in segs] == [3, 3, 3]
    f = snr.trial_figures(segs)
    assert f["best"] == pytest.approx(4.0) and f["stopped"] == pytest.approx(0.0)
    assert f["signal"] == pytest.approx(2.0) and f["noise"] == pytest.approx(0.2)
    assert f["snr"] == pytest.approx(10.0)


def test_the_quick_run_slows_the_millipede_down(tmp_path):
    """Real physics and controllers: the best-known gait walks, half the hips reversed nearly stop it."""
    r = run_cli("experiment", "signal-to-noise", "--quick", "--workers", "1", "--no-progress", "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    four = json.loads(r.stdout.splitlines()[-1])["summary"]["4"]
    assert four["best"] > 0.03 and four["stopped"] < four["best"] / 5, four
    assert four["snr"] > 3, four
    assert four["exploring"] < four["best"] and four["exploring_noise"] > four["noise"], four
    assert "| 4 | 10 | 1 |" in (tmp_path / "report.md").read_text()
    assert (tmp_path / "figures" / "fig21_signal_to_noise.png").stat().st_size > 10_000
