# SPDX-License-Identifier: MIT
"""Every calibration target (slow ones too) under four world settings, side by side (issue 15).

Usage: python benchmarks/solver_targets.py [SETTING ...]; prints a Markdown table and the pass counts.
"""

import platform
import sys
import time
from ussr.calibration import scenarios as S
from ussr.calibration.targets import load_targets
from ussr import _core

SETTINGS = {
    "QuickStep 15 (before)": dict(direct_max_rows=0, solver_iterations=15, iterations_per_row=0.0),
    "QuickStep 60": dict(direct_max_rows=0, solver_iterations=60, iterations_per_row=0.0),
    "default (direct <= 200 rows)": {},
    "ussr-ase preset": dict(dt=0.01, linear_velocity_factor=0.5),
}
names = sys.argv[1:] or list(SETTINGS)
print(f"{platform.node()} {platform.machine()} python {platform.python_version()}, build {_core.build_id}")
targets = load_targets()
res = {}
for name in names:
    with S.world_settings(**SETTINGS[name]):
        t0 = time.time()
        for t in targets:
            try:
                v = S.SCENARIOS[t.scenario]().value
            except Exception:
                v = float("nan")
            res.setdefault(f"{t.module}:{t.id}", {})[name] = (v, bool(t.passes(v)) if t.test else None)
        print(name, f"{time.time() - t0:.0f} s", file=sys.stderr, flush=True)

print("| target | " + " | ".join(names) + " |")
print("|---|" + "---|" * len(names))
for k, d in res.items():
    cells = []
    for n in names:
        v, ok = d[n]
        cells.append(f"{v:.4g}" + ("" if ok is None else (" ok" if ok else " **fail**")))
    print(f"| {k} | " + " | ".join(cells) + " |")
for n in names:
    print(
        n,
        "passing:",
        sum(1 for d in res.values() if d[n][1]),
        "of",
        sum(1 for d in res.values() if d[n][1] is not None),
    )
