#!/bin/sh
# SPDX-License-Identifier: MIT
# The C++ and C tests (ctest: the core, the SDK, the wire codec, the bundled and fault controllers the
# tests start) built with AddressSanitizer, LeakSanitizer and UBSan into build/asan; any report fails
# (docs/reliability.md, "Sanitizers"). Debug: its build is three times quicker than RelWithDebInfo's,
# more than its slower tests cost. scripts/test.sh runs it; extra arguments go to ctest.
set -eu
cd "$(dirname "$0")/.."
cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DUSSR_BUILD_TESTS=ON -DUSSR_WARNINGS_AS_ERRORS=ON \
      -DUSSR_SANITIZE=ON >/dev/null
cmake --build build/asan
# the controllers the tests start inherit these, so their reports fail the tests too
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build/asan --output-on-failure "$@"
