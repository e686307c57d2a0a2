#!/usr/bin/env bash
# The campaigns of issue 13 (docs/validation.md): Shape1-5 and Size1-5, three replicates each, in the
# periodic cell, at 500 particles (the size at which Shape1 stopped moving: docs/campaign/size_study),
# to 25 % axial strain. One command per campaign:
#
#   scripts/campaigns.sh dense   [OUT]   compaction at friction 0 (the densest jammed samples)
#   scripts/campaigns.sh article [OUT]   compaction at friction 0.1 (the article's preparation)
#   scripts/campaigns.sh dense50 [OUT]   the large-strain subset: Shape1 and Shape3 as `dense`, to 50 %
#                                        (Shape5 at 500 particles is too short a periodic cell at 50 %:
#                                        its minimum image needs at least 1,022)
#   scripts/campaigns.sh clump   [OUT]   Shape1-5 as `article` (friction 0.1), bubble-packed clumps of 20
#                                        pebbles on the long axis (a sphere: one pebble; docs/engine.md)
#   scripts/campaigns.sh clump150 [OUT]  Shape2-4 as `clump`, each shape's fewest pebbles whose neighbours
#                                        meet at a ridge of at least 150 degrees (PFC's bubble-pack
#                                        smoothness; Shape2 5, Shape3 8, Shape4 13; Shape5 would be 19,
#                                        next to `clump`'s 20 at 153 degrees)
#
# OUT defaults to campaign_<name>. A campaign continues where it stopped when run again (each run
# resumes from its checkpoint; finished runs are kept). One run at a time on one thread
# (--jobs 1 --threads 1), so that a 2-core machine keeps a core free; JOBS and THREADS override.
# Then the table and figures (scripts/plot_campaign.py) are copied to docs/campaign/<name>/.
# HARNESS overrides the executable (default build/bin/harness).
set -euo pipefail
cd "$(dirname "$0")/.."
harness="${HARNESS:-build/bin/harness}"
name="${1:-}"
extra=()
case "$name" in
  dense) friction=0 ;;
  article) friction=0.1 ;;
  dense50) friction=0; extra=(--samples Shape1,Shape3 --strain 0.5) ;;
  clump) friction=0.1; extra=(--samples Shape1,Shape2,Shape3,Shape4,Shape5 --geometry clump --spheres 20) ;;
  clump150) friction=0.1; extra=(--samples Shape2,Shape3,Shape4 --geometry clump --clump-ridge-angle 150) ;;
  *) echo "usage: scripts/campaigns.sh dense|article|dense50|clump|clump150 [OUT]" >&2; exit 2 ;;
esac
out="${2:-campaign_$name}"
[ -x "$harness" ] || { echo "campaigns.sh: harness '$harness' not found (build it, or set HARNESS)" >&2; exit 2; }
"$harness" campaign --particles 500 --prep-friction "$friction" --boundary periodic --replicates 3 \
  --jobs "${JOBS:-1}" --threads "${THREADS:-1}" --no-plots --out "$out" "${extra[@]}"
/usr/bin/python3 scripts/plot_campaign.py "$out"  # Debian's python3-matplotlib
mkdir -p "docs/campaign/$name"
cp "$out"/campaign.md "$out"/campaign.json "docs/campaign/$name/"
shopt -s nullglob  # the figures, where matplotlib made them
for figure in "$out"/campaign_*.png; do cp "$figure" "docs/campaign/$name/"; done
