# SPDX-License-Identifier: MIT
"""The experiment framework: reward supervisor, trial tables, analysis helpers, and a quick
two-wheeler experiment that must learn to drive (faster than random actions)."""

import json
import math
from pathlib import Path
import re
import struct

import numpy as np
import pyarrow.parquet as pq
import pytest

from conftest import run_cli
from ussr.experiments import TrialSpec
from ussr.learning import report
from ussr.learning.trial import RewardSupervisor, learner_args
from ussr.sim import Simulation


class FakeSim:
    def __init__(self):
        self.center_of_mass = np.array([0.0, 0.0, 0.05])
        self.time = 0.0
        self.sent = []

    def broadcast(self, data):
        self.sent.append(data)


def test_the_reward_is_horizontal_displacement_over_the_period():
    sim = FakeSim()
    sup = RewardSupervisor(sim, period=7.0)
    sim.center_of_mass = np.array([0.3, 0.4, 0.9])  # 0.5 m in the plane; height does not count
    sim.time = 7.0
    sup(sim)
    assert sup.records == [(1, 7.0, pytest.approx(0.5 / 7.0))]
    # exactly the IEEE operations of sqrt(dx dx + dy dy) / T, each rounded once: the same on every machine
    sim.center_of_mass = np.array([0.1, 1.0 / 3.0, 0.9])
    sim.time = 14.0
    sup(sim)
    dx, dy = 0.1 - 0.3, 1.0 / 3.0 - 0.4
    assert sup.records[1][2] == math.sqrt(dx * dx + dy * dy) / 7.0
    tag, k, r = sim.sent[0][:1], *struct.unpack("<Hf", sim.sent[0][1:])
    assert tag == b"R" and k == 1 and r == pytest.approx(0.5 / 7.0, rel=1e-6)


def test_learner_arguments_follow_the_spec():
    spec = TrialSpec(
        "x",
        "quadruped",
        strategy="normal",
        alpha=0.1,
        epsilon=0.2,
        q0=(0.1, 0, 0),
        disabled_labels=("body",),
        fixed=(("leg_fl", 2),),
    )
    assert learner_args(spec, ["leg"], "leg_fr") == (
        "strategy=normal alpha=0.1 epsilon=0.2 mode=action reward=radio period_ms=7000 q0=0.1,0,0"
    )
    assert learner_args(spec, ["body"], "hip").endswith("disabled=1")
    assert learner_args(spec, ["leg"], "leg_fl") == "strategy=normal alpha=0 epsilon=0 q0=0,0,1"
    # the learner's default (any) is left out of the 127-byte argument string; the other is passed
    assert spec.explore == "any"
    other = TrialSpec("x", "quadruped", explore="other")
    assert learner_args(other, ["leg"], "leg_fr").endswith("period_ms=7000 explore=other")


def test_explore_other_never_repeats_the_greedy_action_when_exploring():
    from ussr.experiments import run_trial

    # epsilon 1 on estimates that never move (alpha 0), the greedy one HomeStop: with explore=other
    # no module ever picks it; with any, a third of the picks would
    picks = {}
    for explore in ("other", "any"):
        spec = TrialSpec(
            "t",
            "two-wheeler",
            strategy="normal",
            seed=3,
            minutes=0.5,
            alpha=0.0,
            epsilon=1.0,
            q0=(1.0, 0.0, 0.0),
            explore=explore,
        )
        table = run_trial(spec)
        assert json.loads(table.schema.metadata[b"ussr.explore"]) == explore
        picks[explore] = [
            a for m, a in zip(table.column("module").to_pylist(), table.column("action").to_pylist()) if m >= 0
        ]
    assert len(picks["other"]) == 3 * 5 and 0 not in picks["other"] and {1, 2} <= set(picks["other"])
    assert 0 in picks["any"]


def test_preferred_controllers_convergence_and_transitions():
    cols = {
        "iteration": [1, 1, 2, 2, 3, 3, 4, 4],
        "module": [0, 1] * 4,
        "q": [[0, 1, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, 1], [0, 0, 1], [0, 0, 1], [0, 0, 1]],
    }
    pref = report.preferred(cols, [0, 1])
    assert pref == {1: (1, 0), 2: (1, 2), 3: (2, 2), 4: (2, 2)}
    assert report.convergence_time(pref, {(2, 2)}, 7.0) == 21.0
    assert report.convergence_time(pref, {(0, 0)}, 7.0) is None
    assert report.transitions(pref) == [1, 1]


