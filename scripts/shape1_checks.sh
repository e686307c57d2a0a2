#!/usr/bin/env bash
# Shape1 (smooth spheres, mu = 0.3) in the periodic cell, dense: what moves M? The base runs and one
# change each: polydisperse spheres (data/mix_spheres_polydisperse.json), shearing to 50 %, a
# five times slower loading (inertial number 1e-4); three seeds each, 500 particles. Then the table
# (scripts/summarise_runs.py) in docs/campaign/shape1_checks.md.
#
#   scripts/shape1_checks.sh [OUT]          (default OUT shape1_checks; HARNESS: the executable)
#
# Each run is one `harness triaxial`; a finished run (summary.json) is not run again.
set -euo pipefail
cd "$(dirname "$0")/.."
harness="${HARNESS:-build/bin/harness}"
out="${1:-shape1_checks}"
common=(--boundary periodic --prep-friction 0 --no-vtu --no-plots --no-progress --overwrite)
run() {  # DIR ARGS...
  local dir="$1"; shift
  [ -s "$out/$dir/summary.json" ] || "$harness" triaxial "$@" "${common[@]}" --out "$out/$dir" > /dev/null
}
for seed in 101 102 103; do
  run "base_$seed" --sample Shape1 --seed "$seed"
  run "poly_$seed" --mix data/mix_spheres_polydisperse.json --seed "$seed"
  run "e50_$seed" --sample Shape1 --seed "$seed" --strain 0.5
  run "i1e4_$seed" --sample Shape1 --seed "$seed" --inertial-number 1e-4
done
/usr/bin/python3 scripts/summarise_runs.py --title "Shape1 in the periodic cell, dense: what moves M (500 particles, 3 seeds each)" \
  "monodisperse, 25 %, I = 5e-4=$out/base_*" "polydisperse (4.2-8.4 mm), 25 %=$out/poly_*" \
  "monodisperse, 50 %=$out/e50_*" "monodisperse, 25 %, I = 1e-4=$out/i1e4_*" > docs/campaign/shape1_checks.md.tmp
cat >> docs/campaign/shape1_checks.md.tmp <<'NOTE'

Made by `scripts/shape1_checks.sh` (seeds 101-103; `--boundary periodic --prep-friction 0`, Table 1
material, 400 kPa; the 50 % runs are the 25 % runs' seeds continued, so their peaks are the same).
Mean ± standard deviation over the seeds. "levelled": runs whose q/p and volume had levelled off
over the window (summary.json's critical_state). Wall time: one thread each, this 2-core VM with
other work on the other core.
NOTE
mv docs/campaign/shape1_checks.md.tmp docs/campaign/shape1_checks.md
