#!/usr/bin/env bash
# Shape1 in the periodic triaxial, the harness against stock LAMMPS on the very same samples: is
# the low M of smooth spheres (docs/validation.md) the contact law, or the test?
#
#   scripts/peer_triaxial.sh [OUT [PARTICLES [SEEDS...]]]    (default /tmp/hertzmorph-peer-triaxial, 500, 11 12 13)
#
# For each seed: `harness triaxial --sample Shape1 --convention hertz` (dense: --prep-friction 0;
# periodic; to 25 %), which writes the sample at the start of shearing as shearing_start.data; then
# LAMMPS (bench/peers/triaxial_periodic.lmp, the same law through bench/peers/material.lmp) shears
# that sample at the harness's closing speed and timestep, its lateral lengths on a Berendsen servo
# to the same 400 kPa, twice: with `fix deform ... remap x` (positions mapped affinely, velocities
# the fluctuations: the contacts' tangential increments miss the affine part of the relative
# motion) and `remap v` (the bodies carry the streaming velocity: the whole relative motion, as the
# harness's contacts see it). M over 20-25 %; the table goes to docs/campaign/peer_triaxial.{md,json}.
# `hertz` is the classical Hertz-Mindlin that LAMMPS's hertz/material + mindlin implement
# (bench/peers/probe.lmp checks the two laws agree); the article's `paper` convention is sqrt(2)
# stiffer in the normal direction and has no LAMMPS form.
# HARNESS (default build/bin/harness) and LMP (default lmp) override the executables. A seed whose
# finished harness run and LAMMPS runs (peer_x.json, peer_v.json) are kept.
set -euo pipefail
cd "$(dirname "$0")/.."
harness="${HARNESS:-build/bin/harness}"
lmp="${LMP:-lmp}"
out="${1:-/tmp/hertzmorph-peer-triaxial}"
particles="${2:-500}"
shift 2 || shift $# || true
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(11 12 13)
command -v "$lmp" >/dev/null || { echo "peer_triaxial.sh: LAMMPS '$lmp' not found (apt-get install lammps, or set LMP)" >&2; exit 2; }
[ -x "$harness" ] || { echo "peer_triaxial.sh: harness '$harness' not found (build it, or set HARNESS)" >&2; exit 2; }
mkdir -p "$out"
for seed in "${seeds[@]}"; do
  dir="$out/n${particles}_seed$seed"
  if [ ! -f "$dir/summary.json" ] || [ ! -f "$dir/shearing_start.data" ]; then
    echo "peer_triaxial.sh: seed $seed, $particles particles: harness"
    rm -f "$dir"/peer_*.json "$dir"/lammps_*.log  # a new sample: LAMMPS results of another one go
    "$harness" triaxial --sample Shape1 --particles "$particles" --prep-friction 0 --boundary periodic --convention hertz \
    --seed "$seed" --threads 1 --no-vtu --no-plots --no-progress --overwrite --out "$dir" > "$dir.harness.log"
  fi
  read -r speed dt steps < <(python3 scripts/peer_triaxial.py protocol "$dir")
  for remap in x v; do
    [ -f "$dir/peer_$remap.json" ] && continue
    echo "peer_triaxial.sh: seed $seed: LAMMPS (remap $remap), $steps steps at dt $dt s, closing at $speed m/s"
    "$lmp" -in bench/peers/triaxial_periodic.lmp -var here bench/peers -var data "$dir/shearing_start.data" \
      -var closing_speed "$speed" -var timestep "$dt" -var steps "$steps" -var remap "$remap" \
      -log "$dir/lammps_$remap.log" -screen none
    python3 scripts/peer_triaxial.py log "$dir/lammps_$remap.log" > "$dir/peer_$remap.json.tmp"
    mv "$dir/peer_$remap.json.tmp" "$dir/peer_$remap.json"
  done
done
python3 scripts/peer_triaxial.py report "$out" docs/campaign/peer_triaxial
