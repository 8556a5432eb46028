# SPDX-License-Identifier: MIT
"""Loading trial tables and writing results: preferred controllers, convergence, Markdown."""

from __future__ import annotations

import datetime
import json
import math
import platform
from pathlib import Path
from typing import Iterable, Optional, Sequence

import numpy as np
import pyarrow.parquet as pq


def load_trial(path: Path):
    """A trial's table as a dict of numpy columns, plus its spec (from the Parquet metadata); a
    ResultsError if the file does not match the checksum its store's manifest has for it."""
    from .store import trial_checksums, verify_trial_file

    verify_trial_file(path, *trial_checksums(path))
    table = pq.read_table(path)
    meta = {
        k.decode()[5:]: json.loads(v.decode())
        for k, v in (table.schema.metadata or {}).items()
        if k.decode().startswith("ussr.")
    }
    cols = {name: table.column(name).to_pylist() for name in table.column_names}
    return cols, meta


def reward_trace(cols) -> tuple[np.ndarray, np.ndarray]:
    """(time [s], reward [m/s]) per iteration."""
    rows = sorted(
        (it, t, r) for it, t, r, m in zip(cols["iteration"], cols["time"], cols["reward"], cols["module"]) if m == -1
    )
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


def init_iterations(meta: dict, choices: int = 3) -> int:
    """Iterations of a trial's initialisation phase: each learner tries each of its `choices` once
    (the 3 actions; in table mode its set-points), all in parallel; none when the trial's spec gives
    the initial Q values (learning.c)."""
    return 0 if meta.get("q0") is not None else choices


def settled(ok: Sequence[bool], hold: Optional[int]) -> Optional[int]:
    """Index of the first element from which `ok` stays true for `hold` elements in a row (None:
    to the end of the sequence); None if there is none. A run cut off by the end of the sequence
    before `hold` elements does not count: it was not seen to stay."""
    run = 0
    for i, v in enumerate(ok):
        run = run + 1 if v else 0
        if hold is not None and run >= hold:
            return i - hold + 1
    return len(ok) - run if hold is None and run else None


def settle_time(
    pref: dict[int, tuple], optimal: set, period: float, hold: Optional[float], start: int = 0
) -> Optional[float]:
    """Time [s] from which the preferred controller is one of the optimal ones and stays one for
    `hold` seconds (None: to the end of the trial), counted from iteration `start` on (the end of
    the initialisation phase, whose preferences come from partly initialised estimates)."""
    its = [it for it in pref if it >= start]
    iterations = None if hold is None else max(1, math.ceil(hold / period))
    k = settled([pref[it] in optimal for it in its], iterations)
    return None if k is None else its[k] * period


def time_to_reach(
    t: np.ndarray, r: np.ndarray, level: float, smooth: int = 5, start: int = 0, hold: Optional[int] = 1
) -> Optional[float]:
    """Time [s] at which the reward, smoothed over `smooth` iterations, first reaches `level` and
    stays there for `hold` iterations in a row (None: to the end). Rewards before index `start` (the
    initialisation phase) are left out, so no window includes them."""
    t, r = t[start:], r[start:]
    if len(r) == 0:
        return None
    n = min(smooth, len(r))
    sm = np.convolve(r, np.ones(n) / n, mode="valid")
    k = settled(sm >= level, hold)
    return None if k is None else float(t[k + n - 1])


def per_minute(traces: list[tuple[np.ndarray, np.ndarray]], minutes: float) -> tuple[np.ndarray, np.ndarray]:
    """(end of each minute, mean over trials of each trial's mean reward in that minute [m/s])."""
    edges = np.arange(0, minutes + 1e-9, 1.0)
    means = [
        np.mean([r[(t / 60 > a) & (t / 60 <= b)].mean() for t, r in traces]) for a, b in zip(edges[:-1], edges[1:])
    ]
    return edges[1:], np.array(means)


