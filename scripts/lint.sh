#!/bin/sh
# SPDX-License-Identifier: MIT
# Lint and format checks, as CI runs them (scripts/test.sh) and pre-commit (.pre-commit-config.yaml):
# ruff (lint and format) over the Python, clang-format over the C and C++. With --fix, apply them.
set -eu
cd "$(dirname "$0")/.."
BIN=.venv/bin
# every C/C++ source of the project except tests/data (controllers whose line numbers the tests quote)
CFILES=$(find cpp tests fuzz benchmarks docs -path tests/data -prune -o \( -name '*.c' -o -name '*.h' -o -name '*.cpp' \) \
         -type f -print | sort)
if [ "${1:-}" = "--fix" ]; then
  $BIN/ruff format .
  $BIN/ruff check --fix .
  $BIN/clang-format -i $CFILES
else
  $BIN/ruff check .
  $BIN/ruff format --check .
  $BIN/clang-format --dry-run -Werror $CFILES
fi
