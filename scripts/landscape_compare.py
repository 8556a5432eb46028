# SPDX-License-Identifier: MIT
"""The Sect. 6.1 fitness landscape (every fixed leg controller of the quadruped, Fig. 5b) under the
calibrated default world and under a world preset, side by side (issue 15: USSR's learning settings).

Usage: python scripts/landscape_compare.py [--preset ussr-ase] [--seeds 1] [--workers 2] [--out DIR]
Writes DIR/landscape.md (the table, the command, the machine) and keeps the trials in DIR/<setting>/.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

from ussr import _core
from ussr.experiments import quadruped, run_trials
from ussr.learning import report


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--preset", default="ussr-ase")
    ap.add_argument("--seeds", type=int, default=1, help="search trials per controller")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default="results/landscape")
    args = ap.parse_args()
    out = Path(args.out)
    fixed = [
        s
        for s in quadruped.specs(1, 1.0, 1, quick=False)
        if s.strategy == "fixed" and dict(s.tags).get("c") and s.seed < 1 + args.seeds
    ]
    land = {}
    for name, preset in (("default", ""), (args.preset, args.preset)):
        specs = [dataclasses.replace(s, world_preset=preset) for s in fixed]
        paths = run_trials(specs, out / name, workers=args.workers, progress=False)
        land[name] = quadruped.landscape(paths)
    names = list(land)
    codes = sorted(land[names[0]], key=lambda c: -land[names[0]][c])
    rows = [["".join(map(str, c))] + [f"{land[n].get(c, float('nan')) * 100:.2f}" for n in names] for c in codes]
    rank = {n: sorted(land[n], key=lambda c: -land[n][c]) for n in names}
    text = report.header(
        f"Sect. 6.1 landscape: default world against the {args.preset} preset",
        "python " + " ".join(sys.argv),
        [p for n in names for p in (out / n / "trials").glob("*.parquet")],
    )
    text += (
        f"Every fixed leg controller, {args.seeds} trial(s) of 3 iterations (T = 7 s), mean speed [cm/s] "
        f"without the first iteration; build {_core.build_id}.\n\n"
    )
    text += "Best four: " + "; ".join(f"{n}: " + ", ".join("".join(map(str, c)) for c in rank[n][:4]) for n in names)
    text += "\n\n" + report.markdown_table(rows, ["controller"] + [f"{n} [cm/s]" for n in names])
    (out / "landscape.md").write_text(text)
    print(text[:1500])
    return 0


if __name__ == "__main__":
    sys.exit(main())
