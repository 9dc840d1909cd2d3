#!/usr/bin/env bash
# Fuzzes the configuration parser with libFuzzer (clang from Debian) for SECONDS (default 60).
# Seeds: examples/*.json and tests/data/bad/*.json. Crashes are written to build-fuzz/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
mkdir -p build-fuzz/corpus
cp examples/*.json tests/data/bad/*.json build-fuzz/corpus/
clang++ -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -Iinclude -I/usr/include/eigen3 \
  tests/fuzz/config_fuzz.cpp src/config/*.cpp src/geometry/*.cpp -o build-fuzz/config_fuzz
cd build-fuzz && ./config_fuzz -max_total_time="$seconds" -max_len=4096 corpus