def test_table2_censors_controllers_preferred_one_or_two_iterations():
    from ussr.experiments.quadruped import table2_steps

    A, B, C, D, E = (0, 0, 0, 0), (1, 0, 0, 0), (1, 1, 0, 0), (1, 1, 1, 0), (1, 1, 1, 1)
    seq = [A, A, A, B, A, A, A, C, C, D, D, D, D, E]  # B 1 iteration, C 2: brief; E last: kept
    pref = dict(enumerate(seq))
    assert report.transitions(pref) == [1, 1, 2, 1, 1]
    kept = report.censor(pref)
    assert list(kept.values()) == [A] * 6 + [D] * 4 + [E]
    assert report.transitions(kept) == [3, 1]  # A -> D at once, then D -> E
    # three iterations are not brief; the first controller stays however short
    assert report.transitions(report.censor(dict(enumerate([B, A, A, A, B, B, B, A, A, A])))) == [1, 1, 1]
    # two brief ones in a row both go, measured before either is removed: A -> D
    assert report.transitions(report.censor(dict(enumerate([A] * 3 + [B, C] + [D] * 3)))) == [3]
    # counted until the first optimum of the censored sequence: the brief visit to D does not end it
    pref = dict(enumerate([A] * 3 + [D] * 2 + [C] * 4 + [D] * 5))
    assert table2_steps(pref, {D}) == [2, 1]  # A -> C, C -> D
    assert table2_steps(pref, {E}) is None


def test_convergence_needs_the_optimum_to_stay_after_the_initialisation():
    X, Y = (0,), (1,)
    pref = dict(enumerate([X, Y, Y, X, Y, Y, Y, Y]))
    assert report.settle_time(pref, {Y}, 7.0, hold=14.0) == 7.0  # 2 iterations: the first visit
    assert report.settle_time(pref, {Y}, 7.0, hold=21.0) == 28.0  # reached at 7 s and left: not yet
    assert report.settle_time(pref, {Y}, 7.0, hold=None) == 28.0  # to the end of the trial
    assert report.settle_time(pref, {Y}, 7.0, hold=35.0) is None  # cut off by the end: not seen to stay
    assert report.settle_time(dict(enumerate([Y, Y, X])), {Y}, 7.0, hold=None) is None
    # at the optimum from the start, during the initialisation phase: converged at its end, not at 0
    start = dict(enumerate([Y] * 6))
    assert report.convergence_time(start, {Y}, 7.0) == 0.0
    assert report.settle_time(start, {Y}, 7.0, hold=14.0, start=3) == 21.0
    assert report.init_iterations({"q0": None}) == 3 and report.init_iterations({"q0": [0.1, 0, 0]}) == 0
    # the reward criterion: windows of the initialisation phase left out, and the stay
    t = np.arange(1, 11) * 7.0
    r = np.array([5, 5, 5, 0, 0, 5, 5, 5, 5, 5], dtype=float)
    assert report.time_to_reach(t, r, 4.0, smooth=2) == t[1]
    assert report.time_to_reach(t, r, 4.0, smooth=2, start=3) == t[6]
    assert report.time_to_reach(t, r, 4.0, smooth=2, start=3, hold=None) == t[6]
    assert report.time_to_reach(t, r, 4.0, smooth=2, start=3, hold=5) is None
    assert report.time_to_reach(t, r, 4.0, smooth=2, hold=4) == t[6]  # the first 2 windows pass, then dip


def test_standard_deviations_are_sample_ones():
    assert report.sample_std([1, 2, 3, 4]) == pytest.approx(np.sqrt(5 / 3))  # n - 1 = 3
    assert np.isnan(report.sample_std([5.0])) and np.isnan(report.sample_std([]))
    assert report.mean_std([1, 2, 3, 4]) == "2.5 +- 1.3"
    assert report.mean_std([0.05], 2, 100.0) == "5.00 +- -" and report.mean_std([]) == "-"


