#!/usr/bin/env bash
# Runs every benchmark driver in BUILD/bench (Google Benchmark fixtures plus the tables that put
# each figure next to its baseline, measured in the same run), timing each driver and the whole.
# The machine, its load and the date head the output so that bench/README.md can quote them.
# Each baseline run is capped (DODECA_BENCH_CAP seconds, default per driver); a baseline that would
# exceed its cap is reported as "> cap".
set -euo pipefail
build=${1:-build}
shopt -s nullglob
echo "date: $(date -u '+%Y-%m-%d %H:%M UTC')"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), $(free -g | awk '/Mem:/ {print $2}') GiB"
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "BLAS: $(readlink -f /usr/lib/x86_64-linux-gnu/libblas.so.3 2>/dev/null || echo unknown)"
start=$(date +%s)
for b in "$build"/bench/*_bench; do
  echo "== $(basename "$b")"
  t0=$(date +%s)
  "$b" --benchmark_counters_tabular=true
  echo "== $(basename "$b"): $(( $(date +%s) - t0 )) s (load $(cut -d' ' -f1 /proc/loadavg))"
done
# Scripted benchmarks of the executables (bench/*.sh), e.g. the MPI island search.
for b in "$(dirname "${BASH_SOURCE[0]}")"/../bench/*.sh; do
  echo "== $(basename "$b")"
  t0=$(date +%s)
  bash "$b" "$build"
  echo "== $(basename "$b"): $(( $(date +%s) - t0 )) s (load $(cut -d' ' -f1 /proc/loadavg))"
done
echo "== all benchmarks: $(( $(date +%s) - start )) s, load after: $(cut -d' ' -f1-3 /proc/loadavg)"
