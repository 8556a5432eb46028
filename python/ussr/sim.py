# SPDX-License-Identifier: MIT
"""The Pythonic simulation API: ``Simulation`` and per-module handles over ``_core.World``."""

from __future__ import annotations

import os
import re
import secrets
import shutil
import sys
import tempfile
import time
import warnings
import weakref
from dataclasses import dataclass
from typing import Callable, Dict, List, Optional, Union

import numpy as np

from . import _core
from .controllers import controller_command
from .errors import ControllerError, description_error
from .recording import DEFAULT_FPS, Recorder
from .robots import load
from .steering import apply_action, check_action, load_steering

Description = Union[str, "os.PathLike[str]", _core.Model]

_DIRECTIONS = {
    "shortest": _core.Direction.shortest,
    "positive": _core.Direction.positive,
    "negative": _core.Direction.negative,
}


def _remove_stale_tmpdirs() -> None:
    """Remove the socket folders (ussr-PID-*) of runs that died without cleaning up (SIGKILL).

    Only our own folders, of processes that no longer exist; a live run's folder is never touched.
    """
    root = tempfile.gettempdir()
    try:
        names = os.listdir(root)
    except OSError:
        return
    for name in names:
        match = re.fullmatch(r"ussr-(\d+)-[A-Za-z0-9_]+", name)
        path = os.path.join(root, name)
        try:
            if not match or os.lstat(path).st_uid != os.getuid() or not os.path.isdir(path):
                continue
            os.kill(int(match.group(1)), 0)
        except ProcessLookupError:
            shutil.rmtree(path, ignore_errors=True)  # its process is gone
        except (OSError, OverflowError):
            continue  # alive (or not ours to signal), or gone meanwhile


class ControllerOverrideWarning(UserWarning):
    """A command from Python to a module whose own controller process also commands it: the
    controller's next command wins (docs/controllers.md, "Driving modules from Python")."""


class ModuleHandle:
    """One module of a running simulation, addressed by index (stable for the simulation's life).
    Joint commands take `joint` (ATRON: 0, its centre joint; M-TRAN: 0 the north block, 1 the south)."""

    def __init__(self, world: _core.World, index: int, sim: "Simulation"):
        self._world = world
        self._sim = weakref.proxy(sim)
        self.index = index
        self.name = world.module_name(index)
        self.controller = world.model.modules[index].controller

    def __repr__(self) -> str:
        return f"ModuleHandle({self.index}, {self.name!r})"

    @property
    def pose(self) -> _core.Pose:
        """Pose of the module centre (orientation of its north half)."""
        return self._world.module_pose(self.index)

    @property
    def position(self) -> np.ndarray:
        """Module centre [m]."""
        return np.asarray(self._world.module_pose(self.index).pos)

    @property
    def num_joints(self) -> int:
        return self._world.num_joints(self.index)

    @property
    def num_connectors(self) -> int:
        return self._world.num_connectors(self.index)

    @property
    def joint_angle(self) -> float:
        """Joint 0's angle [rad], in (-pi, pi]."""
        return self._world.joint_angle(self.index)

    @property
    def joint_angles(self) -> np.ndarray:
        """Every joint's angle [rad] (ATRON: one, M-TRAN: two)."""
        return np.array([self._world.joint_angle(self.index, j) for j in range(self.num_joints)])

    def proximity(self, connector: int, range: Optional[float] = None) -> float:
        """Distance [m] from a connector along its normal to the nearest other surface (its IR
        proximity sensor), -1 if there is none within `range` (default 0.3 m, the host's)."""
        return self._world.proximity(self.index, connector, 0.3 if range is None else float(range))

    @property
    def joint_speed(self) -> float:
        """Centre-joint speed [rad/s]."""
        return self._world.joint_speed(self.index)

    @property
    def tilt(self) -> np.ndarray:
        """Tilt of the north half's x, y, z axes above the horizontal [deg]."""
        return np.asarray(self._world.tilt(self.index))

    @property
    def is_rotating(self) -> bool:
        return self._world.is_rotating(self.index)

    def _check_driver(self) -> None:
        if self.controller_alive:
            warnings.warn(
                f"module '{self.name}' runs its own controller ({self.controller}), whose next command "
                f"overrides this one; start the Simulation with controllers=False (or give the module "
                f"no controller) to drive it from Python",
                ControllerOverrideWarning,
                stacklevel=3,
            )

    def rotate_to(self, angle: float, direction: str = "shortest", joint: int = 0) -> None:
        """Turn a joint to an angle [rad] (shortest, positive or negative way), then hold."""
        if direction not in _DIRECTIONS:
            raise ValueError(f"direction must be one of {sorted(_DIRECTIONS)}, got {direction!r}")
        self._check_driver()
        self._world.rotate_to(self.index, angle, _DIRECTIONS[direction], joint)

    def rotate_continuous(self, speed: float, joint: int = 0) -> None:
        """Rotate a joint at a fraction of the maximum speed, in [-1, 1]."""
        self._check_driver()
        self._world.rotate_continuous(self.index, speed, joint)

    def stop(self, joint: int = 0) -> None:
        """Stop and hold a joint."""
        self._check_driver()
        self._world.stop(self.index, joint)

    def connect(self, connector: int) -> bool:
        """Start closing a male connector's latch; False if it cannot."""
        return self._world.connect(self.index, connector)

    def disconnect(self, connector: int) -> bool:
        """Start opening a male connector's latch; False if it cannot."""
        return self._world.disconnect(self.index, connector)

    def is_connected(self, connector: int) -> bool:
        return self._world.is_connected(self.index, connector)

    def connector_state(self, connector: int) -> _core.ConnectorState:
        return self._world.connector_state(self.index, connector)

    def push(self, force, duration: float = 0.2) -> None:
        """Push the module: `force` [N, world frame, at its centre] for `duration` [s] of simulated
        time, from the next step on (logged in sim.steering like a push from the live page)."""
        self._sim.steer_now(
            {"action": "push", "module": self.index, "force": [float(v) for v in force], "duration": float(duration)}
        )

    @property
    def controller_alive(self) -> bool:
        """True while the module's controller process is connected and answering."""
        host = self._sim.host
        return host is not None and host.alive(self.index)

    @property
    def counters(self) -> Optional[_core.CommCounters]:
        """Packets sent, received and dropped by this module (None without controllers)."""
        host = self._sim.host
        return None if host is None else host.counters(self.index)


