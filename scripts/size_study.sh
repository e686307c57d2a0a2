#!/usr/bin/env bash
# The sample-size study of issue 13: M and peak q of Shape1 and Shape5 in the periodic cell, dense
# (compaction at friction 0), three seeds each, at 500, 2,000 and 8,000 particles; then the table
# and figure (scripts/size_study.py) in docs/campaign/size_study/.
#
#   scripts/size_study.sh [OUT] [SIZES...]      (default OUT size_study, SIZES 500 2000 8000)
#
# Each size is one `harness campaign` in OUT/n<N>; an interrupted study continues where it stopped
# when run again (a campaign resumes its runs). One run at a time on all cores (--jobs 1): the
# large runs are the long ones. HARNESS overrides the executable (default build/bin/harness).
set -euo pipefail
cd "$(dirname "$0")/.."
harness="${HARNESS:-build/bin/harness}"
out="${1:-size_study}"
shift || true
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(500 2000 8000)
for n in "${sizes[@]}"; do
  samples="Shape1,Shape5"
  "$harness" campaign --samples "$samples" --particles "$n" --prep-friction 0 --boundary periodic --replicates 3 \
    --jobs 1 --no-plots --out "$out/n$n"
done
/usr/bin/python3 scripts/size_study.py "$out" docs/campaign/size_study
