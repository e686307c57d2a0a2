#!/usr/bin/env bash
# The LAMMPS front end (hertzmorph-lmp) against stock LAMMPS on the same settled sphere bed, same
# machine, one MPI rank and one thread each, alternating.
#
#   bench/peers/run_front_end.sh [options]
#
# Options (each also settable by the environment variable in brackets):
#   --harness PATH   the harness binary (builds the bed)   [HARNESS]   default: REPO/build/bin/harness
#   --front PATH     the front end                          [FRONT]     default: REPO/build/bin/hertzmorph-lmp
#   --lmp PATH       stock LAMMPS                           [LMP]       default: lmp (on PATH)
#   --particles N    spheres in the bed                                 default: 4000
#   --steps N        timed steps per run                                default: 10000
#   --out DIR        output directory                                   default: /tmp/hertzmorph-front-end
#   --reps N         runs of each code, alternating         [REPS]      default: 3
#   -h, --help
#
# The bed is the harness's settled bed of P1 spheres (`harness bench bed --shape P1 --particles N
# --convention hertz --export-lammps FILE`, built once and cached in OUT/cache). Stock LAMMPS runs
# bed.lmp (pair granular hertz/material, tangential mindlin, wall/gran, nve/sphere: the law checked
# against the harness's by run_peer.sh's probe); the front end runs bed_hertzmorph.lmp (pair_style
# hertzmorph convention hertz, fix hertzmorph/wall and hertzmorph/nve: the same scene and law).
# Prints each run's loop time and its Pair and Modify (fixes) times, the medians, and the ratio
# stock / front end of the loop times (above 1: the front end is faster); writes OUT/front_end.json.
#
# Exit codes: 0 done; 1 a run failed or gave output that could not be read; 2 bad usage or a
# missing tool.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"

harness="${HARNESS:-$root/build/bin/harness}"
front="${FRONT:-$root/build/bin/hertzmorph-lmp}"
lmp="${LMP:-lmp}"
particles=4000
steps=10000
out=/tmp/hertzmorph-front-end
reps="${REPS:-3}"

script=run_front_end.sh
# shellcheck source=common.sh
. "$here/common.sh"

while [ $# -gt 0 ]; do
  case "$1" in
    --harness) need_value --harness $#; harness="$2"; shift 2 ;;
    --front) need_value --front $#; front="$2"; shift 2 ;;
    --lmp) need_value --lmp $#; lmp="$2"; shift 2 ;;
    --particles) need_value --particles $#; particles="$2"; shift 2 ;;
    --steps) need_value --steps $#; steps="$2"; shift 2 ;;
    --out) need_value --out $#; out="$2"; shift 2 ;;
    --reps) need_value --reps $#; reps="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
need_count particles "$particles"
need_count steps "$steps"
need_count reps "$reps" "3 or more for a meaningful median"
command -v python3 >/dev/null 2>&1 || die "python3 not found; it reads the logs and writes front_end.json"
command -v "$lmp" >/dev/null 2>&1 || die "stock LAMMPS not found: '$lmp' (apt-get install lammps, or set LMP / --lmp)"
lmp="$(command -v "$lmp")"
[ -x "$harness" ] || die "harness not found or not executable: '$harness' (build it, or set HARNESS / --harness)"
[ -x "$front" ] || die "hertzmorph-lmp not found or not executable: '$front' (build it, or set FRONT / --front)"

export OMP_NUM_THREADS=1
mkdir -p "$out/cache" "$out/logs"
data="$out/bed.data"
echo "front-end benchmark: $particles P1 spheres, $steps steps of 1e-6 s, $reps runs each (alternating), one rank"
echo "  stock:     $lmp"
echo "  front end: $front"
echo "preparing the bed (built once, then cached in $out/cache) ..."
"$harness" bench bed --shape P1 --particles "$particles" --steps 1 --threads 1 --json --convention hertz \
  --cache "$out/cache" --export-lammps "$data" > "$out/logs/harness-prepare.json" 2> "$out/logs/harness-prepare.err" \
  || { cat "$out/logs/harness-prepare.err" >&2; fail "harness bench bed failed (log: $out/logs/harness-prepare.err)"; }