@dataclass
class _Periodic:
    period: float
    fn: Callable[["Simulation"], None]
    next: float


# the stages of Simulation.profile(), in the order they are printed
PROFILE_STAGES = ("collision", "solver", "core", "comm", "controllers", "recording", "logging", "python")

# simulated seconds between pacing sleeps (and live-view frames) when running at a real-time factor
PACE_SLICE = 0.02


class Simulation:
    """A world built from a description (file, bundled robot name or Model), stepped in simulated time.

    Modules whose description names a controller get one controller process each, run in lockstep
    with the physics over a socket (Unix by default). Use it as a context manager, or call close(),
    so the processes and the socket are cleaned up.

    Args:
        description: a description file, a bundled robot name, or a Model.
        seed: run seed (default: the description's); controllers get seeds derived from it.
        controllers: start the described controllers (False: ignore them).
        extern: do not start controllers; wait for externally started ones to connect.
        strict: a controller fault (exit, crash, hang, bad packet) raises ControllerError.
        endpoint: "unix:/path" or "tcp:HOST:PORT" (default: a fresh Unix socket in a temp directory;
            "tcp::PORT" listens on 127.0.0.1 only, "tcp:0.0.0.0:PORT" on every interface).
        turn_timeout: CPU seconds a controller may use for one turn before it is killed as hung (wall
            seconds for an external controller, whose CPU time the simulator cannot see).
        blocked_timeout: wall seconds a started controller may wait inside one turn without using
            CPU before it is killed as blocked.
        token: with extern, the HELLO token every external controller must give (USSR_TOKEN);
            default: a random one per module, printed and in ``tokens``.
        hello_timeout: wall seconds to wait for every controller to connect.
        on_event: called with every controller event (logs, faults) as it is collected.
        record: write a recording of the run to this file (see ussr.recording, docs/recording.md),
            record_fps frames per simulated second; the file is written by close().

    Attributes:
        model: the Model the world was built from.
        world: the core World (every query and command; the Simulation adds controllers and time).
        modules: a ModuleHandle per module, in description order (also sim.module(name)).
        host: the ControllerHost, None without controllers.
        tokens: with extern, each waiting module's HELLO token, by module index.
        events: every controller event so far (logs, faults), in simulated-time order.
        recorder: the Recorder while recording, else None.
        steering: every steering action applied so far (radio packets, connects, disconnects, pushes from
            a live view, steer_now() or steer()), with its simulated time and step (docs/viewing.md).
        realtime: run at this many times real time (pacing only sleeps between steps), None: as fast as
            possible.
        live: the LiveView while one is open (view()), else None.

    Example:
        >>> with Simulation("two-wheeler", seed=1) as sim:
        ...     sim.run(5.0)
        ...     print(sim.center_of_mass)
    """

    def __init__(
        self,
        description: Description,
        seed: Optional[int] = None,
        *,
        controllers: bool = True,
        extern: bool = False,
        strict: bool = False,
        endpoint: Optional[str] = None,
        turn_timeout: float = 5.0,
        blocked_timeout: float = 60.0,
        token: Optional[str] = None,
        hello_timeout: Optional[float] = None,
        on_event: Optional[Callable[[_core.HostEvent], None]] = None,
        record: Optional[Union[str, "os.PathLike[str]"]] = None,
        record_fps: float = DEFAULT_FPS,
    ):
        self.model = description if isinstance(description, _core.Model) else load(description)
        if seed is not None and not (isinstance(seed, (int, np.integer)) and 0 <= seed < 2**63):
            raise ValueError(f"seed must be an integer in [0, 2^63), got {seed!r}")
        self.world = _core.World(self.model, self.model.seed if seed is None else int(seed))
        self.modules = [ModuleHandle(self.world, i, self) for i in range(self.world.num_modules())]
        self.host: Optional[_core.ControllerHost] = None
        self.tokens: dict = {}
        self.events: List[_core.HostEvent] = []
        self._on_event = on_event
        self._periodic: List[_Periodic] = []
        # wall time inside run() and in its Python-side stages, for profile()
        self._wall = {"run": 0.0, "logging": 0.0, "recording": 0.0}
        self._tmpdir: Optional[str] = None
        self._finalizer = None
        self.recorder: Optional[Recorder] = None
        self.steering: List[dict] = []
        self._scheduled: List[dict] = []  # steer(): checked actions by step, not yet applied
        self.realtime: Optional[float] = None
        self._pace_anchor: Optional[tuple] = None  # (wall, simulated time, factor) pacing counts from
        self.live = None
        wanted = [m for m in self.modules if m.controller] if controllers else []
        if wanted:
            self._start_controllers(
                wanted,
                extern,
                strict,
                endpoint,
                (turn_timeout, blocked_timeout),
                token,
                hello_timeout if hello_timeout is not None else (300.0 if extern else 10.0),
            )
        if record is not None:
            try:
                self.record(record, record_fps)
            except BaseException:
                self.close()
                raise
        self._wall = dict.fromkeys(self._wall, 0.0)  # profile() covers run(), not the start-up

    # ---- controllers ----------------------------------------------------------------------

    def _start_controllers(self, wanted, extern, strict, endpoint, timeouts, token, hello_timeout) -> None:
        for name, value in zip(("turn_timeout", "blocked_timeout"), timeouts):
            if not value > 0:
                raise ValueError(f"{name} must be positive, got {value}")
        if token is not None and not (isinstance(token, str) and 0 < len(token) <= 32 and token.isprintable()):
            raise ValueError(f"token must be 1 to 32 printable characters, got {token!r}")
        programs = {}
        if not extern:
            base = os.path.dirname(self.model.source) or "."
            for m in wanted:
                try:
                    programs[m.index] = controller_command(m.controller, base, self.dt)
                except ControllerError as e:
                    where = self.model.modules[m.index].where
                    raise description_error(
                        where.file or self.model.source, where.line, f"module '{m.name}': {e}"
                    ) from None
        if endpoint is None:
            _remove_stale_tmpdirs()
            self._tmpdir = tempfile.mkdtemp(prefix=f"ussr-{os.getpid()}-")
            endpoint = "unix:" + os.path.join(self._tmpdir, "sim.sock")
        cfg = _core.HostConfig()
        cfg.endpoint, cfg.strict = endpoint, bool(strict)
        cfg.turn_timeout, cfg.blocked_timeout = map(float, timeouts)
        try:
            self.host = _core.ControllerHost(self.world, cfg, self.world.seed)
        except BaseException:
            self._remove_tmpdir()
            raise
        # clean up even if the user forgets close(): processes, socket, temp directory
        self._finalizer = weakref.finalize(self, Simulation._cleanup, self.host, self._tmpdir)
        try:
            for m in wanted:
                args = self.model.modules[m.index].controller_args
                if extern:
                    self.tokens[m.index] = token or secrets.token_hex(16)
                    self.host.expect(m.index, args, self.tokens[m.index])
                else:
                    self.host.launch(m.index, programs[m.index], args)
            if extern:
                print(
                    f"ussr: waiting for {len(wanted)} external controllers on {self.host.endpoint} "
                    f"(set USSR_SOCKET={self.host.endpoint}, and USSR_MODULE and USSR_TOKEN to a module's "
                    f"index and token{', or leave USSR_MODULE unset' if token else ''}):",
                    file=sys.stderr,
                )
                for m in wanted:
                    print(
                        f"ussr:   USSR_MODULE={m.index} USSR_TOKEN={self.tokens[m.index]}   # {m.name}", file=sys.stderr
                    )
                sys.stderr.flush()
            # wait in slices so Ctrl-C is noticed
            waited = 0.0
            while not self.host.wait_hellos(0.1):
                waited += 0.1
                self._collect_events()
                if waited >= hello_timeout:
                    missing = ", ".join(self.modules[i].name for i in self.host.missing())
                    raise ControllerError(
                        f"controllers of {missing} did not connect to {self.host.endpoint} within {hello_timeout:g} s"
                    )
            self._collect_events()
        except BaseException:
            self.close()
            raise

    @staticmethod
    def _cleanup(host: Optional[_core.ControllerHost], tmpdir: Optional[str]) -> None:
        if host is not None:
            host.shutdown()
        if tmpdir is not None:
            shutil.rmtree(tmpdir, ignore_errors=True)

    def _remove_tmpdir(self) -> None:
        if self._tmpdir is not None:
            shutil.rmtree(self._tmpdir, ignore_errors=True)
            self._tmpdir = None

    def _collect_events(self) -> None:
        if self.host is None:
            return
        t0 = time.perf_counter()
        for e in self.host.take_events():
            self.events.append(e)
            if self._on_event is not None:
                self._on_event(e)
        self._wall["logging"] += time.perf_counter() - t0

    def close(self) -> None:
        """Write the recording, if any, stop the controller processes and remove the socket (idempotent)."""
        try:
            if self.live is not None:
                self.live.close()
            if self.recorder is not None:
                self.recorder.close()
        finally:
            if self._finalizer is not None:
                self._finalizer()
                self._finalizer = None
            self._remove_tmpdir()

    @property
    def logs(self) -> List[_core.HostEvent]:
        """The controllers' log lines so far."""
        return [e for e in self.events if e.kind == _core.HostEventKind.log]

    @property
    def faults(self) -> List[_core.HostEvent]:
        """Controller faults so far (exits, crashes, hangs, bad packets)."""
        return [e for e in self.events if e.fault]

    def broadcast(self, data: bytes) -> None:
        """Send a radio packet (1 to 128 bytes) from the supervisor to every module's controller."""
        if self.host is None:
            raise ControllerError("this simulation has no controllers to broadcast to")
        self.host.broadcast(bytes(data))

    def send_to(self, module: int, data: bytes) -> None:
        """Send a radio packet (1 to 128 bytes) from the supervisor to one module's controller."""
        if self.host is None:
            raise ControllerError("this simulation has no controllers to send to")
        self.host.send_to(int(module), bytes(data))

    def every(self, period: float, fn: Callable[["Simulation"], None]) -> Callable[[], None]:
        """Call fn(sim) every period [s] of simulated time from now on, between physics steps.
        Returns a function that stops the calls."""
        if not period > 0:
            raise ValueError(f"period must be positive, got {period}")
        p = _Periodic(float(period), fn, self.time + float(period))
        self._periodic.append(p)

        def cancel() -> None:
            self._periodic = [q for q in self._periodic if q is not p]

        return cancel

    def record(self, path: Union[str, "os.PathLike[str]"], fps: float = DEFAULT_FPS) -> Recorder:
        """Record the run from now on into `path` at `fps` frames per simulated second (docs/recording.md);
        close() writes the file. One recording at a time."""
        if self.recorder is not None and not self.recorder.closed:
            raise ValueError(f"this simulation is already recording to {self.recorder.path}")
        self.recorder = Recorder(
            self.world, self.host, self._every_recording, path, fps, events=self.events, steering=self.steering
        )
        return self.recorder

    def _every_recording(self, period: float, fn: Callable[[], None]) -> Callable[[], None]:
        """every() as the Recorder's scheduler (recording.Every): fn() without the Simulation, its time
        counted as profile()'s "recording" stage."""

        def timed(sim: "Simulation") -> None:
            t0 = time.perf_counter()
            fn()
            self._wall["recording"] += time.perf_counter() - t0

        return self.every(period, timed)

    # ---- steering and watching ----------------------------------------------------------

    def steer_now(self, action: dict) -> dict:
        """Apply a steering action now, between steps: {"action": "radio", "module": M, "text": ...} (or
        "hex"), {"action": "connect" / "disconnect", "module": M, "connector": C}, {"action": "push",
        "module": M, "force": [FX, FY, FZ], "duration": S}; M is an index or a name. Returns the entry
        logged in `steering`; raises SteeringError for a bad action."""
        entry = apply_action(self, check_action(self, action))
        self.steering.append(entry)
        return entry

    def steer(self, log) -> int:
        """Replay a steering log (a JSON file, e.g. from ``ussr-run --steer-log``, or the list): each
        action is applied when the run reaches its step. Returns the number of actions scheduled."""
        actions = load_steering(self, log)
        now = int(round(self.time / self.dt))
        late = [a for a in actions if a["step"] < now]
        if late:
            raise ValueError(f"steering log: an action at step {late[0]['step']} is before now (step {now})")
        self._scheduled = sorted(self._scheduled + actions, key=lambda a: a["step"])
        return len(actions)

    def _steer_due(self) -> None:
        now = int(round(self.time / self.dt))
        while self._scheduled and self._scheduled[0]["step"] <= now:
            a = self._scheduled.pop(0)
            a = {k: v for k, v in a.items() if k != "step"}
            self.steering.append(apply_action(self, a))

    def view(
        self,
        *,
        port: int = 0,
        paused: bool = False,
        realtime: Optional[float] = 1.0,
        open_browser: Optional[bool] = None,
        camera=None,
    ):
        """Serve a live view of this simulation on http://127.0.0.1:PORT (a random free port by default,
        a random token in the URL): the page shows every run() as it happens, can pause, single-step,
        change the pace, inspect modules and steer them (docs/viewing.md). `realtime` sets sim.realtime
        (None: as fast as possible); `paused` starts paused; `open_browser` (default: when a desktop is
        there) opens the page. In Jupyter the returned LiveView shows the page inline."""
        from .viewer.live import LiveView

        if self.live is not None:
            return self.live
        self.realtime = realtime
        self.live = LiveView(self, port=port, paused=paused, open_browser=open_browser, camera=camera)
        return self.live

    def _pace(self) -> None:
        """Sleep until the wall clock catches up with simulated time / realtime."""
        f = self.realtime
        if not f:
            self._pace_anchor = None
            return
        now = time.perf_counter()
        if self._pace_anchor is None or self._pace_anchor[2] != f:
            self._pace_anchor = (now, self.time, f)
            return
        wall0, sim0, _ = self._pace_anchor
        ahead = wall0 + (self.time - sim0) / f - now
        if ahead > 0:
            time.sleep(ahead)
        elif ahead < -0.25:  # far behind (a slow machine): do not race to catch up
            self._pace_anchor = (now, self.time, f)

    # ---- lifetime and stepping ------------------------------------------------------------

    def __enter__(self) -> "Simulation":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"Simulation({len(self.modules)} modules, t={self.time:.3f} s)"

    @property
    def time(self) -> float:
        """Simulated time since reset [s]."""
        return self.world.time

    @property
    def dt(self) -> float:
        return self.world.dt

    @property
    def seed(self) -> int:
        return self.world.seed

    def module(self, name: str) -> ModuleHandle:
        """The module with this name; raises IndexError if there is none."""
        return self.modules[self.world.module_index(name)]

    def _advance_to(self, t: float) -> None:
        if self.host is not None:
            self.host.run_until(t)
            self._collect_events()
        else:
            n = int(round((t - self.time) / self.dt))
            if n > 0:
                self.world.step(n)

    def step(self, n: int = 1) -> None:
        """Advance n physics steps (with the controllers, if any)."""
        if n < 0:
            raise ValueError(f"step count must be non-negative, got {n}")
        self.run(n * self.dt)

    def run(
        self, duration: float, progress: Optional[Callable[[float, float], None]] = None, chunk: float = 0.5
    ) -> None:
        """Advance by duration [s] of simulated time, calling progress(t, end) after each chunk [s]
        and the every() callbacks at their times."""
        if duration < 0:
            raise ValueError(f"duration must be non-negative, got {duration}")
        if self.realtime is not None and not (self.realtime > 0 and np.isfinite(self.realtime)):
            raise ValueError(f"realtime must be a positive factor or None, got {self.realtime!r}")
        dt = self.dt
        end = self.time + round(duration / dt) * dt
        self._pace_anchor = None
        if self.live is not None:
            self.live.running(self, True)
        try:
            self._run_to(end, progress, chunk)
        finally:
            if self.live is not None:
                self.live.running(self, False)

    def _run_to(self, end: float, progress, chunk: float) -> None:
        dt = self.dt
        while self.time < end - 0.5 * dt:
            self._steer_due()
            # the live view applies the page's actions here; it blocks while paused (then allows one step)
            limit = self.live.gate(self) if self.live is not None else None
            target = min(end, self.time + chunk)
            for p in self._periodic:
                target = min(target, p.next)
            if self._scheduled:
                target = min(target, self._scheduled[0]["step"] * dt)
            if limit is not None:
                target = min(target, self.time + limit)
            if self.realtime or self.live is not None:
                target = min(target, self.time + PACE_SLICE)
            # targets on the step grid, at least one step ahead
            target = max(self.time + dt, round(target / dt) * dt)
            t0 = time.perf_counter()
            self._advance_to(target)
            for p in self._periodic:
                if p.next <= self.time + 0.5 * dt:
                    p.next += p.period
                    p.fn(self)
            if progress is not None:
                progress(self.time, end)
            self._wall["run"] += time.perf_counter() - t0
            self._pace()

    def profile(self) -> Dict[str, float]:
        """Where the wall time of run() went since the start [s], by stage (PROFILE_STAGES):
        collision and solver (ODE), core (the rest of World.step: motors, connectors, clusters, poses),
        comm (the IR and radio model), controllers (turns over the socket, the controller processes'
        own time included), recording (frames copied and written, packet counters read), logging
        (controller events taken into Python) and python (everything else: this loop and the every()
        callbacks). Also 'wall',
        'simulated' [s], 'steps' and 'turns'."""
        w = self.world.timings()
        h = self.host.timings() if self.host is not None else None
        out = {
            "collision": w.collision,
            "solver": w.solver,
            "core": w.total - w.collision - w.solver - w.recording,
            "comm": h.comm if h else 0.0,
            "controllers": h.controllers if h else 0.0,
            "recording": w.recording + self._wall["recording"],
            "logging": self._wall["logging"],
        }
        out["python"] = max(0.0, self._wall["run"] - sum(out.values()))
        out.update(
            wall=self._wall["run"],
            simulated=self.time,
            steps=float(self.world.stats().steps),
            turns=float(h.turns if h else 0),
        )
        return out

    def reset(self, seed: Optional[int] = None) -> None:
        """Rebuild the initial state (same seed unless given)."""
        if self.recorder is not None and not self.recorder.closed:
            raise ValueError(f"reset() while recording to {self.recorder.path}: close the recording first")
        self.world.reset(self.world.seed if seed is None else int(seed))
        self.steering, self._scheduled = [], []
        self._wall = dict.fromkeys(self._wall, 0.0)

    @property
    def center_of_mass(self) -> np.ndarray:
        """Mass-weighted centre of all modules [m]."""
        return np.asarray(self.world.center_of_mass())

    @property
    def part_positions(self) -> np.ndarray:
        """Read-only view [parts x 3] of part positions [m], refreshed after every step."""
        return self.world.part_positions

    @property
    def part_quaternions(self) -> np.ndarray:
        """Read-only view [parts x 4] of part orientations (w, x, y, z)."""
        return self.world.part_quaternions

    @property
    def module_positions(self) -> np.ndarray:
        """Read-only view [modules x 3] of module centres [m]."""
        return self.world.module_positions

    @property
    def joint_angles(self) -> np.ndarray:
        """Read-only view [joints] of joint angles [rad]."""
        return self.world.joint_angles

    def state_hash(self) -> int:
        """Hash of the full dynamic state (for determinism checks)."""
        return self.world.state_hash()
