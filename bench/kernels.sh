#!/usr/bin/env bash
# The settled-bed benchmark on the three contact-law kernels (fast, batch, pfc; and optionally a
# baseline binary), runs alternating, the medians and their ratios printed (docs/performance.md).
#
#   bench/kernels.sh [--harness PATH] [--baseline PATH] [--shape P1] [--particles 1000]
#                    [--steps 5000] [--reps 5] [--threads 1]
#
# --harness: the binary measured on --kernel fast, batch and pfc (default REPO/build/bin/harness);
# --baseline: another harness binary (e.g. an older commit's) run beside them with its defaults.
# Each round runs fast, batch, pfc (and the baseline) once; the bed is built once and cached
# (bench bed's --cache). Prints one line per run and then the medians; exit 1 if a run fails.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
harness="$root/build/bin/harness"
baseline=""
shape=P1
particles=1000
steps=5000
reps=5
threads=1

die() { echo "kernels.sh: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --harness) harness="${2:?--harness needs a value}"; shift 2 ;;
    --baseline) baseline="${2:?--baseline needs a value}"; shift 2 ;;
    --shape) shape="${2:?--shape needs a value}"; shift 2 ;;
    --particles) particles="${2:?--particles needs a value}"; shift 2 ;;
    --steps) steps="${2:?--steps needs a value}"; shift 2 ;;
    --reps) reps="${2:?--reps needs a value}"; shift 2 ;;
    --threads) threads="${2:?--threads needs a value}"; shift 2 ;;
    -h|--help) sed -n '2,11p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[ -x "$harness" ] || die "no harness at $harness (build it, or give --harness)"
[ -z "$baseline" ] || [ -x "$baseline" ] || die "no baseline harness at $baseline"

out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
common=(bench bed --shape "$shape" --particles "$particles" --threads "$threads" --json)
# The bed once, before the timed rounds.
"$harness" "${common[@]}" --steps 1 > /dev/null
[ -z "$baseline" ] || "$baseline" "${common[@]}" --steps 1 > /dev/null

run() {  # NAME BINARY ARGS...: one timed run, its particle-steps per second appended to OUT/NAME
  local name="$1" binary="$2"; shift 2
  "$binary" "${common[@]}" --steps "$steps" "$@" > "$out/run.json" || { echo "kernels.sh: the $name run failed" >&2; exit 1; }
  python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["particle_steps_per_second"])' "$out/run.json" \
    >> "$out/$name"
  echo "  $name: $(tail -1 "$out/$name") particle-steps/s"
}

echo "bench bed $shape, $particles particles, $steps steps, $threads thread(s), $reps rounds: $(nproc) cores, $(uname -n)"
for ((r = 1; r <= reps; ++r)); do
  echo "round $r"
  run fast "$harness" --kernel fast
  run batch "$harness" --kernel batch
  run pfc "$harness" --kernel pfc
  [ -z "$baseline" ] || run baseline "$baseline"
done

python3 - "$out" <<'EOF'
import os, statistics, sys
out = sys.argv[1]
medians = {name: statistics.median(float(x) for x in open(os.path.join(out, name)))
           for name in ("fast", "batch", "pfc", "baseline") if os.path.exists(os.path.join(out, name))}
for name, value in medians.items():
    print(f"median {name}: {value:.4g} particle-steps/s")
print(f"fast / batch: {medians['fast'] / medians['batch']:.3f}")
print(f"batch / pfc: {medians['batch'] / medians['pfc']:.3f}")
if "baseline" in medians:
    for name in ("fast", "batch", "pfc"):
        print(f"{name} / baseline: {medians[name] / medians['baseline']:.3f}")
EOF
