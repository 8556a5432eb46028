#!/bin/sh
# Sect. 6.1 with the initial Q[HomeStop] in cm/s (0.1 cm/s = 0.001 m/s) instead of m/s
# (docs/REPRODUCTION.md): the 20 learning trials as a sweep, then the analysis of Sect. 6.1 with
# the systematic search of docs/results/quadruped. Usage: scripts/quadruped_q0.sh [OUT] [ussr args]
set -e
out=${1:-docs/results/quadruped-q0}
[ $# -gt 0 ] && shift
ussr sweep docs/results/quadruped-q0/sweep.toml --out "$out" "$@"
python3 - "$out" <<'PY'
import sys
from pathlib import Path
from ussr.experiments import quadruped
out = Path(sys.argv[1])
paths = sorted(Path("docs/results/quadruped/trials").glob("quadruped-fixed-*.parquet"))
paths += sorted((out / "trials").glob("*.parquet"))
print(quadruped.analyse(out, paths, 60.0, "scripts/quadruped_q0.sh " + str(out)))
PY
