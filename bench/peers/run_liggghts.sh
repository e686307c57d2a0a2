#!/usr/bin/env bash
# The P3 bed side by side with the superquadric peer (LIGGGHTS-PUBLIC 3.8), same machine, one thread.
#
#   bench/peers/run_liggghts.sh --lmp PATH [options]
#
# Options (each also settable by the environment variable in brackets):
#   --lmp PATH       the LIGGGHTS binary (lmp_auto, superquadrics on)   [LMP]      required
#   --harness PATH   the harness binary          [HARNESS]  default: REPO/build/bin/harness
#   --peers DIR      the peer decks and run.sh   [PEERS]    default: REPO/../shared/peers
#   --steps N        timed steps per run                    default: 5000
#   --reps N         runs of each code, alternating         default: 3
#   --out DIR        output directory                       default: /tmp/hertzmorph-liggghts
#   -h, --help
#
# The scenes are not one bed exported to both codes (LIGGGHTS cannot read the harness's bed): the
# harness runs `bench bed --shape P3 --particles 1000` (P3's semi-axes 2.5 x 2.5 x 5 mm, curvature-based
# effective radius, Table 1 material, its own settled bed), LIGGGHTS the peer's scene B1 (1,053 prolate
# spheroids of the same semi-axes, blockiness 2 2, 100 x 100 mm box, 5 walls, Hertz with tangential
# history; its Hertz radius from bounding spheres). Both: dt 1e-6 s, one thread, settled. So the
# comparison is in particle-steps per second, alternating harness, LIGGGHTS, harness, ... and the
# medians' ratio is printed and written to OUT/liggghts.json. Building LIGGGHTS and preparing B1
# (once, cached): ../shared/peers/README.md.
#
# Exit codes: 0 done; 1 a run failed or gave output that could not be read; 2 bad usage or a
# missing tool.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
harness="${HARNESS:-$root/build/bin/harness}"
lmp="${LMP:-}"
peers="${PEERS:-$root/../shared/peers}"
steps=5000
reps=3
out=/tmp/hertzmorph-liggghts

script=run_liggghts.sh
# shellcheck source=common.sh
. "$here/common.sh"

while [ $# -gt 0 ]; do
  case "$1" in
    --lmp) need_value --lmp $#; lmp="$2"; shift 2 ;;
    --harness) need_value --harness $#; harness="$2"; shift 2 ;;
    --peers) need_value --peers $#; peers="$2"; shift 2 ;;
    --steps) need_value --steps $#; steps="$2"; shift 2 ;;
    --reps) need_value --reps $#; reps="$2"; shift 2 ;;
    --out) need_value --out $#; out="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
need_count steps "$steps"
need_count reps "$reps" "3 or more for a meaningful median"
[ -n "$lmp" ] || die "the LIGGGHTS binary is needed: --lmp PATH (or LMP); building it: $peers/README.md"
[ -x "$lmp" ] || die "LIGGGHTS binary not found or not executable: '$lmp'"
[ -x "$harness" ] || die "harness not found or not executable: '$harness' (build it, or set HARNESS / --harness)"
[ -x "$peers/liggghts/run.sh" ] || die "the peer's run.sh not found: '$peers/liggghts/run.sh' (set PEERS / --peers)"
command -v python3 >/dev/null 2>&1 || die "python3 not found; it reads the JSON and writes liggghts.json"

export OMP_NUM_THREADS=1
mkdir -p "$out/logs"
echo "superquadric peer: harness P3 bed (1,000) against LIGGGHTS B1 (1,053 spheroids), $steps steps, $reps runs each (alternating), one thread"
echo "  harness:  $harness"
echo "  liggghts: $lmp"
echo "preparing both beds (cached after the first time; LIGGGHTS's B1 takes about ten minutes) ..."
"$harness" bench bed --shape P3 --particles 1000 --steps 1 --threads 1 > "$out/logs/harness-prepare.log" 2>&1 ||
  { tail -n 5 "$out/logs/harness-prepare.log" >&2; fail "harness bench bed failed while preparing (log: $out/logs/harness-prepare.log)"; }
