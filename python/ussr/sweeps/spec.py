# SPDX-License-Identifier: MIT
"""Sweep specs: a TOML file naming an experiment, the parameters every trial shares, a grid of
parameters to combine, the number of trials per grid point and the base seed.

    experiment = "alpha-sweep"      # name: part of every trial's key and stored with it
    trials = 10                     # per grid point; trial k has seed = seed + k
    seed = 1
    robot = "quadruped"             # any trial parameter here is shared by all trials
    minutes = 60

    [grid]                          # every combination of these lists
    strategy = ["normal", "accelerated"]
    alpha = [0.05, 0.1, 0.2]
    T = [5.0, 7.0]                  # T is the learning period (the paper's name for it)
"""

from __future__ import annotations

import itertools
import re
import sys
from dataclasses import dataclass
from pathlib import Path

from ..learning.trial import TrialSpec

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python < 3.11
    import tomli as tomllib

STRATEGIES = ("normal", "accelerated", "random")
MODES = ("action", "table")
REWARDS = ("radio", "ir")
EXPLORE = ("any", "other")
ALIASES = {"T": "period"}


def _number(name, v, lo=None, hi=None, lo_open=False):
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ValueError(f"{name} must be a number, got {v!r}")
    v = float(v)
    if lo is not None and (v < lo or (lo_open and v == lo)):
        raise ValueError(f"{name} must be {'>' if lo_open else '>='} {lo:g}, got {v:g}")
    if hi is not None and v > hi:
        raise ValueError(f"{name} must be <= {hi:g}, got {v:g}")
    return v


def _choice(options):
    def check(name, v):
        if v not in options:
            raise ValueError(f"{name} must be one of {', '.join(options)}, got {v!r}")
        return v

    return check


def _text(name, v):
    if not isinstance(v, str):
        raise ValueError(f"{name} must be a string, got {v!r}")
    return v


def _robot(name, v):
    from ..errors import Error
    from ..robots import load

    _text(name, v)
    try:
        load(v)
    except Error as e:
        raise ValueError(f"{name}: {e}") from e
    return v


def _numbers(name, v):
    if not isinstance(v, list) or not v:
        raise ValueError(f"{name} must be a non-empty list of numbers, got {v!r}")
    return tuple(_number(f"{name}[{i}]", x) for i, x in enumerate(v))


def _labels(name, v):
    if not isinstance(v, list):
        raise ValueError(f"{name} must be a list of module labels, got {v!r}")
    return tuple(_text(f"{name}[{i}]", x) for i, x in enumerate(v))


# the trial parameters a sweep may set or vary, with their checks
PARAMETERS = {
    "robot": _robot,
    "strategy": _choice(STRATEGIES),
    "minutes": lambda n, v: _number(n, v, 0, lo_open=True),
    "period": lambda n, v: _number(n, v, 0, lo_open=True),
    "alpha": lambda n, v: _number(n, v, 0, 1),
    "epsilon": lambda n, v: _number(n, v, 0, 1),
    "explore": _choice(EXPLORE),
    "q0": _numbers,
    "mode": _choice(MODES),
    "reward": _choice(REWARDS),
    "extra": _text,
    "disabled_labels": _labels,
}
_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")


@dataclass(frozen=True)
class Sweep:
    experiment: str
    trials: int
    seed: int
    fixed: dict  # parameter -> value, shared by all trials
    grid: dict  # parameter -> tuple of values
    source: str

    def trial_specs(self) -> list[TrialSpec]:
        """Seed-major: a sweep stopped early has the same number of trials at every grid point."""
        names = list(self.grid)
        points = list(itertools.product(*(self.grid[n] for n in names)))
        specs = []
        for k in range(self.trials):
            for values in points:
                params = dict(self.fixed) | dict(zip(names, values))
                # the varied parameters name the trial, beside robot, strategy and seed
                tags = tuple((n, _tag(v)) for n, v in zip(names, values) if n not in ("robot", "strategy"))
                specs.append(TrialSpec(self.experiment, seed=self.seed + k, tags=tags, **params))
        return specs

    def as_dict(self) -> dict:
        return {
            "experiment": self.experiment,
            "trials": self.trials,
            "seed": self.seed,
            "fixed": self.fixed,
            "grid": self.grid,
            "source": self.source,
        }


def _tag(v) -> str:
    if isinstance(v, tuple):
        return "_".join(_tag(x) for x in v)
    return f"{v:g}" if isinstance(v, float) else re.sub(r"[^A-Za-z0-9_.]+", "_", str(v))


def parse_sweep(text: str, source: str = "<sweep>") -> Sweep:
    """Parse and check a sweep spec; every error names the source and the offending entry."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ValueError(f"{source}: not valid TOML: {e}") from e
    try:
        return _build(data, source)
    except ValueError as e:
        raise ValueError(f"{source}: {e}") from e


def load_sweep(path) -> Sweep:
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as e:
        raise OSError(f"cannot read the sweep spec {path}: {e.strerror or e}") from e
    return parse_sweep(text, str(path))


def _build(data: dict, source: str) -> Sweep:
    data = dict(data)
    experiment = data.pop("experiment", None)
    if not isinstance(experiment, str) or not _NAME.match(experiment):
        raise ValueError(
            f"'experiment' must be a name of letters, digits, '.', '_' or '-' (it names the trials), got {experiment!r}"
        )
    trials = data.pop("trials", 10)
    seed = data.pop("seed", 1)
    for name, v, lo in (("trials", trials, 1), ("seed", seed, 0)):
        if isinstance(v, bool) or not isinstance(v, int) or v < lo:
            raise ValueError(f"'{name}' must be an integer >= {lo}, got {v!r}")
    grid_raw = data.pop("grid", {})
    if not isinstance(grid_raw, dict):
        raise ValueError("'grid' must be a table: [grid] with one list per parameter")
    fixed = {}
    for k, v in data.items():
        name = _param(k, "the top level")
        fixed[name] = PARAMETERS[name](k, v)
    grid = {}
    for k, values in grid_raw.items():
        name = _param(k, "[grid]")
        if name in fixed:
            raise ValueError(f"'{k}' is set both at the top level and in [grid]")
        if not isinstance(values, list) or not values:
            raise ValueError(f"[grid] {k} must be a non-empty list of values, got {values!r}")
        checked = tuple(PARAMETERS[name](f"[grid] {k}[{i}]", v) for i, v in enumerate(values))
        if len(set(checked)) != len(checked):
            raise ValueError(f"[grid] {k} lists a value twice: {values!r}")
        grid[name] = checked
    if "robot" not in fixed and "robot" not in grid:
        raise ValueError("no robot: set 'robot' at the top level or list robots in [grid]")
    return Sweep(experiment, trials, seed, fixed, grid, source)


def _param(key: str, where: str) -> str:
    name = ALIASES.get(key, key)
    if name not in PARAMETERS:
        known = ", ".join(sorted(set(PARAMETERS) | set(ALIASES)))
        raise ValueError(
            f"unknown parameter '{key}'{' in ' + where if where else ''} (known: {known}; "
            f"and experiment, trials, seed, [grid])"
        )
    return name
