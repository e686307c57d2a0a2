#!/usr/bin/env bash
# What a second thread pays on this host, and whether the host lent two real cores.
#
#   bench/two_threads.sh [--harness PATH] [--shape P1] [--particles 1000] [--steps 3000]
#                        [--reps 3] [--kernel fast]
#
# Each round, alternating: `bench bed` on one thread alone; on two threads alone; and two
# one-thread runs at the same time. Prints the medians, two threads / one thread, and how much of a
# lone one-thread run each concurrent run kept (the concurrency check: at 90 % or more each, the
# host gave two real cores; well below, a two-thread speed-up measured here says little).
# Exit 1 if a run fails.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
harness="$root/build/bin/harness"
shape=P1
particles=1000
steps=3000
reps=3
kernel=fast

die() { echo "two_threads.sh: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --harness) harness="${2:?--harness needs a value}"; shift 2 ;;
    --shape) shape="${2:?--shape needs a value}"; shift 2 ;;
    --particles) particles="${2:?--particles needs a value}"; shift 2 ;;
    --steps) steps="${2:?--steps needs a value}"; shift 2 ;;
    --reps) reps="${2:?--reps needs a value}"; shift 2 ;;
    --kernel) kernel="${2:?--kernel needs a value}"; shift 2 ;;
    -h|--help) sed -n '2,11p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[ -x "$harness" ] || die "no harness at $harness (build it, or give --harness)"

out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
common=(bench bed --shape "$shape" --particles "$particles" --kernel "$kernel" --json)
"$harness" "${common[@]}" --steps 1 > /dev/null  # the bed, built once and cached

rate() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["particle_steps_per_second"])' "$1"; }
run() {  # NAME THREADS: one timed run alone
  "$harness" "${common[@]}" --steps "$steps" --threads "$2" > "$out/$1.json" || { echo "two_threads.sh: the $1 run failed" >&2; exit 1; }
  rate "$out/$1.json" >> "$out/$1"
  echo "  $1: $(tail -1 "$out/$1") particle-steps/s"
}

echo "bench bed $shape, $particles particles, $steps steps, kernel $kernel, $reps rounds: $(nproc) cores, $(uname -n)"
for ((r = 1; r <= reps; ++r)); do
  echo "round $r"
  run one 1
  run two 2
  "$harness" "${common[@]}" --steps "$steps" --threads 1 > "$out/a.json" &
  first=$!
  "$harness" "${common[@]}" --steps "$steps" --threads 1 > "$out/b.json" &
  second=$!
  wait "$first" && wait "$second" || { echo "two_threads.sh: a concurrent run failed" >&2; exit 1; }
  rate "$out/a.json" >> "$out/concurrent"
  rate "$out/b.json" >> "$out/concurrent"
  echo "  two one-thread runs at once: $(tail -2 "$out/concurrent" | paste -sd' ') particle-steps/s"
done

python3 - "$out" <<'EOF'
import os, statistics, sys
out = sys.argv[1]
median = {name: statistics.median(float(x) for x in open(os.path.join(out, name))) for name in ("one", "two", "concurrent")}
print(f"median one thread: {median['one']:.4g} particle-steps/s")
print(f"median two threads: {median['two']:.4g} particle-steps/s")
print(f"two threads / one thread: {median['two'] / median['one']:.3f}")
kept = median["concurrent"] / median["one"]
print(f"each of two concurrent one-thread runs kept {100 * kept:.0f} % of a lone run "
      f"({'two real cores' if kept >= 0.9 else 'not two real cores: the speed-up above says little'})")
EOF
