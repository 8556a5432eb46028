# SPDX-License-Identifier: MIT
"""Sweeps on Dask: the spec format and its errors, a sweep on a local cluster of two workers,
identical results with one and two workers, a worker killed during a sweep, a failing trial, and
resuming an interrupted sweep."""

import json
import os
import signal
import subprocess
import sys
import time

import pyarrow.parquet as pq
import pytest

from conftest import run_cli, sigint_default
from ussr import sweeps
from ussr.learning.store import sha256_file
from ussr.experiments import TrialSpec

SPEC = """
experiment = "tw-sweep"
trials = 2
seed = 5
robot = "two-wheeler"
minutes = 0.25      # 15 s: 10 iterations of 1.5 s
T = 1.5
alpha = 0.1

[grid]
strategy = ["accelerated", "random"]
epsilon = [0.2]
"""


def test_spec_combines_the_grid_and_names_each_trial():
    sweep = sweeps.parse_sweep(SPEC + 'mode = ["action", "table"]\n', "s.toml")
    specs = sweep.trial_specs()
    assert len(specs) == 2 * 2 * 2
    assert len({s.key for s in specs}) == len(specs)
    assert {s.seed for s in specs} == {5, 6}
    assert all(s.period == 1.5 and s.minutes == 0.25 and s.experiment == "tw-sweep" for s in specs)
    # seed-major: the first grid's worth of trials all have the first seed
    assert [s.seed for s in specs[:4]] == [5] * 4
    assert specs[0].key == "two-wheeler-accelerated-s5-epsilon0.2-modeaction"
    both = sweeps.parse_sweep(SPEC + 'explore = ["any", "other"]\n', "s.toml").trial_specs()
    assert [s.explore for s in both[:2]] == ["any", "other"] and both[1].key.endswith("-exploreother")


def test_the_documented_example_spec_loads():
    from conftest import DATA

    sweep = sweeps.load_sweep(DATA.parents[1] / "docs" / "examples" / "alpha.toml")
    assert len(sweep.trial_specs()) == 5 * 4 and sweep.grid == {"alpha": (0.05, 0.1, 0.2, 0.4)}


@pytest.mark.parametrize(
    "text, message",
    [
        ('experiment = "x"\nrobot = "two-wheeler"\nalpah = 0.1\n', "unknown parameter 'alpah'"),
        ('experiment = "x"\nrobot = "two-wheeler"\n[grid]\nalpha = [0.1, 2.0]\n', "[grid] alpha[1] must be <= 1"),
        ('experiment = "x"\nrobot = "two-wheeler"\n[grid]\nalpha = 0.1\n', "[grid] alpha must be a non-empty list"),
        ('experiment = "x"\nrobot = "two-wheeler"\nalpha = 0.1\n[grid]\nalpha = [0.2]\n', "both at the top level"),
        ('experiment = "x"\nrobot = "two-wheeler"\nstrategy = "greedy"\n', "strategy must be one of"),
        ('experiment = "x"\nrobot = "two-wheeler"\nexplore = "others"\n', "explore must be one of any, other"),
        ('experiment = "x"\nrobot = "two-wheeler"\ntrials = 0\n', "'trials' must be an integer >= 1"),
        ('experiment = "x"\nrobot = "two-wheeler"\nminutes = "long"\n', "minutes must be a number"),
        ('experiment = "a b"\nrobot = "two-wheeler"\n', "'experiment' must be a name"),
        ('experiment = "x"\n', "no robot"),
        ('experiment = "x"\nrobot = "no-such-robot"\n', "no-such-robot"),
        ('experiment = "x"\nrobot = [\n', "not valid TOML"),
    ],
)
def test_bad_specs_are_clear_errors(text, message):
    with pytest.raises(Exception) as e:
        sweeps.parse_sweep(text, "bad.toml")
    assert message in str(e.value) and "bad.toml" in str(e.value)