read -r E nu mu bn bs diameter < <(python3 -c '
import json, sys
j = json.load(open(sys.argv[1])); m = j["material"]
print(m["young_modulus"], m["poisson_ratio"], m["friction"], m["normal_damping_ratio"], m["shear_damping_ratio"],
      j["equivalent_diameter"])' "$out/logs/harness-prepare.json") || fail "cannot read the material from the harness's JSON"

for r in $(seq 1 "$reps"); do
  "$lmp" -nocite -screen none -log "$out/logs/stock-$r.log" -in "$here/bed.lmp" -var here "$here" -var data "$data" \
    -var steps "$steps" -var thermo "$steps" > "$out/logs/stock-$r.out" 2>&1 \
    || { tail -n 20 "$out/logs/stock-$r.log" >&2; fail "stock LAMMPS run $r failed (log: $out/logs/stock-$r.log)"; }
  "$front" -nocite -screen none -log "$out/logs/front-$r.log" -in "$here/bed_hertzmorph.lmp" -var data "$data" \
    -var E "$E" -var nu "$nu" -var mu "$mu" -var bn "$bn" -var bs "$bs" -var diameter "$diameter" \
    -var steps "$steps" -var thermo "$steps" > "$out/logs/front-$r.out" 2>&1 \
    || { tail -n 20 "$out/logs/front-$r.log" >&2; fail "front-end run $r failed (log: $out/logs/front-$r.log)"; }
  echo "  round $r done"
done

python3 - "$out" "$reps" "$particles" "$steps" "$lmp" "$front" "$root" <<'PY'
import json, os, re, statistics, subprocess, sys
out, reps, particles, steps, lmp, front, root = sys.argv[1:]
reps, particles, steps = int(reps), int(particles), int(steps)
loop_re = re.compile(r"^Loop time of ([0-9.eE+-]+) on 1 procs for (\d+) steps with (\d+) atoms")
section_re = re.compile(r"^(Pair|Neigh|Comm|Output|Modify|Other)\s*\|\s*([0-9.eE+-]+)")
end_re = re.compile(r"^PEER_END atoms (\d+) pair_contacts (\S+) wall_contacts (\S+)")
def read(path):
    loop, sections, end = None, {}, None
    for line in open(path):
        m = loop_re.match(line)
        if m and loop is None:
            if int(m.group(2)) != steps or int(m.group(3)) != particles:
                sys.exit(f"run_front_end.sh: {path}: '{line.strip()}' is not {steps} steps with {particles} atoms")
            loop = float(m.group(1))
        m = section_re.match(line)
        if m and loop is not None and m.group(1) not in sections:
            sections[m.group(1)] = float(m.group(2))
        m = end_re.match(line)
        if m:
            end = {"atoms": int(m.group(1)), "pair_contacts": float(m.group(2)), "wall_contacts": float(m.group(3))}
    if loop is None or end is None or end["atoms"] != particles:
        sys.exit(f"run_front_end.sh: {path}: no loop time, no PEER_END line, or atoms lost")
    return {"loop_seconds": loop, "sections_seconds": sections, "end": end}
runs = {k: [read(os.path.join(out, "logs", f"{k}-{r}.log")) for r in range(1, reps + 1)] for k in ("stock", "front")}
med = {k: statistics.median(x["loop_seconds"] for x in v) for k, v in runs.items()}
sec = {k: {s: statistics.median(x["sections_seconds"].get(s, 0.0) for x in v) for s in ("Pair", "Neigh", "Modify", "Other")}
       for k, v in runs.items()}
ratio = med["stock"] / med["front"]
for k, label in (("stock", "stock lmp"), ("front", "hertzmorph-lmp")):
    loops = ", ".join(f"{x['loop_seconds']:.2f}" for x in runs[k])
    print(f"{label:15s} loop {loops} s (median {med[k]:.2f} s, "
          f"{particles * steps / med[k] / 1e6:.3f} M particle-steps/s); Pair {sec[k]['Pair']:.2f} s, Neigh "
          f"{sec[k]['Neigh']:.2f} s, Modify {sec[k]['Modify']:.2f} s; contacts at the end {runs[k][-1]['end']['pair_contacts']:.0f} "
          f"pair, {runs[k][-1]['end']['wall_contacts']:.0f} wall")
print(f"ratio stock / front end (loop time medians): {ratio:.3f} (Pair {sec['stock']['Pair'] / max(sec['front']['Pair'], 1e-12):.3f}, "
      f"Modify {sec['stock']['Modify'] / max(sec['front']['Modify'], 1e-12):.3f})")
commit = subprocess.run(["git", "-C", root, "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
json.dump({"particles": particles, "steps": steps, "reps": reps, "stock": lmp, "front_end": front, "commit": commit,
           "median_loop_seconds": med, "median_section_seconds": sec, "ratio_stock_over_front_end": ratio, "runs": runs},
          open(os.path.join(out, "front_end.json"), "w"), indent=1)
print(f"wrote {os.path.join(out, 'front_end.json')}")
PY
