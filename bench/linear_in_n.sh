#!/usr/bin/env bash
# Cost per particle-step against the body count: lattice packs of 10^3, 10^4 and 10^5 spheres and
# P3 ellipsoids stepped on the default kernel, one thread (bench_engine's pack_steps).
#
#   bench/linear_in_n.sh [--bench PATH] [--reps 9]
#
# The repetitions of all six sizes run in random interleaved order (Google Benchmark's
# --benchmark_enable_random_interleaving), so a slow spell of the host falls on every size alike.
# Prints, per shape and size, the median ns per particle-step and per contact, and the growth from
# the smallest size (the target: within 15 %). Exit 1 if the benchmark fails.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bench="$root/build/bin/bench_engine"
reps=9

die() { echo "linear_in_n.sh: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --bench) bench="${2:?--bench needs a value}"; shift 2 ;;
    --reps) reps="${2:?--reps needs a value}"; shift 2 ;;
    -h|--help) sed -n '2,10p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[ -x "$bench" ] || die "no bench_engine at $bench (build it, or give --bench)"
case "$reps" in ''|*[!0-9]*) die "--reps must be a whole number >= 1, got '$reps'" ;; esac
[ "$reps" -ge 1 ] || die "--reps must be a whole number >= 1, got '$reps'"

out="$(mktemp)"
trap 'rm -f "$out"' EXIT
echo "bench_engine pack_steps, $reps interleaved repetitions: $(nproc) cores, $(uname -n), revision $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)" >&2
"$bench" --benchmark_filter='pack_steps/(spheres|ellipsoids_p3)/' --benchmark_repetitions="$reps" \
  --benchmark_enable_random_interleaving=true --benchmark_format=json --benchmark_out="$out" \
  --benchmark_out_format=json > /dev/null || { echo "linear_in_n.sh: bench_engine failed" >&2; exit 1; }

python3 - "$out" <<'EOF'
import collections, json, statistics, sys
runs = json.load(open(sys.argv[1]))["benchmarks"]
per = collections.defaultdict(list)  # (shape, bodies) -> [(ns per particle-step, contacts per body)]
for run in runs:
    if run.get("run_type") != "iteration":
        continue
    _, shape, bodies = run["run_name"].split("/")[:3]
    per[(shape, int(bodies))].append((run["ns_per_particle_step"], run["contacts_per_body"]))
for shape in ("spheres", "ellipsoids_p3"):
    sizes = sorted(n for s, n in per if s == shape)
    if not sizes:
        continue
    base = None
    print(f"{shape}:")
    for n in sizes:
        ns = statistics.median(x for x, _ in per[(shape, n)]) * 1e9  # the counter is in seconds
        contacts = statistics.median(c for _, c in per[(shape, n)])
        base = base or (ns, ns / contacts)
        print(f"  {n:>7} bodies: {ns:8.1f} ns per particle-step ({100 * (ns / base[0] - 1):+.1f} %), "
              f"{ns / contacts:7.1f} ns per contact ({100 * (ns / contacts / base[1] - 1):+.1f} %), "
              f"{contacts:.3f} contacts per body, {len(per[(shape, n)])} runs")
EOF
