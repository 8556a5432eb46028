# SPDX-License-Identifier: MIT
"""The live view: the replay page served while the simulation runs, fed over a WebSocket.

A server thread (asyncio, the ``websockets`` package) on 127.0.0.1 serves the page and the socket; a
random token in the URL is checked on every request. It never touches the World: it only passes
messages. The simulation loop calls ``gate()`` between slices of steps (Simulation.run); there, at a
step boundary, it applies the page's actions, answers frame requests and waits while paused. So
watching changes nothing and a run with a view ends in the same state as one without (docs/viewing.md).
"""

from __future__ import annotations

import asyncio
import base64
import collections
import hmac
import html
import json
import math
import os
import queue
import secrets
import sys
import threading
import time
import webbrowser
from http import HTTPStatus
from pathlib import Path
from typing import TYPE_CHECKING, Optional
from urllib.parse import parse_qs, urlsplit

import numpy as np

from ..learning.log import ACTION_NAMES
from ..recording import QUAT_SCALE, _module_table, terrain_table
from ..steering import ACTIONS, MAX_PUSH_DURATION, MAX_PUSH_FORCE, SteeringError, apply_action, check_action
from .page import ViewerError, page_html

if TYPE_CHECKING:
    from ..sim import Simulation

LOG_TAIL = 8  # log lines kept per module for its panel
LOG_OVERLAY = 6  # latest log lines of all modules over the scene
MAX_MESSAGE = 1 << 16  # bytes: a client message is a small JSON object
MAX_REALTIME = 1000.0
CONTROL = ("frame", "inspect", "pause", "play", "step", "speed")


def _b64(a, dtype: str) -> str:
    return base64.b64encode(np.ascontiguousarray(a, dtype=dtype).tobytes()).decode("ascii")


