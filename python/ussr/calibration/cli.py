# SPDX-License-Identifier: MIT
"""``ussr calibrate``: run the calibration targets, write the report, or fit an open parameter."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def add_calibrate_parser(sub) -> None:
    """Add the ``calibrate`` subcommand to the ``ussr`` command group."""
    p = sub.add_parser("calibrate", help="measure the models against the hardware targets (docs/calibration.md)")
    p.add_argument("--module", choices=("atron", "mtran"), default=None, help="one module family (default: both)")
    p.add_argument(
        "--report",
        default=None,
        metavar="FILE",
        help="write the Markdown report here, plots in FILE-figures/ (default: calibration-report.md)",
    )
    p.add_argument("--quick", action="store_true", help="only the targets CI runs (no slow ones)")
    p.add_argument(
        "--fit",
        default=None,
        metavar="NAME",
        help="search an open parameter and record it in calibration/parameters "
        "(ground_friction, max_torque, brake_torque, brake_tolerance, align_force)",
    )
    p.add_argument(
        "--parameters-dir",
        default=None,
        metavar="DIR",
        help="with --fit: the parameter files to update (default: the checkout's calibration/parameters)",
    )
    p.add_argument("--dry-run", action="store_true", help="with --fit: print the record, write nothing")
    p.set_defaults(fn=_cmd_calibrate)


def _cmd_calibrate(args: argparse.Namespace) -> int:
    from .. import _core
    from .report import run_targets, write_report
    from .targets import load_targets

    if args.fit is not None:
        from .fit import fit, write_record

        record = fit(args.fit, args.parameters_dir)
        print(json.dumps(record))
        if not args.dry_run:
            path = write_record(record, args.parameters_dir)
            changed = record["chosen"] != record["before"]
            print(
                f"ussr calibrate: recorded in {path}"
                + ("; the value changed: rebuild (pip install .) to embed it" if changed else ""),
                file=sys.stderr,
            )
        return 0
    targets = [t for t in load_targets(args.module) if not (args.quick and t.slow)]

    def show(r) -> None:
        mark = ("ok  " if r.passed else "FAIL") if r.target.test else "info"
        print(
            f"{mark} {r.target.module}:{r.target.id:<32} {r.measurement.value:12.6g}  "
            f"target {r.target.expected}  ({r.seconds:.1f} s)",
            file=sys.stderr,
            flush=True,
        )

    results = run_targets(targets, progress=show)
    report = Path(args.report or "calibration-report.md")
    write_report(results, report, "ussr " + " ".join(args.argv), _core.default_parameters())
    failed = [r.target for r in results if r.target.test and not r.passed]
    print(
        json.dumps({"report": str(report), "targets": len(results), "failed": [f"{t.module}:{t.id}" for t in failed]})
    )
    return 1 if failed else 0
