#!/usr/bin/env bash
# Shape3 (500 P3) in the periodic triaxial, the harness against the LAMMPS front end on the very same
# samples, on 1 and 2 ranks (issue 31; docs/lammps.md, "A periodic triaxial test"):
#
#   scripts/lammps_triaxial.sh [OUT [PARTICLES [SEEDS...]]]    (default /tmp/hertzmorph-lammps-triaxial, 500, 1 2 3)
#
# For each seed: `harness triaxial --sample Shape3 --boundary periodic` (the quick scale, to 25 %),
# which writes the sample at the start of shearing as shearing_start.data; then hertzmorph-lmp runs
# lammps/examples/triaxial_periodic.lmp on that sample at the harness's closing speed and timestep,
# on 1 rank and on 2 (mpirun). M: the mean q/p over the last 5 % of axial strain, as the harness's.
# The table goes to docs/campaign/lammps_triaxial.{md,json}. A seed's finished runs are kept.
# HARNESS (default build/bin/harness), LMP (default build/bin/hertzmorph-lmp) and MPIRUN (default
# "mpirun --allow-run-as-root --oversubscribe") override the programs. A benchmark-sized job (about
# 25 minutes on 2 cores), by hand, not in CI.
set -euo pipefail
cd "$(dirname "$0")/.."
harness="${HARNESS:-build/bin/harness}"
lmp="${LMP:-build/bin/hertzmorph-lmp}"
mpirun="${MPIRUN:-mpirun --allow-run-as-root --oversubscribe}"
out="${1:-/tmp/hertzmorph-lammps-triaxial}"
particles="${2:-500}"
shift 2 || shift $# || true
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(1 2 3)
for exe in "$harness" "$lmp"; do
  [ -x "$exe" ] || { echo "lammps_triaxial.sh: '$exe' not found (build it, or set HARNESS / LMP)" >&2; exit 2; }
done
mkdir -p "$out"
for seed in "${seeds[@]}"; do
  dir="$out/n${particles}_seed$seed"
  if [ ! -f "$dir/summary.json" ] || [ ! -f "$dir/shearing_start.data" ]; then
    echo "lammps_triaxial.sh: seed $seed, $particles P3: harness ($(date +%T))"
    rm -f "$dir"/lammps_np*.json "$dir"/lammps_np*.log  # a new sample: LAMMPS results of another one go
    "$harness" triaxial --sample Shape3 --particles "$particles" --boundary periodic --seed "$seed" \
      --no-vtu --no-plots --no-progress --overwrite --out "$dir" > "$dir.harness.log"
  fi
  read -r speed dt steps < <(python3 scripts/peer_triaxial.py protocol "$dir")
  for ranks in 1 2; do
    [ -f "$dir/lammps_np$ranks.json" ] && continue
    echo "lammps_triaxial.sh: seed $seed: hertzmorph-lmp on $ranks rank(s), $steps steps at dt $dt s ($(date +%T))"
    launch=()
    [ "$ranks" = 1 ] || read -r -a launch <<< "$mpirun -np $ranks"
    "${launch[@]}" "$lmp" -in lammps/examples/triaxial_periodic.lmp -var data "$dir/shearing_start.data" \
      -var closing_speed "$speed" -var timestep "$dt" -var steps "$steps" \
      -log "$dir/lammps_np$ranks.log" -screen none
    python3 scripts/peer_triaxial.py log "$dir/lammps_np$ranks.log" > "$dir/lammps_np$ranks.json.tmp"
    mv "$dir/lammps_np$ranks.json.tmp" "$dir/lammps_np$ranks.json"
  done
done
python3 scripts/lammps_triaxial.py "$out" docs/campaign/lammps_triaxial
