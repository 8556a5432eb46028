# SPDX-License-Identifier: MIT
"""Fitting the parameters the hardware papers leave open (``ussr calibrate --fit NAME``).

Each open parameter has a stated search range and the targets it affects. The search evaluates
those targets on a grid over the range (plus the current value), through a parameter override, so
nothing is rebuilt. The rule for the choice: keep the current value if every affected target
passes; otherwise take the passing grid value nearest the current one that has passing neighbours
on both sides (a value that is not on the edge of what works); if nothing passes, the least
residual. The result is written into the parameter file the models read: the value itself, and a
``[fit.NAME]`` table with the range, the feasible interval, the chosen value and its residual.
Rebuild (``pip install .``) to embed a changed value.
"""

from __future__ import annotations

import datetime
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, List, Optional, Tuple

import numpy as np

from .. import _core
from .report import run_targets
from .targets import Target, load_targets


@dataclass(frozen=True)
class OpenParameter:
    key: str  # Parameters key
    lo: float
    hi: float
    points: int
    geometric: bool  # grid spacing
    targets: Tuple[str, ...]  # "module:id"
    why: str


OPEN: Dict[str, OpenParameter] = {
    "ground_friction": OpenParameter(
        "material.concrete.friction",
        0.3,
        1.5,
        13,
        False,
        ("atron:connect_capture", "atron:wheel_speed_bound", "atron:double_lift"),
        "contact friction of module parts on the concrete floor (USSR mu 1)",
    ),
    "max_torque": OpenParameter(
        "atron.max_torque",
        1.0,
        6.0,
        11,
        False,
        (
            "atron:double_lift",
            "atron:triple_lift_fails",
            "atron:lift_capacity",
            "atron:hold_after_lift",
            "atron:hold_horizontal",
            "atron:limited_stop",
        ),
        "ATRON motor torque cap (USSR 3 N m 'realistic'; 'maxacceleration=2 just able to lift two')",
    ),
    "brake_torque": OpenParameter(
        "atron.brake_torque",
        1.0,
        50.0,
        9,
        True,
        ("atron:double_lift", "atron:hold_horizontal", "atron:free_rotation_time"),
        "ATRON braking torque (USSR 15 N m, 'not validated')",
    ),
    "brake_tolerance": OpenParameter(
        "atron.brake_tolerance",
        0.02,
        0.5,
        13,
        True,
        (
            "atron:double_lift",
            "atron:hold_horizontal",
            "atron:free_rotation_time",
            "atron:step_90_time",
            "atron:limited_stop",
        ),
        "overspeed before the ATRON brake engages (ours; USSR brakes at any overspeed)",
    ),
    "align_force": OpenParameter(
        "atron.align_force",
        1.0,
        50.0,
        9,
        True,
        ("atron:connect_capture", "atron:connect_time"),
        "ATRON connector alignment force per point pair (USSR 10 N)",
    ),
}

_FILES = {
    "material": "world.toml",
    "world": "world.toml",
    "comm": "world.toml",
    "atron": "atron.toml",
    "mtran": "mtran.toml",
}


def _grid(p: OpenParameter, current: float) -> List[float]:
    g = np.geomspace(p.lo, p.hi, p.points) if p.geometric else np.linspace(p.lo, p.hi, p.points)
    return sorted(set(float(f"{v:.6g}") for v in g) | {current})


def _score(targets: List[Target], params: _core.Parameters) -> float:
    """Sum of the targets' residuals, each relative to its tolerance or bound (0: all pass)."""
    total = 0.0
    for r in run_targets(targets, params):
        t = r.target
        scale = t.tolerance or abs(t.value or t.max or t.min or 1.0) or 1.0
        res = t.residual(r.measurement.value)
        total += 10.0 if not math.isfinite(res) else res / scale
    return total


def file_parameters(directory: Optional[Path] = None) -> _core.Parameters:
    """The parameters of the files as they are now (the embedded ones overlaid with them), so that
    fits made one after the other see each other's results before a rebuild."""
    directory = Path(directory) if directory is not None else parameters_dir()
    params = _core.default_parameters()
    for f in sorted(set(_FILES.values())):
        params = _core.load_parameters(str(directory / f), params)
    return params


