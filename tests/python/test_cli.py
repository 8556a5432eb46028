# SPDX-License-Identifier: MIT
"""The command line: summaries, JSON, bundled robots, and one-line errors for bad input."""

import json

import pytest

from conftest import DATA, run_cli

GOOD = '<ussr>\n<robot>\n<module name="a" cell="0 0 0"/>\n</robot>\n</ussr>\n'


def test_run_json_has_the_documented_fields():
    r = run_cli("run", "quadruped.xml", "--duration", "2", "--seed", "4", "--json")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    for key in ("modules", "sim_time", "wall_time", "realtime_factor", "center_of_mass", "displacement"):
        assert key in s
    assert s["modules"] == 8
    assert s["sim_time"] == pytest.approx(2.0)
    assert s["seed"] == 4
    assert len(s["center_of_mass"]["start"]) == 3 and len(s["center_of_mass"]["end"]) == 3
    assert s["displacement"] >= 0


def test_quadruped_moves_with_its_builtin_behaviour():
    s = json.loads(run_cli("run", "quadruped", "--duration", "20", "--json").stdout)
    assert s["displacement"] > 0.03


def test_profile_splits_the_wall_time_by_stage():
    r = run_cli("run", "quadruped", "--duration", "2", "--profile", "--json")
    assert r.returncode == 0, r.stderr
    p = json.loads(r.stdout)["profile"]
    stages = ("collision", "solver", "core", "comm", "controllers", "recording", "logging", "python")
    assert all(p[k] >= 0 for k in stages)
    # the stages are measured inside run(), so together they make up its wall time (python is the rest)
    assert sum(p[k] for k in stages) == pytest.approx(p["wall"], rel=1e-6, abs=1e-6)
    assert p["solver"] > 0 and p["collision"] > 0 and p["turns"] >= 8 and p["steps"] > 0
    human = run_cli("run", "quadruped", "--duration", "1", "--profile", "--quiet")
    assert "wall time by stage" in human.stdout and "controllers" in human.stdout


def test_the_readme_recording_demo_records_a_robot_that_walks(tmp_path):
    r = run_cli("run", "walker", "--record", str(tmp_path / "run.rec"), "--json", "--quiet")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["controllers"] == 4 and not s["controller_faults"] and s["displacement"] > 0.5  # about 1.2 m in 20 s
    assert (tmp_path / "run.rec").stat().st_size > 0


def test_human_summary(tmp_path):
    (tmp_path / "one.xml").write_text(GOOD)
    r = run_cli("run", "one.xml", "--duration", "1", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "1 modules" in r.stdout and "real time" in r.stdout


def test_local_file_wins_over_bundled_robot(tmp_path):
    (tmp_path / "quadruped.xml").write_text(GOOD)
    s = json.loads(run_cli("run", "quadruped.xml", "--duration", "0.1", "--json", cwd=tmp_path).stdout)
    assert s["modules"] == 1


def test_robots_lists_the_bundled_robots():
    r = run_cli("robots")
    assert r.returncode == 0
    lines = r.stdout.splitlines()
    assert lines[0].split() == ["robot", "modules", "family", "controllers", "file"]
    rows = {line.split()[0]: line for line in lines[1:]}
    assert {"quadruped", "two-wheeler", "snake", "mtran-walker", "millipede"} <= set(rows)
    assert "M-TRAN" in rows["mtran-walker"] and "ATRON" in rows["quadruped"]
    assert "8 of 8" in rows["quadruped"] and "4 of 12" in rows["walker"] and "none" in rows["crawler"]
    # columns line up: every row's family starts where the header's does
    col = lines[0].index("family")
    assert all(
        line[col:].split()[0] in ("ATRON", "M-TRAN", "ATRON/M-TRAN")
        for line in lines[1:]
        if not line.startswith("millipede")
    )


def test_a_negative_view_angle_is_a_value_not_an_option(tmp_path):
    from ussr.cli import _join_negative_values

    assert _join_negative_values(["render", "f.rec", "--view", "-60,25,1.5", "--png", "a.png"], ("--view",)) == [
        "render",
        "f.rec",
        "--view=-60,25,1.5",
        "--png",
        "a.png",
    ]
    r = run_cli("render", str(tmp_path / "none.rec"), "--view", "-60,25,1.5", "--png", str(tmp_path / "a.png"))
    assert "expected one argument" not in r.stderr and "none.rec" in r.stderr


def test_an_unknown_parameter_is_a_key_error():
    import ussr

    params = ussr.load("quadruped").params
    with pytest.raises(KeyError, match="unknown parameter 'atron.nosuch'"):
        params.get("atron.nosuch")
    with pytest.raises(KeyError, match="unknown parameter 'nosuch'"):
        params.set("nosuch", 1.0)


def test_legacy_files_run():
    for f in ("legacy_snake.xml", "legacy_simulation.xml"):
        r = run_cli("run", str(DATA / f), "--duration", "0.5", "--json")
        assert r.returncode == 0, r.stderr
        assert json.loads(r.stdout)["modules"] == 2


BAD = {
    "not_xml": ("<ussr><robot>", 1, "not well-formed"),
    "wrong_root": ("<robots/>", 1, "unknown root element"),
    "unknown_element": ('<ussr>\n<robot>\n<modul cell="0 0 0"/>\n</robot>\n</ussr>', 3, "unknown element"),
    "unknown_attribute": (
        '<ussr>\n<robot>\n<module cell="0 0 0" size="2"/>\n</robot>\n</ussr>',
        3,
        "unknown attribute",
    ),
    "unknown_type": ('<ussr>\n<robot>\n<module type="Odin" cell="0 0 0"/>\n</robot>\n</ussr>', 3, "known types"),
    "bad_number": (
        '<ussr>\n<world\n dt="fast"/>\n<robot><module cell="0 0 0"/></robot></ussr>',
        2,
        "expected a number",
    ),
    "overlap": (
        '<ussr>\n<robot>\n<module name="a" cell="0 0 0"/>\n<module name="b" position="0.01 0 0.056"/>\n'
        "</robot>\n</ussr>",
        4,
        "overlaps",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_input_gives_one_line_with_file_and_line(tmp_path, case):
    text, line, words = BAD[case]
    (tmp_path / "bad.xml").write_text(text)
    r = run_cli("run", "bad.xml", cwd=tmp_path)
    assert r.returncode == 2
    assert r.stdout == ""
    err = r.stderr.strip()
    assert len(err.splitlines()) == 1, err
    assert "Traceback" not in err
    assert f"bad.xml:{line}:" in err and words in err


def test_missing_file(tmp_path):
    r = run_cli("run", "nothing_here.xml", cwd=tmp_path)
    assert r.returncode == 2
    assert "nothing_here.xml" in r.stderr and "no such file" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


def test_bad_duration(tmp_path):
    r = run_cli("run", "snake", "--duration", "-1")
    assert r.returncode == 2 and "duration" in r.stderr