LMP="$lmp" SCENES=B1 PREP_ONLY=1 "$peers/liggghts/run.sh" > "$out/logs/liggghts-prepare.log" 2>&1 ||
  { tail -n 5 "$out/logs/liggghts-prepare.log" >&2; fail "LIGGGHTS B1 preparation failed (log: $out/logs/liggghts-prepare.log)"; }

for r in $(seq 1 "$reps"); do
  hjson="$out/logs/harness-$r.json"
  "$harness" bench bed --shape P3 --particles 1000 --steps "$steps" --threads 1 --json > "$hjson" 2> "$out/logs/harness-$r.err" ||
    { cat "$out/logs/harness-$r.err" >&2; fail "harness run $r failed (log: $out/logs/harness-$r.err)"; }
  hrate="$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["particle_steps_per_second"])' "$hjson")" ||
    fail "cannot read particle_steps_per_second from $hjson"
  echo "  run $r  harness   $hrate particle-steps/s"
  llog="$out/logs/liggghts-$r.txt"
  LMP="$lmp" SCENES=B1 REPEAT=1 "$peers/liggghts/run.sh" "$steps" > "$llog" 2>&1 ||
    { tail -n 5 "$llog" >&2; fail "LIGGGHTS run $r failed (log: $llog)"; }
  lrate="$(awk '$1 == "B1" { print $5 }' "$llog" | tail -n 1)"
  [ -n "$lrate" ] || fail "no 'B1 atoms steps loop_s rate' line in $llog"
  echo "  run $r  liggghts  $lrate particle-steps/s"
done

python3 - "$out" "$reps" "$steps" "$harness" "$lmp" <<'PY'
import json, os, platform, statistics, sys
out, reps, steps, harness, lmp = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4], sys.argv[5]
h = [json.load(open(os.path.join(out, "logs", f"harness-{r}.json"))) for r in range(1, reps + 1)]
lig = []
for r in range(1, reps + 1):
    rows = [l.split() for l in open(os.path.join(out, "logs", f"liggghts-{r}.txt")) if l.startswith("B1 ")]
    lig.append({"atoms": int(rows[-1][1]), "steps": int(rows[-1][2]), "loop_seconds": float(rows[-1][3]),
                "particle_steps_per_second": float(rows[-1][4])})
h_rate = statistics.median(j["particle_steps_per_second"] for j in h)
l_rate = statistics.median(j["particle_steps_per_second"] for j in lig)
ratio = h_rate / l_rate
ratios = [a["particle_steps_per_second"] / b["particle_steps_per_second"] for a, b in zip(h, lig)]
print(f"medians: harness {h_rate:.4g}, LIGGGHTS {l_rate:.4g} particle-steps/s; "
      f"ratio {ratio:.3f} (per round {min(ratios):.3f} to {max(ratios):.3f})")
record = {
    "benchmark": "P3 bed against the superquadric peer (LIGGGHTS B1), one thread, alternating",
    "steps": steps, "timestep": 1e-6, "reps": reps, "harness": harness, "liggghts": lmp,
    "harness_version": h[0].get("version"), "harness_revision": h[0].get("revision"), "machine": platform.node(), "cpus": os.cpu_count(),
    "harness_particle_steps_per_second": [j["particle_steps_per_second"] for j in h],
    "liggghts_runs": lig,
    "median_harness_particle_steps_per_second": h_rate,
    "median_liggghts_particle_steps_per_second": l_rate,
    "ratio_of_medians": ratio, "ratio_per_round": ratios,
}
tmp = os.path.join(out, "liggghts.json.tmp")
with open(tmp, "w") as f:
    json.dump(record, f, indent=2)
os.replace(tmp, os.path.join(out, "liggghts.json"))
print(f"written: {os.path.join(out, 'liggghts.json')}")
PY
