# SPDX-License-Identifier: MIT
"""The results store: one Parquet file per finished trial, named by its key (experiment settings
and seed), plus manifest.json with the spec, the versions, every trial's status and the SHA-256
of every trial file.

A file is written beside its final name, its checksum stored in the manifest, then renamed, so a
file that is there is complete and its checksum is on record. A rerun treats a present file as
done after checking its checksum (a file that is missing, unreadable or does not match is moved
into OUT/corrupt/ and run again) and that it was made by the same settings; trials of other
settings in the directory are refused (or, with replace, moved aside), so they never mix."""

from __future__ import annotations

import hashlib
import json
import os
import platform
import sys
import time
from dataclasses import asdict
from pathlib import Path
from typing import Iterable, Optional

import pyarrow as pa
import pyarrow.parquet as pq

from ..errors import Error
from .trial import TrialSpec


class ResultsError(Error, ValueError):
    """A results directory that cannot be used as it is: a trial file that does not match its stored
    checksum, or trials of other settings where a run would mix them with its own."""


class ResultsWarning(UserWarning):
    """Results that are read without a check: trial files written before checksums were stored."""


def sha256_file(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def read_manifest(out: Path) -> dict:
    """OUT/manifest.json as a dict ({} if there is none)."""
    path = Path(out) / "manifest.json"
    if not path.is_file():
        return {}
    try:
        m = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:
        raise ResultsError(
            f"{path}: not a readable manifest ({e}); it holds the trials' checksums: restore it, "
            f"or move it away to use the trials unchecked"
        ) from None
    if not isinstance(m, dict) or not isinstance(m.get("checksums", {}), dict):
        raise ResultsError(f"{path}: not a ussr results manifest (expected an object with a 'checksums' object)")
    return m


def verify_trial_file(path: Path, out: Path, checksums: Optional[dict]) -> None:
    """Raise ResultsError if the trial file's SHA-256 is not the one stored when it was written
    (`checksums`: the manifest's; None for a directory written before checksums were stored)."""
    if checksums is None:
        return
    rel = Path(path).resolve().relative_to(Path(out).resolve()).as_posix()
    want = checksums.get(rel)
    if want is None:
        raise ResultsError(
            f"{path}: no checksum for it in {Path(out) / 'manifest.json'}: not written by "
            f"this results store (move it away, or rerun into a new --out)"
        )
    got = sha256_file(path)
    if got != want:
        raise ResultsError(
            f"{path}: corrupt: its SHA-256 is {got[:16]}..., the manifest stored {want[:16]}... "
            f"when it was written; rerun the sweep or experiment into the same --out to redo it"
        )


_manifests: dict = {}  # manifest path -> ((mtime, size), checksums): a report reads many trials of one


def trial_checksums(trial: Path) -> tuple[Path, Optional[dict]]:
    """(OUT, the manifest's checksums or None) for a trial file at OUT/trials/KEY.parquet."""
    out = Path(trial).parent.parent if Path(trial).parent.name == "trials" else Path(trial).parent
    path = out / "manifest.json"
    try:
        st = path.stat()
        stamp = (st.st_mtime_ns, st.st_size)
    except OSError:
        return out, None
    cached = _manifests.get(path)
    if cached is None or cached[0] != stamp:
        cached = _manifests[path] = (stamp, read_manifest(out).get("checksums"))
    return out, cached[1]


def spec_metadata(spec: TrialSpec) -> dict[str, str]:
    """The spec as the table metadata run_trial writes: field -> JSON text."""
    return {k: json.dumps(v) for k, v in asdict(spec).items()}


def versions() -> dict[str, str]:
    import dask
    import distributed

    from .. import _core

    return {
        "ussr": _core.__version__,
        "python": platform.python_version(),
        "pyarrow": pa.__version__,
        "dask": dask.__version__,
        "distributed": distributed.__version__,
    }


class ResultStore:
    def __init__(self, out: Path):
        self.out = Path(out)
        self.trials = self.out / "trials"
        self.trials.mkdir(parents=True, exist_ok=True)
        self.manifest = read_manifest(self.out)
        # None: a directory written before checksums were stored; its files are read whole and adopted
        self.checksums: Optional[dict] = self.manifest.get("checksums")
        self.legacy = self.checksums is None
        self.checksums = dict(self.checksums or {})
        self.adopted = 0  # trial files without a checksum that were taken as they are
        self._checked: set[str] = set()  # keys whose file was verified in this run

    def path(self, spec: TrialSpec) -> Path:
        return self.trials / f"{spec.key}.parquet"

    def _rel(self, path: Path) -> str:
        return path.relative_to(self.out).as_posix()

    def is_done(self, spec: TrialSpec) -> bool:
        """True if the trial's file is there, whole (its checksum matches the one stored when it was
        written) and readable; such a file that is not is moved into OUT/corrupt/ with a warning, so
        the trial runs again. An error if it was made by other settings."""
        path = self.path(spec)
        if spec.key in self._checked:
            return path.is_file()
        if not path.is_file():
            return False
        rel = self._rel(path)
        want = self.checksums.get(rel)
        if want is None and not self.legacy:
            return self._set_aside(path, "no checksum for it in the manifest")
        if want is not None and sha256_file(path) != want:
            return self._set_aside(path, "its SHA-256 differs from the one stored when it was written")
        try:
            # a file without a checksum is read whole: at least it must be a readable table
            meta = (pq.read_table(path).schema if want is None else pq.read_schema(path)).metadata or {}
        except (pa.ArrowException, OSError) as e:
            return self._set_aside(path, f"not a readable trial table ({e})")
        stored = {k.decode()[5:]: v.decode() for k, v in meta.items() if k.startswith(b"ussr.")}
        wanted = spec_metadata(spec)
        diff = [k for k in wanted if k in stored and stored[k] != wanted[k]]
        if diff:
            k = diff[0]
            raise ResultsError(
                f"{path} was made with {k} = {stored[k]}, this run asks for {wanted[k]}; "
                f"use another --out directory or --replace"
            )
        if want is None:
            self.checksums[rel] = sha256_file(path)
            self.adopted += 1
        self._checked.add(spec.key)
        return True

    def _set_aside(self, path: Path, why: str) -> bool:
        """Move a damaged trial file into OUT/corrupt/ (never over an earlier one) so it runs again."""
        dest = self.out / "corrupt" / path.name
        dest.parent.mkdir(exist_ok=True)
        if dest.exists():
            dest = dest.with_name(f"{path.stem}.{time.strftime('%Y%m%d-%H%M%S')}.{os.getpid()}{path.suffix}")
        os.replace(path, dest)
        self.checksums.pop(self._rel(path), None)
        print(f"ussr: warning: trial file {path}: {why}; moved to {dest}, the trial runs again", file=sys.stderr)
        return False

    def stale(self, specs: Iterable[TrialSpec]) -> list[tuple[Path, str]]:
        """Trial files in the store that this run's specs would not make: (path, how they differ)."""
        wanted = {s.key: s for s in specs}
        values: dict[str, set] = {}  # field -> the JSON values this run has
        for s in wanted.values():
            for k, v in spec_metadata(s).items():
                values.setdefault(k, set()).add(v)
        out = []
        for p in sorted(self.trials.glob("*.parquet")):
            try:
                meta = pq.read_schema(p).metadata or {}
            except (pa.ArrowException, OSError):
                meta = {}  # unreadable: judged by its key alone (is_done sets a damaged one aside)
            stored = {k.decode()[5:]: v.decode() for k, v in meta.items() if k.startswith(b"ussr.")}
            spec = wanted.get(p.stem)
            if spec is None:
                other = [f"{k} = {v}" for k, v in stored.items() if k in values and v not in values[k]]
                out.append((p, "not a trial of this run" + (f" ({', '.join(other[:3])})" if other else "")))
                continue
            want = spec_metadata(spec)
            diff = [k for k in want if k in stored and stored[k] != want[k]]
            if diff:
                k = diff[0]
                out.append((p, f"was made with {k} = {stored[k]}, this run asks for {want[k]}"))
        return out

    def check_stale(self, specs: Iterable[TrialSpec], sweep: Optional[dict] = None, replace: bool = False) -> None:
        """Refuse a run into a directory holding trials of other settings (a changed grid, seeds,
        trial count or shared setting), saying what changed; with `replace`, move those trials (and
        their recordings) aside into OUT/replaced-DATE/ instead."""
        specs = list(specs)
        stale = self.stale(specs)
        if not stale:
            return
        if replace:
            dest = self.out / time.strftime("replaced-%Y%m%d-%H%M%S")
            (dest / "trials").mkdir(parents=True, exist_ok=True)
            for p, _ in stale:
                os.replace(p, dest / "trials" / p.name)
                rec = self.out / "recordings" / f"{p.stem}.rec"
                if rec.is_file():
                    (dest / "recordings").mkdir(exist_ok=True)
                    os.replace(rec, dest / "recordings" / rec.name)
                self.checksums.pop(self._rel(p), None)
            if self.manifest:  # the old run's manifest goes with its trials
                (dest / "manifest.json").write_text(json.dumps(self.manifest, indent=1, default=str))
            self._save()
            print(f"ussr: moved {len(stale)} trials of other settings from {self.trials} to {dest}", file=sys.stderr)
            return
        changes = sweep_changes(self.manifest.get("sweep"), sweep)
        examples = "; ".join(f"{p.name}: {why}" for p, why in stale[:3])
        raise ResultsError(
            f"{self.out} holds {len(stale)} trials of other settings that would mix with this run's"
            f"{': ' + ', '.join(changes) if changes else ''} (e.g. {examples}). Use another --out directory, "
            f"or --replace to move them aside into {self.out}/replaced-DATE/"
        )

    def write(self, spec: TrialSpec, table: pa.Table) -> Path:
        path = self.path(spec)
        tmp = path.with_name(path.name + f".{os.getpid()}.tmp")
        pq.write_table(table, tmp)
        # the checksum is on record before the file has its name: a file that is there can be checked
        self.checksums[self._rel(path)] = sha256_file(tmp)
        self._save()
        os.replace(tmp, path)
        self._checked.add(spec.key)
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

    def _save(self) -> Path:
        """Write the manifest as it is, with the current checksums."""
        self.manifest = {**self.manifest, "checksums": dict(sorted(self.checksums.items()))}
        path = self.out / "manifest.json"
        tmp = path.with_name("manifest.json.tmp")
        tmp.write_text(json.dumps(self.manifest, indent=1, default=str))
        os.replace(tmp, path)
        return path

    def write_manifest(self, specs: Iterable[TrialSpec], failed: dict[str, str], sweep: Optional[dict] = None) -> Path:
        rows = []
        for s in specs:
            status = "done" if self.path(s).is_file() else ("failed" if s.key in failed else "missing")
            row = asdict(s) | {"key": s.key, "status": status}
            if s.key in failed:
                row["reason"] = failed[s.key]
            rows.append(row)
        self.manifest = {
            "sweep": sweep,
            "versions": versions(),
            "updated": time.strftime("%Y-%m-%d %H:%M:%S %Z"),
            "machine": f"{platform.node()} {platform.machine()}",
            "trials": rows,
            "failed": [{"key": k, "reason": r} for k, r in failed.items()],
        }
        return self._save()


def sweep_changes(old: Optional[dict], new: Optional[dict]) -> list[str]:
    """What differs between two sweeps' as_dict() (the manifest's and this run's), in words."""
    if not old or not new:
        return []
    new = json.loads(json.dumps(new, default=str))  # tuples as lists, as the manifest has them
    changes = [
        f"{k} {old.get(k)!r} -> {new.get(k)!r}" for k in ("experiment", "trials", "seed") if old.get(k) != new.get(k)
    ]
    for part in ("fixed", "grid"):
        a, b = old.get(part) or {}, new.get(part) or {}
        for k in sorted(set(a) | set(b)):
            if a.get(k) != b.get(k):
                was = "(not set)" if k not in a else json.dumps(a[k])
                now = "(not set)" if k not in b else json.dumps(b[k])
                changes.append(f"{'grid ' if part == 'grid' else ''}{k} {was} -> {now}")
    return changes
