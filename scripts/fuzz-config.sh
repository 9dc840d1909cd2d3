#!/usr/bin/env bash
# Fuzzes the parsers of user input with libFuzzer, SECONDS each (default 60): configures build-fuzz/
# with clang (DODECA_BUILD_FUZZ=ON, only the libraries the targets need are built), builds
# config_fuzz, override_fuzz and evaluate_fuzz and runs each (targets fuzz_<name>_run,
# tests/fuzz/CMakeLists.txt); TARGETS="config" runs a subset. Crashes are written to
# build-fuzz/tests/fuzz/. A first build from scratch compiles every module with clang and the
# sanitizers: about 7 min on 2 idle cores; later runs rebuild only what changed.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
bash scripts/install-deps.sh --fuzz
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DDODECA_BUILD_FUZZ=ON -DDODECA_BUILD_CLI=OFF -DDODECA_BUILD_TESTS=OFF -DDODECA_BUILD_BENCH=OFF \
  -DDODECA_BUILD_EXAMPLES=OFF -DDODECA_INSTALL=OFF -DDODECA_FUZZ_SECONDS="$seconds" >/dev/null
targets=${TARGETS:-config override evaluate}
for t in $targets; do cmake --build build-fuzz -j "$(nproc)" --target "${t}_fuzz"; done
for t in $targets; do cmake --build build-fuzz --target "fuzz_${t}_run"; done
