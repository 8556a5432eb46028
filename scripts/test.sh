#!/bin/sh
# SPDX-License-Identifier: MIT
# Set up what is missing, then run the whole test suite: C++ tests (ctest) and Python tests (pytest).
set -eu
cd "$(dirname "$0")/.."
sh scripts/setup.sh

# lint and format: ruff over the Python, clang-format over the C and C++ (scripts/lint.sh --fix applies them)
sh scripts/lint.sh

cmake -S . -B build/cpp -G Ninja -DCMAKE_BUILD_TYPE=Release -DUSSR_BUILD_TESTS=ON -DUSSR_WARNINGS_AS_ERRORS=ON >/dev/null
cmake --build build/cpp
ctest --test-dir build/cpp --output-on-failure

# the same tests with AddressSanitizer and UBSan (docs/reliability.md, "Sanitizers")
sh scripts/sanitize.sh

# fuzz the file readers for 10 s each from fresh corpora (docs/reliability.md, "Fuzzing"): any crash,
# unexpected exception or hang fails the run
rm -rf build/fuzz-ci
.venv/bin/python -m fuzz.run --seconds 10 --out build/fuzz-ci

# every experiment of the paper in its quick form, into one fresh results tree with its index (issue 17)
rm -rf build/reproduce-quick
.venv/bin/ussr reproduce --quick --no-progress --out build/reproduce-quick

.venv/bin/python -m pytest "$@"
