#!/usr/bin/env bash
# Island search over MPI ranks (dodeca-mpi) at 1 and 2 ranks, one thread each, 10 s budget:
# 12-module 6DOF torque vehicles (seeds 1-2) as ratios to the best known value (the built-in
# omni-12), and 100-module 6DOF torque vehicles (seed 1), which have no best known value, as
# ratios to the 1-rank value of the same seed. About 80 s. Run by scripts/run-benchmarks.sh when
# dodeca-mpi is built.
set -euo pipefail
build=${1:-build}
mpi="$build/dodeca-mpi"
[ -x "$mpi" ] || { echo "mpi_ranks: $mpi not built (DODECA_BUILD_MPI off), skipped"; exit 0; }
# The best known value (N m): the built-in omni-12's Program V.1 value (bench/README.md).
best12=67.98
run() {  # modules ranks seed -> JSON of the search
  mpirun --allow-run-as-root --oversubscribe -np "$2" "$mpi" optimize --modules "$1" --dof 6 \
    --objective torque --threads 1 --seed "$3" --time-limit 10 --json --quiet
}
printf '%-8s %-6s %-5s %-12s %-22s %-10s %-10s %-8s\n' modules ranks seed value_Nm ratio wall_s t_best_s rounds
for modules in 12 100; do
  seeds="1 2"
  [ "$modules" = 100 ] && seeds="1"
  for seed in $seeds; do
    ref=""
    for np in 1 2; do
      t0=$(date +%s.%N)
      j=$(run "$modules" "$np" "$seed")
      wall=$(jq -n "$(date +%s.%N) - $t0")
      v=$(jq .value <<<"$j")
      if [ "$modules" = 12 ]; then
        ratio="$(jq -n "$v / $best12 * 10000 | round / 10000") of best known"
      else
        [ -z "$ref" ] && ref=$v
        ratio="$(jq -n "$v / $ref * 10000 | round / 10000") of 1 rank"
      fi
      printf '%-8s %-6s %-5s %-12.4f %-22s %-10.2f %-10.2f %-8s\n' "$modules" "$np" "$seed" "$v" "$ratio" "$wall" \
        "$(jq .time_to_best_s <<<"$j")" "$(jq .rounds <<<"$j")"
    done
  done
done
