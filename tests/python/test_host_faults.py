# SPDX-License-Identifier: MIT
"""The controller host against hand-written wire traffic: lockstep timing, and every kind of bad
input a broken controller can send (oversized, truncated, unknown, malformed, out of turn, fuzz)."""

import random
import threading
import time

import pytest

import ussr
from wire import BYE, LOG, SEND, SLEEP, TICK, P, WireController, frame

ONE = '<ussr version="1"><world gravity="0"/><robot><module name="m" cell="0 0 0" controller="idle"/></robot></ussr>'


def start(tmp_path, client, xml=ONE, **kw):
    """A Simulation waiting for one external controller, played by client(WireController) in a thread."""
    desc = tmp_path / "robot.xml"
    desc.write_text(xml)
    endpoint = f"unix:{tmp_path}/sim.sock"
    errors = []

    def play():
        for _ in range(200):  # the socket appears once the Simulation listens
            try:
                w = WireController(endpoint, module=0)
                break
            except OSError:
                time.sleep(0.01)
        else:
            errors.append("could not connect")
            return
        try:
            client(w)
        except Exception as e:  # noqa: BLE001 - reported to the test
            errors.append(repr(e))
        finally:
            w.close()

    thread = threading.Thread(target=play, daemon=True)
    thread.start()
    kw.setdefault("token", "wire-test")  # WireController's default token
    sim = ussr.Simulation(desc, extern=True, endpoint=endpoint, hello_timeout=10, **kw)
    return sim, thread, errors


def test_lockstep_ticks_come_at_the_requested_times(tmp_path):
    seen = []

    def client(w):
        hello = w.welcome()
        seen.append(hello)
        for wake in (0, 100, 102, 1000):
            t = w.tick()
            seen.append(t["time_ms"])
            w.sleep(wake)
        w.tick()
        seen.append(w.finish())

    sim, thread, errors = start(tmp_path, client)
    with sim:
        sim.run(1.5)
    thread.join(5)
    assert not errors
    hello = seen[0]
    assert hello["module"] == 0 and hello["name"] == "m" and hello["count"] == 1 and hello["connectors"] == 8
    # first tick at 0; sleep(0) wakes at the next 10 ms step; 102 ms rounds up to the 110 ms step
    assert seen[1:] == [0, 10, 100, 110, BYE]
    assert not sim.faults


def test_commands_take_effect_at_the_next_step_and_logs_are_collected(tmp_path):
    ticks = []

    def client(w):
        w.welcome()
        w.tick()
        w.rotate_continuous(1.0)
        w.log("spinning")
        w.sleep(500)
        ticks.append(w.tick())
        w.finish()

    sim, thread, errors = start(tmp_path, client)
    with sim:
        sim.run(1.0)
    thread.join(5)
    assert not errors
    assert ticks[0]["time_ms"] == 500 and ticks[0]["rotating"]
    assert ticks[0]["speed"] == pytest.approx(2 * 3.14159 / 6, rel=0.05)  # the ATRON speed cap
    assert [e.text for e in sim.logs] == ["spinning"]
    assert not sim.faults


