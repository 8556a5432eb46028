# SPDX-License-Identifier: MIT
"""The live view (ussr-run --view, Simulation.view()): a real WebSocket server, a real headless
Chromium, real physics and controller processes; steering logged and replayed to the same state.

Nothing here depends on how fast the machine is: conditions are waited for with generous timeouts, and
the pause test reads the simulated time twice with a wait in between."""

import json
import os
import re
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

import ussr
from conftest import run_cli
from test_viewer import atron_pixels, pixels
from ussr.steering import SteeringError
from ussr.viewer import Browser

TIMEOUT = 120.0  # wall seconds any awaited condition may take on a loaded machine


def start_run(tmp_path: Path, *args: str):
    """`ussr run ... --view --no-browser` in a subprocess; returns it and the URL it printed."""
    with open(tmp_path / "stderr.txt", "w") as err:  # the child keeps its own copy
        proc = subprocess.Popen(
            [sys.executable, "-m", "ussr.cli", "run", *args, "--view", "--no-browser", "--quiet", "--json"],
            stdout=subprocess.PIPE,
            stderr=err,
            text=True,
            env=dict(os.environ, PYTHONWARNINGS="error"),
        )
    deadline = time.monotonic() + TIMEOUT
    while time.monotonic() < deadline:
        m = re.search(r"live view on (\S+)\n", (tmp_path / "stderr.txt").read_text())
        if m:
            return proc, m.group(1)
        if proc.poll() is not None:
            break
        time.sleep(0.05)
    proc.kill()
    raise AssertionError("no URL printed: " + (tmp_path / "stderr.txt").read_text())


def wait_for(b: Browser, expr: str, what: str):
    """Poll a page expression until it is truthy; returns its value."""
    deadline = time.monotonic() + TIMEOUT
    while time.monotonic() < deadline:
        v = b.evaluate(expr)
        if v:
            return v
        b.evaluate("new Promise(r => setTimeout(r, 50))")
    raise AssertionError(f"timed out waiting for {what} ({expr}); page errors: {b.errors}")


def live_state(b: Browser) -> dict:
    return b.evaluate("ussrViewer.live.state()")


