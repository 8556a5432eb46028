# SPDX-License-Identifier: MIT
"""A results folder as one table: every trial of ``ussr experiment`` or ``ussr sweep``, with its
settings (experiment, robot, strategy, seed, ..., tags as tag_NAME) as columns.

    >>> t = ussr.results.load("docs/results/morphology")     # a pyarrow.Table
    >>> df = ussr.results.load_pandas("docs/results/morphology")  # pandas (pip install 'ussr[analysis]')

Trial files written since the settings became columns read as one table with ``pyarrow.dataset``,
pandas or polars directly; older ones keep them only in the file's metadata, which this adds back.
Each file is checked against the SHA-256 the manifest stored when it was written (ResultsError if
it differs); a directory from before checksums were stored is read with a ResultsWarning.
"""

from __future__ import annotations

import json
import os
import warnings
from pathlib import Path
from typing import Union

import pyarrow as pa
import pyarrow.parquet as pq

from .learning.trial import TrialSpec, with_setting_columns
from .learning.store import ResultsError, ResultsWarning, read_manifest, verify_trial_file

__all__ = ["ResultsError", "ResultsWarning", "load", "load_pandas"]


def _spec(path: Path, table: pa.Table) -> TrialSpec:
    meta = {
        k.decode()[5:]: json.loads(v.decode())
        for k, v in (table.schema.metadata or {}).items()
        if k.decode().startswith("ussr.")
    }
    fields = {k: v for k, v in meta.items() if k in TrialSpec.__dataclass_fields__}
    if "experiment" not in fields or "robot" not in fields:
        raise ValueError(f"{path}: not a ussr trial file (no ussr.experiment / ussr.robot in its metadata)")
    for k in ("q0", "disabled_labels", "fixed", "tags", "events"):  # JSON lists back to the spec's tuples
        if isinstance(fields.get(k), list):
            fields[k] = tuple(tuple(x) if isinstance(x, list) else x for x in fields[k])
    return TrialSpec(**fields)


def load(directory: Union[str, "os.PathLike[str]"]) -> pa.Table:
    """Every trial under `directory` (its trials/ folder, or the folder itself) as one table."""
    root = Path(directory)
    folder = root / "trials" if (root / "trials").is_dir() else root
    files = sorted(folder.glob("*.parquet"))
    if not files:
        raise FileNotFoundError(f"{folder}: no trial files (*.parquet)")
    out = folder.parent if folder.name == "trials" else folder
    checksums = read_manifest(out).get("checksums")
    if checksums is None:
        warnings.warn(
            f"{out}: no checksums in {out / 'manifest.json'} (written before ussr stored them, or "
            f"not a results store): damaged trial files cannot be told from good ones",
            ResultsWarning,
            stacklevel=2,
        )
    tables = []
    for f in files:
        verify_trial_file(f, out, checksums)
        try:
            t = pq.read_table(f)
        except (OSError, pa.ArrowException) as e:
            raise ValueError(f"{f}: not a readable Parquet file ({e})") from None
        t = with_setting_columns(t, _spec(f, t))
        # string settings as plain strings: dictionaries of different files do not concatenate as one
        t = pa.table(
            {
                n: (c.cast(pa.string()) if pa.types.is_dictionary(c.type) else c)
                for n, c in zip(t.column_names, t.columns)
            }
        )
        tables.append(t)
    return pa.concat_tables(tables, promote_options="default")


def load_pandas(directory: Union[str, "os.PathLike[str]"]):
    """load() as a pandas DataFrame (needs pandas: pip install 'ussr[analysis]')."""
    try:
        import pandas  # noqa: F401
    except ImportError:
        raise ImportError("ussr.results.load_pandas needs pandas: pip install 'ussr[analysis]'") from None
    return load(directory).to_pandas()
