# SPDX-License-Identifier: MIT
"""Who may claim a module, and what happens to controller processes: HELLO tokens, the loopback
default for TCP, process groups, death with the simulator, stdin, stale socket folders, and hung
or blocked turns judged the same on a loaded machine."""

import signal
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import pytest

import ussr
from ussr import _core
from ussr.controllers import bundled_controllers

from conftest import faulty_program
from wire import P, REFUSE, WireController

HERE = Path(__file__).parent
ONE = '<ussr version="1"><world gravity="0"/><robot><module name="m" cell="0 0 0" controller="{}"/></robot></ussr>'


def script(tmp_path: Path, name: str, body: str) -> Path:
    """An executable shell-script controller (it ends by exec-ing a real controller)."""
    path = tmp_path / name
    path.write_text("#!/bin/sh\n" + body)
    path.chmod(0o755)
    return path


def gone(pid: int, timeout: float = 10.0) -> bool:
    """True once pid no longer runs (a zombie nobody reaps counts as gone); waits up to timeout."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except (FileNotFoundError, ProcessLookupError):
            return True
        if state in ("Z", "X"):
            return True
        time.sleep(0.02)
    return False


def wait_for_file(path: Path, timeout: float = 20.0) -> str:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if path.exists() and path.read_text().strip():
            return path.read_text().strip()
        time.sleep(0.02)
    raise AssertionError(f"{path} was not written")


# ---- tokens ----------------------------------------------------------------------------------


def test_an_external_controller_needs_the_token(tmp_path):
    desc = tmp_path / "robot.xml"
    desc.write_text(ONE.format("idle"))
    endpoint = f"unix:{tmp_path}/sim.sock"
    replies = {}

    def play():
        for _ in range(500):
            if (tmp_path / "sim.sock").exists():
                break
            time.sleep(0.01)
        for name, kw in [
            ("no token", dict(module=0, token=b"")),
            ("guess", dict(token=b"guess")),
            ("module and guess", dict(module=0, token=b"secreT")),
        ]:
            w = WireController(endpoint, **kw)
            replies[name] = w.welcome()
            w.close()
        w = WireController(endpoint, token=b"secret")
        replies["owner"] = w.welcome()
        w.tick()
        w.sleep(10_000)
        w.read_frame()
        w.close()

    thread = threading.Thread(target=play, daemon=True)
    thread.start()
    with ussr.Simulation(desc, extern=True, endpoint=endpoint, token="secret", hello_timeout=20) as sim:
        sim.run(0.1)
        assert sim.tokens == {0: "secret"}
    thread.join(10)
    for name in ("no token", "guess", "module and guess"):
        assert "no module is waiting for a controller with this token" in replies[name]["refused"], name
    assert replies["owner"]["module"] == 0
    assert not sim.faults
    assert len([e for e in sim.events if e.kind == ussr.HostEventKind.refused]) == 3


def test_a_launched_controller_cannot_be_hijacked(tmp_path):
    # a process that reaches the socket first, without the token, is refused; the module's own
    # controller (token in its environment) gets it
    (tmp_path / "robot.xml").write_text(ONE.format("idle"))
    model = ussr.load(tmp_path / "robot.xml")
    world = _core.World(model, 1)
    cfg = _core.HostConfig()
    cfg.endpoint = f"unix:{tmp_path}/sim.sock"
    host = _core.ControllerHost(world, cfg, 1)
    hijackers = []
    try:
        hijackers += [WireController(cfg.endpoint, token=b""), WireController(cfg.endpoint, module=0, token=b"0" * 32)]
        host.launch(0, [str(bundled_controllers()["idle"])], "")
        assert host.wait_hellos(20)
        assert all(REFUSE == h.read_frame()[0] for h in hijackers)
        host.run_until(0.1)
        assert host.alive(0) and host.turns(0) >= 1
        events = host.take_events()
        assert [e.kind for e in events].count(ussr.HostEventKind.refused) == 2
        assert not [e for e in events if e.fault]
    finally:
        host.shutdown()
        for h in hijackers:
            h.close()


def test_tcp_listens_on_loopback_unless_told_otherwise(tmp_path):
    (tmp_path / "robot.xml").write_text(ONE.format("idle"))
    model = ussr.load(tmp_path / "robot.xml")
    world = _core.World(model, 1)
    cfg = _core.HostConfig()
    cfg.endpoint = "tcp::0"
    host = _core.ControllerHost(world, cfg, 1)
    try:
        assert host.endpoint.startswith("tcp:127.0.0.1:")
    finally:
        host.shutdown()


def test_a_bad_token_argument_is_refused(tmp_path):
    desc = tmp_path / "robot.xml"
    desc.write_text(ONE.format("idle"))
    with pytest.raises(ValueError, match="token"):
        ussr.Simulation(desc, extern=True, token="x" * 33)


# ---- processes ---------------------------------------------------------------------------------


def test_a_hung_controllers_children_are_killed_with_it(tmp_path):
    hang = faulty_program("hang")
    ctrl = script(tmp_path, "ctrl.sh", f"sleep 300 &\necho $! > {tmp_path}/child.pid\nexec {hang} after_ms=100\n")
    desc = tmp_path / "robot.xml"
    desc.write_text(ONE.format(ctrl))
    with ussr.Simulation(desc, turn_timeout=0.2) as sim:
        sim.run(0.5)
    child = int(wait_for_file(tmp_path / "child.pid"))
    assert [e.kind for e in sim.faults] == [ussr.HostEventKind.hung]
    assert gone(child)


def test_a_controller_that_ends_leaves_no_children(tmp_path):
    ctrl = script(tmp_path, "ctrl.sh", f"sleep 300 &\necho $! > {tmp_path}/child.pid\nexit 0\n")
    desc = tmp_path / "robot.xml"
    desc.write_text(ONE.format(ctrl))
    with ussr.Simulation(desc) as sim:
        sim.run(0.1)
    assert "before saying hello" in sim.faults[0].text
    assert gone(int(wait_for_file(tmp_path / "child.pid")))


def test_a_controller_reads_nothing_from_the_simulators_stdin(tmp_path):
    idle = bundled_controllers()["idle"]
    ctrl = script(tmp_path, "ctrl.sh", f"readlink /proc/$$/fd/0 > {tmp_path}/stdin\nexec {idle}\n")
    desc = tmp_path / "robot.xml"
    desc.write_text(ONE.format(ctrl))
    with ussr.Simulation(desc) as sim:
        sim.run(0.1)
    assert wait_for_file(tmp_path / "stdin") == "/dev/null"
    assert not sim.faults


def test_controllers_die_with_a_killed_simulator_and_its_folder_is_cleaned_up_later(tmp_path):
    hang = faulty_program("hang")
    ctrl = script(tmp_path, "ctrl.sh", f"echo $$ > {tmp_path}/ctrl.pid\nexec {hang}\n")
    desc = tmp_path / "robot.xml"
    desc.write_text(ONE.format(ctrl))
    # the controller hangs in its first turn, so the simulator waits for it when it is killed
    proc = subprocess.Popen(
        [sys.executable, "-m", "ussr", "run", str(desc), "--quiet", "--turn-timeout", "1000"],
        stdin=subprocess.DEVNULL,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        ctrl_pid = int(wait_for_file(tmp_path / "ctrl.pid"))
        folders = []
        deadline = time.monotonic() + 20
        while not folders and time.monotonic() < deadline:
            folders = list(Path(tempfile.gettempdir()).glob(f"ussr-{proc.pid}-*"))
            time.sleep(0.02)
        assert folders, "the run made no socket folder"
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(10)
    assert gone(ctrl_pid), "the controller outlived the simulator"
    assert folders[0].exists()  # SIGKILL left it behind ...
    desc.write_text(ONE.format("idle"))
    with ussr.Simulation(desc) as sim:  # ... and the next run with controllers removes it
        sim.run(0.01)
    assert not folders[0].exists()


def test_a_live_runs_folder_is_never_removed(tmp_path):
    desc = tmp_path / "robot.xml"
    desc.write_text(ONE.format("idle"))
    with ussr.Simulation(desc) as first, ussr.Simulation(desc) as second:
        first.run(0.01)
        second.run(0.01)
        assert not first.faults and not second.faults


# ---- turns judged the same under load ------------------------------------------------------------


def test_a_controller_waiting_inside_its_turn_is_judged_blocked(tmp_path):
    # a launched controller that waits without using CPU: the CPU-time limit never trips, the
    # blocked limit does
    ctrl = tmp_path / "ctrl.py"
    ctrl.write_text(
        f"#!{sys.executable}\n"
        + "\n".join(
            [
                "import os, sys, time",
                f"sys.path.insert(0, {str(HERE)!r})",
                "from wire import WireController",
                "w = WireController(os.environ['USSR_SOCKET'], int(os.environ['USSR_MODULE']),",
                "                   token=os.environ['USSR_TOKEN'].encode())",
                "assert 'module' in w.welcome()",
                "w.tick()",
                "time.sleep(120)",
            ]
        )
        + "\n"
    )
    ctrl.chmod(0o755)
    desc = tmp_path / "robot.xml"
    desc.write_text(ONE.format(ctrl))
    with ussr.Simulation(desc, turn_timeout=0.2, blocked_timeout=0.5) as sim:
        sim.run(0.5)
    assert [e.kind for e in sim.faults] == [ussr.HostEventKind.hung]
    assert "blocked" in sim.faults[0].text and sim.faults[0].time == 0.0


def test_a_log_flood_in_one_turn_is_cut_off(tmp_path):
    desc = tmp_path / "robot.xml"
    desc.write_text(ONE.format("idle"))
    endpoint = f"unix:{tmp_path}/sim.sock"

    def play():
        for _ in range(500):
            if (tmp_path / "sim.sock").exists():
                break
            time.sleep(0.01)
        w = WireController(endpoint, module=0)
        w.welcome()
        w.tick()
        try:
            for _ in range(2000):
                w.raw(P.encode_log(b"flood"))
            w.raw(P.encode_sleep(0, 0))
        except OSError:
            pass  # cut off mid-flood
        w.close()

    thread = threading.Thread(target=play, daemon=True)
    thread.start()
    with ussr.Simulation(desc, extern=True, endpoint=endpoint, token="wire-test", hello_timeout=20) as sim:
        sim.run(0.1)
    thread.join(10)
    assert len(sim.faults) == 1 and "more than 1024 frames in one turn" in sim.faults[0].text
    assert len([e for e in sim.events if e.kind == ussr.HostEventKind.log]) == 0  # nothing applied