def test_time_to_reach_uses_the_smoothed_reward():
    t = np.arange(1, 11) * 7.0
    r = np.array([0, 0, 0, 5, 0, 5, 5, 5, 5, 5], dtype=float)
    # a single good iteration is not enough: the 3-iteration mean first reaches 4 at t[7]
    assert report.time_to_reach(t, r, 4.0, smooth=3) == t[7]
    assert report.time_to_reach(t, r, 6.0, smooth=3) is None
    assert report.time_to_reach(t[:2], r[:2] + 5, 4.0, smooth=5) == t[1]
    assert report.time_to_reach(t[:0], r[:0], 1.0) is None


def test_quick_two_wheeler_learns_to_drive_faster_than_random(tmp_path):
    out = tmp_path / "tw"
    r = run_cli("experiment", "two-wheeler", "--quick", "--out", str(out), "--no-progress")
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout)["summary"]
    assert summary["accelerated"] > 1.5 * summary["random"], summary
    trials = sorted((out / "trials").glob("*.parquet"))
    assert len(trials) == 6
    table = pq.read_table(trials[0])
    assert {"iteration", "time", "reward", "module", "action", "q"} <= set(table.column_names)
    assert b"ussr.seed" in table.schema.metadata
    assert "| accelerated | 3 |" in (out / "report.md").read_text()
    # a rerun finds every trial done and only re-analyses
    again = run_cli("experiment", "two-wheeler", "--quick", "--out", str(out), "--no-progress")
    assert json.loads(again.stdout)["summary"] == summary


def test_unknown_experiment_is_a_clear_error():
    r = run_cli("experiment", "nosuch")
    assert r.returncode == 2 and "unknown experiment 'nosuch'" in r.stderr


def _choices(table, module):
    return [
        (it, a)
        for it, m, a in zip(
            table.column("iteration").to_pylist(),
            table.column("module").to_pylist(),
            table.column("action").to_pylist(),
        )
        if m == module
    ]


def test_the_reward_spreads_over_ir_from_one_module():
    from ussr.experiments import run_trial

    spec = TrialSpec("t", "two-wheeler", strategy="accelerated", seed=2, minutes=0.5, reward="ir")
    table = run_trial(spec)
    # the reward enters the driver only; the wheels learn from the beacons their neighbour relays
    for m in (0, 1, 2):
        assert [it for it, _ in _choices(table, m)] == [0, 1, 2, 3, 4], m


def test_gait_table_mode_learns_one_entry_per_row():
    from ussr.experiments import run_trial

    spec = TrialSpec("t", "snake", strategy="accelerated", seed=1, minutes=0.5, mode="table", epsilon=0.04)
    table = run_trial(spec)
    rows = [r for m, r in zip(table.column("module").to_pylist(), table.column("row").to_pylist()) if m == 0]
    qs = [q for m, q in zip(table.column("module").to_pylist(), table.column("q").to_pylist()) if m == 0]
    assert sorted(set(rows)) == [0, 1, 2, 3, 4] and len(rows) == 5 * 5  # it=0..4, 5 rows each
    assert all(len(q) == 5 for q in qs)  # set-points -60, -30, 0, 30, 60


def test_mtran_modules_learn_one_gait_table_per_actuator():
    from ussr.experiments import run_trial

    spec = TrialSpec(
        "t",
        "mtran-mini-walker",
        strategy="accelerated",
        seed=2,
        minutes=0.15,
        period=1.5,
        alpha=0.0333,
        epsilon=0.04,
        mode="table",
    )
    table = run_trial(spec)
    cols = (table.column(c).to_pylist() for c in ("module", "row", "joint", "q"))
    mine = [(r, j, len(q)) for m, r, j, q in zip(*cols) if m == 0]
    # two actuators of five rows each, three set-points; logged with the first choices and after each
    # of the five rewards that arrive before the end (the one sent at 9 s comes as the run stops)
    assert sorted({(r, j) for r, j, _ in mine}) == [(r, j) for r in range(5) for j in range(2)]
    assert len(mine) == 6 * 10 and {n for *_, n in mine} == {3}


def test_mtran_gait_table_moves_both_joints_to_their_set_points():
    from ussr.learning.trial import build_model

    spec = TrialSpec(
        "t",
        "mtran-mini-walker",
        strategy="normal",
        seed=3,
        minutes=1.0,
        period=1.5,
        mode="table",
        q0=(0.0, 0.0, 1.0),
        alpha=0.0,
        epsilon=0.0,
    )  # greedy on +30 degrees
    with Simulation(build_model(spec), seed=3) as sim:
        start = sim.joint_angles.copy()
        sim.run(1.2)
        moved = sim.joint_angles - start
    assert moved.shape == (8,)  # four modules, two joints each
    assert np.allclose(np.degrees(moved), 30.0, atol=3.0), np.degrees(moved)


