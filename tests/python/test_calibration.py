# SPDX-License-Identifier: MIT
"""The calibration targets (calibration/targets/*.toml) as tests: each tested target's scenario must meet
it with the embedded parameters. The slow ones (the paper's gaits, with controller processes) are
marked slow: run them with ``pytest -m slow tests/python/test_calibration.py``. Also the target and
parameter files' checks, the report, the CLI and the fitting records."""

import json
import math
from pathlib import Path

import pytest

import ussr
from conftest import run_cli
from ussr.calibration import SCENARIOS, load_targets
from ussr.calibration.fit import OPEN, _set_record, _set_value
from ussr.calibration.report import run_targets, write_report

TARGETS = load_targets()
TESTED = [t for t in TARGETS if t.test]


def _param(t):
    marks = [pytest.mark.slow] if t.slow else []
    if t.known_failure:  # strict: the day the model meets it, the test says so
        marks.append(pytest.mark.xfail(reason=t.known_failure, strict=True))
    return pytest.param(t, id=f"{t.module}:{t.id}", marks=marks)


@pytest.mark.parametrize("target", [_param(t) for t in TESTED])
def test_target(target):
    m = SCENARIOS[target.scenario]()
    assert target.passes(m.value), (
        f"{target.module}:{target.id}: measured {m.value} {target.unit} ({m.note}), "
        f"target {target.expected}; source: {target.source}"
    )


def test_every_firm_and_reference_target_is_tested():
    # hardware (FIRM, FIRM*) and USSR (REF) sources are tests; only the paper's figure values are not
    assert {t.firmness for t in TARGETS if not t.test} <= {"PAPER"}
    assert len(TARGETS) >= 30 and {t.module for t in TARGETS} == {"atron", "mtran"}


def test_targets_catch_a_model_change():
    # a weaker motor breaks the lift targets, a lighter module the mass target: the tests can fail
    weak = ussr.Parameters()
    weak.set("atron.max_torque", 1.0)
    light = ussr.Parameters()
    light.set("atron.mass", 0.80)
    by_id = {(t.module, t.id): t for t in TARGETS}
    assert not by_id["atron", "double_lift"].passes(SCENARIOS["double_lift"](weak).value)
    assert not by_id["atron", "lift_capacity"].passes(SCENARIOS["lift_capacity"](weak).value)
    assert not by_id["atron", "mass"].passes(SCENARIOS["atron_mass"](light).value)


def test_parameters_from_python_reach_the_model():
    model = ussr.parse_description('<ussr><robot><module cell="0 0 0"/></robot></ussr>')
    assert model.params.get("atron.max_torque") == 3.0
    model.params.set("atron.mass", 1.0)
    assert ussr.World(model).total_mass() == pytest.approx(1.0)
    with pytest.raises(KeyError, match="unknown parameter"):
        model.params.get("atron.nope")
    with pytest.raises(ValueError, match="must be in"):
        model.params.set("atron.mass", -1)
    assert [p for p, _ in ussr.embedded_parameter_files()] == [
        "calibration/parameters/world.toml",
        "calibration/parameters/atron.toml",
        "calibration/parameters/mtran.toml",
    ]


def test_embedded_parameters_are_the_repository_files():
    # a stale build (files edited, not rebuilt) would calibrate something else than the files say
    root = Path(__file__).resolve().parents[2]
    for path, text in ussr.embedded_parameter_files():
        assert (root / path).read_text() == text, f"{path} changed since the build: reinstall (pip install .)"


def test_bad_parameter_file_names_file_and_line(tmp_path):
    bad = tmp_path / "p.toml"
    bad.write_text("[atron]\nmass = 0.85\nmax_torqe = 3\n")
    with pytest.raises(ussr.DescriptionError) as e:
        ussr.load_parameters(str(bad))
    assert e.value.line == 3 and "unknown key 'atron.max_torqe'" in str(e.value)


