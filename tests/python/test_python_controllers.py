# SPDX-License-Identifier: MIT
"""Module controllers in Python (ussr.controller): the same controller in C and in Python, on the same robot
and seed, gives the same state hash; random numbers and arguments match the C SDK's; faults are clear."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

import ussr
from conftest import DATA, robot_xml
from ussr.errors import ControllerError

EXAMPLES = Path(__file__).resolve().parents[2] / "docs" / "examples"
CONTROLLERS = DATA / "controllers"


@pytest.fixture(autouse=True)
def _cache(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))  # the .c controllers compile on first use


def two_wheeler(tmp_path: Path, program: str, name: str) -> str:
    """The two-wheeler with each module's controller `program` (a bundled name or a path) and car arguments;
    the wheels start after 0.5 s and every controller wakes every 10 ms (many turns)."""
    modules = (
        f'<module name="driver" cell="0 0 0" controller="{program} speed=0 wake_ms=10"/>'
        f'<module name="wl" type="ATRON rubberRing" cell="1 1 0" orientation="NS" '
        f'controller="{program} speed=1 start_ms=500 wake_ms=10"/>'
        f'<module name="wr" type="ATRON rubberRing" cell="1 -1 0" orientation="SN" '
        f'controller="{program} speed=-0.75 start_ms=500 wake_ms=30"/>'
    )
    path = tmp_path / f"{name}.xml"
    path.write_text(robot_xml(modules, world='ground="concrete"'))
    return str(path)


def run(scene: str, seconds: float, seed: int = 1):
    with ussr.Simulation(scene, seed=seed) as sim:
        sim.run(seconds)
        logs = [(round(e.time, 3), e.module, e.text) for e in sim.logs]
        faults = [e.text for e in sim.faults]
        return sim.state_hash(), logs, faults, sim.modules[0].position


def test_car_in_c_and_in_python_gives_the_same_state_hash(tmp_path):
    c = run(two_wheeler(tmp_path, "car", "c"), 3.0)
    py = run(two_wheeler(tmp_path, str(EXAMPLES / "car.py"), "py"), 3.0)
    assert not c[2] and not py[2]
    assert abs(c[3][0]) + abs(c[3][1]) > 0.02  # the car drove: the hash is of a run that did something
    assert py[0] == c[0], f"state hash {py[0]:016x} (Python) != {c[0]:016x} (C)"


def test_nudge_in_c_and_in_python_gives_the_same_state_hash_and_logs(tmp_path):
    xml = (EXAMPLES / "nudge.xml").read_text()
    scenes = {}
    for lang, program in (("c", EXAMPLES / "nudge.c"), ("py", EXAMPLES / "nudge.py")):
        path = tmp_path / f"nudge_{lang}.xml"
        path.write_text(xml.replace('"nudge.c', f'"{program}'))
        scenes[lang] = run(str(path), 7.0)
    c, py = scenes["c"], scenes["py"]
    assert not c[2] and not py[2]
    # messages, wake() and wait_idle() at the same steps: the follower turned three times in both
    assert py[1] == c[1]
    assert [t for _, _, t in py[1] if "turned" in t] == [f"follower: turned to {d}" for d in (90, 180, 270)]
    assert py[0] == c[0], f"state hash {py[0]:016x} (Python) != {c[0]:016x} (C)"


def test_c_and_python_controllers_mix_in_one_run(tmp_path):
    xml = (EXAMPLES / "nudge.xml").read_text()
    path = tmp_path / "mixed.xml"
    path.write_text(
        xml.replace('"nudge.c leader=1', f'"{EXAMPLES / "nudge.py"} leader=1').replace(
            '"nudge.c"', f'"{EXAMPLES / "nudge.c"}"'
        )
    )
    both_c = tmp_path / "c.xml"
    both_c.write_text(xml.replace('"nudge.c', f'"{EXAMPLES / "nudge.c"}'))
    assert run(str(path), 4.0)[:3] == run(str(both_c), 4.0)[:3]


ARGS = "i=-42 big=99999999999 f=0.1 g=-1.5e-3 h=123456789.123 bad=1.2.3 fs=0.3,1e2,-7,x,9 flag mode=a mode=b"


def test_random_numbers_args_and_time_match_the_c_sdk(tmp_path):
    logs = {}
    for lang in ("c", "py"):
        path = tmp_path / f"probe_{lang}.xml"
        program = CONTROLLERS / ("probe." + lang)
        modules = "".join(f'<module name="m{i}" cell="{2 * i} 0 0" controller="{program} {ARGS}"/>' for i in range(2))
        path.write_text(robot_xml(modules))
        for seed in (1, 7):
            h, log, faults, _ = run(str(path), 0.2, seed=seed)
            assert not faults
            logs[lang, seed] = log
    assert logs["py", 1] == logs["c", 1]
    assert logs["py", 7] == logs["c", 7]
    texts = [t for _, m, t in logs["py", 1] if m == 0]
    assert texts[:7] == ["id=0", "count=2", "m0", "family=1", "connectors=8", "joints=1", ARGS]
    assert "i=-42" in texts and "big=-1" in texts and "has flag=1" in texts and "is mode=b=1" in texts
    i = texts.index("b")
    assert texts[i : i + 3] == ["b", "t=40", "t=50"]  # delay(35) wakes at the first step at or after 35 ms
    assert "rot=-10" in texts and "deg=-10" in texts and "cont=-10" in texts and "send=-10" in texts
    # the two modules and the two seeds draw different numbers
    draws = lambda log, m: [t for _, mm, t in log if mm == m and t.startswith("u32=")]  # noqa: E731
    assert draws(logs["py", 1], 0) != draws(logs["py", 1], 1) != draws(logs["py", 7], 1)


# ---- faults ------------------------------------------------------------------------------------------


def faulty(tmp_path: Path, body: str, name: str = "bad.py") -> str:
    """A scene of a Python controller `body` on module "a" and the C car on "b"."""
    (tmp_path / name).write_text(body)
    path = tmp_path / "scene.xml"
    path.write_text(
        robot_xml(
            f'<module name="a" cell="0 0 0" controller="{name}"/>'
            f'<module name="b" cell="2 0 0" controller="car speed=1"/>'
        )
    )
    return str(path)


RAISES = """
from ussr.controller import init, delay
init()
delay(100)
def deep(x):
    return 1 // x
