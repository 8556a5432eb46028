# SPDX-License-Identifier: MIT
"""Recordings: what a run writes, that reading it back gives the same state, and clear errors for bad files."""

import io
import json
import zipfile

import numpy as np
import pytest

import ussr
from conftest import run_cli
from ussr.learning.trial import TrialSpec, run_trial
from ussr.recording import Recorder, RecordingError, load_recording


def test_round_trip_gives_the_state_of_the_run(tmp_path):
    path = tmp_path / "q.rec"
    with ussr.Simulation("quadruped", seed=1, record=path) as sim:  # with its 8 controller processes
        sim.run(2.0)
        end_pos, end_quat = sim.part_positions.copy(), sim.part_quaternions.copy()
        end_joints, names = sim.joint_angles.copy(), [m.name for m in sim.modules]
        assert not path.exists()  # written when the simulation closes
    rec = load_recording(path)
    assert rec.frames == 51 and rec.fps == 25.0
    assert np.allclose(rec.time, np.arange(51) * 0.04)
    assert [m["name"] for m in rec.modules] == names
    assert rec.header["description"]["source"].endswith("quadruped.xml")
    assert "<ussr" in rec.header["description"]["text"]
    assert all(m["kind"] == "atron" and len(m["parts"]) == 2 and len(m["connectors"]) == 8 for m in rec.modules)
    assert np.allclose(rec.part_pos[-1], end_pos, atol=1e-6)
    assert np.allclose(rec.part_quat[-1], end_quat, atol=1e-4)
    assert np.allclose(rec.joint_angle[-1], end_joints, atol=1e-6)
    assert not np.allclose(rec.joint_angle[0], rec.joint_angle[-1])  # the legs turned
    assert np.allclose(np.linalg.norm(rec.part_quat, axis=2), 1.0, atol=1e-4)
    assert len(rec.events["initial_connections"]) == 8 and rec.events["connections"] == []
    # numpy opens the file as it is
    with np.load(path) as z:
        assert z["part_pos"].shape == (51, 16, 3) and z["part_quat"].dtype == np.int16
        assert json.loads(z["header.json"])["format"] == "ussr-recording"


def test_recording_does_not_change_the_run(tmp_path):
    hashes = []
    for record in (None, tmp_path / "run.rec"):
        with ussr.Simulation("two-wheeler", seed=5, record=record) as sim:
            sim.run(3.0)
            hashes.append(sim.state_hash())
    assert hashes[0] == hashes[1]


