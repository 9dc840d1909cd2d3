#!/usr/bin/env bash
# Island search over MPI ranks (dodeca-mpi): the value of 12-module 6DOF torque vehicles with a
# 10 s budget at 1 and 2 ranks (one thread each), seeds 1-2, as ratios to the best known value
# (the built-in omni-12). About 40 s. Run by scripts/run-benchmarks.sh when dodeca-mpi is built.
set -euo pipefail
build=${1:-build}
mpi="$build/dodeca-mpi"
[ -x "$mpi" ] || { echo "mpi_ranks: $mpi not built (DODECA_BUILD_MPI off), skipped"; exit 0; }
# The best known value (N m): the built-in omni-12's Program V.1 value (bench/README.md).
best=67.98
printf '%-6s %-5s %-12s %-8s %-10s %-8s\n' ranks seed value_Nm ratio t_best_s rounds
for seed in 1 2; do
  for np in 1 2; do
    j=$(mpirun --allow-run-as-root --oversubscribe -np "$np" "$mpi" optimize --modules 12 --dof 6 \
          --objective torque --threads 1 --seed "$seed" --time-limit 10 --json --quiet)
    v=$(jq .value <<<"$j")
    printf '%-6s %-5s %-12.4f %-8.4f %-10.2f %-8s\n' "$np" "$seed" "$v" "$(jq -n "$v / $best")" \
      "$(jq .time_to_best_s <<<"$j")" "$(jq .rounds <<<"$j")"
  done
done
