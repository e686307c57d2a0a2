#!/usr/bin/env bash
# What one step of `bench bed` executes, counted by valgrind's cachegrind: instructions, data reads
# and writes, and first-level data-cache misses (cachegrind's simulated D1, this host's geometry),
# per step, on one thread. Counts, not times: the same build gives the same figures on a loaded host
# (to a few in 10^4), so two builds can be compared where the host's speed drifts more than their
# difference. A miss count is cachegrind's model of the first-level cache only; it says nothing of
# the second level, whose misses a 10^5-body scene pays. Exit 1 if a run fails.
#
#   bench/step_counts.sh [--harness PATH] [--baseline PATH] [--shape P1] [--particles 1000]
#                        [--kernel fast]
#
# Each build runs 200 and 500 steps of the same cached bed; the per-step figures are the difference
# over 300 steps (loading the bed and the set-up cancel). --baseline: a second build, counted the same
# way, and the ratios this build / baseline.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
harness="$root/build/bin/harness"
baseline=""
shape=P1
particles=1000
kernel=fast

die() { echo "step_counts.sh: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --harness) harness="${2:?--harness needs a value}"; shift 2 ;;
    --baseline) baseline="${2:?--baseline needs a value}"; shift 2 ;;
    --shape) shape="${2:?--shape needs a value}"; shift 2 ;;
    --particles) particles="${2:?--particles needs a value}"; shift 2 ;;
    --kernel) kernel="${2:?--kernel needs a value}"; shift 2 ;;
    -h|--help) sed -n '2,15p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
command -v valgrind > /dev/null || die "valgrind is not installed (Debian: apt-get install valgrind)"
[ -x "$harness" ] || die "no harness at $harness (build it, or give --harness)"
[ -z "$baseline" ] || [ -x "$baseline" ] || die "no baseline harness at $baseline"

out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

count() {  # NAME BINARY STEPS: cachegrind's totals of one run into $out/NAME.STEPS
  valgrind --tool=cachegrind --cache-sim=yes --cachegrind-out-file=/dev/null "$2" bench bed --shape "$shape" \
    --particles "$particles" --kernel "$kernel" --threads 1 --steps "$3" > /dev/null 2> "$out/$1.$3.log" \
    || { echo "step_counts.sh: $2 failed under valgrind (log: $out/$1.$3.log)" >&2; cat "$out/$1.$3.log" >&2; exit 1; }
}

# The bed, built once and cached (not under valgrind).
"$harness" bench bed --shape "$shape" --particles "$particles" --kernel "$kernel" --threads 1 --steps 1 \
  > /dev/null 2> "$out/warm.log" || { cat "$out/warm.log" >&2; echo "step_counts.sh: $harness failed" >&2; exit 1; }
echo "bench bed $shape, $particles particles, kernel $kernel, one thread: per-step counts (cachegrind, 500 - 200 steps)"
names=(build)
count build "$harness" 200
count build "$harness" 500
if [ -n "$baseline" ]; then
  names+=(baseline)
  count baseline "$baseline" 200
  count baseline "$baseline" 500
fi

python3 - "$out" "${names[@]}" <<'EOF'
import re, sys
out, names = sys.argv[1], sys.argv[2:]
fields = {"I": r"I\s+refs:\s+([\d,]+)", "D": r"D\s+refs:\s+([\d,]+)", "D1": r"D1\s+misses:\s+([\d,]+)"}

def totals(name, steps):
    text = open(f"{out}/{name}.{steps}.log").read()
    return {k: int(re.search(p, text).group(1).replace(",", "")) for k, p in fields.items()}

per_step = {}
for name in names:
    a, b = totals(name, 200), totals(name, 500)
    per_step[name] = {k: (b[k] - a[k]) / 300 for k in fields}
    s = per_step[name]
    print(f"{name}: instructions {s['I']:.4g}, data accesses {s['D']:.4g}, D1 misses {s['D1']:.4g} per step")
if "baseline" in per_step:
    n, o = per_step["build"], per_step["baseline"]
    print("build / baseline: " + ", ".join(f"{label} {n[k] / o[k]:.3f}" for k, label in
                                            (("I", "instructions"), ("D", "data accesses"), ("D1", "D1 misses"))))
EOF
