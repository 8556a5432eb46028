# SPDX-License-Identifier: MIT
"""`ussr reproduce`: sections run into one tree with an index, resumable, bad sections refused."""

import json

import pytest

from conftest import run_cli
from ussr.experiments import reproduce as rep
from ussr.experiments import two_wheeler


def test_sections_run_into_one_tree_with_an_index_and_resume(tmp_path, monkeypatch):
    # the two-wheeler's quick experiment stands in for a section (the real ones take minutes)
    monkeypatch.setattr(rep, "sections", lambda: [("6.0", "two-wheeler", "stand-in"), ("6.9", None, "not there yet")])
    rows = rep.reproduce(tmp_path, quick=True, workers=1, progress=False)
    assert rows[0]["trials"] == rows[0]["planned"] == 6
    assert rows[0]["simulated_hours"] == pytest.approx(6 * two_wheeler.QUICK["minutes"] / 60)
    index = (tmp_path / "index.md").read_text()
    assert "| 6.0 stand-in | `two-wheeler` | 6 of 6 |" in index and "| 6.9 not there yet | not implemented yet" in index
    assert "[report](two-wheeler/report.md)" in index and (tmp_path / "two-wheeler" / "report.md").exists()
    page = (tmp_path / "index.html").read_text()
    assert "<h2>6.0 stand-in</h2>" in page and '<a href="two-wheeler/report.md">' in page
    # a rerun finds every trial on disk: nothing is simulated again, the summary is the same
    before = sorted(p.stat().st_mtime_ns for p in (tmp_path / "two-wheeler" / "trials").glob("*.parquet"))
    again = rep.reproduce(tmp_path, quick=True, only=["6.0"], workers=1, progress=False)
    after = sorted(p.stat().st_mtime_ns for p in (tmp_path / "two-wheeler" / "trials").glob("*.parquet"))
    assert before == after and again[0]["summary"] == rows[0]["summary"]
    # the page shows a section's figures (the two-wheeler's report has none: one is put there)
    (tmp_path / "two-wheeler" / "figures").mkdir()
    (tmp_path / "two-wheeler" / "figures" / "fig.png").write_bytes(b"\x89PNG")
    rep.reproduce(tmp_path, quick=True, only=["6.0"], workers=1, progress=False)
    assert '<img src="two-wheeler/figures/fig.png"' in (tmp_path / "index.html").read_text()
    assert json.loads((tmp_path / "index.json").read_text())["two-wheeler"]["trials"] == 6


def test_every_section_of_the_paper_has_its_experiment():
    assert [(s, n) for s, n, _ in rep.sections()] == [
        ("6.1", "quadruped"),
        ("6.2", "morphology"),
        ("6.3", "physical"),
        ("6.4", "gait-table"),
        ("6.5", "mtran-gait-table"),
        ("6.6", "reconfiguration"),
        ("6.7", "module-loss"),
        ("6.8", "scalability"),
        ("6.8", "signal-to-noise"),
    ]


def test_an_unknown_section_is_a_clear_error(tmp_path):
    r = run_cli("reproduce", "--only", "6.1,7.2", "--out", str(tmp_path))
    assert r.returncode == 2 and "unknown section '7.2'" in r.stderr
    assert not (tmp_path / "quadruped").exists()


def test_summaries_print_as_valid_json_with_null_for_nan():
    import math

    import numpy as np

    from ussr.learning.report import json_safe

    x = {"p": float("nan"), "v": [1.0, math.inf, np.float64("nan"), np.float64(2.5)], "n": ("a", None, 3)}
    text = json.dumps(json_safe(x), allow_nan=False)
    assert json.loads(text) == {"p": None, "v": [1.0, None, None, 2.5], "n": ["a", None, 3]}


def test_the_quick_61_prints_valid_json_and_shows_the_acceleration(tmp_path):
    """2 trials of 5 minutes per strategy: too short to converge, so P is null with its reason, and the
    velocity of the second half shows what acceleration does (accelerated leaves the HomeStop phase first)."""
    r = run_cli("experiment", "quadruped", "--quick", "--workers", "2", "--no-progress", "--out", str(tmp_path / "q"))
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout.splitlines()[-1])["summary"]  # json.loads refuses a bare NaN
    assert summary["p"] is None and "needs two converged trials" in summary["p_note"]
    v = summary["velocity_second_half"]
    assert v["accelerated"] > v["normal"], v
    assert "velocity, minutes 2.5-5 [cm/s]" in (tmp_path / "q" / "report.md").read_text()
