#!/usr/bin/env bash
# The settled-bed benchmark side by side with a peer code (LAMMPS), same scene, same machine.
#
#   bench/peers/run_peer.sh [options] [PARTICLES [STEPS [OUT]]]
#
# Options (each also settable by the environment variable in brackets):
#   --harness PATH   the harness binary           [HARNESS]   default: REPO/build/bin/harness
#   --lmp PATH       the LAMMPS binary            [LMP]       default: lmp (on PATH)
#   --particles N    spheres in the bed                       default: 2000
#   --steps N        timed steps per run                      default: 20000
#   --out DIR        output directory                         default: /tmp/hertzmorph-peer
#   --reps N         runs of each code, alternating [REPS]    default: 3
#   --thermo N       LAMMPS thermo interval                   default: 5000
#   -h, --help
#
# It builds (or takes from OUT/cache) the harness's settled bed of P1 spheres, exports it as a
# LAMMPS data file, checks material.lmp against the harness's contact law (probe.lmp), then runs
# harness, LAMMPS, harness, LAMMPS, ... (REPS times each, one thread,
# one MPI rank), takes the medians and writes OUT/peer.json. See bench/peers/README.md.
#
# Exit codes: 0 done; 1 a run failed or gave output that could not be read; 2 bad usage or a
# missing tool (lmp, python3, the harness).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"

harness="${HARNESS:-$root/build/bin/harness}"
lmp="${LMP:-lmp}"
particles=2000
steps=20000
out=/tmp/hertzmorph-peer
reps="${REPS:-3}"
thermo=5000
shape=P1
convention=hertz   # the classical Hertz-Mindlin that LAMMPS's hertz/material + mindlin implement
deck="$here/bed.lmp"

script=run_peer.sh
# shellcheck source=common.sh
. "$here/common.sh"

positional=()
while [ $# -gt 0 ]; do
  case "$1" in
    --harness) need_value --harness $#; harness="$2"; shift 2 ;;
    --lmp) need_value --lmp $#; lmp="$2"; shift 2 ;;
    --particles) need_value --particles $#; particles="$2"; shift 2 ;;
    --steps) need_value --steps $#; steps="$2"; shift 2 ;;
    --out) need_value --out $#; out="$2"; shift 2 ;;
    --reps) need_value --reps $#; reps="$2"; shift 2 ;;
    --thermo) need_value --thermo $#; thermo="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    --) shift; positional+=("$@"); break ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) positional+=("$1"); shift ;;
  esac
