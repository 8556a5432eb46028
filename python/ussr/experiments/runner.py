# SPDX-License-Identifier: MIT
"""Run trials over the local cores: one trial per worker process (ODE's global state is per
process), each trial's table written to Parquet as soon as it finishes, finished trials skipped
on a rerun."""

from __future__ import annotations

import json
import multiprocessing as mp
import os
import sys
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import asdict
from pathlib import Path
from typing import Callable, Iterable, Optional

import pyarrow.parquet as pq

from .trial import TrialSpec, run_trial


def trial_path(out: Path, spec: TrialSpec) -> Path:
    return out / "trials" / f"{spec.key}.parquet"


def _work(spec: TrialSpec, path: str) -> tuple[str, float]:
    t0 = time.perf_counter()
    table = run_trial(spec)
    # write beside, then rename: a half-written file never looks finished
    tmp = path + ".tmp"
    pq.write_table(table, tmp)
    os.replace(tmp, path)
    return path, time.perf_counter() - t0


class Progress:
    """A one-line progress bar on stderr: trials done of all, failures, time left."""

    def __init__(self, total: int, enabled: bool):
        self.total, self.done, self.failed, self.enabled = total, 0, 0, enabled and total > 0
        self.start = time.perf_counter()

    def update(self, ok: bool) -> None:
        self.done += 1
        self.failed += not ok
        if not self.enabled:
            return
        spent = time.perf_counter() - self.start
        left = spent / self.done * (self.total - self.done)
        bar = "#" * int(30 * self.done / self.total)
        sys.stderr.write(f"\r[{bar:<30}] {self.done}/{self.total} trials, {self.failed} failed, "
                         f"{left / 60:5.1f} min left")
        if self.done == self.total:
            sys.stderr.write("\n")
        sys.stderr.flush()


RETRIES = 2  # pool restarts after a worker died


def _run_pool(todo, out: Path, workers: int, bar: "Progress", failures: list, on_done) -> bool:
    """Run todo in one pool; returns True if the pool broke (a worker died) before the end."""
    # spawn: a fresh interpreter per worker; one trial per process keeps ODE's state private
    ctx = mp.get_context("spawn")
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx, max_tasks_per_child=1) as pool:
        pending = {pool.submit(_work, s, str(trial_path(out, s))): s for s in todo}
        while pending:
            finished, _ = wait(pending, return_when=FIRST_COMPLETED)
            for f in finished:
                spec = pending.pop(f)
                try:
                    f.result()
                except BrokenProcessPool:
                    return True
                except Exception as e:  # noqa: BLE001 - one failed trial must not stop the rest
                    bar.update(False)
                    failures.append((spec.key, repr(e)))
                    print(f"ussr: trial {spec.key} failed: {e}", file=sys.stderr)
                    continue
                bar.update(True)
                if on_done:
                    on_done(spec, trial_path(out, spec))
    return False


def run_trials(specs: Iterable[TrialSpec], out: Path, workers: Optional[int] = None, progress: bool = True,
               on_done: Optional[Callable[[TrialSpec, Path], None]] = None) -> list[Path]:
    """Run every spec not already finished under out/trials; returns the paths of all finished trials.

    A trial that raises is reported on stderr and left out; the others go on. If a worker process
    dies, the pool is restarted for the unfinished trials (RETRIES times)."""
    out = Path(out)
    (out / "trials").mkdir(parents=True, exist_ok=True)
    specs = list(specs)
    keys = [s.key for s in specs]
    if len(set(keys)) != len(keys):
        raise ValueError("two trials of the experiment have the same key")
    todo = [s for s in specs if not trial_path(out, s).is_file()]
    bar = Progress(len(todo), progress and sys.stderr.isatty())
    workers = max(1, min(workers or os.cpu_count() or 1, len(todo) or 1))
    failures = []
    # a worker that dies (killed, out of memory) breaks the pool: start a new one for what is left
    for attempt in range(1 + RETRIES):
        todo = [s for s in todo if not trial_path(out, s).is_file() and s.key not in dict(failures)]
        if not todo:
            break
        broken = _run_pool(todo, out, workers, bar, failures, on_done)
        if not broken:
            break
        if attempt < RETRIES:
            print(f"ussr: a worker process died; restarting the pool for the {len(todo)} unfinished trials",
                  file=sys.stderr)
    else:
        for s in todo:
            if not trial_path(out, s).is_file():
                failures.append((s.key, "worker process died repeatedly"))
    manifest = {"trials": [asdict(s) | {"key": s.key} for s in specs], "failed": failures}
    (out / "manifest.json").write_text(json.dumps(manifest, indent=1, default=str))
    return [trial_path(out, s) for s in specs if trial_path(out, s).is_file()]