def test_a_recorder_needs_a_world_and_a_scheduler_not_a_simulation(tmp_path):
    world = ussr.World(ussr.load("snake"), 1)
    scheduled = []  # a scheduler driven by hand: [period, fn, next time]

    def every(period, fn):
        entry = [period, fn, world.time + period]
        scheduled.append(entry)
        return lambda: scheduled.remove(entry)

    rec = Recorder(world, None, every, tmp_path / "w.rec")
    while world.time < 12.0 - 1e-9:
        world.step(100)
        for entry in list(scheduled):
            if entry[2] <= world.time + 1e-9:
                entry[2] += entry[0]
                entry[1]()
    rec.close()
    assert scheduled == []  # close() cancelled its calls
    # the same file as a Simulation's, which schedules with every()
    with ussr.Simulation("snake", seed=1, controllers=False, record=tmp_path / "s.rec") as sim:
        sim.run(12.0)
    a, b = load_recording(tmp_path / "w.rec"), load_recording(tmp_path / "s.rec")
    assert a.header == b.header and a.events == b.events and a.frames == 301
    for name in ("time", "part_pos", "part_quat", "joint_angle", "message_time", "messages"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name


def test_frame_rate_is_whole_physics_steps(tmp_path):
    with ussr.Simulation("snake", controllers=False, record=tmp_path / "a.rec", record_fps=10) as sim:
        sim.run(1.0)
    assert np.allclose(load_recording(tmp_path / "a.rec").time, np.arange(11) * 0.1)
    with ussr.Simulation("snake", controllers=False, record=tmp_path / "b.rec", record_fps=30) as sim:
        sim.run(0.07)
    rec = load_recording(tmp_path / "b.rec")
    assert rec.fps == pytest.approx(1 / 0.03)  # 3 steps of 10 ms
    assert np.allclose(rec.time, [0.0, 0.03, 0.06])
    with ussr.Simulation("snake", controllers=False) as sim:
        with pytest.raises(ValueError, match="fps must be in"):
            sim.record(tmp_path / "c.rec", fps=1000)


def test_recording_started_later_and_partial_runs_are_kept(tmp_path):
    path = tmp_path / "late.rec"
    with pytest.raises(RuntimeError, match="stop here"):
        with ussr.Simulation("snake", controllers=False) as sim:
            sim.run(1.0)
            rec = sim.record(path)
            with pytest.raises(ValueError, match="already recording"):
                sim.record(tmp_path / "other.rec")
            with pytest.raises(ValueError, match="close the recording first"):
                sim.reset()
            sim.run(0.48)
            assert rec.frames == 0  # moved to disk every 5 simulated seconds
            raise RuntimeError("stop here")
    rec = load_recording(path)
    assert rec.time[0] == pytest.approx(1.0) and rec.time[-1] == pytest.approx(1.48) and rec.frames == 13
    assert not list(tmp_path.glob(".late.rec.*")) and not list(tmp_path.glob("*.partial"))  # no leftovers


def test_connection_changes_are_recorded(tmp_path):
    path = tmp_path / "loss.rec"
    with ussr.Simulation("quadruped-limb-loss", controllers=False, record=path) as sim:
        leg, hip = sim.world.module_index("leg_fl"), sim.world.module_index("hip_front")
        assert sim.world.disconnect(leg, 4)
        sim.run(2.5)
    rec = load_recording(path)
    assert rec.events["connections"] == [[pytest.approx(2.0, abs=0.041), "disconnect", leg, 4, hip, 7]]
    assert (leg, 4, hip, 7) in rec.connections_at(1.9)
    assert (leg, 4, hip, 7) not in rec.connections_at(2.1)


def test_trial_records_learning_rewards_and_messages(tmp_path):
    path = tmp_path / "trial.rec"
    spec = TrialSpec(experiment="t", robot="two-wheeler", seed=2, minutes=0.25, period=7.0, reward="ir")
    table = run_trial(spec, record=str(path))
    rec = load_recording(path)
    assert rec.frames == 15 * 25 + 1
    rewards = rec.events["rewards"]
    assert [r[1] for r in rewards] == [1, 2] and [r[0] for r in rewards] == pytest.approx([7.0, 14.0])
    rows = table.to_pydict()  # the supervisor's reward trace is the rows of module -1
    assert [r[2] for r in rewards] == [r for m, r in zip(rows["module"], rows["reward"]) if m == -1]
    learning = rec.events["learning"]
    assert {e[1] for e in learning} == {0, 1, 2}  # every module logged its iterations
    assert all(e[4] in (0, 1, 2) for e in learning)
    assert len(rec.events["logs"]) >= len(learning)
    # in IR mode the modules pass the reward on as beacons: packets sent, counted every second
    assert rec.message_time == pytest.approx(np.arange(16))
    sent = rec.messages[:, :, 0].sum(axis=1)
    assert sent[0] == 0 and sent[-1] > 0 and np.all(np.diff(sent) >= 0)
    assert sent[8] > sent[7]  # the beacons after the reward of t = 7 s show within a second


def test_ussr_run_records_and_says_so(tmp_path):
    r = run_cli("run", "two-wheeler", "--duration", "1", "--quiet", "--record", "tw.rec", "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["recording"] == "tw.rec"
    assert load_recording(tmp_path / "tw.rec").frames == 26


def test_bad_record_paths_are_clear_errors(tmp_path):
    r = run_cli("run", "snake", "--duration", "0.1", "--record", str(tmp_path / "no" / "such" / "x.rec"))
    assert r.returncode == 2 and "does not exist" in r.stderr and "Traceback" not in r.stderr
    r = run_cli("run", "snake", "--duration", "0.1", "--record", str(tmp_path))
    assert r.returncode == 2 and "is a directory" in r.stderr


def _good(tmp_path):
    path = tmp_path / "good.rec"
    with ussr.Simulation("snake", controllers=False, record=path) as sim:
        sim.run(0.2)
    return path


def _rewrite(src, dst, change):
    """Copy a recording, passing each member's bytes through change(name, data) (None drops it)."""
    with zipfile.ZipFile(src) as a, zipfile.ZipFile(dst, "w") as b:
        for name in a.namelist():
            data = change(name, a.read(name))
            if data is not None:
                b.writestr(name, data)
    return dst


def test_bad_recording_files_are_clear_errors(tmp_path):
    good = _good(tmp_path)
    (tmp_path / "text.rec").write_text("hello")
    cases = {
        tmp_path / "missing.rec": "no such recording file",
        tmp_path / "text.rec": "not a ZIP archive",
        _rewrite(good, tmp_path / "nohead.rec", lambda n, d: None if n == "header.json" else d): "no header.json",
        _rewrite(
            good, tmp_path / "json.rec", lambda n, d: b"{oops" if n == "events.json" else d
        ): "events.json: not valid JSON",
        _rewrite(
            good,
            tmp_path / "ver.rec",
            lambda n, d: d.replace(b'"version": 1', b'"version": 9') if n == "header.json" else d,
        ): "version 9 is not supported",
        _rewrite(
            good,
            tmp_path / "frames.rec",
            lambda n, d: d.replace(b'"frames": 6', b'"frames": 7') if n == "header.json" else d,
        ): r"time.npy: shape \(6,\), expected \(7,\) from header.json",
        _rewrite(
            good, tmp_path / "npy.rec", lambda n, d: d[:60] if n == "part_pos.npy" else d
        ): "part_pos.npy: not a .npy array header",
    }
    for path, message in cases.items():
        with pytest.raises(RecordingError, match=message):
            load_recording(path)
    r = run_cli("view", str(tmp_path / "ver.rec"), "-o", str(tmp_path / "x.html"))
    assert r.returncode == 2 and "version 9 is not supported" in r.stderr and "Traceback" not in r.stderr


def _check_one_clear_error(path):
    """Loading `path` gives a recording or one RecordingError naming the file, nothing else."""
    try:
        load_recording(path)
    except RecordingError as e:
        assert str(path) in str(e) and "\n" not in str(e), e


def test_byte_flipped_recordings_load_or_give_a_recording_error(tmp_path):
    import random

    data = _good(tmp_path).read_bytes()
    rng = random.Random(18)  # fixed: the same 300 files every run
    bad = tmp_path / "flipped.rec"
    for _ in range(300):
        b = bytearray(data)
        for _ in range(rng.randint(1, 4)):
            b[rng.randrange(len(b))] ^= 1 << rng.randrange(8)
        bad.write_bytes(b)
        _check_one_clear_error(bad)  # zlib.error, NotImplementedError, ... were tracebacks
    r = run_cli("view", str(bad), "-o", str(tmp_path / "x.html"))  # the last one: damaged or not, one line
    assert r.returncode in (0, 2) and "Traceback" not in r.stderr and len(r.stderr.splitlines()) <= 1, r.stderr
    bad.write_bytes(data[: len(data) // 2])  # cut in half: no ZIP directory at all
    for cmd in (["view", str(bad), "-o", str(tmp_path / "x.html")], ["render", str(bad), "--png", "x.png"]):
        r = run_cli(*cmd, cwd=tmp_path)
        assert r.returncode == 2 and r.stderr.count("\n") == 1, r.stderr
        assert "flipped.rec: not a ussr recording (not a ZIP archive" in r.stderr, r.stderr


def _npy_header(dtype, shape) -> bytes:
    buf = io.BytesIO()
    np.lib.format.write_array_header_1_0(buf, {"descr": dtype, "fortran_order": False, "shape": shape})
    return buf.getvalue()


def test_a_header_claiming_huge_arrays_is_refused_before_allocating(tmp_path):
    import tracemalloc

    good = _good(tmp_path)
    frames = 10**12

    def claim(name, data):
        if name == "header.json":
            return data.replace(b'"frames": 6', f'"frames": {frames}'.encode())
        if name == "time.npy":  # the array claims as many frames, with 8 bytes of data
            return _npy_header("<f8", (frames,)) + bytes(8)
        return data

    bad = _rewrite(good, tmp_path / "huge.rec", claim)
    tracemalloc.start()
    try:
        with pytest.raises(
            RecordingError,
            match=r"time.npy: 8 bytes of data after the header at offset 128, "
            r"shape \(1000000000000,\) needs 8000000000000",
        ):
            load_recording(bad)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 10 << 20  # a few small members, not the 8 TB claimed
    # 40 MB claimed by a 2 kB file: refused on the size, not read then found short
    frames = 5_000_000
    bad = _rewrite(good, tmp_path / "big.rec", claim)
    tracemalloc.start()
    try:
        with pytest.raises(RecordingError, match="time.npy: 8 bytes of data"):
            load_recording(bad)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 10 << 20


def _central_size(data: bytes, member: str, size: int) -> bytes:
    """The archive with the uncompressed size its central directory gives `member` set to `size`."""
    b = bytearray(data)
    i = b.index(b"PK\x01\x02")  # the first central directory entry
    while True:
        name_len = int.from_bytes(b[i + 28 : i + 30], "little")
        if b[i + 46 : i + 46 + name_len] == member.encode():
            b[i + 24 : i + 28] = size.to_bytes(4, "little")
            return bytes(b)
        i = b.index(b"PK\x01\x02", i + 46)


def test_a_member_claiming_more_than_deflate_can_make_is_refused(tmp_path):
    good = _good(tmp_path)
    bad = tmp_path / "bomb.rec"
    bad.write_bytes(_central_size(good.read_bytes(), "events.json", 0xFFFF0000))
    with pytest.raises(RecordingError, match="events.json: claims 4294901760 bytes from .* compressed ones"):
        load_recording(bad)


@pytest.mark.parametrize(
    "member, change, message",
    [
        ("header.json", lambda h: "[" * 100_000, "header.json: nested too deeply"),
        ("events.json", lambda e: '{"logs": ' + "[" * 100_000, "events.json: nested too deeply"),
        ("header.json", lambda h: h | {"fps": "25"}, "'fps' must be a positive number, got '25'"),
        ("header.json", lambda h: h | {"frames": 6.5}, "'frames' must be an integer >= 1, got 6.5"),
        ("header.json", lambda h: h | {"modules": "abc"}, "missing list 'modules'"),
        ("header.json", lambda h: h | {"description": "x"}, "'description' must be an object"),
        (
            "header.json",
            lambda h: h | {"modules": [dict(h["modules"][0], parts=5)] + h["modules"][1:]},
            r"modules\[0\]: 'parts' and 'connectors' must be lists",
        ),
        (
            "header.json",
            lambda h: h | {"modules": [dict(h["modules"][0], first_part=99)] + h["modules"][1:]},
            r"modules\[0\]: 'first_part' and 'first_joint' must be 0 and 0",
        ),
        (
            "header.json",
            lambda h: h | {"shapes": [dict(h["shapes"][0], faces=[[0, 1, 10**6]])]},
            r"shapes\[0\]: 'faces' must be lists of indices",
        ),
        ("events.json", lambda e: e | {"logs": [[0.1, 999, "hi"]]}, r"events.json: logs\[0\]: expected \[t, m, s\]"),
        ("events.json", lambda e: e | {"connections": [[0.1, "connect", 0, 1]]}, r"connections\[0\]: expected"),
        ("events.json", lambda e: e | {"learning": [[float("nan"), 0, 1, 0, 0, 0.0]]}, r"learning\[0\]: expected"),
        (
            "part_pos.npy",
            lambda d: _npy_header("<f8", (6, 8, 3)) + bytes(6 * 8 * 24),
            "part_pos.npy: dtype float64, expected float32",
        ),
        ("time.npy", lambda d: _npy_header("|O", (6,)) + bytes(6 * 8), "time.npy: dtype object"),
        ("time.npy", lambda d: d[:10] + b"\x00\xff" + d[12:], "time.npy: not a .npy array header"),
        ("time.npy", lambda d: d[:-8] + np.float64(np.nan).tobytes(), "time.npy: times are not finite and increasing"),
    ],
)
def test_crafted_members_are_recording_errors_naming_the_place(tmp_path, member, change, message):
    good = _good(tmp_path)

    def edit(name, data):
        if name != member:
            return data
        if name.endswith(".json"):
            out = change(json.loads(data))
            return (out if isinstance(out, str) else json.dumps(out)).encode()
        return change(data)

    with pytest.raises(RecordingError, match=message):
        load_recording(_rewrite(good, tmp_path / "crafted.rec", edit))
