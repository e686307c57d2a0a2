#!/usr/bin/env bash
# 100,000 P3 ellipsoids: hertzmorph-lmp on 1 and 2 MPI ranks and the harness (one thread), side by
# side on one machine, alternating (LAMMPS np 1, LAMMPS np 2, harness; REPS rounds), medians.
#
#   lammps/bench/run_bench.sh [--lmp PATH] [--bench-engine PATH] [--steps N] [--reps N] [--out DIR]
#
#   --lmp           hertzmorph-lmp             default: REPO/build/bin/hertzmorph-lmp
#   --bench-engine  the harness's bench_engine  default: REPO/build/bin/bench_engine
#   --steps         timed LAMMPS steps per run  default: 200 (after 20 warm-up steps)
#   --harness-time  seconds of harness steps per run (Google Benchmark's min_time)  default: 30
#   --reps          rounds                      default: 3
#   --out           output directory            default: /tmp/hertzmorph-lmp-bench
#   --analyse-only  only read the logs already in --out and print the summary again
#
# LAMMPS: lammps/bench/pack100k.lmp (a dense lattice pack, 2.9 body-body contacts per body); particle-steps
# per second = atoms x steps / the timed run's "Loop time". The harness: `bench_engine
# --benchmark_filter=pack_steps/ellipsoids_p3/100000`, the same construction (lattice squeezed
# 2e-3, jitter 0.05 rad and 1e-4 of the spacing, six walls, Table 1, the same timestep) from the
# harness's own generator on a 47^3 lattice cut at 100,000; its ns_per_particle_step counter.
# Writes DIR/bench.json and prints the medians, the ratios and the parallel efficiency.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
lmp="$root/build/bin/hertzmorph-lmp"
engine="$root/build/bin/bench_engine"
steps=200
harness_time=30
reps=3
out=/tmp/hertzmorph-lmp-bench
analyse_only=0
while [ $# -gt 0 ]; do
  case "$1" in
    --lmp) lmp="$2"; shift 2 ;;
    --bench-engine) engine="$2"; shift 2 ;;
    --steps) steps="$2"; shift 2 ;;
    --harness-time) harness_time="$2"; shift 2 ;;
    --reps) reps="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --analyse-only) analyse_only=1; shift ;;
    -h|--help) sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | grep -v '^set -euo' | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "run_bench.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[ -x "$lmp" ] || { echo "run_bench.sh: no hertzmorph-lmp at $lmp (--lmp)" >&2; exit 2; }
[ -x "$engine" ] || { echo "run_bench.sh: no bench_engine at $engine (--bench-engine)" >&2; exit 2; }
mpirun="mpirun --allow-run-as-root --oversubscribe"
export OMP_NUM_THREADS=1
mkdir -p "$out"
if [ "$analyse_only" = 0 ]; then
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //') ($(nproc --all) cores), load at start $(cut -d' ' -f1-3 /proc/loadavg)"
for r in $(seq 1 "$reps"); do
  for np in 1 2; do
    echo "round $r: LAMMPS np $np, $steps steps ..."
    (cd "$out" && $mpirun -np "$np" "$lmp" -in "$here/pack100k.lmp" -var steps "$steps" -log "lammps.np$np.$r.log" \
       -screen none > /dev/null)
  done
  echo "round $r: harness (bench_engine), ${harness_time} s of steps ..."
  "$engine" --benchmark_filter='pack_steps/ellipsoids_p3/100000$' --benchmark_min_time="$harness_time" \
    --benchmark_format=json > "$out/harness.$r.json"
done
echo "load at the end $(cut -d' ' -f1-3 /proc/loadavg)"
fi
python3 - "$out" "$reps" "$steps" <<'PY'
import json, re, statistics, sys
out, reps, steps = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
rates = {1: [], 2: []}
contacts = {}
for r in range(1, reps + 1):
    for np in (1, 2):
        log = open(f"{out}/lammps.np{np}.{r}.log").read()
        loops = re.findall(r"^Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", log, re.M)
        seconds, procs, n, atoms = loops[-1]
        assert int(procs) == np and int(n) == steps
        rates[np].append(int(atoms) * steps / float(seconds))
        m = re.search(r"^HM_BENCH atoms (\d+) steps \d+ contacts (\S+) walls (\S+)", log, re.M)
        contacts[np] = (int(m.group(1)), float(m.group(2)), float(m.group(3)))
harness, harness_contacts, harness_iterations = [], None, []
for r in range(1, reps + 1):
    b = [x for x in json.load(open(f"{out}/harness.{r}.json"))["benchmarks"] if x.get("run_type") == "iteration"][0]
    # the counter is a rate inverted (kIsRate | kInvert): Google Benchmark reports seconds per particle-step
    harness.append(1.0 / b["ns_per_particle_step"])
    harness_contacts = b["contacts_per_body"]
    harness_iterations.append(b["iterations"])
med = {k: statistics.median(v) for k, v in rates.items()}
mh = statistics.median(harness)
result = {
    "lammps_np1_particle_steps_per_second": rates[1], "lammps_np2_particle_steps_per_second": rates[2],
    "harness_particle_steps_per_second": harness, "harness_steps_per_run": harness_iterations,
    "lammps_steps_per_run": steps, "median": {"lammps_np1": med[1], "lammps_np2": med[2], "harness": mh},
    "speedup_np2_over_np1": med[2] / med[1], "parallel_efficiency_np2": med[2] / med[1] / 2,
    "lammps_np1_over_harness": med[1] / mh, "lammps_np2_over_harness": med[2] / mh,
    "lammps_atoms_contacts_wall_contacts_at_end": contacts, "harness_contacts_per_body": harness_contacts,
}
json.dump(result, open(f"{out}/bench.json", "w"), indent=2)
f = lambda v: ", ".join(f"{x / 1e3:.1f}k" for x in v)
print(f"LAMMPS np 1: {f(rates[1])} particle-steps/s, median {med[1] / 1e3:.1f}k")
print(f"LAMMPS np 2: {f(rates[2])} particle-steps/s, median {med[2] / 1e3:.1f}k")
print(f"harness (1 thread): {f(harness)} particle-steps/s, median {mh / 1e3:.1f}k ({harness_iterations} steps)")
print(f"np 2 / np 1 = {med[2] / med[1]:.3f} (parallel efficiency {med[2] / med[1] / 2:.2f}); "
      f"LAMMPS np 1 / harness = {med[1] / mh:.3f}, np 2 / harness = {med[2] / mh:.3f}")
n, c, w = contacts[1]
print(f"LAMMPS: {n} bodies, {c:.0f} body-body contacts ({c / n:.2f} per body) and {w:.0f} wall contacts at the end; "
      f"harness: {harness_contacts:.2f} contacts per body")
PY