RESULTS = Path(__file__).resolve().parents[2] / "docs" / "results"


@pytest.mark.parametrize(
    "name,minutes,pattern",
    [
        ("quadruped", 60.0, "quadruped-*-s1*.parquet"),
        ("physical", 30.0, "*-s[12]*.parquet"),
        ("morphology", 60.0, "*-s1.parquet"),
        ("gait-table", 60.0, "*-s[12].parquet"),
        ("mtran-gait-table", 120.0, "*-s[12].parquet"),
        ("module-loss", 233.33333333333334, "*-s[12].parquet"),
        ("reconfiguration", 116.66666666666667, "*-s[12].parquet"),
    ],
)
def test_analysis_of_committed_trials(tmp_path, name, minutes, pattern):
    """Each experiment's analysis remakes its report and figures from stored trial tables."""
    import importlib

    paths = sorted((RESULTS / name / "trials").glob(pattern))
    if not paths:
        pytest.skip(f"no committed trials under docs/results/{name}")
    module = importlib.import_module(f"ussr.experiments.{name.replace('-', '_')}")
    summary = module.analyse(tmp_path, paths, minutes, "test")
    text = (tmp_path / "report.md").read_text()
    assert "Made by `test`" in text and "| --- |" not in text
    assert list((tmp_path / "figures").glob("*.png"))
    if name == "physical":
        assert summary["two-wheeler"]["final_velocity"] > 0.01
        assert "paper, physical [s]" in text
    if name == "quadruped":
        assert "4.4 (1.17)" in text and len(summary["optimal"]) == 4


def test_a_trial_records_its_provenance_and_a_world_preset_changes_the_parameters_hash():
    import ussr
    from ussr.experiments import run_trial
    from ussr.learning.trial import build_model

    spec = TrialSpec("t", "two-wheeler", strategy="accelerated", seed=2, minutes=0.25)
    prov = json.loads(run_trial(spec).schema.metadata[b"ussr.provenance"])
    assert prov["build"] == ussr._core.build_id and prov["version"] == ussr.__version__
    ase = TrialSpec("t", "two-wheeler", strategy="accelerated", seed=2, minutes=0.25, world_preset="ussr-ase")
    model = build_model(ase)
    assert model.world.dt == 0.01 and model.world.linear_velocity_factor == 0.5
    assert (
        json.loads(run_trial(ase).schema.metadata[b"ussr.provenance"])["parameters_sha256"] != prov["parameters_sha256"]
    )
    with pytest.raises(ValueError, match="unknown world preset 'nope'"):
        build_model(TrialSpec("t", "two-wheeler", world_preset="nope"))


def test_gait_table_specs_follow_table_1_and_the_paper_s_gait_tables():
    from ussr.experiments import EXPERIMENTS, gait_table
    from ussr.learning.trial import build_model

    assert EXPERIMENTS["gait-table"] is gait_table
    specs = gait_table.specs(**gait_table.FULL, seed=1)
    settings = {(s.robot, s.strategy) for s in specs}
    assert settings == {
        (r, s)
        for r in ("snake-7", "millipede-2", "millipede-3", "quadruped-limited")
        for s in ("accelerated", "random")
    }
    assert len(specs) == 10 * 8 and len({s.key for s in specs}) == len(specs)
    assert all(
        s.mode == "table" and s.alpha == 0.1 and s.epsilon == 0.04 and s.period == 7.0 and s.minutes == 60.0
        for s in specs
    )
    # seed-major: a stopped run has as many trials of every robot and strategy
    assert {(s.robot, s.strategy) for s in specs[:8]} == settings and {s.seed for s in specs[:8]} == {1}
    quick = gait_table.specs(**gait_table.QUICK, seed=1, quick=True)
    assert len(quick) == 8 and {s.minutes for s in quick} == {3.0}
    # the paper's table (5 rows, set-points -60 .. 60 degrees) in every module's arguments, within the
    # 127 bytes of USSR_MAX_ARGS (the host cuts longer strings off)
    for s in specs[:8]:
        for m in build_model(s).modules:
            args = m.controller_args
            assert len(args.encode()) <= 127, args
            assert f"strategy={s.strategy}" in args and "mode=table" in args and "epsilon=0.04" in args
            assert args.endswith("period_ms=7000 rows=5 setpoints=-60,-30,0,30,60")