def test_the_live_page_in_chromium_watches_pauses_steps_inspects_and_steers(tmp_path):
    """ussr-run quadruped --view: frames arrive, pause stops simulated time, Step advances exactly one
    step, a click on a module opens its panel, steering from the panel is logged and replays to the
    same state hash."""
    log = tmp_path / "steer.json"
    proc, url = start_run(tmp_path, "quadruped", "--paused", "--duration", "4", "--steer-log", str(log))
    try:
        with Browser(960, 640) as b:
            b.open_url(url)
            wait_for(b, "ussrViewer.live && ussrViewer.live.state().frames >= 2", "the first frames")
            s = live_state(b)
            assert s["connected"] and s["paused"] and s["running"] and s["t"] == 0
            b.evaluate("document.getElementById('play').click()")
            wait_for(b, "ussrViewer.live.state().t > 0.3", "simulated time to advance while playing")

            # pause: simulated time stops, frames keep coming
            b.evaluate("document.getElementById('play').click()")
            wait_for(b, "ussrViewer.live.state().paused", "the pause")
            frames = live_state(b)["frames"]
            wait_for(b, f"ussrViewer.live.state().frames > {frames} + 2", "frames while paused")
            t1 = live_state(b)["t"]
            b.evaluate("new Promise(r => setTimeout(r, 700))")
            s = live_state(b)
            assert s["t"] == t1 and s["paused"]

            # one step: exactly one dt
            step = s["step"]
            b.evaluate("document.getElementById('step').click()")
            wait_for(b, f"ussrViewer.live.state().step > {step}", "the single step")
            b.evaluate("new Promise(r => setTimeout(r, 500))")
            s = live_state(b)
            assert s["step"] == step + 1 and s["t"] == pytest.approx(t1 + s["dt"], abs=1e-9)

            # inspect: a real mouse click on leg_fl (module 4) opens its panel
            point = b.evaluate("ussrViewer.live.screenPoint(4)")
            assert point is not None, "leg_fl is not visible"
            b.click(point["x"], point["y"])
            wait_for(b, "ussrViewer.live.state().selected === 4", "the click to select leg_fl")
            text = wait_for(
                b, "/\\d+\\.\\d deg/.test(ussrViewer.live.panelText()) && ussrViewer.live.panelText()", "the panel"
            )
            assert "leg_fl" in text and "ATRON" in text and "walker" in text and "hip_front #7" in text

            # steer from the panel: a push, a radio packet
            b.evaluate("document.querySelector('#panel [data-dir=\"+x\"]').click()")
            b.evaluate("document.getElementById('radio-text').value = 'hello'")
            b.evaluate("document.getElementById('radio-send').click()")
            wait_for(b, "ussrViewer.live.state().done.length >= 2", "the steering actions to be applied")
            # the overlays draw, the screenshot shows the robot
            b.evaluate("document.getElementById('showconn').click(); document.getElementById('showir').click()")
            wait_for(b, "ussrViewer.live.state().irLinks > 0", "the IR-link overlay")
            b.evaluate("ussrViewer.core.afterPaint()")
            png = b.screenshot()
            blue, red = atron_pixels(pixels(png))
            assert blue > 0.01 and red > 0.01
            if os.environ.get("USSR_DOCS_IMAGES"):  # docs/viewing.md's picture: USSR_DOCS_IMAGES=docs/images
                Path(os.environ["USSR_DOCS_IMAGES"], "live-view.png").write_bytes(png)

            # bad messages get error replies and change nothing
            b.evaluate("ussrViewer.live.send({action: 'launch', module: 4})")
            b.evaluate("ussrViewer.live.send({action: 'push', module: 99, force: [1, 0, 0]})")
            errors = wait_for(
                b, "ussrViewer.live.state().errors.length >= 2 && ussrViewer.live.state().errors", "the error replies"
            )
            assert "unknown action 'launch'" in errors[0]
            assert "'module' must be an index in [0, 8)" in errors[1]
            done = live_state(b)["done"]
            assert [d["action"] for d in done] == ["push", "radio"] and done[0]["step"] == step + 1

            # as fast as possible to the end
            b.evaluate(
                "const p = document.getElementById('pace'); p.value = 'max'; p.dispatchEvent(new Event('change'))"
            )
            b.evaluate("document.getElementById('play').click()")
            out, _ = proc.communicate(timeout=TIMEOUT)
            assert b.errors == []
        assert proc.returncode == 0, (tmp_path / "stderr.txt").read_text()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    steered = json.loads(out)
    assert steered["sim_time"] == pytest.approx(4.0) and steered["steering"] == 2
    entries = json.loads(log.read_text())
    assert [e["action"] for e in entries] == ["push", "radio"] and entries[1]["hex"] == b"hello".hex()

    # the log replays to the same state; without it the run ends elsewhere
    replay = run_cli("run", "quadruped", "--duration", "4", "--steer", str(log), "--json", "--quiet")
    assert replay.returncode == 0, replay.stderr
    assert json.loads(replay.stdout)["state_hash"] == steered["state_hash"]
    plain = run_cli("run", "quadruped", "--duration", "4", "--json", "--quiet")
    assert json.loads(plain.stdout)["state_hash"] != steered["state_hash"]


class Client:
    """A WebSocket client in a thread, asking for frames one after the other like the page does."""

    def __init__(self, url: str, messages=()):
        from websockets.sync.client import connect

        self.ws = connect(url.replace("http://", "ws://").replace("/?", "/ws?")).__enter__()  # closed by close()
        self.received: list = []
        for m in messages:
            self.ws.send(m if isinstance(m, str) else json.dumps(m))
        self.stop = False
        self.thread = threading.Thread(target=self._pull, daemon=True)
        self.thread.start()

    def _pull(self) -> None:
        try:
            self.ws.send(json.dumps({"action": "frame"}))
            while not self.stop:
                msg = json.loads(self.ws.recv(timeout=TIMEOUT))
                self.received.append(msg)
                if msg["type"] == "frame":
                    self.ws.send(json.dumps({"action": "frame"}))
        except Exception:  # closed by the test
            pass

    def wait_for(self, pred) -> None:
        deadline = time.monotonic() + TIMEOUT
        while not any(pred(m) for m in list(self.received)):
            assert time.monotonic() < deadline, "timed out waiting for a message"
            time.sleep(0.02)

    def close(self) -> None:
        self.stop = True
        self.ws.close()
        self.thread.join(TIMEOUT)

    def of(self, kind: str) -> list:
        return [m for m in self.received if m["type"] == kind]


