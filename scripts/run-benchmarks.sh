#!/usr/bin/env bash
# Runs every benchmark driver in BUILD/bench (Google Benchmark), printing their tables.
# Drivers that compare against a baseline print the ratio themselves.
set -euo pipefail
build=${1:-build}
shopt -s nullglob
for b in "$build"/bench/*_bench; do
  echo "== $(basename "$b")"
  "$b" --benchmark_counters_tabular=true
done
