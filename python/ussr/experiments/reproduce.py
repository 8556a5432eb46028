# SPDX-License-Identifier: MIT
"""``ussr reproduce``: every experiment of the paper into one results tree, with an index.

Each section runs as ``ussr experiment NAME`` would, into OUT/NAME, so a rerun skips the trials
already there (resumable) and only re-analyses. ``index.md`` and ``index.html`` name the build,
the machine, and each section's trials, simulated hours and wall time, and link its report and
figures. Sections whose experiment does not exist yet are listed as such.
"""

from __future__ import annotations

import dataclasses
import html
import json
import platform
import time
from datetime import datetime, timezone
from pathlib import Path
from typing import Optional

from .. import _core
from ..learning.report import json_safe


def sections() -> list[tuple[str, str, str]]:
    """The paper's Sect. 6 in order: (section, experiment name, title), from each experiment's SECTION."""
    from . import EXPERIMENTS

    found = [(m.SECTION[0], m.NAME, m.SECTION[1]) for m in EXPERIMENTS.values() if m.SECTION]
    return sorted(found, key=lambda s: tuple(int(x) for x in s[0].split(".")))


def run_experiment(
    name: str,
    out: Path,
    *,
    quick: bool = False,
    trials: Optional[int] = None,
    minutes: Optional[float] = None,
    seed: int = 1,
    world_preset: str = "",
    workers: Optional[int] = None,
    scheduler: Optional[str] = None,
    retries: Optional[int] = None,
    progress: bool = True,
    record: bool = False,
    command: str = "",
    replace: bool = False,
    analyse_only: bool = False,
) -> dict:
    """Run (or resume) one experiment into `out` and analyse it: its summary, trial counts,
    simulated hours and wall time. Trials of other settings in `out` are refused, or with `replace`
    moved aside. `analyse_only`: run nothing, analyse the trials already there (a partial run)."""
    from . import EXPERIMENTS, run_trials

    if name not in EXPERIMENTS:
        raise ValueError(f"unknown experiment '{name}' (known: {', '.join(EXPERIMENTS)})")
    exp = EXPERIMENTS[name]
    base = exp.QUICK if quick else exp.FULL
    trials = base["trials"] if trials is None else trials
    minutes = base["minutes"] if minutes is None else minutes
    if trials < 1 or minutes <= 0:
        raise ValueError(f"--trials must be >= 1 and --minutes > 0, got {trials} and {minutes}")
    specs = exp.specs(trials, minutes, seed, quick=quick)
    if world_preset:
        specs = [dataclasses.replace(s, world_preset=world_preset) for s in specs]
    t0 = time.perf_counter()
    if analyse_only:
        from ..learning.store import ResultStore

        store = ResultStore(out)
        store.check_stale(specs)
        paths = [store.path(s) for s in specs if store.is_done(s)]
        if not paths:
            raise ValueError(f"{out}: no finished trials of '{name}' to analyse")
    else:
        paths = run_trials(
            specs,
            out,
            workers=workers,
            progress=progress,
            scheduler=scheduler,
            retries=retries,
            record=record,
            replace=replace,
        )
    summary = exp.analyse(out, paths, minutes, command)
    return {
        "experiment": exp.NAME,
        "out": str(out),
        "trials": len(paths),
        "planned": len(specs),
        "simulated_hours": sum(s.minutes for s in specs) / 60.0,
        "wall_s": time.perf_counter() - t0,
        "summary": summary,
    }


