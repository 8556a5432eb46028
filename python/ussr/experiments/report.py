# SPDX-License-Identifier: MIT
"""Loading trial tables and writing results: preferred controllers, convergence, Markdown."""

from __future__ import annotations

import datetime
import json
import platform
from pathlib import Path
from typing import Iterable, Optional

import numpy as np
import pyarrow.parquet as pq


def load_trial(path: Path):
    """A trial's table as a dict of numpy columns, plus its spec (from the Parquet metadata)."""
    table = pq.read_table(path)
    meta = {k.decode()[5:]: json.loads(v.decode()) for k, v in (table.schema.metadata or {}).items()
            if k.decode().startswith("ussr.")}
    cols = {name: table.column(name).to_pylist() for name in table.column_names}
    return cols, meta


def reward_trace(cols) -> tuple[np.ndarray, np.ndarray]:
    """(time [s], reward [m/s]) per iteration."""
    rows = sorted((it, t, r) for it, t, r, m in zip(cols["iteration"], cols["time"], cols["reward"],
                                                    cols["module"]) if m == -1)
    return np.array([t for _, t, _ in rows]), np.array([r for _, _, r in rows])


def preferred(cols, modules: Iterable[int]) -> dict[int, tuple]:
    """The preferred controller after each iteration: per module the action with the highest Q
    (the lowest index among equals, as the learner breaks ties)."""
    modules = list(modules)
    best = {}
    for it, m, q in zip(cols["iteration"], cols["module"], cols["q"]):
        if m in modules and q:
            best.setdefault(it, {})[m] = int(np.argmax(q))
    return {it: tuple(v[m] for m in modules) for it, v in sorted(best.items()) if len(v) == len(modules)}


def convergence_time(pref: dict[int, tuple], optimal: set, period: float) -> Optional[float]:
    """Time [s] at which the preferred controller first is one of the optimal ones."""
    for it, c in pref.items():
        if c in optimal:
            return it * period
    return None


def time_to_reach(t: np.ndarray, r: np.ndarray, level: float, smooth: int = 5) -> Optional[float]:
    """Time [s] at which the reward, smoothed over `smooth` iterations, first reaches `level`."""
    if len(r) == 0:
        return None
    n = min(smooth, len(r))
    sm = np.convolve(r, np.ones(n) / n, mode="valid")
    idx = np.nonzero(sm >= level)[0]
    return float(t[idx[0] + n - 1]) if len(idx) else None


def per_minute(traces: list[tuple[np.ndarray, np.ndarray]], minutes: float) -> tuple[np.ndarray, np.ndarray]:
    """(end of each minute, mean over trials of each trial's mean reward in that minute [m/s])."""
    edges = np.arange(0, minutes + 1e-9, 1.0)
    means = [np.mean([r[(t / 60 > a) & (t / 60 <= b)].mean() for t, r in traces])
             for a, b in zip(edges[:-1], edges[1:])]
    return edges[1:], np.array(means)


def transitions(pref: dict[int, tuple], until: Optional[int] = None) -> list[int]:
    """Step sizes (modules that changed) of every change of the preferred controller."""
    steps, last = [], None
    for it, c in pref.items():
        if until is not None and it > until:
            break
        if last is not None and c != last:
            steps.append(sum(a != b for a, b in zip(c, last)))
        last = c
    return steps


def machine() -> str:
    return f"{platform.node()} ({platform.machine()}, {platform.system()} {platform.release()}), " \
           f"Python {platform.python_version()}"


def header(title: str, command: str) -> str:
    return (f"# {title}\n\nMade by `{command}` on {datetime.date.today().isoformat()}, "
            f"machine: {machine()}.\n\n")


def markdown_table(rows: list[list], head: list[str]) -> str:
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out) + "\n"
