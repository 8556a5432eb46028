# SPDX-License-Identifier: MIT
"""Steering a running simulation: a radio packet to a module, a connector's latch closed or opened, a
push on a module. Actions are applied between physics steps and logged with their simulated time and
step, so the log (a JSON list, ``ussr-run ROBOT --steer-log FILE``) replays a steered run to the same
state (``ussr-run ROBOT --steer FILE``). See docs/viewing.md."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any, List, Union

from .errors import Error

if TYPE_CHECKING:
    from .sim import Simulation

#: What can be done to a running simulation.
ACTIONS = ("radio", "connect", "disconnect", "push")
MAX_PUSH_FORCE = 50.0  # N: a hard shove for an ATRON module (0.85 kg), not a launch
MAX_PUSH_DURATION = 2.0  # s
DEFAULT_PUSH_DURATION = 0.2
MAX_PACKET = 128  # bytes (the radio's largest payload)


class SteeringError(Error):
    """A steering action that is malformed or does not fit the simulation."""


def _module(sim: "Simulation", a: dict) -> int:
    m = a.get("module")
    if isinstance(m, str):
        try:
            return sim.world.module_index(m)
        except IndexError:
            raise SteeringError(f"no module named {m!r}") from None
    if not isinstance(m, int) or isinstance(m, bool):
        raise SteeringError(f"'module' must be a module index or name, got {m!r}")
    if not 0 <= m < len(sim.modules):
        raise SteeringError(f"module {m} is out of range (the robot has {len(sim.modules)} modules)")
    name = a.get("name")
    if name is not None and name != sim.modules[m].name:
        raise SteeringError(f"module {m} is '{sim.modules[m].name}', not {name!r} (a log of another robot?)")
    return m


def _number(a: dict, key: str, default: Any = None) -> float:
    v = a.get(key, default)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise SteeringError(f"'{key}' must be a finite number, got {v!r}")
    return float(v)


def check_action(sim: "Simulation", a: Any) -> dict:
    """The action `a` (a dict from a page or a log) checked against the simulation and normalised:
    {"action", "module", "name", ...}; raises SteeringError saying what is wrong. Nothing in it is run:
    only these four actions exist."""
    if not isinstance(a, dict):
        raise SteeringError(f"a steering action must be a JSON object, got {type(a).__name__}")
    kind = a.get("action")
    if kind not in ACTIONS:
        raise SteeringError(f"unknown action {kind!r} (known: {', '.join(ACTIONS)})")
    m = _module(sim, a)
    out: dict = {"action": kind, "module": m, "name": sim.modules[m].name}
    if kind == "radio":
        if "hex" in a:
            try:
                data = bytes.fromhex(a["hex"]) if isinstance(a["hex"], str) else None
            except ValueError:
                data = None
            if data is None:
                raise SteeringError(f"'hex' must be a string of hex digits, got {a['hex']!r}")
        elif isinstance(a.get("text"), str):
            data = a["text"].encode("utf-8")
        else:
            raise SteeringError("a radio action needs 'text' (a string) or 'hex' (the bytes in hex)")
        if not 1 <= len(data) <= MAX_PACKET:
            raise SteeringError(f"a radio packet is 1 to {MAX_PACKET} bytes, got {len(data)}")
        if sim.host is None or not sim.host.has_controller(m):
            raise SteeringError(f"module '{out['name']}' has no controller to receive a radio packet")
        out["hex"] = data.hex()
    elif kind in ("connect", "disconnect"):
        c = a.get("connector")
        n = sim.world.num_connectors(m)
        if not isinstance(c, int) or isinstance(c, bool) or not 0 <= c < n:
            raise SteeringError(f"'connector' must be an integer in [0, {n}) for module '{out['name']}', got {c!r}")
        out["connector"] = c
    else:  # push
        f = a.get("force")
        if not (isinstance(f, list) and len(f) == 3):
            raise SteeringError(f"'force' must be a list of 3 numbers [N], got {f!r}")
        force = [_number({"force": v}, "force") for v in f]
        size = math.sqrt(sum(v * v for v in force))
        if size > MAX_PUSH_FORCE:
            raise SteeringError(f"a push is at most {MAX_PUSH_FORCE:g} N, got {size:.3g} N")
        d = _number(a, "duration", DEFAULT_PUSH_DURATION)
        if not 0 < d <= MAX_PUSH_DURATION:
            raise SteeringError(f"'duration' must be in (0, {MAX_PUSH_DURATION:g}] s, got {d:g}")
        out["force"], out["duration"] = force, d
    return out


def apply_action(sim: "Simulation", a: dict) -> dict:
    """Carry out a checked action now (between steps) and return its log entry (time and step added,
    and for connect and disconnect whether the latch started moving)."""
    m = a["module"]
    entry = {"time": sim.time, "step": int(round(sim.time / sim.dt)), **a}
    if a["action"] == "radio":
        sim.host.send_to(m, bytes.fromhex(a["hex"]))
    elif a["action"] == "connect":
        entry["ok"] = bool(sim.world.connect(m, a["connector"]))
    elif a["action"] == "disconnect":
        entry["ok"] = bool(sim.world.disconnect(m, a["connector"]))
    else:
        sim.world.push(m, a["force"], a["duration"])
    return entry


def load_steering(sim: "Simulation", source: Union[str, "os.PathLike[str]", List[dict]]) -> List[dict]:
    """A steering log (a JSON file or the list itself) checked against the simulation: each entry's
    action with its step, in step order."""
    where = "steering log"
    if isinstance(source, (str, os.PathLike)):
        where = str(source)
        try:
            source = json.loads(Path(source).read_text(encoding="utf-8"))
        except OSError as e:
            raise SteeringError(f"{where}: cannot read it ({e.strerror or e})") from None
        except ValueError as e:
            raise SteeringError(f"{where}: not valid JSON ({e})") from None
    if not isinstance(source, list):
        raise SteeringError(f"{where}: expected a JSON list of actions")
    out = []
    for i, e in enumerate(source):
        try:
            a = check_action(sim, e)
            step = e.get("step")
            if not isinstance(step, int) or isinstance(step, bool) or step < 0:
                raise SteeringError(f"'step' must be a non-negative integer, got {step!r}")
        except SteeringError as err:
            raise SteeringError(f"{where}: entry {i}: {err}") from None
        out.append({"step": step, **a})
    out.sort(key=lambda a: a["step"])  # stable: actions of one step keep their order
    return out


def save_steering(path: Union[str, "os.PathLike[str]"], log: List[dict]) -> Path:
    """Write a steering log as JSON (one action a line, for diffs)."""
    path = Path(path)
    path.write_text("[\n" + ",\n".join(json.dumps(e) for e in log) + ("\n" if log else "") + "]\n", encoding="utf-8")
    return path
