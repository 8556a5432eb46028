# SPDX-License-Identifier: MIT
"""Trials as Dask tasks: a local cluster sized to the machine by default, or any running
scheduler (a lab's cluster: see docs/sweeps.md).

One trial is one task. Workers run one task at a time (one thread each), so a trial has its worker
process to itself. The finished trial's table comes back to this process, which writes it to the
store at once: results land in one place even when workers share no file system.

Faults: a worker that dies during a trial (killed, out of memory) loses that attempt only; the
trial is submitted again, up to `retries` times, then recorded as failed with the reason. A trial
that raises is recorded as failed with its error at once. Ctrl-C cancels what is running and
leaves every finished trial in the store.
"""

from __future__ import annotations

import logging
import os
import sys
import time
from typing import Callable, Optional

from ..learning.trial import TrialSpec, run_trial
from ..learning.store import ResultStore

RETRIES = 2  # resubmissions after a worker died during the trial


def _execute(spec: TrialSpec, record: bool = False):
    """Runs on a worker: the trial's table, its recording (bytes, or None) and the wall time it took.
    The recording travels back with the table, so workers need no shared file system."""
    import tempfile

    t0 = time.perf_counter()
    if not record:
        return run_trial(spec), None, time.perf_counter() - t0
    with tempfile.TemporaryDirectory(prefix="ussr-trial-") as d:
        path = os.path.join(d, "trial.rec")
        table = run_trial(spec, record=path)
        with open(path, "rb") as f:
            data = f.read()
    return table, data, time.perf_counter() - t0


def _worker_version() -> str:
    from .. import _core

    return _core.__version__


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
        sys.stderr.write(
            f"\r[{bar:<30}] {self.done}/{self.total} trials, {self.failed} failed, {left / 60:5.1f} min left"
        )
        if self.done == self.total:
            sys.stderr.write("\n")
        sys.stderr.flush()


def _has_bokeh() -> bool:
    try:
        import bokeh  # noqa: F401
    except ImportError:
        return False
    return True


class Backend:
    """A Dask client, on a new local cluster or on the scheduler at `scheduler` (host:port or a
    tcp:// address). Use as a context manager; closing shuts down a cluster it started."""

    def __init__(self, scheduler: Optional[str] = None, workers: Optional[int] = None):
        import dask
        from distributed import Client, LocalCluster

        self.cluster = None
        # a worker death fails the task at once; run_specs resubmits, so retries are counted here
        # the same way whichever scheduler runs them (a remote scheduler's own allowed-failures
        # setting adds to these)
        dask.config.set({"distributed.scheduler.allowed-failures": 0})
        if scheduler:
            address = scheduler if "://" in scheduler else f"tcp://{scheduler}"
            try:
                self.client = Client(address, timeout="15s")
            except (OSError, TimeoutError) as e:
                raise OSError(f"cannot reach the Dask scheduler at {address}: {e}") from e
        else:
            n = max(1, workers or os.cpu_count() or 1)
            self.cluster = LocalCluster(
                n_workers=n,
                threads_per_worker=1,
                processes=True,
                dashboard_address=":0" if _has_bokeh() else None,
                silence_logs=logging.ERROR,
            )
            self.client = Client(self.cluster)
        self._check_workers()

    def _check_workers(self) -> None:
        from .. import _core

        try:
            found = self.client.run(_worker_version)
        except Exception as e:  # noqa: BLE001 - a worker without ussr cannot run trials
            raise OSError(
                f"the Dask workers cannot import ussr ({e}); install ussr {_core.__version__} "
                f"in every worker's environment"
            ) from e
        other = {w: v for w, v in found.items() if v != _core.__version__}
        if other:
            raise OSError(
                f"Dask workers run other ussr versions than this one ({_core.__version__}): {other}; "
                f"results would not be comparable"
            )

    @property
    def dashboard(self) -> Optional[str]:
        try:
            services = self.client.scheduler_info().get("services", {})
        except Exception:  # noqa: BLE001 - no dashboard is fine
            return None
        return self.client.dashboard_link if "dashboard" in services else None

    @property
    def workers(self) -> int:
        return len(self.client.scheduler_info().get("workers", {}))

    def close(self) -> None:
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()

    def __enter__(self) -> "Backend":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def run_specs(
    backend: Backend,
    specs: list[TrialSpec],
    store: ResultStore,
    progress: bool = True,
    retries: int = RETRIES,
    on_done: Optional[Callable[[TrialSpec, "object"], None]] = None,
    record: bool = False,
) -> dict[str, str]:
    """Run every spec the store does not hold yet; returns {key: reason} of the trials that failed.
    Each finished trial is written to the store as soon as it arrives (with its recording, if
    `record`)."""
    from distributed import as_completed
    from distributed.scheduler import KilledWorker

    keys = [s.key for s in specs]
    if len(set(keys)) != len(keys):
        dup = sorted({k for k in keys if keys.count(k) > 1})
        raise ValueError(f"two trials have the same key: {', '.join(dup[:3])}")
    todo = [s for s in specs if not store.is_done(s)]
    bar = Progress(len(todo), progress and sys.stderr.isatty())
    failed: dict[str, str] = {}
    if not todo:
        return failed
    client = backend.client
    attempts = {s.key: 0 for s in todo}
    by_key = {s.key: s for s in todo}

    def submit(spec: TrialSpec):
        attempts[spec.key] += 1
        # the attempt is part of the task key: a resubmission is a new task, never a cached failure
        return client.submit(_execute, spec, record, key=f"trial-{spec.key}-a{attempts[spec.key]}", pure=False)

    running = {}  # task key -> (future, trial key)
    for s in todo:
        f = submit(s)
        running[f.key] = (f, s.key)
    pending = as_completed([f for f, _ in running.values()])
    try:
        for f in pending:
            _, key = running.pop(f.key)
            spec = by_key[key]
            try:
                table, recording, _ = f.result()
            except KilledWorker as e:
                if attempts[key] <= retries:
                    print(
                        f"ussr: a worker died during trial {key}; running it again "
                        f"(attempt {attempts[key] + 1} of {retries + 1})",
                        file=sys.stderr,
                    )
                    g = submit(spec)
                    running[g.key] = (g, key)
                    pending.add(g)
                    continue
                failed[key] = f"worker died {attempts[key]} times ({e})"
            except Exception as e:  # noqa: BLE001 - one failed trial must not stop the rest
                failed[key] = f"{type(e).__name__}: {e}"
            else:
                if recording is not None:
                    store.write_recording(spec, recording)  # first: a trial on file is complete
                store.write(spec, table)
                if on_done:
                    on_done(spec, store.path(spec))
                bar.update(True)
                continue
            print(f"ussr: trial {key} failed: {failed[key]}", file=sys.stderr)
            bar.update(False)
    except KeyboardInterrupt:
        client.cancel([f for f, _ in running.values()])
        raise
    return failed