def test_watching_changes_nothing_and_bad_messages_get_errors_while_the_run_goes_on():
    with ussr.Simulation("quadruped", seed=1) as sim:
        sim.run(2.0)
        plain = sim.state_hash()
    with ussr.Simulation("quadruped", seed=1) as sim:
        view = sim.view(realtime=None, open_browser=False)
        bad = [
            "{not json",
            json.dumps([1, 2]),
            {"action": "explode"},
            {"action": "push", "module": 8, "force": [1, 0, 0]},
            {"action": "push", "module": "0", "force": [1, 0, 0]},
            {"action": "step", "steps": 0},
            {"action": "speed", "realtime": -1},
        ]
        client = Client(view.url, bad)
        sim.run(1.0)
        late = [
            {"action": "push", "module": 0, "force": [500, 0, 0]},
            {"action": "radio", "module": 4, "text": "x" * 200},
            {"action": "connect", "module": 0, "connector": 8},
            {"action": "radio", "module": 0, "hex": "zz"},
        ]
        for m in late:  # checked in full by the simulation loop: errors too, nothing applied
            client.ws.send(json.dumps(m))
        sim.run(1.0)
        client.wait_for(lambda m: m["type"] == "frame" and not m["running"] and m["t"] > 1.5)  # the last frame
        client.close()
        assert sim.state_hash() == plain and sim.steering == []
    errors = [m["message"] for m in client.of("error")]
    assert len(errors) == len(bad) + len(late), errors
    for want in (
        "not valid JSON",
        'a JSON object with an "action"',
        "unknown action 'explode'",
        "'module' must be an index in [0, 8), got 8",
        "got '0'",
        "'steps' must be an integer",
        "'realtime' must be a factor",
        "a push is at most 50 N",
        "a radio packet is 1 to 128 bytes",
        "'connector' must be an integer in [0, 8)",
        "'hex' must be a string of hex digits",
    ):
        assert any(want in e for e in errors), (want, errors)
    frames = client.of("frame")
    assert len(frames) >= 3 and frames[-1]["t"] == pytest.approx(2.0) and not frames[-1]["running"]
    assert all(a["t"] <= b["t"] for a, b in zip(frames, frames[1:]))


def test_the_server_wants_its_token_and_its_own_host_name():
    with ussr.Simulation("two-wheeler", controllers=False) as sim:
        view = sim.view(open_browser=False)
        base = view.url.split("?")[0]
        with urllib.request.urlopen(view.url, timeout=30) as r:
            page = r.read().decode()
            assert r.headers["Content-Type"].startswith("text/html") and r.headers["Referrer-Policy"] == "no-referrer"
        assert "<title>ussr live: two-wheeler.xml" in page and "ussrViewer" in page
        for url, want in (
            (base, "missing or wrong token"),
            (base + "?token=nope", "missing or wrong token"),
            (view.url.replace("/?", "/other?"), "not found"),
        ):
            with pytest.raises(urllib.error.HTTPError) as e:
                urllib.request.urlopen(url, timeout=30)
            assert want in e.value.read().decode()
        req = urllib.request.Request(view.url, headers={"Host": f"evil.example:{view.port}"})  # DNS rebinding
        with pytest.raises(urllib.error.HTTPError) as e:
            urllib.request.urlopen(req, timeout=30)
        assert e.value.code == 403

        from websockets.exceptions import InvalidStatus
        from websockets.sync.client import connect

        with pytest.raises(InvalidStatus) as e:
            with connect(base.replace("http://", "ws://") + "ws?token=wrong"):
                pass
        assert e.value.response.status_code == 403
        assert view.url.startswith("http://127.0.0.1:")
    assert view.closed  # sim.close() stopped the server
    with pytest.raises(OSError):
        urllib.request.urlopen(view.url, timeout=5)


def test_in_jupyter_the_view_shows_inline():
    with ussr.Simulation("two-wheeler", controllers=False) as sim:
        view = sim.view(open_browser=False)
        html = view._repr_html_()
        assert html.startswith("<iframe ") and f'src="{view.url}"' in html and "token=" in html
        assert sim.view() is view  # one view per simulation


def test_a_steered_run_replays_to_the_same_state_and_the_recording_keeps_the_actions(tmp_path):
    def steered(log=None, record=None):
        with ussr.Simulation("quadruped", seed=3, record=record) as sim:
            if log is not None:
                sim.steer(log)
                sim.run(3.0)
            else:
                sim.run(0.5)
                sim.module("leg_fl").push([0, 8, 0], 0.3)
                sim.steer_now({"action": "radio", "module": "leg_br", "text": "hi"})
                sim.run(0.77)
                sim.steer_now({"action": "disconnect", "module": 4, "connector": 4})
                sim.steer_now({"action": "connect", "module": 4, "connector": 0})
                sim.run(3.0 - sim.time)
            return sim.state_hash(), list(sim.steering)

    h, log = steered(record=tmp_path / "s.rec")
    assert [(e["step"], e["action"]) for e in log] == [
        (50, "push"),
        (50, "radio"),
        (127, "disconnect"),
        (127, "connect"),
    ]
    assert log[2]["ok"] is True and log[3]["ok"] is False
    path = ussr.steering.save_steering(tmp_path / "log.json", log)
    assert steered(str(path))[0] == h
    assert steered([])[0] != h
    events = json.loads(__import__("zipfile").ZipFile(tmp_path / "s.rec").read("events.json"))
    assert events["steering"] == log
    assert ussr.recording.load_recording(tmp_path / "s.rec").events["steering"] == log

    with ussr.Simulation("quadruped", seed=3) as sim:
        for bad, want in (
            (
                [{"action": "push", "module": 4, "name": "hip_front", "force": [1, 0, 0], "step": 3}],
                "module 4 is 'leg_fl', not 'hip_front'",
            ),
            ([{"action": "push", "module": 4, "force": [1, 0, 0]}], "'step' must be a non-negative"),
            ({"action": "push"}, "expected a JSON list"),
        ):
            with pytest.raises(SteeringError, match=re.escape(want)):
                sim.steer(bad)
        (tmp_path / "bad.json").write_text("[{")
        with pytest.raises(SteeringError, match="not valid JSON"):
            sim.steer(tmp_path / "bad.json")
        with pytest.raises(SteeringError, match=re.escape("'duration' must be in (0, 2] s, got 5")):
            sim.steer_now({"action": "push", "module": 0, "force": [1, 0, 0], "duration": 5})
    with ussr.Simulation("quadruped", controllers=False) as sim:
        with pytest.raises(SteeringError, match="no controller"):
            sim.steer_now({"action": "radio", "module": 0, "text": "hi"})


