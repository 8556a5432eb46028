#!/bin/sh
# SPDX-License-Identifier: MIT
# The pictures of docs/robots.md: every bundled robot (and the generated millipede, 16 legs) at its
# initial state, made with `ussr render`, into docs/images/robots/NAME.png. Needs chromium (setup.sh).
set -eu
cd "$(dirname "$0")/.."
USSR=${USSR:-.venv/bin/ussr}
out=docs/images/robots
mkdir -p "$out"
for name in $($USSR robots | awk '{print $1}') millipede; do
  $USSR render "$name" --png "$out/$name.png" --size 480x320 --no-label
done