@pytest.mark.parametrize(
    "text, where, words",
    [
        ('[[target]]\nid = "x"\n', 2, "needs behaviour"),
        (
            '[[target]]\nid = "x"\nbehaviour = "b"\nscenario = "nope"\nunit = "s"\nsource = "s"\nfirmness = "REF"\n'
            "value = 1\ntolerance = 0.1\n",
            2,
            "unknown scenario 'nope'",
        ),
        (
            '[[target]]\nid = "x"\nbehaviour = "b"\nscenario = "step_90"\nunit = "s"\nsource = "s"\nfirmness = "SURE"\n'
            "value = 1\ntolerance = 0.1\n",
            2,
            "firmness must be one of",
        ),
        (
            '[[target]]\nid = "x"\nbehaviour = "b"\nscenario = "step_90"\nunit = "s"\nsource = "s"\nfirmness = "REF"\n'
            "value = 1\n",
            2,
            "numeric tolerance",
        ),
        (
            '[[target]]\nid = "x"\nbehaviour = "b"\nscenario = "step_90"\nunit = "s"\nsource = "s"\nfirmness = "REF"\n'
            "max = 1\nexpect = true\n",
            2,
            "exactly one of",
        ),
        ("[[target]\n", 1, "TOML"),
    ],
)
def test_bad_target_file_names_file_line_and_field(tmp_path, text, where, words):
    (tmp_path / "atron.toml").write_text(text)
    with pytest.raises(ussr.DescriptionError) as e:
        load_targets("atron", tmp_path)
    assert e.value.line == where and words in str(e.value)
    assert str(tmp_path / "atron.toml") in str(e.value)


def test_report_has_every_target_and_its_plots(tmp_path):
    chosen = [t for t in TARGETS if t.id in ("free_rotation_time", "double_lift_torque", "joint_limit", "mass")]
    results = run_targets(chosen)
    out = tmp_path / "r.md"
    write_report(results, out, "test")
    text = out.read_text()
    for t in chosen:
        assert f"`{t.id}`" in text
    pngs = sorted(p.name for p in (tmp_path / "r-figures").glob("*.png"))
    assert pngs == ["atron_double_lift_torque.png", "atron_free_rotation_time.png", "mtran_joint_limit.png"]
    assert "Machine:" in text and "Date:" in text and "Fitted parameters" in text


def test_cli_runs_one_family_and_reports(tmp_path):
    r = run_cli("calibrate", "--module", "mtran", "--report", str(tmp_path / "m.md"))
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout.strip().splitlines()[-1])
    assert summary["targets"] == len(load_targets("mtran")) and summary["failed"] == []
    assert "## M-TRAN III" in (tmp_path / "m.md").read_text()
    bad = run_cli("calibrate", "--fit", "colour")
    assert bad.returncode == 2 and "unknown open parameter 'colour'" in bad.stderr


def test_fit_records_the_chosen_value_in_the_file():
    text = "[atron]\nmass = 0.85   # kg\nmax_torque = 3.0  # N m\n[atron.variant.super]\nmax_torque = 500.0\n"
    new = _set_value(text, "atron.max_torque", 2.5)
    assert "max_torque = 2.5  # N m" in new and "max_torque = 500.0" in new
    rec = {"name": "max_torque", "key": "atron.max_torque", "chosen": 2.5, "before": 3.0, "residual": 0.0}
    once = _set_record(new, rec)
    assert _set_record(once, dict(rec, chosen=2.6)).count("[fit.max_torque]") == 1
    assert ussr.parse_parameters(once).get("atron.max_torque") == 2.5
    world = '[[material]]\nname = "concrete"\nfriction = 1.0\nbounce = 0.01\n'
    assert "friction = 0.8" in _set_value(world, "material.concrete.friction", 0.8)


def test_every_open_parameter_was_fitted_and_its_record_is_consistent():
    from ussr.calibration.report import fit_records

    records = {r["name"]: r for r in fit_records()}
    assert set(records) == set(OPEN)
    params = ussr.Parameters()
    for name, rec in records.items():
        assert rec["key"] == OPEN[name].key
        assert params.get(rec["key"]) == pytest.approx(rec["chosen"]), f"{name}: the file's value is not the fit's"
        assert rec["residual"] == 0 or rec.get("note"), f"{name}: a fit that misses its targets must say why"
        assert rec["range"][0] <= rec["chosen"] <= rec["range"][1]
        assert math.isfinite(rec["residual"])
