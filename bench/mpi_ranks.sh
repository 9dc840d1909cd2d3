#!/usr/bin/env bash
# Island search over MPI ranks (dodeca-mpi) at 1 and 2 ranks, one thread each, 10 s budget:
# 12-module 6DOF torque vehicles (seeds 1-2) as ratios to the best known value (the built-in
# omni-12), and 100-module 6DOF torque vehicles (seed 1), which have no best known value, as
# ratios to the 1-rank value of the same seed. Then the certified branch and bound shared by the
# ranks: the 6-module 6DOF certification from its known optimum (omni-6, no warm start), 60 s at 1
# and at 2 ranks, as nodes per second of the branch and bound (all ranks' nodes over the seconds
# after the first pass) and their ratio to 1 rank. About 3.5 minutes. Run by
# scripts/run-benchmarks.sh when dodeca-mpi is built.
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
# The certified branch and bound: the same certification at 1 and 2 ranks.
certify() {  # ranks -> JSON of the certification
  mpirun --allow-run-as-root --oversubscribe -np "$1" "$mpi" optimize --modules 6 --dof 6 --method certify \
    --start omni-6 --warm-start 0 --threads 1 --time-limit 60 --json --quiet
}
echo
# Ranks share the cores with whatever else runs: the load says how far the ratio can be trusted.
echo "certify over ranks (load average $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores)"
printf '%-8s %-6s %-8s %-8s %-8s %-8s %-12s %-12s %-8s %-8s\n' modules ranks status wall_s bb_s pass1_s nodes nodes_per_s ratio gap
ref=""
for np in 1 2; do
  t0=$(date +%s.%N)
  j=$(certify "$np")
  wall=$(jq -n "$(date +%s.%N) - $t0")
  bb=$(jq '.seconds - .first_pass_s' <<<"$j")
  rate=$(jq -n "$(jq .nodes_all_ranks <<<"$j") / $bb")
  [ -z "$ref" ] && ref=$rate
  printf '%-8s %-6s %-8s %-8.2f %-8.2f %-8.2f %-12s %-12.0f %-8.3f %-8.4f\n' 6 "$np" "$(jq -r .status <<<"$j")" "$wall" "$bb" \
    "$(jq .first_pass_s <<<"$j")" "$(jq .nodes_all_ranks <<<"$j")" "$rate" "$(jq -n "$rate / $ref")" "$(jq .gap <<<"$j")"
done