def test_gait_table_trials_learn_tables_on_every_robot_and_are_analysed(tmp_path):
    from ussr.experiments import gait_table, run_trial

    (tmp_path / "trials").mkdir()
    paths = []
    for spec in gait_table.specs(trials=1, minutes=1.0, seed=2):
        table = run_trial(spec)
        cols = {c: table.column(c).to_pylist() for c in ("module", "iteration", "row", "q")}
        modules = {m for m in cols["module"] if m >= 0}
        assert len(modules) == {"snake-7": 7, "millipede-2": 10, "millipede-3": 15, "quadruped-limited": 8}[spec.robot]
        for module in modules:
            mine = [(it, r, len(q)) for m, it, r, q in zip(*cols.values()) if m == module]
            # the first choices and one line per row after each of the 8 rewards of a minute; 5 set-points
            assert sorted({(it, r) for it, r, _ in mine}) == [(it, r) for it in range(9) for r in range(5)]
            assert {n for *_, n in mine} == {5}
        assert cols["module"].count(-1) == 8  # the reward trace
        paths.append(tmp_path / "trials" / f"{spec.key}.parquet")
        pq.write_table(table, paths[-1])
    summary = gait_table.analyse(tmp_path, paths, 1.0, "test")
    text = (tmp_path / "report.md").read_text()
    assert "Made by `test`" in text and "| millipede-3 | accelerated | 1 |" in text and "| 13.3 |" in text
    assert re.fullmatch(r"\d of 4 \(\d+%\)", summary["converged"]), summary["converged"]
    assert all(summary[r]["accelerated"] > 0 and summary[r]["random"] > 0 for r in gait_table.ROBOTS)
    assert (tmp_path / "figures" / "fig11_gait_table.png").stat().st_size > 10_000


def test_a_lost_module_detaches_itself_and_leaves_the_reward(tmp_path):
    from ussr.experiments import module_loss
    from ussr.learning.trial import build_model

    spec = module_loss.specs(1, 1.0, seed=3)[0]
    assert spec.lose_at == 28.0 and spec.mode == "table"
    model = build_model(spec)
    lost = [i for i, m in enumerate(model.modules) if "lost" in m.labels]
    assert [model.modules[i].name for i in lost] == ["leg_fl"]
    with Simulation(model, seed=spec.seed) as sim:
        sup = RewardSupervisor(sim, spec.period)
        sim.every(spec.period, sup)
        sim.run(spec.lose_at)
        m = lost[0]
        assert sim.world.is_connected(m, 4)
        sup.lose(lost)
        sim.run(14.0)
        assert not any(sim.world.is_connected(m, c) for c in range(8))  # it opened its only latch
        assert sup.robot == [i for i in range(8) if i != m]
        assert sup.records[-1][2] > 0  # the rest still earns a reward
        assert any(e.module == m and "detached" in e.text for e in sim.logs)
        assert not sim.faults
        # and learns no more: no learner lines of it after the loss
        late = [e for e in sim.logs if e.module == m and e.time > spec.lose_at + 1]
        assert late == []


def test_module_loss_trials_are_analysed_with_the_changed_share(tmp_path):
    from ussr.experiments import EXPERIMENTS, module_loss, run_trial

    assert EXPERIMENTS["module-loss"] is module_loss
    full = module_loss.specs(**module_loss.FULL, seed=1)
    assert len(full) == 10 + module_loss.RANDOM_TRIALS and {s.lose_at for s in full} == {7000.0}
    assert {s.minutes for s in full} == {2000 * 7 / 60}
    (tmp_path / "trials").mkdir()
    paths = []
    for spec in module_loss.specs(trials=1, minutes=2.0, seed=2):
        paths.append(tmp_path / "trials" / f"{spec.key}.parquet")
        pq.write_table(run_trial(spec), paths[-1])
    summary = module_loss.analyse(tmp_path, paths, 2.0, "test")
    text = (tmp_path / "report.md").read_text()
    assert "| accelerated | 1 |" in text and "| random | 1 |" in text
    n, of = map(int, re.search(r"trial seed 2: (\d+) of (\d+) entries changed", text).groups())
    assert of == 35 and summary["changed"] == [n / 35]
    assert "[" in text.split("at the end")[1]  # the lost module's column, frozen
    assert (tmp_path / "figures" / "fig17_module_loss.png").stat().st_size > 10_000