def fit(name: str, directory: Optional[Path] = None) -> dict:
    """Search one open parameter from the parameter files' values; the record of the search (not yet
    written anywhere)."""
    if name not in OPEN:
        raise ValueError(f"unknown open parameter '{name}' (known: {', '.join(OPEN)})")
    p = OPEN[name]
    by_id = {f"{t.module}:{t.id}": t for t in load_targets()}
    targets = [by_id[k] for k in p.targets]
    base = file_parameters(directory)
    current = base.get(p.key)
    scores = []
    for v in _grid(p, current):
        params = file_parameters(directory)
        params.set(p.key, v)
        scores.append((v, _score(targets, params)))
    ok = [s == 0 for _, s in scores]
    values = [v for v, _ in scores]
    i_cur = values.index(current)
    if ok[i_cur]:
        chosen = current
    else:
        robust = [
            i for i in range(len(values)) if ok[i] and (i == 0 or ok[i - 1]) and (i + 1 == len(values) or ok[i + 1])
        ]
        cands = robust or [i for i in range(len(values)) if ok[i]]
        if cands:
            chosen = values[min(cands, key=lambda i: abs(values[i] - current))]
        else:
            chosen = min(scores, key=lambda vs: (vs[1], abs(vs[0] - current)))[0]
    feasible = [v for v, good in zip(values, ok) if good]
    return {
        "name": name,
        "key": p.key,
        "why": p.why,
        "range": [p.lo, p.hi],
        "grid": values,
        "residuals": [round(s, 6) for _, s in scores],
        "feasible": [min(feasible), max(feasible)] if feasible else [],
        "before": current,
        "chosen": chosen,
        "residual": round(dict(scores)[chosen], 6),
        "targets": list(p.targets),
        "date": datetime.date.today().isoformat(),
    }


def parameters_dir() -> Path:
    """The repository's calibration/parameters (the files CMake embeds)."""
    for d in (
        Path(__file__).resolve().parents[3] / "calibration" / "parameters",
        Path.cwd() / "calibration" / "parameters",
    ):
        if d.is_dir():
            return d
    raise FileNotFoundError(
        "calibration/parameters not found: run the fit in a source checkout (or give --parameters-dir)"
    )


def _set_value(text: str, key: str, value: float) -> str:
    """The TOML text with one parameter's value replaced, comments kept."""
    section, rest = key.split(".", 1)
    lines = text.splitlines(keepends=True)
    if section == "material":
        material, field = rest.split(".")
        start = next(i for i, ln in enumerate(lines) if re.match(rf'\s*name\s*=\s*"{re.escape(material)}"', ln))
    else:
        field = rest
        start = next(i for i, ln in enumerate(lines) if ln.strip() == f"[{section}]")
    for i in range(start, len(lines)):
        if i > start and lines[i].lstrip().startswith("["):
            break
        m = re.match(rf"(\s*{re.escape(field)}\s*=\s*)([^#\n]*?)(\s*(#.*)?\n?)$", lines[i])
        if m:
            lines[i] = f"{m.group(1)}{value!r}{m.group(3)}"
            return "".join(lines)
    raise KeyError(f"{key} not found in the parameter file")


def _toml_value(v) -> str:
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return repr(v)


def _set_record(text: str, record: dict) -> str:
    """The TOML text with the [fit.NAME] table replaced (or appended)."""
    header = f"[fit.{record['name']}]"
    body = header + "\n" + "".join(f"{k} = {_toml_value(v)}\n" for k, v in record.items() if k != "name")
    lines = text.splitlines(keepends=True)
    try:
        start = next(i for i, ln in enumerate(lines) if ln.strip() == header)
    except StopIteration:
        return text.rstrip("\n") + "\n\n" + body
    end = next((i for i in range(start + 1, len(lines)) if lines[i].lstrip().startswith("[")), len(lines))
    tail = "".join(lines[end:])
    return "".join(lines[:start]) + body + ("\n" + tail if tail else "")


def write_record(record: dict, directory: Optional[Path] = None) -> Path:
    """Write the chosen value and the [fit.NAME] record into the parameter file of its key; the
    file is checked by the core's loader before it is replaced."""
    directory = Path(directory) if directory is not None else parameters_dir()
    path = directory / _FILES[record["key"].split(".")[0]]
    text = path.read_text()
    new = _set_value(text, record["key"], record["chosen"]) if record["chosen"] != record["before"] else text
    new = _set_record(new, record)
    _core.parse_parameters(new, str(path))  # refuse to write a file the core would not read
    path.write_text(new)
    return path
