# SPDX-License-Identifier: MIT
"""Run the calibration targets and write the Markdown report of ``ussr calibrate`` (with PNG plots)."""

from __future__ import annotations

import datetime
import math
import platform
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, List, Optional

from .. import _core
from .scenarios import SCENARIOS, Measurement
from .targets import Target

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib


@dataclass
class Result:
    target: Target
    measurement: Measurement
    passed: bool
    seconds: float  # wall time of the scenario


def run_targets(
    targets: List[Target],
    params: Optional[_core.Parameters] = None,
    progress: Optional[Callable[[Result], None]] = None,
) -> List[Result]:
    """Measure every target with its scenario (each a fresh simulation)."""
    out = []
    for t in targets:
        t0 = time.perf_counter()
        try:
            m = SCENARIOS[t.scenario](params)
        except _core.Error as e:  # a scenario that cannot run is a failed measurement, reported
            m = Measurement(math.nan, note=f"error: {e}")
        r = Result(t, m, t.passes(m.value), time.perf_counter() - t0)
        out.append(r)
        if progress is not None:
            progress(r)
    return out


def _fmt(v: float) -> str:
    if not math.isfinite(v):
        return str(v)
    return f"{v:.4g}" if abs(v) >= 1e-3 or v == 0 else f"{v:.2e}"


def _plot(result: Result, path: Path, params: _core.Parameters) -> bool:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    m = result.measurement
    if not m.series:
        return False
    fig, ax = plt.subplots(figsize=(6, 3.4))
    for label, (x, y) in m.series.items():
        torque = result.target.scenario == "double_lift_torque"
        ax.plot(x, y, "o-" if torque else "-", label=label)
        ax.set_ylabel(label)
    if result.target.scenario == "double_lift_torque":
        cap = params.get("atron.max_torque")
        ax.axhline(cap, color="red", linestyle="--", label=f"torque cap {cap:g} N m")
        ax.set_xlabel("modules held out horizontally")
        ax.set_xticks([1, 2, 3, 4])
        ax.legend()
    else:
        ax.set_xlabel("time [s]")
    ax.set_title(f"{result.target.module}: {result.target.id}", fontsize=10)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def fit_records() -> List[dict]:
    """The [fit.*] records of the embedded parameter files (written by ``ussr calibrate --fit``)."""
    out = []
    for path, text in _core.embedded_parameter_files():
        for name, rec in tomllib.loads(text).get("fit", {}).items():
            out.append(dict(rec, name=name, file=path))
    return out


def write_report(results: List[Result], path: Path, command: str, params: Optional[_core.Parameters] = None) -> None:
    """The Markdown report: a table per module family, the plots beside it, the fitting records."""
    params = params if params is not None else _core.default_parameters()
    path = Path(path)
    figdir = path.parent / (path.stem + "-figures")
    figdir.mkdir(parents=True, exist_ok=True)
    tested = [r for r in results if r.target.test]
    lines = [
        "# Calibration report",
        "",
        f"Command: `{command}`  ",
        f"Date: {datetime.datetime.now().astimezone().isoformat(timespec='seconds')}  ",
        f"Machine: {platform.node()}, {platform.machine()}, {platform.platform()}, Python {platform.python_version()}, "
        f"ussr {_core.__version__}  ",
        f"Parameters: {', '.join(params.sources)}  ",
        f"Wall time of the scenarios: {sum(r.seconds for r in results):.1f} s",
        "",
        f"**{sum(r.passed for r in tested)} of {len(tested)} tested targets pass**"
        + (f"; {len(results) - len(tested)} reported only." if len(results) > len(tested) else "."),
        "",
    ]
    for module in dict.fromkeys(r.target.module for r in results):
        lines += [
            f"## {'ATRON' if module == 'atron' else 'M-TRAN III'}",
            "",
            "| target | behaviour | measured | target | result | firmness | source |",
            "|---|---|---|---|---|---|---|",
        ]
        plots = []
        for r in (r for r in results if r.target.module == module):
            t, m = r.target, r.measurement
            unit = "" if t.unit == "-" else f" {t.unit}"
            measured = (
                ("yes" if m.value >= 0.5 else "no")
                if t.expect is not None and math.isfinite(m.value)
                else _fmt(m.value) + unit
            )
            if m.note:
                measured += f" ({m.note})"
            if t.known_failure and not r.passed:
                measured += f"; known: {t.known_failure}"
            verdict = (
                ("pass" if r.passed else "**FAIL**")
                if t.test
                else ("within" if r.passed else "outside") + " (reported)"
            )
            lines.append(
                f"| `{t.id}` | {t.behaviour} | {measured} | {t.expected} | {verdict} | {t.firmness} | {t.source} |"
            )
            png = figdir / f"{module}_{t.id}.png"
            if _plot(r, png, params):
                plots.append(f"![{t.id}]({figdir.name}/{png.name})")
        lines += [""] + [p + "\n" for p in plots]
    records = fit_records()
    if records:
        lines += [
            "## Fitted parameters",
            "",
            "Written by `ussr calibrate --fit NAME` into the parameter files (the `[fit.NAME]` tables).",
            "",
            "| parameter | key | range searched | feasible | chosen | before | residual | targets | date |",
            "|---|---|---|---|---|---|---|---|---|",
        ]
        for f in records:
            feas = f.get("feasible", [])
            lines.append(
                f"| {f['name']} | `{f.get('key')}` | {f.get('range')} | "
                f"{feas if feas else 'none'} | {f.get('chosen')} | {f.get('before')} | "
                f"{f.get('residual')} | {', '.join(f.get('targets', []))} | {f.get('date')} |"
            )
        lines.append("")
    path.write_text("\n".join(lines) + "\n")