def test_a_push_moves_a_module_and_bad_pushes_are_refused():
    with ussr.Simulation("two-wheeler", controllers=False) as sim:
        sim.run(0.5)
        x0 = sim.modules[0].position.copy()
        sim.modules[0].push([0, 0, 40], 0.1)  # a hop
        assert sim.world.pushes_pending() == 10
        sim.run(0.2)
        assert sim.world.pushes_pending() == 0 and sim.modules[0].position[2] > x0[2] + 0.01
        with pytest.raises(ValueError, match="push duration must be positive"):
            sim.world.push(0, [1, 0, 0], -1)
        with pytest.raises(IndexError):
            sim.world.push(9, [1, 0, 0], 0.1)


def test_the_command_line_checks_its_live_options(tmp_path):
    r = run_cli("run", "two-wheeler", "--paused")
    assert r.returncode == 2 and "--paused only apply with --view" in r.stderr
    r = run_cli("run", "two-wheeler", "--realtime", "fast")
    assert r.returncode == 2 and "--realtime must be a factor in (0, 1000] or 'max'" in r.stderr
    r = run_cli("run", "two-wheeler", "--steer", str(tmp_path / "none.json"))
    assert r.returncode == 2 and "none.json: cannot read it" in r.stderr
    # pacing only sleeps: 0.5 simulated seconds at 2x real time take at least 0.25 wall seconds
    r = run_cli("run", "two-wheeler", "--duration", "0.5", "--realtime", "2", "--json", "--quiet")
    s = json.loads(r.stdout)
    plain = json.loads(run_cli("run", "two-wheeler", "--duration", "0.5", "--json", "--quiet").stdout)
    assert s["wall_time"] >= 0.24 and s["state_hash"] == plain["state_hash"]
    # ussr render takes the camera as --camera (its old --view still works)
    for flag in ("--camera", "--view"):
        r = run_cli("render", str(tmp_path / "none.rec"), flag, "-60,25", "--png", str(tmp_path / "a.png"))
        assert r.returncode == 2 and "none.rec" in r.stderr and "AZ,EL" not in r.stderr, r.stderr
        r = run_cli("render", str(tmp_path / "none.rec"), flag, "north", "--png", str(tmp_path / "a.png"))
        assert r.returncode == 2 and "expected AZ,EL or AZ,EL,ZOOM" in r.stderr


def test_a_notebook_shows_the_live_view_inline():
    """A real Jupyter kernel (ipykernel, run by nbclient): sim.view() as a cell's value is the live page
    in an iframe, served while the notebook holds the simulation."""
    import nbclient
    import nbformat

    cells = [
        "import re, urllib.request\nimport ussr\nsim = ussr.Simulation('two-wheeler', controllers=False)\n"
        "view = sim.view(open_browser=False, realtime=None)\nsim.run(0.5)",
        "view",
        "page = urllib.request.urlopen(view.url, timeout=30).read().decode()\nprint('served', len(page))",
        "sim.close()\nprint('closed', view.closed)",
    ]
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in cells])
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nbclient.NotebookClient(nb, timeout=120, kernel_name="python3").execute()
    shown = nb.cells[1].outputs[0]["data"]
    assert shown["text/html"].startswith("<iframe ") and "token=" in shown["text/html"]
    assert shown["text/plain"].startswith("LiveView(http://127.0.0.1:")
    served = int(nb.cells[2].outputs[0]["text"].split()[1])
    assert served > 1000  # the live page itself
    assert nb.cells[3].outputs[0]["text"].strip() == "closed True"