deep(0)
"""


def test_an_exception_is_a_fault_naming_the_module_and_the_exception(tmp_path, capfd):
    with ussr.Simulation(faulty(tmp_path, RAISES), seed=1) as sim:
        sim.run(1.0)
        logs = [(round(e.time, 3), e.module, e.text) for e in sim.logs]
        faults = [(round(e.time, 3), e.module, e.text) for e in sim.faults]
        assert sim.modules[1].controller_alive and not sim.modules[0].controller_alive
        assert sim.modules[1].is_rotating  # the run went on
    err = capfd.readouterr().err
    assert "Traceback (most recent call last)" in err and "ZeroDivisionError" in err and "deep" in err
    assert logs == [(0.1, 0, "uncaught ZeroDivisionError: integer division or modulo by zero")]
    assert len(faults) == 1 and faults[0][1] == 0 and faults[0][0] == 0.11
    assert re.match(r"module 'a' \(0\): controller said goodbye \(it exited with status 1\)", faults[0][2])


def test_an_exception_in_the_message_handler_is_a_fault_too(tmp_path, capfd):
    body = """
from ussr.controller import init, delay, set_message_handler, FOREVER
def on_message(channel, data):
    raise RuntimeError(f"bad packet on {channel}")
set_message_handler(on_message)
init()
while True:
    delay(FOREVER)
"""
    (tmp_path / "sender.py").write_text("""
from ussr.controller import init, delay, send, connector_count
init()
while True:
    for c in range(connector_count()):
        send(c, b"x")
    delay(500)