def _int(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _desktop() -> bool:
    """True where webbrowser would open a graphical browser (never a text one inside our terminal)."""
    return sys.platform in ("darwin", "win32") or bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


class LiveView:
    """A live view of a Simulation, made by ``sim.view()`` (see there); ``url`` is the page. Shows
    inline in Jupyter. ``close()`` (also done by ``sim.close()``) stops the server."""

    def __init__(
        self, sim: "Simulation", port: int = 0, paused: bool = False, open_browser: Optional[bool] = None, camera=None
    ):
        if not _int(port) or not 0 <= port < 65536:
            raise ViewerError(f"port must be 0 (any free one) to 65535, got {port!r}")
        self.token = secrets.token_urlsafe(18)
        self.paused = bool(paused)
        self.closed = False
        self._lock = threading.Lock()
        self._steps = 0  # single steps asked for while paused
        self._realtime = ("keep",)  # a pace asked for, applied by the simulation loop
        self._inbox: "queue.Queue[tuple]" = queue.Queue()  # server thread -> simulation loop
        self._want = threading.Event()  # some client waits for a frame
        self._selected: set = set()  # modules whose panel is open on some page
        self._running = False
        self._dt = sim.dt
        self._connectors = [sim.world.num_connectors(m) for m in range(len(sim.modules))]
        self._names = [m.name for m in sim.modules]
        self._seen = 0  # sim.events taken into the log tails
        self._faults = 0
        self._tails = [collections.deque(maxlen=LOG_TAIL) for _ in sim.modules]
        self._overlay: collections.deque = collections.deque(maxlen=LOG_OVERLAY)
        self._rate: collections.deque = collections.deque()  # (wall, simulated time) for the readout
        self._page = page_html(self._page_data(sim, camera), live=True)
        self._latest = self._frame(sim, range(len(sim.modules)))
        self._clients: dict = {}  # websocket -> its selected module (server thread only)
        self._wanting: set = set()  # websockets waiting for a frame (server thread only)
        self._loop = asyncio.new_event_loop()
        ready = threading.Event()
        self._error: Optional[BaseException] = None
        self._thread = threading.Thread(target=self._serve_forever, args=(port, ready), name="ussr-live", daemon=True)
        self._thread.start()
        ready.wait(30)
        if self._error is not None or not hasattr(self, "port"):
            self.close()
            raise ViewerError(f"cannot serve the live view on 127.0.0.1:{port}: {self._error or 'no answer'}")
        self.url = f"http://127.0.0.1:{self.port}/?token={self.token}"
        print(f"ussr: live view on {self.url}", file=sys.stderr, flush=True)
        if open_browser or (open_browser is None and _desktop()):
            try:
                webbrowser.open(self.url)
            except webbrowser.Error:
                pass

    def __repr__(self) -> str:
        return f"LiveView({self.url if not self.closed else 'closed'})"

    def _repr_html_(self) -> str:
        """Jupyter: the live page in an iframe, with its address."""
        url = html.escape(self.url, quote=True)
        return (
            f'<iframe src="{url}" width="100%" height="640" style="border:1px solid #ccd" '
            f'title="ussr live view"></iframe><div><a href="{url}" target="_blank">{url}</a></div>'
        )

    # ---- page data (simulation thread) -----------------------------------------------------------

    def _page_data(self, sim: "Simulation", camera) -> dict:
        """The replay page's data for one frame, the state now, plus what the live page needs."""
        modules, shapes = _module_table(sim.world)
        w, comm = sim.world, sim.model.comm
        return {
            "title": f"{Path(sim.model.source or 'model').name}, seed {sim.seed}",
            "fps": round(1.0 / max(sim.dt, 0.02), 6),
            "t0": 0.0,
            "frames": 1,
            "parts": w.num_parts_total(),
            "modules": [{k: m[k] for k in ("name", "kind", "type", "parts", "connectors")} for m in modules],
            "shapes": shapes,
            "terrain": terrain_table(sim.model),
            "time": _b64([0.0], "<f8"),
            "pos": _b64(w.part_positions, "<f4"),
            "quat": _b64(np.rint(w.part_quaternions * QUAT_SCALE), "<i2"),
            "quat_scale": QUAT_SCALE,
            "message_time": _b64([0.0], "<f8"),
            "messages": _b64([0, 0, 0], "<i4"),
            "connections": {"initial": [], "changes": []},
            "actions": [],
            "action_names": list(ACTION_NAMES),
            "rewards": [],
            "reward_source": None,
            "faults": [],
            "logs": [],
            "live": {
                "dt": sim.dt,
                "ir_range": comm.ir_range,
                "ir_cone_deg": comm.ir_cone_deg,
                "max_force": MAX_PUSH_FORCE,
                "max_push_duration": MAX_PUSH_DURATION,
                "controllers": [
                    bool(sim.host is not None and sim.host.has_controller(m)) for m in range(len(sim.modules))
                ],
                "camera": list(camera) if camera else None,
            },
        }

    # ---- simulation thread ---------------------------------------------------------------------

    def running(self, sim: "Simulation", on: bool) -> None:
        """Simulation.run() starts or ends: the pages see it; at the end every module's details go
        into the last frame, which answers the pages until the next run()."""
        self._running = on
        self._rate.clear()
        if on:
            self._want.set()  # a fresh frame for pages waiting since the last run
        else:
            self._take_events(sim)
            self._latest = self._frame(sim, range(len(self._names)))
            self._post(self._send_frame, self._latest, True)

    def gate(self, sim: "Simulation") -> Optional[float]:
        """Called by Simulation.run() between slices: apply the pages' actions, send a frame if one is
        wanted, wait while paused. Returns the simulated seconds the next slice may cover (one step
        after a single-step request), None for no limit."""
        waited = False
        self._take_events(sim)
        while True:
            self._apply(sim)
            if self._want.is_set():
                self._want.clear()
                self._post(self._send_frame, self._frame(sim, sorted(self._selected)), False)
            with self._lock:
                if self._steps > 0:
                    self._steps -= 1
                    allow = sim.dt
                    break
                if not self.paused or self.closed:
                    allow = None
                    break
            waited = True
            try:
                self._handle(sim, self._inbox.get(timeout=0.1))  # woken by any message
            except queue.Empty:
                pass
        if waited:
            sim._pace_anchor = None  # pacing counts from the end of the pause
            self._rate.clear()
        self._rate.append((time.perf_counter(), sim.time))
        while len(self._rate) > 2 and self._rate[-1][0] - self._rate[0][0] > 1.0:
            self._rate.popleft()
        return allow

    def _apply(self, sim: "Simulation") -> None:
        """Carry out the queued steering actions and pace changes (at a step boundary)."""
        with self._lock:
            pace, self._realtime = self._realtime, ("keep",)
        if pace != ("keep",):
            sim.realtime = pace[0]
        while True:
            try:
                self._handle(sim, self._inbox.get_nowait())
            except queue.Empty:
                return

    def _handle(self, sim: "Simulation", item: tuple) -> None:
        if item[0] == "steer":  # else a wake-up
            _, ws, msg = item
            try:
                entry = apply_action(sim, check_action(sim, msg))
            except SteeringError as e:
                self._post(self._reply, ws, {"type": "error", "action": msg.get("action"), "message": str(e)})
                return
            sim.steering.append(entry)
            self._post(self._reply, ws, {"type": "done", **entry})

    def _take_events(self, sim: "Simulation") -> None:
        """Controller log lines and faults since the last call, into the tails the page shows."""
        events = sim.events
        for e in events[self._seen :]:
            if e.fault:
                self._faults += 1
            elif e.text and 0 <= e.module < len(self._tails) and e.kind.name == "log":
                line = [round(e.time, 3), e.module, e.text[:160]]
                self._tails[e.module].append(line)
                self._overlay.append(line)
        self._seen = len(events)

    def _frame(self, sim: "Simulation", details) -> str:
        """The state now as the JSON message the page draws."""
        w = sim.world
        now = time.perf_counter()
        rtf = None
        if len(self._rate) >= 2 and now - self._rate[0][0] > 0.05:
            rtf = (sim.time - self._rate[0][1]) / (now - self._rate[0][0])
        conns = [[c.module_a, c.connector_a, c.module_b, c.connector_b] for c in w.connections()]
        states = "".join(str(int(w.connector_state(m, c))) for m, n in enumerate(self._connectors) for c in range(n))
        host = sim.host
        packets = [0, 0, 0]
        if host is not None:
            for m in range(len(self._names)):
                if host.has_controller(m):
                    k = host.counters(m)
                    packets = [packets[0] + k.sent, packets[1] + k.received, packets[2] + k.dropped]
        with self._lock:
            paused, steps = self.paused, self._steps
        partners = {}
        for a, ca, b, cb in conns:
            partners[(a, ca)], partners[(b, cb)] = [b, cb], [a, ca]
        return json.dumps(
            {
                "type": "frame",
                "t": sim.time,
                "step": int(round(sim.time / sim.dt)),
                "running": self._running,
                "paused": paused,
                "steps_pending": steps,
                "realtime": sim.realtime,
                "rtf": None if rtf is None or not math.isfinite(rtf) else round(rtf, 3),
                "pos": _b64(w.part_positions, "<f4"),
                "quat": _b64(np.rint(w.part_quaternions * QUAT_SCALE), "<i2"),
                "connections": conns,
                "states": states,
                "packets": packets,
                "faults": self._faults,
                "logs": list(self._overlay),
                "steering": len(sim.steering),
                "modules": {str(m): self._detail(sim, m, partners) for m in details},
            },
            separators=(",", ":"),
        )

    def _detail(self, sim: "Simulation", m: int, partners: dict) -> dict:
        """What the page's panel shows about module m."""
        w, h, d = sim.world, sim.modules[m], sim.model.modules[m]
        host = sim.host
        k = host.counters(m) if host is not None and host.has_controller(m) else None
        return {
            "name": h.name,
            "type": d.type,
            "family": "M-TRAN" if w.module_kind(m).name == "mtran" else "ATRON",
            "controller": h.controller or None,
            "alive": bool(h.controller_alive),
            "turns": host.turns(m) if k is not None else None,
            "joints": [round(math.degrees(w.joint_angle(m, j)), 2) for j in range(w.num_joints(m))],
            "joint_modes": [w.joint_mode(m, j).name for j in range(w.num_joints(m))],
            "position": [round(float(v), 4) for v in w.module_pose(m).pos],
            "connectors": [
                {"male": bool(w.is_male(m, c)), "state": w.connector_state(m, c).name, "partner": partners.get((m, c))}
                for c in range(self._connectors[m])
            ],
            "counters": None if k is None else {"sent": k.sent, "received": k.received, "dropped": k.dropped},
            "log": list(self._tails[m]),
        }

    def _post(self, fn, *args) -> None:
        if not self.closed:
            try:
                self._loop.call_soon_threadsafe(fn, *args)
            except RuntimeError:  # the loop has stopped
                pass

    # ---- server thread -------------------------------------------------------------------------

    def _serve_forever(self, port: int, ready: threading.Event) -> None:
        asyncio.set_event_loop(self._loop)
        try:
            self._loop.run_until_complete(self._serve(port, ready))
        except BaseException as e:  # reported by __init__ if it happens before the server is up
            self._error = e
        finally:
            ready.set()
            self._loop.close()

    async def _serve(self, port: int, ready: threading.Event) -> None:
        from websockets.asyncio.server import serve

        self._stop = self._loop.create_future()
        async with serve(
            self._session, "127.0.0.1", port, process_request=self._http, max_size=MAX_MESSAGE, ping_interval=None
        ) as server:
            self.port = server.sockets[0].getsockname()[1]
            ready.set()
            await self._stop
            for ws in list(self._clients):
                await ws.close(1001, "the simulation closed its view")

    def _http(self, connection, request):
        """Every request: the token (and our own host name, against DNS rebinding) first; then the page
        at /, the socket at /ws."""
        url = urlsplit(request.path)
        token = parse_qs(url.query).get("token", [""])[0]
        host = request.headers.get("Host", "")
        if host not in (f"127.0.0.1:{self.port}", f"localhost:{self.port}"):
            return connection.respond(HTTPStatus.FORBIDDEN, "wrong host\n")
        if not hmac.compare_digest(token.encode(), self.token.encode()):
            return connection.respond(HTTPStatus.FORBIDDEN, "missing or wrong token\n")
        if url.path == "/ws":
            return None  # go on with the WebSocket handshake
        if url.path != "/":
            return connection.respond(HTTPStatus.NOT_FOUND, "not found\n")
        r = connection.respond(HTTPStatus.OK, self._page)
        del r.headers["Content-Type"]
        r.headers["Content-Type"] = "text/html; charset=utf-8"
        r.headers["Cache-Control"] = "no-store"
        r.headers["Referrer-Policy"] = "no-referrer"  # the token stays here
        return r

    async def _session(self, ws) -> None:
        self._clients[ws] = None
        try:
            await ws.send(self._latest)
            async for raw in ws:
                self._on_message(ws, raw)
        except Exception:  # a connection that breaks ends its session only
            pass
        finally:
            self._clients.pop(ws, None)
            self._wanting.discard(ws)
            self._select()

    def _select(self) -> None:
        with self._lock:
            self._selected = {m for m in self._clients.values() if m is not None}

    def _reply(self, ws, msg: dict) -> None:
        if ws in self._clients:
            self._loop.create_task(self._send(ws, json.dumps(msg)))

    async def _send(self, ws, text: str) -> None:
        try:
            await ws.send(text)
        except Exception:  # closed meanwhile
            pass

    def _send_frame(self, text: str, everyone: bool) -> None:
        for ws in list(self._clients):
            if everyone or ws in self._wanting:
                self._wanting.discard(ws)
                self._loop.create_task(self._send(ws, text))

    def _broadcast_state(self) -> None:
        with self._lock:
            msg = json.dumps(
                {"type": "state", "paused": self.paused, "steps_pending": self._steps, "running": self._running}
            )
        for ws in list(self._clients):
            self._loop.create_task(self._send(ws, msg))

    def _on_message(self, ws, raw) -> None:
        """One client message, checked; anything wrong gets an error reply and nothing else."""

        def error(text: str) -> None:
            self._reply(ws, {"type": "error", "message": text})

        try:
            msg = json.loads(raw)
        except (ValueError, TypeError) as e:
            return error(f"not valid JSON: {e}")
        if not isinstance(msg, dict) or not isinstance(msg.get("action"), str):
            return error('a message is a JSON object with an "action"')
        action = msg["action"]
        if action not in CONTROL + ACTIONS:
            return error(f"unknown action {action!r} (known: {', '.join(CONTROL + ACTIONS)})")
        m = msg.get("module")
        if action in ACTIONS or (action == "inspect" and m is not None):
            if not _int(m) or not 0 <= m < len(self._names):
                return error(f"'module' must be an index in [0, {len(self._names)}), got {m!r}")
        if action == "frame":
            self._wanting.add(ws)
            if self._running:
                self._want.set()
                self._inbox.put(("wake",))
        elif action == "inspect":
            self._clients[ws] = m
            self._select()
            self._want.set()
        elif action in ("pause", "play", "step"):
            n = msg.get("steps", 1)
            if action == "step" and (not _int(n) or not 1 <= n <= 100000):
                return error(f"'steps' must be an integer in [1, 100000], got {n!r}")
            with self._lock:
                self.paused = action != "play"
                if action == "step":
                    self._steps += n
                elif action == "play":
                    self._steps = 0
            self._inbox.put(("wake",))
            self._broadcast_state()
        elif action == "speed":
            f = msg.get("realtime")
            if f is not None and (
                isinstance(f, bool)
                or not isinstance(f, (int, float))
                or not math.isfinite(f)
                or not 0 < f <= MAX_REALTIME
            ):
                return error(
                    f"'realtime' must be a factor in (0, {MAX_REALTIME:g}] or null (as fast as possible), got {f!r}"
                )
            with self._lock:
                self._realtime = (None if f is None else float(f),)
            self._inbox.put(("wake",))
        else:  # a steering action: checked in full and applied by the simulation loop
            self._inbox.put(("steer", ws, msg))
            if not self._running:
                self._reply(
                    ws,
                    {
                        "type": "queued",
                        "action": action,
                        "message": f"{action}: applied when the simulation runs again",
                    },
                )

    # ---- lifetime --------------------------------------------------------------------------------

    def close(self) -> None:
        """Stop the server (the pages say so); idempotent."""
        if self.closed:
            return
        self.closed = True
        stop = getattr(self, "_stop", None)
        if stop is not None and self._thread.is_alive():
            try:
                self._loop.call_soon_threadsafe(lambda: stop.done() or stop.set_result(None))
            except RuntimeError:
                pass
        self._thread.join(10)
