# SPDX-License-Identifier: MIT
"""Run an experiment's trials on the sweep backend (Dask: all local cores, or a scheduler's
cluster): each trial written to Parquet as soon as it finishes, finished trials skipped on a rerun,
a trial whose worker died run again (see ussr.sweeps)."""

from __future__ import annotations

from pathlib import Path
from typing import Callable, Iterable, Optional

from ..learning.trial import TrialSpec


def run_trials(
    specs: Iterable[TrialSpec],
    out: Path,
    workers: Optional[int] = None,
    progress: bool = True,
    on_done: Optional[Callable[[TrialSpec, Path], None]] = None,
    scheduler: Optional[str] = None,
    retries: Optional[int] = None,
    record: bool = False,
    replace: bool = False,
) -> list[Path]:
    """Run every spec not already finished under out/trials; returns the paths of all finished trials.
    A trial that fails is reported on stderr and in out/manifest.json; the others go on. With
    `record`, every trial is also recorded into out/recordings/KEY.rec. Trials of other settings in
    out are refused, or with `replace` moved aside into out/replaced-DATE/."""
    from .. import sweeps  # Dask is imported only when trials run

    paths, _ = sweeps.run(
        specs,
        Path(out),
        scheduler=scheduler,
        workers=workers,
        progress=progress,
        on_done=on_done,
        retries=sweeps.RETRIES if retries is None else retries,
        record=record,
        replace=replace,
    )
    return paths