""")
    nudge = (
        (EXAMPLES / "nudge.xml")
        .read_text()
        .replace('"nudge.c leader=1"', '"sender.py"')
        .replace('"nudge.c"', '"bad.py"')
    )
    (tmp_path / "bad.py").write_text(body)
    (tmp_path / "scene.xml").write_text(nudge)
    with ussr.Simulation(str(tmp_path / "scene.xml"), seed=1) as sim:
        sim.run(1.0)
        faults = [e.text for e in sim.faults]
        logs = [e.text for e in sim.logs]
        assert sim.modules[0].controller_alive and not sim.modules[1].controller_alive
    assert len(faults) == 1 and faults[0].startswith("module 'b' (1): controller said goodbye")
    assert len(logs) == 1 and re.fullmatch(r"uncaught RuntimeError: bad packet on \d", logs[0])
    assert "RuntimeError: bad packet on" in capfd.readouterr().err


def test_a_controller_that_exits_early_is_a_fault(tmp_path):
    body = (
        "import sys\nfrom ussr.controller import init, delay, log\ninit()\ndelay(50)\nlog('bye now')\n"
        "delay(10)\nsys.exit(4)\n"
    )
    with ussr.Simulation(faulty(tmp_path, body), seed=1) as sim:
        sim.run(0.5)
        faults = [e.text for e in sim.faults]
        assert [e.text for e in sim.logs] == ["bye now"]
        assert sim.modules[1].controller_alive
    assert len(faults) == 1
    # the interpreter closes the socket while it shuts down: the host reaps it within 0.5 s (a loaded
    # machine could make that "was killed")
    assert re.match(
        r"module 'a' \(0\): controller closed its connection.* "
        r"\(it (exited with status 4|was killed)\)",
        faults[0],
    )


def test_a_syntax_error_is_a_clear_error_before_the_run(tmp_path):
    scene = faulty(tmp_path, "from ussr.controller import init\ninit(\nx = = 1\n")
    with pytest.raises(ussr.DescriptionError) as e:
        ussr.Simulation(scene, seed=1)
    assert re.search(r"module 'a': Python controller .*bad\.py:\d+: SyntaxError", str(e.value))


def test_a_missing_python_file_is_a_clear_error(tmp_path):
    scene = faulty(tmp_path, "", name="absent.py")
    (tmp_path / "absent.py").unlink()
    with pytest.raises(ussr.DescriptionError) as e:
        ussr.Simulation(scene, seed=1)
    assert re.search(r"module 'a': Python controller .*absent\.py: no such file", str(e.value))


def test_the_controller_command_of_a_py_file_is_this_interpreter_and_the_file(tmp_path):
    from ussr.controllers import controller_command

    (tmp_path / "c.py").write_text("pass\n")
    assert controller_command("c.py", tmp_path) == [sys.executable, str((tmp_path / "c.py").resolve())]
    with pytest.raises(ControllerError, match="no such file"):
        controller_command("nope.py", tmp_path)


def test_the_package_needs_only_the_codec_of_the_core():
    """ussr.controller imports nothing of ussr but its C extension, for the wire codec (ussr._core.protocol:
    the format has one copy, protocol.h): not the simulation layer, not numpy."""
    pkg = Path(ussr.__file__).parent / "controller"
    code = (
        "import sys, importlib.util, types\n"
        f"root = types.ModuleType('ussr'); root.__path__ = [{str(pkg.parent)!r}]\n"
        "sys.modules['ussr'] = root\n"
        "import ussr.controller as u\n"
        "assert not [m for m in sys.modules if m.split('.')[0] == 'ussr' and m.split('.')[1:2] "
        "not in ([], ['controller'], ['_core'])]\n"
        "assert 'numpy' not in sys.modules\n"
        "print(u.init.__module__, u.session.P.__name__)\n"
    )
    out = subprocess.run([sys.executable, "-I", "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["ussr.controller.session", "ussr._core.protocol"]


def test_without_a_simulator_the_controller_says_why(tmp_path):
    env = {"PATH": "/usr/bin:/bin", "USSR_SOCKET": f"unix:{tmp_path}/none.sock"}
    (tmp_path / "c.py").write_text("import ussr.controller as u\nu.init()\n")
    pkg_parent = str(Path(ussr.__file__).parent.parent)
    out = subprocess.run(
        [sys.executable, str(tmp_path / "c.py")], capture_output=True, text=True, env=dict(env, PYTHONPATH=pkg_parent)
    )
    assert out.returncode == 2
    assert "ussr: cannot connect to the simulator at USSR_SOCKET=unix:" in out.stderr
    del env["USSR_SOCKET"]
    out = subprocess.run(
        [sys.executable, str(tmp_path / "c.py")], capture_output=True, text=True, env=dict(env, PYTHONPATH=pkg_parent)
    )
    assert out.returncode == 2 and "USSR_SOCKET is not set" in out.stderr


# ---- the wire, byte for byte, against a scripted simulator ---------------------------------------


def fake_simulator(
    tmp_path: Path,
    command: list,
    args: str,
    ticks,
    module: int = 3,
    seed: int = 99,
    welcome_version: int = 2,
    raw_after_hello: bytes = b"",
    family=(1, 8, 1),
):
    """Run one controller against a scripted simulator: WELCOME (an ATRON, with args), then each tick of
    `ticks` (time, sensor block, packets) whatever the controller asked for, then BYE. Returns (HELLO,
    the frames the controller sent after each tick, its exit status, its stderr)."""
    import socket as so

    from wire import P

    path = str(tmp_path / f"fake{len(list(tmp_path.iterdir()))}.sock")
    server = so.socket(so.AF_UNIX, so.SOCK_STREAM)
    server.bind(path)
    server.listen(1)
    server.settimeout(120)
    env = dict(__import__("os").environ, USSR_SOCKET=f"unix:{path}", USSR_MODULE=str(module), USSR_TOKEN="tok3n")
    proc = subprocess.Popen(command, env=env, stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    turns = []
    try:
        conn, _ = server.accept()
        conn.settimeout(120)
        buf = b""

        def send(data: bytes) -> None:
            try:
                conn.sendall(data)
            except (BrokenPipeError, ConnectionResetError):
                pass  # the controller has left already (its status and stderr say why)

        def read_frame():
            nonlocal buf
            while True:
                if len(buf) >= 2:
                    n = buf[0] | buf[1] << 8
                    if len(buf) >= 2 + n:
                        f, buf = buf[2 : 2 + n], buf[2 + n :]
                        return f
                try:
                    chunk = conn.recv(4096)
                except ConnectionResetError:
                    chunk = b""
                if not chunk:
                    return None
                buf += chunk

        hello = read_frame()
        if raw_after_hello:
            send(raw_after_hello)
        else:
            send(P.encode_welcome(module, 5, seed, 0, *family, b"m3", args.encode(), version=welcome_version))
            for t, block, packets in ticks:
                send(P.encode_tick(t, len(packets), block) + b"".join(P.encode_packet(ch, d) for ch, d in packets))
                sent = []
                while True:
                    f = read_frame()
                    if f is None:
                        break
                    sent.append(f)
                    if f[0] in (0x20, 0x30):  # SLEEP or BYE ends the turn
                        break
                turns.append(sent)
                if not sent or sent[-1][0] == 0x30:
                    break
            else:
                send(P.encode_bye())
        rest = read_frame() if not raw_after_hello else None
        code = proc.wait(timeout=120)
        conn.close()
        return hello, turns, code, proc.stderr.read(), rest
    finally:
        server.close()
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        proc.stderr.close()


def atron_block(angle: float, flags: int, connected: int, nearby: int, latch: int = 0) -> bytes:
    from wire import atron_block

    return atron_block(angle, flags, connected, nearby, latch)


def scripted_ticks():
    """Ticks of 10 ms with a joint that turns, stops and is idle, and requests 'N' on connector 7."""
    ticks = []
    for i in range(120):
        angle = -3.1 + 0.0537 * i
        rotating = 1 if 20 <= i % 40 < 35 else 0
        packets = [(7, bytes((ord("N"), i // 10)))] if i % 25 == 3 else []
        if i == 50:
            packets.append((2, b"A\x01"))
        ticks.append((i * 10, atron_block(angle, rotating, 0b10000001, 0b10000101), packets))
    return ticks


@pytest.mark.parametrize(
    "example,args", [("car", "speed=0.3 start_ms=25 wake_ms=7"), ("nudge", ""), ("nudge", "leader=1"), ("probe", ARGS)]
)
def test_python_and_c_put_the_same_bytes_on_the_wire(tmp_path, example, args):
    """The same inputs give the same frames, turn by turn: every command, float bit and wake time."""
    from ussr.controllers import bundled_controllers, compile_controller

    if example == "car":
        c_cmd, py = [str(bundled_controllers()["car"])], EXAMPLES / "car.py"
    elif example == "nudge":
        c_cmd, py = [str(compile_controller(EXAMPLES / "nudge.c"))], EXAMPLES / "nudge.py"
    else:
        c_cmd, py = [str(compile_controller(CONTROLLERS / "probe.c"))], CONTROLLERS / "probe.py"
    c = fake_simulator(tmp_path, c_cmd, args, scripted_ticks())
    p = fake_simulator(tmp_path, [sys.executable, str(py)], args, scripted_ticks())
    assert c[0] == p[0] == b"\x01\x02\x00\x03\x00\x05tok3n"  # HELLO: version 2, module 3, the token
    assert len(p[1]) == len(c[1]) == 120
    assert sum(len(t) for t in p[1]) > 120  # more than the SLEEPs: commands went out
    for i, (pt, ct) in enumerate(zip(p[1], c[1])):
        assert pt == ct, f"turn {i}: Python sent {pt}, C sent {ct}"
    assert p[2] == c[2] == 0  # BYE from the simulator: a normal end


def test_python_and_c_put_the_same_bytes_on_the_wire_for_an_mtran(tmp_path):
    from ussr.controllers import compile_controller
    from wire import mtran_block

    ticks = []
    for i in range(60):
        flags = (1 if 10 <= i < 30 else 0) | (2 if 15 <= i < 25 else 0)
        # proximity once SENSE asked for it
        block = mtran_block(
            (-1.5 + 0.051 * i, 0.7 - 0.023 * i),
            (0.1, -0.2),
            flags,
            0b000011,
            0b100 if i < 12 else 0,
            0b010011,
            (-7, 8, 90),
            bytes(range(40, 46)) if i >= 2 else b"",
        )
        ticks.append((i * 10, block, []))
    c = fake_simulator(tmp_path, [str(compile_controller(CONTROLLERS / "mtran_probe.c"))], "", ticks, family=(2, 6, 2))
    p = fake_simulator(tmp_path, [sys.executable, str(CONTROLLERS / "mtran_probe.py")], "", ticks, family=(2, 6, 2))
    assert len(p[1]) == len(c[1]) == 60 and sum(len(t) for t in p[1]) > 60
    for i, (pt, ct) in enumerate(zip(p[1], c[1])):
        assert pt == ct, f"turn {i}: Python sent {pt}, C sent {ct}"
    assert p[2] == c[2] == 0
    logs = [f[2:].decode() for t in p[1] for f in t if f[0] == 0x27]
    assert "to=-10" in logs and "rad=-10" in logs and "con=-10" in logs and "prox=40" in logs


def test_refuse_version_and_protocol_errors_end_as_in_c(tmp_path):
    from ussr.controllers import bundled_controllers
    from wire import REFUSE, frame

    c_cmd, py_cmd = [str(bundled_controllers()["car"])], [sys.executable, str(EXAMPLES / "car.py")]
    import struct

    from wire import P, WELCOME, atron_block

    facts = struct.pack("<HHHIIBBB", 2, 3, 5, 99, 0, 1, 8, 1)  # a WELCOME's fixed fields: an ATRON

    def welcome(facts=facts, name=b"m3", args=b"", extra=b""):  # (raw: the codec would refuse the bad ones)
        return frame(WELCOME, facts + bytes((len(name),)) + name + bytes((len(args),)) + args + extra)

    tick = P.encode_tick(0, 1, atron_block(0.0, 0, 0, 0))
    cases = [
        (frame(REFUSE, b"\x04nope"), 2, "ussr: the simulator refused the session: nope"),
        (welcome(name=b"n" * 32), 3, "ussr: protocol error: WELCOME name of 32 bytes is too long"),
        (welcome(args=b"a" * 128), 3, "ussr: protocol error: WELCOME argument string of 128 bytes is too long"),
        (welcome(facts[:-2] + b"\x09\x01"), 3, "ussr: protocol error: WELCOME gives an ATRON 9 connectors"),
        (welcome(extra=b"\x00"), 3, "WELCOME frame with a payload of 22 bytes does not match its fields"),
        (
            welcome() + tick + frame(0x11, b"\x02\x81" + bytes(129)),
            3,
            "ussr: protocol error: PACKET of 129 bytes is above USSR_MAX_PACKET",
        ),
        (
            welcome() + tick + frame(0x11, b"\x02\x03ab"),
            3,
            "ussr: protocol error: PACKET frame with a payload of 4 bytes does not match its fields",
        ),
        (b"\x00\x00", 3, "ussr: protocol error: frame length 0 from the simulator is not in 1..192"),
        (
            frame(0x10, b"\x00" * 6),
            3,
            "ussr: protocol error: unexpected opcode 0x10 (TICK) from the simulator, expected WELCOME or REFUSE",
        ),
    ]
    for raw, code, message in cases:
        for cmd in (c_cmd, py_cmd):
            _, _, status, err, _ = fake_simulator(tmp_path, cmd, "", [], raw_after_hello=raw)
            assert status == code and message in err, (cmd, err)
    # another protocol version: a note, BYE, and the controller's own exit (car: 2)
    for cmd in (c_cmd, py_cmd):
        _, turns, status, err, rest = fake_simulator(tmp_path, cmd, "", [], welcome_version=3)
        assert "the simulator speaks protocol version 3, this controller 2" in err
        assert status == 2
    # a TICK whose ATRON sensor block has the wrong length
    for cmd in (c_cmd, py_cmd):
        _, _, status, err, _ = fake_simulator(tmp_path, cmd, "", [(0, b"\x00" * 14, [])])
        assert status == 3 and "TICK sensor block of 14 bytes, expected 15 or 23 for an ATRON" in err, err
