#!/bin/sh
# SPDX-License-Identifier: MIT
# Build the core (and the wire codec's C harness) with clang's libFuzzer coverage counters (what -fsanitize=fuzzer-no-link adds, without its runtime) (and libstdc++'s bounds assertions) into
# build/fuzz-clang/pkg/ussr, a copy of the installed package, so the harnesses see the C++ parsers'
# branches (docs/reliability.md, "Fuzzing"). Needs clang and its
# runtimes (apt-get install clang libclang-rt-14-dev). Then:
#   .venv/bin/python -m fuzz.run --native build/fuzz-clang/pkg --runs 1000000 --out build/fuzz-native
set -eu
cd "$(dirname "$0")/.."
B=build/fuzz-clang
# on compiling only (through the launcher): given to the link, clang would want its UBSan runtime
FLAGS="-fsanitize-coverage=inline-8bit-counters,pc-table,trace-cmp -D_GLIBCXX_ASSERTIONS"
# (the C launcher too: the wire codec, cpp/controllers/protocol/protocol.c, is part of the core)
cmake -S . -B $B -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DUSSR_BUILD_PYTHON=ON -DUSSR_BUILD_TESTS=OFF -DPython_EXECUTABLE="$PWD/.venv/bin/python" \
  -Dpybind11_DIR="$(.venv/bin/python -m pybind11 --cmakedir)" \
  "-DCMAKE_CXX_COMPILER_LAUNCHER=sh;-c;exec \"\$0\" \"\$@\" $FLAGS" \
  "-DCMAKE_C_COMPILER_LAUNCHER=sh;-c;exec \"\$0\" \"\$@\" $FLAGS" >/dev/null
cmake --build $B --target _core -j 1
site=$(.venv/bin/python -c "import ussr, os; print(os.path.dirname(ussr.__file__))")
rm -rf $B/pkg && mkdir -p $B/pkg && cp -r "$site" $B/pkg/ussr
rm -f $B/pkg/ussr/_core*.so && cp $B/cpp/bindings/_core*.so $B/pkg/ussr/
# libFuzzer as a shared library to preload: the instrumented core needs its callbacks when it loads,
# before atheris has loaded its own copy (atheris then uses the preloaded one)
clang++ -shared -o $B/pkg/libfuzzer.so -Wl,--whole-archive \
  "$(clang++ --print-runtime-dir)/libclang_rt.fuzzer_no_main-x86_64.a" -Wl,--no-whole-archive -lpthread
# the wire codec's decoders alone, in C, with libFuzzer, AddressSanitizer and UBSan (fuzz/wire_fuzzer.c;
# fuzz.run --native runs it as the "wire" harness)
clang -std=c99 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -Icpp/controllers/protocol fuzz/wire_fuzzer.c cpp/controllers/protocol/protocol.c -o $B/wire_fuzzer
echo "native: instrumented core in $B/pkg/ussr, libFuzzer in $B/pkg/libfuzzer.so, the codec's harness in $B/wire_fuzzer"
