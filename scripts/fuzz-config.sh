#!/usr/bin/env bash
# Fuzzes the configuration parser with libFuzzer for SECONDS (default 60): configures build-fuzz/
# with clang (DODECA_BUILD_FUZZ=ON, only the libraries the target needs are built), builds target
# config_fuzz and runs target fuzz_config_run (tests/fuzz/CMakeLists.txt). Crashes are written to
# build-fuzz/tests/fuzz/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
bash scripts/install-deps.sh --fuzz
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DDODECA_BUILD_FUZZ=ON -DDODECA_BUILD_CLI=OFF -DDODECA_BUILD_TESTS=OFF -DDODECA_BUILD_BENCH=OFF \
  -DDODECA_BUILD_EXAMPLES=OFF -DDODECA_INSTALL=OFF -DDODECA_FUZZ_SECONDS="$seconds" >/dev/null
cmake --build build-fuzz -j "$(nproc)" --target config_fuzz
cmake --build build-fuzz --target fuzz_config_run