def test_cli_reports_a_bad_spec_and_a_missing_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('experiment = "x"\nrobot = "two-wheeler"\n\n[grid]\nalpha = 0.1 0.2\n')
    r = run_cli("sweep", str(bad))
    assert r.returncode == 2 and "bad.toml: not valid TOML" in r.stderr and "line" in r.stderr
    r = run_cli("sweep", str(tmp_path / "none.toml"))
    assert r.returncode == 2 and "cannot read the sweep spec" in r.stderr


def _tables(out):
    return {p.name: pq.read_table(p) for p in sorted((out / "trials").glob("*.parquet"))}


@pytest.fixture(scope="module")
def two_worker_sweep(tmp_path_factory):
    d = tmp_path_factory.mktemp("sweep")
    (d / "spec.toml").write_text(SPEC)
    r = run_cli("sweep", str(d / "spec.toml"), "--workers", "2", "--out", str(d / "out"), "--no-progress")
    return d, r


def test_a_sweep_on_two_local_workers_writes_every_trial(two_worker_sweep):
    d, r = two_worker_sweep
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout) == {"sweep": "tw-sweep", "out": str(d / "out"), "trials": 4, "done": 4, "failed": 0}
    tables = _tables(d / "out")
    assert sorted(tables) == sorted(
        f"two-wheeler-{s}-s{k}-epsilon0.2.parquet" for s in ("accelerated", "random") for k in (5, 6)
    )
    for t in tables.values():
        modules = t.column("module").to_pylist()
        assert modules.count(-1) == 10  # one reward row per 1.5 s iteration
        assert modules.count(0) == modules.count(1) >= 9
    manifest = json.loads((d / "out" / "manifest.json").read_text())
    assert manifest["sweep"]["experiment"] == "tw-sweep" and manifest["failed"] == []
    assert {t["status"] for t in manifest["trials"]} == {"done"}
    assert {"ussr", "dask", "distributed"} <= set(manifest["versions"])
    assert "| accelerated | 0.2 | 2 |" in (d / "out" / "report.md").read_text()


def test_one_worker_gives_the_same_results_as_two(two_worker_sweep, tmp_path):
    d, _ = two_worker_sweep
    specs = sweeps.parse_sweep(SPEC).trial_specs()
    paths, failed = sweeps.run(specs, tmp_path, workers=1, progress=False)
    assert not failed and len(paths) == 4
    one, two = _tables(tmp_path), _tables(d / "out")
    assert one.keys() == two.keys()
    for name in one:
        assert one[name].equals(two[name]), name


def test_a_rerun_with_other_settings_in_the_same_directory_is_refused(two_worker_sweep):
    d, _ = two_worker_sweep
    (d / "other.toml").write_text(SPEC.replace("minutes = 0.25", "minutes = 0.5"))
    r = run_cli("sweep", str(d / "other.toml"), "--out", str(d / "out"), "--no-progress")
    assert r.returncode == 2 and "was made with minutes = 0.25, this run asks for 0.5" in r.stderr


def test_a_killed_worker_loses_no_finished_trial_and_its_trial_runs_again(tmp_path, capsys):
    specs = [
        TrialSpec("kill", "two-wheeler", strategy="accelerated", seed=s, minutes=1.0, period=1.5) for s in range(4)
    ]
    store = sweeps.ResultStore(tmp_path)
    killed = []
    with sweeps.Backend(workers=2) as backend:

        def kill_a_busy_worker(spec, path):
            if killed:
                return
            busy = [w for w, keys in backend.client.processing().items() if keys]
            pid = backend.client.run(os.getpid, workers=busy[:1])[busy[0]]
            os.kill(pid, signal.SIGKILL)
            killed.append((spec.key, path.stat().st_mtime_ns))

        failed = sweeps.backend.run_specs(backend, specs, store, progress=False, on_done=kill_a_busy_worker)
    assert killed and not failed
    assert "a worker died during trial" in capsys.readouterr().err
    assert sorted(p.name for p in (tmp_path / "trials").glob("*")) == sorted(f"{s.key}.parquet" for s in specs)
    key, mtime = killed[0]
    assert (tmp_path / "trials" / f"{key}.parquet").stat().st_mtime_ns == mtime  # written once
    for s in specs:
        assert pq.read_table(store.path(s)).num_rows > 0


