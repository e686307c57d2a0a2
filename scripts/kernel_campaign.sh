#!/usr/bin/env bash
# The kernels' campaign equivalence (docs/validation.md, "Fast kernel against the reference"): the dense
# periodic campaign (scripts/campaigns.sh dense: 500 particles, compaction at friction 0, shearing at
# 0.3 to 25 %) for Shape1, Shape3 and Shape5 at five seeds, once under the reference kernel `batch` and
# once under `fast`, the same seeds for both; then the table of mean M per kernel, their difference
# and twice its standard error (scripts/kernel_campaign.py), written to docs/campaign/kernels/.
#
#   scripts/kernel_campaign.sh [OUT] [SAMPLES]   OUT defaults to campaign_kernels; SAMPLES to
#                                                Shape1,Shape3,Shape5 (comma-separated)
#
# One run at a time on one thread (JOBS, THREADS override); each sample under both kernels before the
# next sample, so that a stopped campaign has whole pairs. Run again, it continues where it stopped
# (finished runs are kept, the others resume from their checkpoints). A benchmark-sized job: hours on
# one core (Shape5 is the longest, about 14 min a run); not part of CI.
set -euo pipefail
cd "$(dirname "$0")/.."
harness="${HARNESS:-build/bin/harness}"
out="${1:-campaign_kernels}"
samples="${2:-Shape1,Shape3,Shape5}"
[ -x "$harness" ] || { echo "kernel_campaign.sh: harness '$harness' not found (build it, or set HARNESS)" >&2; exit 2; }
IFS=, read -r -a names <<<"$samples"
for sample in "${names[@]}"; do
  for kernel in batch fast; do
    echo "kernel_campaign.sh: $sample under $kernel ($out/$kernel/$sample)"
    "$harness" campaign --particles 500 --prep-friction 0 --boundary periodic --replicates 5 \
      --samples "$sample" --kernel "$kernel" --jobs "${JOBS:-1}" --threads "${THREADS:-1}" --no-plots \
      --out "$out/$kernel/$sample"
  done
done
/usr/bin/python3 scripts/kernel_campaign.py "$out" docs/campaign/kernels
