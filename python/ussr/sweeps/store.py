# SPDX-License-Identifier: MIT
"""The results store: one Parquet file per finished trial, named by its key (experiment settings
and seed), plus manifest.json with the spec, the versions and every trial's status.

A file is written beside its final name and renamed, so a half-written file never looks finished;
a rerun treats a present file as done, after checking it was made by the same settings."""

from __future__ import annotations

import json
import os
import platform
import time
from dataclasses import asdict
from pathlib import Path
from typing import Iterable, Optional

import pyarrow as pa
import pyarrow.parquet as pq

from ..experiments.trial import TrialSpec


def spec_metadata(spec: TrialSpec) -> dict[str, str]:
    """The spec as the table metadata run_trial writes: field -> JSON text."""
    return {k: json.dumps(v) for k, v in asdict(spec).items()}


def versions() -> dict[str, str]:
    import dask
    import distributed

    from .. import _core

    return {"ussr": _core.__version__, "python": platform.python_version(), "pyarrow": pa.__version__,
            "dask": dask.__version__, "distributed": distributed.__version__}


class ResultStore:
    def __init__(self, out: Path):
        self.out = Path(out)
        self.trials = self.out / "trials"
        self.trials.mkdir(parents=True, exist_ok=True)

    def path(self, spec: TrialSpec) -> Path:
        return self.trials / f"{spec.key}.parquet"

    def is_done(self, spec: TrialSpec) -> bool:
        """True if the trial's file is there; an error if it was made by other settings (a changed
        spec reusing a results directory must not mix old and new trials)."""
        path = self.path(spec)
        if not path.is_file():
            return False
        try:
            meta = pq.read_schema(path).metadata or {}
        except (pa.ArrowException, OSError) as e:
            raise ValueError(f"{path}: not a readable trial table ({e}); delete it to rerun the trial") from e
        stored = {k.decode()[5:]: v.decode() for k, v in meta.items() if k.startswith(b"ussr.")}
        wanted = spec_metadata(spec)
        diff = [k for k in wanted if k in stored and stored[k] != wanted[k]]
        if diff:
            k = diff[0]
            raise ValueError(f"{path} was made with {k} = {stored[k]}, this run asks for {wanted[k]}; "
                             f"use another --out directory or delete the old results")
        return True

    def write(self, spec: TrialSpec, table: pa.Table) -> Path:
        path = self.path(spec)
        tmp = path.with_name(path.name + f".{os.getpid()}.tmp")
        pq.write_table(table, tmp)
        os.replace(tmp, path)
        return path

    def recording_path(self, spec: TrialSpec) -> Path:
        return self.out / "recordings" / f"{spec.key}.rec"

    def write_recording(self, spec: TrialSpec, data: bytes) -> Path:
        path = self.recording_path(spec)
        path.parent.mkdir(exist_ok=True)
        tmp = path.with_name(path.name + f".{os.getpid()}.tmp")
        tmp.write_bytes(data)
        os.replace(tmp, path)
        return path

    def write_manifest(self, specs: Iterable[TrialSpec], failed: dict[str, str],
                       sweep: Optional[dict] = None) -> Path:
        rows = []
        for s in specs:
            status = "done" if self.path(s).is_file() else ("failed" if s.key in failed else "missing")
            row = asdict(s) | {"key": s.key, "status": status}
            if s.key in failed:
                row["reason"] = failed[s.key]
            rows.append(row)
        manifest = {"sweep": sweep, "versions": versions(), "updated": time.strftime("%Y-%m-%d %H:%M:%S %Z"),
                    "machine": f"{platform.node()} {platform.machine()}", "trials": rows,
                    "failed": [{"key": k, "reason": r} for k, r in failed.items()]}
        path = self.out / "manifest.json"
        tmp = path.with_name("manifest.json.tmp")
        tmp.write_text(json.dumps(manifest, indent=1, default=str))
        os.replace(tmp, path)
        return path