def test_a_failing_trial_is_recorded_and_the_sweep_goes_on(tmp_path):
    good = TrialSpec("fail", "two-wheeler", seed=1, minutes=0.1, period=1.5)
    bad = TrialSpec("fail", str(tmp_path / "missing.xml"), seed=1, minutes=0.1, period=1.5)
    paths, failed = sweeps.run([bad, good], tmp_path / "out", workers=1, retries=0, progress=False)
    assert [p.name for p in paths] == [f"{good.key}.parquet"]
    assert list(failed) == [bad.key] and "missing.xml" in failed[bad.key]
    manifest = json.loads((tmp_path / "out" / "manifest.json").read_text())
    status = {t["key"]: t["status"] for t in manifest["trials"]}
    assert status == {good.key: "done", bad.key: "failed"}


def test_an_interrupted_sweep_resumes_with_only_what_is_missing(tmp_path):
    spec = tmp_path / "spec.toml"
    spec.write_text(SPEC.replace("minutes = 0.25", "minutes = 0.4"))
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "ussr.cli", "sweep", str(spec), "--workers", "1", "--out", str(out), "--no-progress"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=sigint_default)
    deadline = time.monotonic() + 120
    while not list((out / "trials").glob("*.parquet")) and time.monotonic() < deadline:
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    first = {p.name: p.stat().st_mtime_ns for p in (out / "trials").glob("*.parquet")}
    assert 1 <= len(first) < 4
    assert not list((out / "trials").glob("*.tmp"))
    manifest = json.loads((out / "manifest.json").read_text())
    assert sum(t["status"] == "done" for t in manifest["trials"]) == len(first)
    for name in first:
        pq.read_table(out / "trials" / name)  # finished results are readable
    r = run_cli("sweep", str(spec), "--workers", "2", "--out", str(out), "--no-progress")
    assert r.returncode == 0, r.stderr
    after = {p.name: p.stat().st_mtime_ns for p in (out / "trials").glob("*.parquet")}
    assert len(after) == 4 and all(after[n] == m for n, m in first.items())


def test_trials_can_be_recorded_for_the_viewer(tmp_path):
    from ussr.recording import load_recording

    spec = TrialSpec("rec", "two-wheeler", seed=1, minutes=0.1, period=1.5)
    paths, failed = sweeps.run([spec], tmp_path, workers=1, progress=False, record=True)
    assert not failed and len(paths) == 1
    rec = load_recording(tmp_path / "recordings" / f"{spec.key}.rec")
    assert rec.frames == 6 * 25 + 1  # 6 simulated seconds at 25 frames per second, both ends


def _tiny(seeds=(1, 2)):
    return [TrialSpec("sum", "two-wheeler", seed=s, minutes=0.1, period=1.5) for s in seeds]


def test_a_damaged_or_unchecked_trial_file_is_moved_aside_and_run_again(tmp_path, capsys):
    from test_results import _silently_corrupt

    specs = _tiny((1, 2, 3))
    paths, _ = sweeps.run(specs, tmp_path, workers=1, progress=False)
    good = {p.name: pq.read_table(p) for p in paths}
    _silently_corrupt(paths[0])  # reads, with other values
    paths[1].unlink()  # missing
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    del manifest["checksums"][f"trials/{paths[2].name}"]  # there, but not on record
    (tmp_path / "manifest.json").write_text(json.dumps(manifest))
    capsys.readouterr()
    again, failed = sweeps.run(specs, tmp_path, workers=1, progress=False)
    err = capsys.readouterr().err
    assert not failed and again == paths
    assert (
        f"trial file {paths[0]}: its SHA-256 differs" in err
        and f"moved to {tmp_path / 'corrupt' / paths[0].name}" in err
    )
    assert f"trial file {paths[2]}: no checksum for it in the manifest" in err
    assert sorted(p.name for p in (tmp_path / "corrupt").iterdir()) == [paths[0].name, paths[2].name]
    for p in paths:  # rerun: the same tables as the first time (a trial depends only on its spec)
        assert pq.read_table(p).equals(good[p.name]), p.name
    sums = json.loads((tmp_path / "manifest.json").read_text())["checksums"]
    assert sums == {f"trials/{p.name}": sha256_file(p) for p in paths}