def test_a_fall_is_a_tilt_held_above_the_limit():
    from ussr.experiments.mtran_gait_table import FALL_HOLD, PERIOD, fall_time

    t = np.arange(1, 101) * PERIOD
    tilt = np.full(100, 20.0)
    tilt[10:15] = 90.0  # a stumble: shorter than FALL_HOLD
    assert fall_time(t, tilt) is None
    n = int(np.ceil(FALL_HOLD / PERIOD))
    tilt[40 : 40 + n] = 80.0
    assert fall_time(t, tilt) == t[40]


def test_mtran_trials_record_the_tilt_and_are_analysed(tmp_path):
    from ussr.experiments import EXPERIMENTS, mtran_gait_table as mt, run_trial

    assert EXPERIMENTS["mtran-gait-table"] is mt
    full = mt.specs(**mt.FULL, seed=1)
    assert len(full) == 3 * (mt.FULL["trials"] + mt.RANDOM_TRIALS)
    assert {(s.alpha, s.epsilon, s.period, s.minutes) for s in full} == {(0.0333, 0.04, 1.5, 120.0)}
    (tmp_path / "trials").mkdir()
    paths = []
    for spec in mt.specs(trials=1, minutes=0.5, seed=2, quick=True):
        table = run_trial(spec)
        tilt = [a for a, m in zip(table.column("tilt").to_pylist(), table.column("module").to_pylist()) if m == -1]
        assert len(tilt) == 20 and all(0 <= a <= 180 for a in tilt)
        paths.append(tmp_path / "trials" / f"{spec.key}.parquet")
        pq.write_table(table, paths[-1])
    summary = mt.analyse(tmp_path, paths, 0.5, "test")
    assert all(summary[r]["accelerated"]["trials"] == 1 for r in mt.ROBOTS)
    assert "| mtran-walker | accelerated | 1 |" in (tmp_path / "report.md").read_text()
    assert (tmp_path / "figures" / "fig13_mtran.png").stat().st_size > 10_000


def test_scalability_counts_hips_that_drive_the_robot_its_way():
    from ussr.experiments import EXPERIMENTS, scalability as sc
    from ussr.learning.trial import HOME_STOP, LEFT_ROTATE as L, RIGHT_ROTATE as R

    assert EXPERIMENTS["scalability"] is sc
    full = sc.specs(**sc.FULL, seed=1)
    assert len(full) == 90 and {dict(s.robot_params)["legs"] for s in full} == set(range(4, 37, 4))
    assert full[0].key == "millipede-legs4-accelerated-s1"
    # four hips (two left, two right) and a spine module whose actions do not count
    labels = {
        0: "leg hip left pair0",
        1: "leg hip right pair0",
        2: "leg hip left pair1",
        3: "leg hip right pair1",
        4: "body spine pair0",
    }
    plan = {
        1: (L, R, L, R),
        2: (L, R, L, L),
        3: (R, L, R, L),
        4: (HOME_STOP, R, L, R),
        5: (R, R, R, R),
        6: (HOME_STOP,) * 4,
    }
    cols = {"iteration": [], "module": [], "labels": [], "q": []}
    for it, acts in plan.items():
        for m, a in enumerate(acts + (L,)):
            q = [0.0, 0.0, 0.0]
            q[a] = 1.0
            (
                cols["iteration"].append(it),
                cols["module"].append(m),
                cols["labels"].append(labels[m]),
                cols["q"].append(q),
            )
    share = sc.contributing(cols)
    assert share == {1: 1.0, 2: 0.75, 3: 1.0, 4: 0.75, 5: 0.5, 6: 0.0}  # 3: all backwards, also coherent
    assert sc.converge_and_diverge(share) == (7.0, 1)
    assert sc.converge_and_diverge({1: 0.5, 2: 0.8}) == (None, 0)
