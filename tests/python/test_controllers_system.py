# SPDX-License-Identifier: MIT
"""System tests: the simulator with real controller processes over the socket."""

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import ussr
from conftest import DATA, faulty, robot_xml, run_cli, sigint_default

CONTROLLERS = DATA / "controllers"


def write(tmp_path: Path, xml: str, name: str = "robot.xml") -> Path:
    p = tmp_path / name
    p.write_text(xml)
    return p


def test_the_two_wheeler_drives_with_its_car_controllers():
    with ussr.Simulation("two-wheeler", seed=1) as sim:
        start = sim.center_of_mass
        sim.run(10.0)
        moved = ((sim.center_of_mass - start)[:2] ** 2).sum() ** 0.5
        assert all(m.controller_alive for m in sim.modules)
        assert not sim.faults
    assert moved > 0.3  # about 4.9 cm/s with the wheels at full speed


def test_snake_tokens_arrive_in_order_with_the_modelled_latency():
    with ussr.Simulation("snake", seed=1) as sim:
        sim.run(2.5)
        logs = [(e.module, e.text) for e in sim.logs]
        counters = [m.counters for m in sim.modules]
    got = {}
    for module, text in logs:
        m = re.match(r"token seq=(\d+) hop=(\d+) channel=(\d+) t=(\d+)", text)
        if m:
            got.setdefault(module, []).append(tuple(int(x) for x in m.groups()))
    # a 4-byte token takes 2.1 ms at 1920 bytes/s: one 10 ms step per hop, a period of 1 s at the head
    assert sorted(got) == [1, 2, 3]
    for module, tokens in got.items():
        assert [t[0] for t in tokens] == [0, 1, 2], tokens  # every token, in order
        assert all(t[1] == module - 1 for t in tokens)  # hop count down the chain
        assert [t[3] for t in tokens] == [1000 * s + 10 * module for s in range(3)]
    assert counters[0].sent == 3 and counters[3].received == 3
    assert sum(c.dropped for c in counters) == 0


def test_a_crashing_controller_leaves_its_module_limp_and_the_run_alive(tmp_path):
    xml = robot_xml(
        f'<module name="a" cell="0 0 0" controller="{faulty("crash")} after_ms=500"/>'
        '<module name="b" cell="1 1 0" controller="car speed=1"/>'
    )
    with ussr.Simulation(write(tmp_path, xml)) as sim:
        sim.run(2.0)
        assert sim.time == pytest.approx(2.0)
        assert not sim.modules[0].controller_alive and sim.modules[1].controller_alive
        assert sim.world.joint_mode(0) == ussr.JointMode.off
        assert sim.modules[1].is_rotating
    assert len(sim.faults) == 1
    fault = sim.faults[0]
    assert fault.module == 0 and fault.time == pytest.approx(0.5)
    assert "module 'a' (0)" in fault.text and "signal 11" in fault.text and "limp" in fault.text


def test_a_hung_controller_is_killed_after_the_turn_timeout(tmp_path):
    xml = robot_xml(f'<module name="a" cell="0 0 0" controller="{faulty("hang")} after_ms=100"/>')
    with ussr.Simulation(write(tmp_path, xml), turn_timeout=0.3) as sim:
        pid = sim.host.pid(0)
        sim.run(1.0)  # returns only because the host kills the hung process (no wall-clock bound: CI may be loaded)
    assert [e.kind for e in sim.faults] == [ussr.HostEventKind.hung]
    assert "was killed" in sim.faults[0].text and "0.3 s of CPU time" in sim.faults[0].text
    assert sim.faults[0].time == pytest.approx(0.1)  # the turn it hung in, however loaded the machine
    with pytest.raises(ProcessLookupError):
        os.kill(pid, 0)


@pytest.mark.parametrize(
    "mode,expected", [("oversize", "length 65535"), ("badop", "unknown"), ("truncated", "truncated")]
)
def test_a_controller_sending_garbage_is_cut_off(tmp_path, mode, expected):
    xml = robot_xml(f'<module name="a" cell="0 0 0" controller="{faulty("garbage")} mode={mode} after_ms=50"/>')
    # a truncated frame, then waiting without using CPU: judged by blocked_timeout
    with ussr.Simulation(write(tmp_path, xml), turn_timeout=0.3, blocked_timeout=0.3) as sim:
        sim.run(0.5)
    assert len(sim.faults) == 1 and expected in sim.faults[0].text, sim.faults


def test_strict_mode_fails_the_run_with_exit_status_3(tmp_path):
    xml = robot_xml(
        f'<module name="a" cell="0 0 0" controller="{faulty("crash")} after_ms=100"/>', run='<run duration="1"/>'
    )
    r = run_cli("run", str(write(tmp_path, xml)), "--strict", "--quiet")
    assert r.returncode == 3
    assert "module 'a' (0): controller" in r.stderr and "strict" in r.stderr
    ok = run_cli("run", str(write(tmp_path, xml)), "--quiet", "--json")
    assert ok.returncode == 0
    assert len(json.loads(ok.stdout)["controller_faults"]) == 1