def plot_binned(ax, traces: list[np.ndarray], iterations: int, bin_: int, label: str) -> None:
    """Plot the mean over trials of per-iteration rewards [m/s] in bins of `bin_` iterations, in cm/s,
    with a band of +- one sample std; traces shorter than `iterations` are left out."""
    traces = [r[:iterations] for r in traces if len(r) >= iterations]
    if not traces:
        return
    v = np.array(traces)[:, : iterations // bin_ * bin_].reshape(len(traces), -1, bin_).mean(axis=2)
    x = (np.arange(v.shape[1]) + 1) * bin_
    ax.plot(x, v.mean(axis=0) * 100, label=f"{label} (n = {len(traces)})")
    if len(v) > 1:
        sd = np.std(v, axis=0, ddof=1)
        ax.fill_between(x, (v.mean(axis=0) - sd) * 100, (v.mean(axis=0) + sd) * 100, alpha=0.2)


def censor(pref: dict[int, tuple], brief: int = 2) -> dict[int, tuple]:
    """The preferred controllers without the brief ones: a controller preferred for `brief` or fewer
    iterations between two changes is left out, as the paper's Table 2 does ("very brief
    transitions of one or two learning steps (7-14 seconds) are censored away"). The first and the
    last controller of the trial stay: they are not between two changes. Runs are measured in the
    uncensored sequence, so removing one never makes a neighbour brief."""
    its = list(pref)
    runs, i = [], 0  # (first index, length) of each run of one controller
    while i < len(its):
        j = i
        while j + 1 < len(its) and pref[its[j + 1]] == pref[its[i]]:
            j += 1
        runs.append((i, j - i + 1))
        i = j + 1
    keep = {
        its[i + k]
        for n, (i, length) in enumerate(runs)
        if length > brief or n in (0, len(runs) - 1)
        for k in range(length)
    }
    return {it: c for it, c in pref.items() if it in keep}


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


def sample_std(x) -> float:
    """The sample standard deviation (n - 1 in the denominator), NaN for fewer than two values."""
    x = np.asarray(x, dtype=float)
    return float(np.std(x, ddof=1)) if len(x) > 1 else float("nan")


def mean_std(x, digits: int = 1, scale: float = 1.0) -> str:
    """ "mean +- sample std" for a table; "-" for no values, and the std "-" for one value."""
    x = np.asarray(x, dtype=float) * scale
    if len(x) == 0:
        return "-"
    sd = sample_std(x)
    return f"{x.mean():.{digits}f} +- " + ("-" if np.isnan(sd) else f"{sd:.{digits}f}")


def machine() -> str:
    return (
        f"{platform.node()} ({platform.machine()}, {platform.system()} {platform.release()}), "
        f"Python {platform.python_version()}"
    )


def provenance(paths) -> str:
    """Which builds and parameter sets made these trials (from each file's metadata), as one sentence."""
    seen: dict[tuple, int] = {}
    for p in paths:
        meta = pq.read_schema(p).metadata or {}
        raw = meta.get(b"ussr.provenance")
        prov = json.loads(raw) if raw else {}
        key = (prov.get("build", "not recorded"), prov.get("parameters_sha256", "")[:12] or "not recorded")
        seen[key] = seen.get(key, 0) + 1
    parts = [f"{n} by build `{b}` with parameters `{h}`" for (b, h), n in sorted(seen.items())]
    return "Trials: " + ("; ".join(parts) if parts else "none") + "."


def header(title: str, command: str, paths=None) -> str:
    """The report's title, the command, date and machine, and (given the trial files) their provenance."""
    made = provenance(paths) + "\n\n" if paths is not None else ""
    return f"# {title}\n\nMade by `{command}` on {datetime.date.today().isoformat()}, machine: {machine()}.\n\n{made}"


def markdown_table(rows: list[list], head: list[str]) -> str:
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out) + "\n"


def json_safe(x):
    """x with every NaN or infinity replaced by None, so that it prints as valid JSON (null)."""
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    if isinstance(x, dict):
        return {k: json_safe(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [json_safe(v) for v in x]
    if isinstance(x, np.generic):
        return json_safe(x.item())
    return x
