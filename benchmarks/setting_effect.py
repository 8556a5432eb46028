# SPDX-License-Identifier: MIT
"""Does a parameter change a section's trials? Runs each experiment's quick trials with the parameter
at two values and says, trial by trial, whether the per-iteration tables are identical (bit for
bit, metadata aside). Made for the solver's iterations per row (docs/decisions.md, "Solver"):

    .venv/bin/python benchmarks/setting_effect.py world.iterations_per_row 0.5 1.0 gait-table module-loss
"""

import argparse

from ussr.experiments import EXPERIMENTS
from ussr.learning import trial


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("key", help="a parameter key, e.g. world.iterations_per_row")
    ap.add_argument("a", type=float)
    ap.add_argument("b", type=float)
    ap.add_argument("experiments", nargs="+", choices=sorted(EXPERIMENTS))
    args = ap.parse_args()
    build = trial.build_model

    def run(spec, value):
        def with_value(spec, firmware=False):
            model = build(spec, firmware)
            model.params.set(args.key, value)
            return model

        trial.build_model = with_value
        try:
            return trial.run_trial(spec).replace_schema_metadata(None)
        finally:
            trial.build_model = build

    for name in args.experiments:
        exp = EXPERIMENTS[name]
        for spec in exp.specs(exp.QUICK["trials"], exp.QUICK["minutes"], 1, quick=True):
            same = run(spec, args.a).equals(run(spec, args.b))
            print(f"{name:18s} {spec.key:45s} {'same' if same else 'DIFFERENT'}", flush=True)


if __name__ == "__main__":
    main()