def test_runs_with_controllers_are_bit_identical():
    def one():
        with ussr.Simulation("quadruped", seed=3) as sim:
            sim.run(8.0)
            return sim.state_hash(), [m.joint_angle for m in sim.modules]

    assert one() == one()


def test_a_c_source_controller_is_compiled_and_a_supervisor_broadcasts_to_it(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    src = CONTROLLERS / "echo.c"
    xml = robot_xml(
        f'<module name="a" cell="0 0 0" controller="{src} reply=1"/><module name="b" cell="1 1 0" controller="{src}"/>'
    )
    with ussr.Simulation(write(tmp_path, xml), seed=5) as sim:
        sim.every(1.0, lambda s: s.broadcast(bytes([int(round(s.time))])))
        sim.run(3.5)
        logs = [(e.module, e.text) for e in sim.logs]
    got = [(m, t) for m, t in logs if t.startswith("got")]
    # the supervisor's packet at t reaches both at once; a's radio reply reaches b one step later
    assert (0, "got channel=255 size=1 first=1 t=1000") in got
    assert (1, "got channel=255 size=1 first=1 t=1000") in got
    assert (1, "got channel=255 size=2 first=69 t=1010") in got
    assert len([g for g in got if g[0] == 0]) == 3 and len([g for g in got if g[0] == 1]) == 6
    # different modules draw different random numbers from their derived seeds
    rand = [t for _, t in logs if t.startswith("random=")]
    assert len(rand) == 2 and rand[0] != rand[1]
    exes = list((tmp_path / "cache").rglob("echo"))
    assert len(exes) == 1  # compiled once, shared by both modules


def test_controller_problems_in_a_description_point_at_the_module(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    xml = robot_xml('<module name="a" cell="0 0 0"/>\n<module name="b" cell="1 1 0" controller="nosuch"/>')
    with pytest.raises(ussr.DescriptionError) as e:
        ussr.Simulation(write(tmp_path, xml))
    assert e.value.line == 2 and "module 'b'" in str(e.value) and "car" in str(e.value)
    xml = robot_xml(f'<module name="a" cell="0 0 0" controller="{CONTROLLERS / "broken.c"}"/>')
    with pytest.raises(ussr.DescriptionError, match="(?s)cannot compile.*undeclared_symbol"):
        ussr.Simulation(write(tmp_path, xml))


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_ctrl_c_stops_the_controllers_and_removes_the_socket(tmp_path, sig):
    env = dict(os.environ, TMPDIR=str(tmp_path))
    proc = subprocess.Popen(
        [sys.executable, "-m", "ussr.cli", "run", "quadruped", "--duration", "100000", "--quiet"],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=sigint_default,
    )
    try:
        children = []
        for _ in range(500):  # wait for the 8 controllers
            children = _children(proc.pid)
            if len(children) == 8 and list(tmp_path.glob("ussr-*/sim.sock")):
                break
            time.sleep(0.02)
        assert len(children) == 8
        time.sleep(0.3)
        proc.send_signal(sig)
        out, err = proc.communicate(timeout=60)  # a bound for a hang, generous for a loaded machine
    finally:
        proc.kill()
    assert proc.returncode == 130, err
    assert "interrupted" in err
    for pid in children:
        with pytest.raises(ProcessLookupError):
            os.kill(pid, 0)
    assert not list(tmp_path.glob("ussr-*"))


def _children(pid: int) -> list[int]:
    out = []
    for p in Path("/proc").iterdir():
        if p.name.isdigit():
            try:
                if int((p / "stat").read_text().rsplit(")", 1)[1].split()[1]) == pid:
                    out.append(int(p.name))
            except (OSError, IndexError, ValueError):
                pass
    return out


def test_controllers_can_talk_tcp():
    with ussr.Simulation("two-wheeler", seed=1, endpoint="tcp:127.0.0.1:0") as sim:
        assert re.fullmatch(r"tcp:127\.0\.0\.1:\d+", sim.host.endpoint) and not sim.host.endpoint.endswith(":0")
        sim.run(1.0)
        assert all(m.controller_alive for m in sim.modules) and sim.modules[1].is_rotating
    assert not sim.faults


def test_the_messaging_example_of_the_docs_nudges_the_neighbour(tmp_path, monkeypatch):
    """docs/controllers.md, "Messages: a worked example": ussr_send, a message handler, ussr_wake."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    example = Path(__file__).resolve().parents[2] / "docs" / "examples" / "nudge.xml"
    with ussr.Simulation(str(example)) as sim:
        sim.run(7.0)
        logs = [(round(e.time, 3), sim.modules[e.module].name, e.text) for e in sim.logs]
        assert not sim.faults
    # the request of t = 0 wakes b at the next step; its quarter turn takes 1.6 s; the answer a step later
    assert logs[:3] == [
        (0.01, "b", "follower: nudged, request 1"),
        (1.61, "b", "follower: turned to 90"),
        (1.62, "a", "leader: answered on connector 7"),
    ]
    assert sum(1 for _, who, text in logs if who == "b" and "nudged" in text) == 4  # at 0, 2, 4, 6 s
    assert [text for _, who, text in logs if "turned" in text] == [f"follower: turned to {d}" for d in (90, 180, 270)]