BAD = {
    "oversized": (b"\xff\xff\x21", "length 65535"),
    "zero-length": (b"\x00\x00", "length 0"),
    "unknown opcode": (frame(0x77), "unknown or misdirected opcode 0x77"),
    "wrong payload": (frame(SLEEP, b"\x00"), "SLEEP with 1 payload bytes"),
    "tick from controller": (frame(TICK, b"\x00" * 6), "opcode 0x10"),
    "bad joint": (P.encode_rotate_to(3, 1.0, 0), "joint 3 does not exist"),
    "nan angle": (P.encode_rotate_to(0, float("nan"), 0), "not finite"),
    "short log": (frame(LOG, b"\x09ab"), "LOG with 3 payload bytes: the payload ends inside a field"),
    "long sleep": (frame(SLEEP, b"\x00" * 6), "SLEEP with 6 payload bytes (expected 5)"),
    "send of nothing": (frame(SEND, b"\x00\x00"), "SEND with 2 payload bytes: a length or count is out of its range"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_a_bad_frame_cuts_the_controller_off_and_the_run_goes_on(tmp_path, case):
    data, expected = BAD[case]

    def client(w):
        w.welcome()
        w.tick()
        w.rotate_continuous(1.0)
        w.raw(data)
        w.read_frame()  # the simulator closes the connection

    sim, thread, errors = start(tmp_path, client)
    with sim:
        sim.run(1.0)
        thread.join(5)
        assert sim.time == pytest.approx(1.0)
        assert not sim.modules[0].controller_alive
        assert sim.world.joint_mode(0) == ussr.JointMode.off  # limp: its last command is forgotten
    assert [e.kind for e in sim.faults] == [ussr.HostEventKind.protocol]
    assert expected in sim.faults[0].text and "module 'm' (0)" in sim.faults[0].text


def test_a_truncated_frame_then_close_is_reported(tmp_path):
    def client(w):
        w.welcome()
        w.tick()
        w.raw(P.encode_sleep(100, 0)[:4])

    sim, thread, errors = start(tmp_path, client)
    with sim:
        sim.run(0.5)
    assert len(sim.faults) == 1 and "truncated" in sim.faults[0].text


@pytest.mark.parametrize("apart", [False, True])
def test_a_frame_outside_the_turn_is_rejected_at_the_next_tick(tmp_path, apart):
    text = b"out of turn"
    stray = P.encode_log(text)
    sent = threading.Event()

    def client(w):
        w.welcome()
        w.tick()
        sleep = P.encode_sleep(500, 0)
        if apart:
            w.raw(sleep)
            time.sleep(0.05)
            w.raw(stray)
        else:
            w.raw(sleep + stray)
        sent.set()
        w.read_frame()

    # the stray frame, with its SLEEP or a moment after it, is judged at one point of simulated time,
    # the module's next tick (0.5 s), however loaded the machine: the run is not there yet when it is
    # sent (a Unix socket holds what was sent once sendall returns)
    sim, thread, errors = start(tmp_path, client)
    with sim:
        sim.run(0.2)
        assert sent.wait(10)
        sim.run(1.0)
    assert len(sim.faults) == 1 and "outside its turn" in sim.faults[0].text
    assert sim.faults[0].time == pytest.approx(0.5)
    assert not [e for e in sim.events if e.kind == ussr.HostEventKind.log]  # the stray LOG is not taken


def test_a_silent_controller_is_timed_out_as_hung(tmp_path):
    def client(w):
        w.welcome()
        w.tick()
        time.sleep(2.0)  # never answers its turn

    sim, thread, errors = start(tmp_path, client, turn_timeout=0.3)
    with sim:
        sim.run(0.5)
    # hung, not "exited": the host gave up before the client's 2 s sleep ended (no wall-clock bound)
    assert [e.kind for e in sim.faults] == [ussr.HostEventKind.hung]
    assert "0.3 s" in sim.faults[0].text


def test_strict_mode_turns_a_fault_into_an_error(tmp_path):
    def client(w):
        w.welcome()
        w.tick()
        w.raw(b"\xff\xff\x21")
        w.read_frame()

    sim, thread, errors = start(tmp_path, client, strict=True)
    with sim, pytest.raises(ussr.ControllerError, match="length 65535.*strict"):
        sim.run(1.0)


def test_a_wrong_protocol_version_is_refused(tmp_path):
    desc = tmp_path / "robot.xml"
    desc.write_text(ONE)
    endpoint = f"unix:{tmp_path}/sim.sock"
    reply = {}

    def play():
        for _ in range(200):
            try:
                w = WireController(endpoint, module=0, version=99)
                break
            except OSError:
                time.sleep(0.01)
        reply.update(w.welcome())
        w.close()

    thread = threading.Thread(target=play, daemon=True)
    thread.start()
    with pytest.raises(ussr.ControllerError, match="did not connect"):
        ussr.Simulation(desc, extern=True, endpoint=endpoint, hello_timeout=0.5)
    thread.join(5)
    assert "version 99 is not supported" in reply["refused"]


def test_fuzzed_traffic_never_crashes_the_simulator(tmp_path):
    rng = random.Random(7)
    for case in range(25):
        junk = bytes(rng.randrange(256) for _ in range(rng.randrange(1, 300)))
        sub = tmp_path / f"c{case}"
        sub.mkdir()

        def client(w, junk=junk):
            w.welcome()
            w.tick()
            w.raw(junk)
            w.read_frame()

        sim, thread, errors = start(sub, client, turn_timeout=0.2)
        with sim:
            sim.run(0.2)
            thread.join(5)
        assert sim.time == pytest.approx(0.2)
        # either the junk happened to be valid commands (then the turn ended or timed out), or it was cut off
        assert all(
            e.fault for e in sim.events if e.kind != ussr.HostEventKind.connected and e.kind != ussr.HostEventKind.log
        )


def test_a_log_line_of_any_bytes_is_kept_as_printable_text(tmp_path):
    hostile = [
        b"\xff\xfe ok",
        b"\x1b[2J\x1b[Hcleared",
        b"a\r\nussr-run: error: forged",
        "Grüße ✓".encode(),
        b"\xc0\xaf overlong",
        b"\xed\xa0\x80 surrogate",
        b"\xc2\x85 C1",
    ]

    def client(w):
        w.welcome()
        w.tick()
        for b in hostile:
            w.raw(P.encode_log(b))
        w.sleep(0)
        w.tick()
        w.finish()

    sim, thread, errors = start(tmp_path, client, record=tmp_path / "r.rec")
    with sim:
        sim.run(0.1)
        logs = [e.text for e in sim.logs]
    thread.join(5)
    assert not errors and not sim.faults
    assert logs == [
        "\\xff\\xfe ok",
        "\\x1b[2J\\x1b[Hcleared",
        "a\\x0d\\x0aussr-run: error: forged",
        "Grüße ✓",
        "\\xc0\\xaf overlong",
        "\\xed\\xa0\\x80 surrogate",
        "\\xc2\\x85 C1",
    ]
    assert (tmp_path / "r.rec").exists()  # the recording was written whole