def reproduce(
    out: Path,
    *,
    quick: bool = False,
    only: Optional[list[str]] = None,
    workers: Optional[int] = None,
    scheduler: Optional[str] = None,
    progress: bool = True,
    command: str = "",
) -> list[dict]:
    """Run the sections (all, or those in `only`, e.g. ["6.1", "6.3"]) into out/NAME; write the index."""
    paper = sections()
    known = {s for s, _, _ in paper}
    for s in only or []:
        if s not in known:
            raise ValueError(f"unknown section '{s}' (known: {', '.join(sorted(known))})")
    out.mkdir(parents=True, exist_ok=True)
    index_json = out / "index.json"
    done = json.loads(index_json.read_text()) if index_json.exists() else {}
    rows = []
    for section, name, title in paper:
        row = {"section": section, "title": title, "experiment": name}
        if name is not None and (not only or section in only):
            r = run_experiment(
                name, out / name, quick=quick, workers=workers, scheduler=scheduler, progress=progress, command=command
            )
            row.update(r, build=_core.build_id, finished=datetime.now(timezone.utc).isoformat(timespec="seconds"))
            done[name] = row  # by experiment: a section may have several (6.8: Figs. 20 and 21)
            # after each section, so an interrupted run keeps what it finished
            index_json.write_text(json.dumps(json_safe(done), indent=1, default=str, allow_nan=False))
        rows.append(done.get(name, row))
    _write_index(out, rows, quick, command)
    return rows


def _figures(out: Path, name: str) -> list[Path]:
    return sorted((out / name).rglob("*.png")) if name else []


def _write_index(out: Path, rows: list[dict], quick: bool, command: str) -> None:
    machine = (
        f"{platform.node()} ({platform.machine()}, {platform.system()} {platform.release()}), "
        f"Python {platform.python_version()}"
    )
    head = [
        f"# The paper's Sect. 6 reproduced{' (quick version)' if quick else ''}",
        "",
        f"Made by `{command or 'ussr reproduce'}`; ussr {_core.__version__}, build `{_core.build_id}`; "
        f"machine: {machine}; {datetime.now(timezone.utc).date()}.",
        "",
        "| section | experiment | trials | simulated hours | wall time | build | report |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        if r.get("experiment") is None:
            head.append(f"| {r['section']} {r['title']} | not implemented yet | | | | | |")
        elif "trials" not in r:
            head.append(f"| {r['section']} {r['title']} | `{r['experiment']}` | not run | | | | |")
        else:
            head.append(
                f"| {r['section']} {r['title']} | `{r['experiment']}` | {r['trials']} of {r['planned']} | "
                f"{r['simulated_hours']:.1f} | {r['wall_s'] / 60:.1f} min | `{r['build']}` | "
                f"[report]({r['experiment']}/report.md) |"
            )
    ran = [r for r in rows if "wall_s" in r]
    head += [
        "",
        f"Total: {sum(r['simulated_hours'] for r in ran):.1f} simulated hours in "
        f"{sum(r['wall_s'] for r in ran) / 3600:.2f} hours of wall time.",
    ]
    (out / "index.md").write_text("\n".join(head) + "\n")
    body = [
        f"<h1>The paper's Sect. 6 reproduced{' (quick version)' if quick else ''}</h1>",
        f"<p>ussr {html.escape(_core.__version__)}, build <code>{html.escape(_core.build_id)}</code>; "
        f"{html.escape(machine)}</p>",
    ]
    for r in rows:
        body.append(f"<h2>{r['section']} {html.escape(r['title'])}</h2>")
        if "trials" not in r:
            body.append("<p>not run</p>" if r.get("experiment") else "<p>not implemented yet</p>")
            continue
        body.append(
            f"<p>{r['trials']} trials, {r['simulated_hours']:.1f} simulated hours, "
            f'{r["wall_s"] / 60:.1f} min of wall time. <a href="{r["experiment"]}/report.md">report</a></p>'
        )
        for f in _figures(out, r["experiment"]):
            rel = f.relative_to(out).as_posix()
            body.append(
                f'<figure><img src="{html.escape(rel)}" width="640"><figcaption>{html.escape(f.name)}'
                f"</figcaption></figure>"
            )
    (out / "index.html").write_text(
        '<!doctype html><meta charset="utf-8"><title>ussr: the paper reproduced</title>\n' + "\n".join(body) + "\n"
    )