done
[ ${#positional[@]} -le 3 ] || die "at most three positional arguments: PARTICLES STEPS OUT"
[ ${#positional[@]} -ge 1 ] && particles="${positional[0]}"
[ ${#positional[@]} -ge 2 ] && steps="${positional[1]}"
[ ${#positional[@]} -ge 3 ] && out="${positional[2]}"

need_count particles "$particles"
need_count steps "$steps"
need_count reps "$reps" "3 or more for a meaningful median"
need_count thermo "$thermo"

# The default is taken from the repository root; a path given by --harness / $HARNESS from the
# current directory.

command -v python3 >/dev/null 2>&1 || die "python3 not found; it reads the JSON and logs and writes peer.json"
if ! command -v "$lmp" >/dev/null 2>&1; then
  echo "run_peer.sh: LAMMPS not found: '$lmp' is not an executable on PATH." >&2
  echo "  Install it (Debian/Ubuntu: apt-get install lammps) or point LMP / --lmp at an lmp binary." >&2
  exit 2
fi
lmp="$(command -v "$lmp")"
lmp_help="$("$lmp" -h 2>/dev/null || true)"
grep -qw granular <<<"$lmp_help" || die "'$lmp' has no pair style granular (the GRANULAR package is needed)"
[ -x "$harness" ] || die "harness not found or not executable: '$harness' (build it: scripts/setup.sh, or set HARNESS / --harness)"
[ -f "$deck" ] || die "LAMMPS deck missing: $deck"
[ "$reps" -ge 3 ] || echo "run_peer.sh: note: reps = $reps; the brief's medians want 3 or more" >&2

export OMP_NUM_THREADS=1
mkdir -p "$out/cache" "$out/logs"
data="$out/bed.data"
load_start="$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo unknown)"

echo "peer benchmark: $particles $shape spheres, $steps steps of 1e-6 s, $reps runs each (alternating), one thread"
echo "  harness: $harness"
echo "  lammps:  $lmp"
echo "  output:  $out"

# (a) the settled bed (built once, then cached by its parameters) and its LAMMPS data file. One
# step only: the timed runs follow.
echo "preparing the bed (the first build of a 2000-sphere bed takes a few minutes) ..."
if ! "$harness" bench bed --shape "$shape" --particles "$particles" --steps 1 --threads 1 --json \
      --convention "$convention" --cache "$out/cache" --export-lammps "$data" \
      > "$out/logs/harness-prepare.json" 2> "$out/logs/harness-prepare.err"; then
  cat "$out/logs/harness-prepare.err" >&2
  fail "harness bench bed failed while preparing the bed (log: $out/logs/harness-prepare.err)"
fi
[ -s "$data" ] || fail "the harness wrote no LAMMPS data file at $data"

# The contact law: material.lmp's coefficients on two probes against the harness's law for the
# harness's material (stops here if this LAMMPS mixes differently, e.g. another version).
read -r diameter density < <(python3 -c '
import json, sys
j = json.load(open(sys.argv[1]))
print(j["equivalent_diameter"], j["material"]["density"])' "$out/logs/harness-prepare.json") \
  || fail "cannot read the diameter and density from $out/logs/harness-prepare.json"
if ! "$lmp" -nocite -screen none -log "$out/logs/lammps-probe.log" -in "$here/probe.lmp" -var here "$here" \
      -var diameter "$diameter" -var density "$density" > "$out/logs/lammps-probe.out" 2>&1; then
  tail -n 20 "$out/logs/lammps-probe.log" >&2 || true
  fail "the LAMMPS probe failed (log: $out/logs/lammps-probe.log)"
fi
python3 - "$out/logs/lammps-probe.log" "$out/logs/harness-prepare.json" <<'PY' || exit 1
import json, math, re, sys
log, hjson = sys.argv[1:]
line = next((l for l in open(log) if l.startswith("PEER_PROBE ")), None)
if line is None:
    sys.exit(f"run_peer.sh: no PEER_PROBE line in {log}")
got = dict(zip(line.split()[1::2], map(float, line.split()[2::2])))
h = json.load(open(hjson))
m = h["material"]
E, nu, rho, mu = m["young_modulus"], m["poisson_ratio"], m["density"], m["friction"]
bn, bs = m["normal_damping_ratio"], m["shear_damping_ratio"]
D = h["equivalent_diameter"]
R, d, v, dt, n = D / 2, 1e-5, 0.01, 1e-6, 10
mass = rho * math.pi / 6 * D ** 3
Es = E / (2 * (1 - nu * nu))
Gs = E / (2 * (1 + nu)) / (2 * (2 - nu))
want = {}
for key, Rs, ms in (("pair", R / 2, mass / 2), ("wall", R, mass)):
    a = math.sqrt(Rs * d)
    want[key + "_fn"] = 4 / 3 * Es * math.sqrt(Rs) * d ** 1.5 + 2 * bn * math.sqrt(ms * 2 * Es * a) * v
    want[key + "_ft"] = 2 * bs * math.sqrt(ms * 8 * Gs * a) * v + 8 * Gs * a * v * dt * n
    # the probe stays far from the Coulomb limit
    assert want[key + "_ft"] < 0.1 * mu * want[key + "_fn"]
bad = [f"{k}: LAMMPS {got.get(k)} vs harness law {w:.12e}" for k, w in want.items()
       if k not in got or abs(got[k] - w) > 1e-8 * abs(w)]
if bad:
    sys.exit("run_peer.sh: material.lmp does not reproduce the harness's contact law in this LAMMPS "
             "(if its fix wall/gran now mixes moduli correctly, drop the E_wall / kt_wall "
             "corrections in material.lmp; see README.md):\n  " + "\n  ".join(bad))
print("contact law: LAMMPS probes match the harness's law (sphere-sphere and sphere-wall, 1e-8)")
PY

# (b), (c) alternating runs.
for r in $(seq 1 "$reps"); do
  hjson="$out/logs/harness-$r.json"
  if ! "$harness" bench bed --shape "$shape" --particles "$particles" --steps "$steps" --threads 1 --json \
        --convention "$convention" --cache "$out/cache" > "$hjson" 2> "$out/logs/harness-$r.err"; then
    cat "$out/logs/harness-$r.err" >&2
    fail "harness run $r failed (log: $out/logs/harness-$r.err)"
  fi
  hsec="$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["wall_seconds"])' "$hjson")" \
    || fail "cannot read wall_seconds from $hjson"
  echo "  run $r  harness  ${hsec} s"

  llog="$out/logs/lammps-$r.log"
  if ! "$lmp" -nocite -screen none -log "$llog" -in "$deck" \
        -var here "$here" -var data "$data" -var steps "$steps" -var thermo "$thermo" > "$out/logs/lammps-$r.out" 2>&1; then
    tail -n 20 "$llog" >&2 || true
    cat "$out/logs/lammps-$r.out" >&2 || true
    fail "LAMMPS run $r failed (log: $llog)"
  fi
  lsec="$(sed -n "s/^Loop time of \([0-9.eE+-]*\) on 1 procs for $steps steps with $particles atoms.*/\1/p" "$llog" | head -n 1)"
  [ -n "$lsec" ] || fail "no 'Loop time of X on 1 procs for $steps steps with $particles atoms' in $llog (atoms lost?)"
  echo "  run $r  lammps   ${lsec} s"
done

load_end="$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo unknown)"

# (d), (e) medians, table, peer.json.
python3 - "$out" "$reps" "$particles" "$steps" "$shape" "$convention" "$thermo" "$harness" "$lmp" "$deck" \
  "$data" "$load_start" "$load_end" <<'PY'
import json, math, os, platform, re, subprocess, sys, time

out, reps, particles, steps, shape, convention, thermo, harness, lmp, deck, data, load_start, load_end = sys.argv[1:]
reps, particles, steps, thermo = int(reps), int(particles), int(steps), int(thermo)

def median(v):
    s = sorted(v)
    n = len(s)
    return s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])

def fail(msg):
    print("run_peer.sh: " + msg, file=sys.stderr)
    sys.exit(1)

# harness
h_runs = []
for r in range(1, reps + 1):
    with open(os.path.join(out, "logs", f"harness-{r}.json")) as f:
        h_runs.append(json.load(f))
for j in h_runs:
    if j["particles"] != particles or j["steps"] != steps:
        fail(f"harness ran {j['particles']} particles / {j['steps']} steps, expected {particles} / {steps}")
h_sec = [float(j["wall_seconds"]) for j in h_runs]
h_last = h_runs[-1]

# lammps
loop_re = re.compile(r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
end_re = re.compile(r"^PEER_END atoms (\d+) pair_contacts (\d+) wall_contacts (\d+) ke (\S+) vmax (\S+)")
version = None
l_sec, l_end, l_thermo_max = [], [], []
for r in range(1, reps + 1):
    path = os.path.join(out, "logs", f"lammps-{r}.log")
    loop, end, in_thermo, ke_max, v_max = None, None, False, 0.0, 0.0
    with open(path) as f:
        for line in f:
            if version is None and line.startswith("LAMMPS ("):
                version = line.strip()
            m = loop_re.match(line)
            if m and loop is None:
                if int(m.group(3)) != steps or int(m.group(4)) != particles or int(m.group(2)) != 1:
                    fail(f"{path}: '{line.strip()}' is not {steps} steps with {particles} atoms on 1 proc")
                loop = float(m.group(1))
                in_thermo = False
            if line.startswith("Step ") and loop is None:
                in_thermo = True
                continue
            if in_thermo:
                p = line.split()
                if len(p) >= 5 and p[0].isdigit():
                    ke, vmax = float(p[2]), float(p[4])
                    if not (math.isfinite(ke) and math.isfinite(vmax)):
                        fail(f"{path}: non-finite kinetic energy or speed: {line.strip()}")
                    ke_max, v_max = max(ke_max, ke), max(v_max, vmax)
            m = end_re.match(line)
            if m:
                end = {"atoms": int(m.group(1)), "pair_contacts": int(m.group(2)),
                       "wall_contacts": int(m.group(3)), "ke": float(m.group(4)), "vmax": float(m.group(5))}
    if loop is None or end is None:
        fail(f"{path}: no loop time or no PEER_END line")
    if end["atoms"] != particles:
        fail(f"{path}: {end['atoms']} atoms at the end, {particles} at the start (atoms lost)")
    l_sec.append(loop)
    l_end.append(end)
    l_thermo_max.append({"ke_max": ke_max, "vmax_max": v_max})

n_steps = particles * steps
h_med, l_med = median(h_sec), median(l_sec)
h_pps, l_pps = n_steps / h_med, n_steps / l_med
ratio = h_pps / l_pps
le = l_end[-1]
l_cpp = (le["pair_contacts"] + le["wall_contacts"]) / particles

def cpu_model():
    try:
        txt = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
        for line in txt.splitlines():
            if line.startswith("Model name:"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown"

result = {
    "benchmark": "peer-bed",
    "scene": {"shape": shape, "diameter": h_last.get("equivalent_diameter"), "box_width": h_last.get("box_width"),
              "walls": "floor z=0 (+z), x=0, x=box, y=0, y=box; open top", "gravity": [0.0, 0.0, -9.81],
              "timestep": h_last.get("timestep"), "material": h_last.get("material"),
              "bed": h_last.get("bed"), "convention": convention},
    "inputs": {"particles": particles, "steps": steps, "reps": reps, "order": "harness, lammps, alternating",
               "threads": 1, "mpi_ranks": 1, "lammps_thermo_interval": thermo,
               "harness": harness, "lmp": lmp, "deck": deck, "data_file": data,
               "cache": os.path.join(out, "cache"), "OMP_NUM_THREADS": os.environ.get("OMP_NUM_THREADS")},
    "harness": {"version": h_last.get("version"),
                "repetitions_wall_seconds": h_sec,
                "repetitions_particle_steps_per_second": [n_steps / s for s in h_sec],
                "median_wall_seconds": h_med, "particle_steps_per_second": h_pps,
                "contacts": h_last.get("contacts"), "body_contacts": h_last.get("body_contacts"),
                "wall_contacts": h_last.get("wall_contacts"),
                "contacts_per_particle": h_last.get("contacts_per_particle"),
                "neighbour_list_rebuilds": h_last.get("neighbour_list_rebuilds"),
                "max_speed_at_end": h_last.get("max_speed_at_end")},
    "lammps": {"version": version,
               "repetitions_wall_seconds": l_sec,
               "repetitions_particle_steps_per_second": [n_steps / s for s in l_sec],
               "median_wall_seconds": l_med, "particle_steps_per_second": l_pps,
               "pair_contacts": le["pair_contacts"], "wall_contacts": le["wall_contacts"],
               "contacts": le["pair_contacts"] + le["wall_contacts"], "contacts_per_particle": l_cpp,
               "kinetic_energy_at_end": le["ke"], "max_speed_at_end": le["vmax"],
               "per_run_thermo_max": l_thermo_max, "per_run_end": l_end},
    "ratio_harness_over_lammps_particle_steps_per_second": ratio,
    "machine": {"uname_m": platform.machine(), "cpu_model": cpu_model(), "logical_cpus": os.cpu_count(),
                "kernel": platform.release(), "loadavg_start": load_start, "loadavg_end": load_end,
                "date_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())},
}
tmp = os.path.join(out, "peer.json.tmp")  # then renamed: no half-written peer.json
with open(tmp, "w") as f:
    json.dump(result, f, indent=2)
    f.write("\n")
os.replace(tmp, os.path.join(out, "peer.json"))

print()
print(f"{'code':<10} {'particles':>9} {'steps':>7} {'median wall s':>14} {'particle-steps/s':>17} {'contacts/particle':>18}")
print(f"{'harness':<10} {particles:>9} {steps:>7} {h_med:>14.4f} {h_pps:>17.4g} {h_last.get('contacts_per_particle', float('nan')):>18.3f}")
print(f"{'lammps':<10} {particles:>9} {steps:>7} {l_med:>14.4f} {l_pps:>17.4g} {l_cpp:>18.3f}")
print(f"ratio harness/LAMMPS (particle-steps per second): {ratio:.3f}")
print(f"runs (s): harness {' '.join(f'{s:.3f}' for s in h_sec)}; lammps {' '.join(f'{s:.3f}' for s in l_sec)}")
print(f"LAMMPS bed at the end: {le['atoms']} atoms, ke {le['ke']:.3g} J, max speed {le['vmax']:.3g} m/s "
      f"(harness max speed {h_last.get('max_speed_at_end', float('nan')):.3g} m/s)")
print(f"{version}; {platform.machine()}, {cpu_model()}, {os.cpu_count()} CPUs, load {load_start} -> {load_end}")
print(f"wrote {os.path.join(out, 'peer.json')}")
PY