def test_a_directory_from_before_checksums_is_adopted_with_a_warning(tmp_path, capsys):
    specs = _tiny((1,))
    paths, _ = sweeps.run(specs, tmp_path, workers=1, progress=False)
    mtime = paths[0].stat().st_mtime_ns
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    del manifest["checksums"]
    (tmp_path / "manifest.json").write_text(json.dumps(manifest))
    capsys.readouterr()
    assert sweeps.run(specs, tmp_path, workers=1, progress=False)[0] == paths  # done: nothing runs
    assert "1 trial files in" in capsys.readouterr().err and paths[0].stat().st_mtime_ns == mtime
    assert json.loads((tmp_path / "manifest.json").read_text())["checksums"] == {
        f"trials/{paths[0].name}": sha256_file(paths[0])
    }


GRID = """
experiment = "grid"
trials = 1
seed = 1
robot = "two-wheeler"
minutes = 0.1
T = 1.5

[grid]
alpha = [0.1, 0.2]
"""


def test_a_changed_grid_is_refused_and_replace_moves_the_old_trials_aside(tmp_path):
    import ussr.results

    out = tmp_path / "out"
    old = sweeps.parse_sweep(GRID)
    sweeps.run(old.trial_specs(), out, workers=1, progress=False, sweep=old.as_dict())
    first = {p.name: p.stat().st_mtime_ns for p in (out / "trials").glob("*.parquet")}
    (tmp_path / "new.toml").write_text(GRID.replace("[0.1, 0.2]", "[0.1, 0.3]"))
    r = run_cli("sweep", str(tmp_path / "new.toml"), "--out", str(out), "--no-progress")
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    assert "1 trials of other settings that would mix with this run's: grid alpha [0.1, 0.2] -> [0.1, 0.3]" in r.stderr
    assert "two-wheeler-accelerated-s1-alpha0.2.parquet: not a trial of this run (alpha = 0.2" in r.stderr
    assert "Use another --out directory, or --replace" in r.stderr
    assert {p.name: p.stat().st_mtime_ns for p in (out / "trials").glob("*.parquet")} == first  # untouched
    new = sweeps.parse_sweep(GRID.replace("[0.1, 0.2]", "[0.1, 0.3]"))
    paths, _ = sweeps.run(new.trial_specs(), out, workers=1, progress=False, sweep=new.as_dict(), replace=True)
    assert sorted(p.name for p in (out / "trials").glob("*.parquet")) == sorted(p.name for p in paths)
    kept = "two-wheeler-accelerated-s1-alpha0.1.parquet"
    assert (out / "trials" / kept).stat().st_mtime_ns == first[kept]  # a trial of both grids is kept
    aside = list(out.glob("replaced-*/trials/*.parquet"))
    assert [p.name for p in aside] == ["two-wheeler-accelerated-s1-alpha0.2.parquet"]
    assert json.loads((aside[0].parents[1] / "manifest.json").read_text())["sweep"]["grid"] == {"alpha": [0.1, 0.2]}
    assert set(ussr.results.load(out).column("alpha").to_pylist()) == {0.1, 0.3}  # never mixed


def test_an_experiment_rerun_with_other_settings_is_refused(tmp_path):
    out = str(tmp_path / "exp")
    args = (
        "experiment",
        "two-wheeler",
        "--trials",
        "1",
        "--minutes",
        "0.25",
        "--workers",
        "1",
        "--out",
        out,
        "--no-progress",
    )
    r = run_cli(*args)
    assert r.returncode == 0, r.stderr
    r = run_cli(*args, "--seed", "7")  # other seeds: the old trials would stay beside the new ones
    assert r.returncode == 2 and "trials of other settings" in r.stderr and "(seed = 1" in r.stderr, r.stderr
    r = run_cli(*args[:5], "0.3", *args[6:])  # the same keys, made with another minutes
    assert r.returncode == 2 and "was made with minutes = 0.25, this run asks for 0.3" in r.stderr, r.stderr
