# SPDX-License-Identifier: MIT
"""Experiment sweeps on Dask: trials spread over every core here, or over a lab's cluster.

``ussr sweep SPEC.toml [--scheduler ADDRESS] [--out DIR]`` runs a grid of trial settings
(spec.py); ``ussr experiment`` runs on the same backend (backend.py) and store (store.py).
See docs/sweeps.md.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Callable, Iterable, Optional

from ..learning.trial import TrialSpec
from .backend import RETRIES, Backend, run_specs
from .spec import Sweep, load_sweep, parse_sweep
from ..learning.store import ResultsError, ResultStore

__all__ = [
    "RETRIES",
    "Backend",
    "ResultsError",
    "ResultStore",
    "Sweep",
    "load_sweep",
    "parse_sweep",
    "run",
    "summarise",
]


def run(
    specs: Iterable[TrialSpec],
    out: Path,
    *,
    scheduler: Optional[str] = None,
    workers: Optional[int] = None,
    retries: int = RETRIES,
    progress: bool = True,
    sweep: Optional[dict] = None,
    record: bool = False,
    on_done: Optional[Callable[[TrialSpec, Path], None]] = None,
    replace: bool = False,
) -> tuple[list[Path], dict[str, str]]:
    """Run every spec not yet in the store at `out`; returns the paths of all finished trials (in
    spec order) and {key: reason} of the failed ones. With `record`, each trial is also recorded
    into out/recordings/KEY.rec (docs/recording.md). The manifest is written even on Ctrl-C.
    Trials of other settings already in `out` are refused (ResultsError), or with `replace` moved
    aside into out/replaced-DATE/."""
    if workers is not None and workers < 1:
        raise ValueError(f"--workers must be >= 1, got {workers}")
    if workers is not None and scheduler:
        raise ValueError("--workers sizes a local cluster; with --scheduler the cluster's own workers run the trials")
    if retries < 0:
        raise ValueError(f"--retries must be >= 0, got {retries}")
    specs = list(specs)
    store = ResultStore(out)
    store.check_stale(specs, sweep, replace)
    failed: dict[str, str] = {}
    todo = [s for s in specs if not store.is_done(s)]
    if store.adopted:
        print(
            f"ussr: warning: {store.adopted} trial files in {store.trials} were written before checksums "
            f"were stored; they were read whole and are taken as they are, with checksums from now on",
            file=sys.stderr,
        )
    try:
        if todo:
            with Backend(scheduler, workers=min(workers or os.cpu_count() or 1, len(todo))) as b:
                if b.dashboard:
                    print(f"ussr: Dask dashboard at {b.dashboard}", file=sys.stderr)
                failed = run_specs(b, todo, store, progress=progress, retries=retries, on_done=on_done, record=record)
    finally:
        store.write_manifest(specs, failed, sweep)
    return [store.path(s) for s in specs if store.path(s).is_file()], failed


def summarise(sweep: Sweep, paths: list[Path], failed: dict[str, str], command: str) -> str:
    """A Markdown table: per grid point, the trials done and the mean and sample standard deviation
    of the velocity over the last sixth of each trial."""
    import numpy as np

    from ..learning import report

    names = list(sweep.grid)
    groups: dict[tuple, list[float]] = {}
    for p in paths:
        cols, meta = report.load_trial(p)
        t, r = report.reward_trace(cols)
        point = tuple(_value(meta[n]) for n in names)
        tail = r[t > t.max() * 5 / 6] if len(t) else r
        groups.setdefault(point, []).append(float(tail.mean()) if len(tail) else float("nan"))
    rows = []
    for point, v in sorted(groups.items(), key=lambda kv: [str(x) for x in kv[0]]):
        sd = report.sample_std(v)  # n - 1; "-" for a single trial
        rows.append(
            [*[str(x) for x in point], len(v), f"{np.mean(v) * 100:.2f}", "-" if np.isnan(sd) else f"{sd * 100:.2f}"]
        )
    text = report.header(f"Sweep {sweep.experiment} ({sweep.source})", command)
    text += report.markdown_table(rows, [*names, "trials", "velocity [cm/s]", "std [cm/s]"])
    if failed:
        text += "\nFailed trials:\n\n" + "".join(f"- {k}: {r}\n" for k, r in sorted(failed.items()))
    return text


def _value(v):
    return tuple(v) if isinstance(v, list) else v
