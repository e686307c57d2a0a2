#!/usr/bin/env python3
"""The harness's settled bed in LAMMPS (hertzmorph-lmp) against the harness.

`harness bench bed --shape P3 --particles 1000 --seed 2 --steps N --export-lammps bed.data` writes the
settled bed (bodies at rest, their shapes, orientations in the data file's Hertzmorph section) and
bed.data.after: the same bodies and walls (no contact history) stepped N steps by the harness at
1 g, with its kinetic energy and active contacts in the title. LAMMPS reads bed.data
(lammps/tests/bed_harness.lmp: the harness's five walls, material, gravity and timestep), runs N
steps (on the ranks --mpirun gives), and this script compares: the kinetic energy (translation + rotation),
LAMMPS's thermo pe (the pair's and the walls' strain energy) with the harness's Scene::strain_energy, the
body-body and body-wall contact counts, and every body's position, velocity and orientation.

The two codes sum each body's forces in different orders (LAMMPS: pairs in neighbour-list order,
then gravity, then the walls; the harness: in contact order) and LAMMPS computes the mass as
(4/3) pi r^3 rho from the file's density, so the state differs by round-off that grows over the
run; the tolerances (relative 1e-6 on the kinetic and strain energies, 1e-9 of D_e on positions, contact counts
equal) are far above that growth and far below any real difference (one contact lost or doubled,
a wrong wall, a wrong inertia)."""
import argparse
import json
import math
import os
import re
import sys

import common
from common import run


def data_state(path):
    """title, {id: [x y z vx vy vz qw qx qy qz]} of a harness-written data file"""
    lines = open(path).read().splitlines()
    section, rows = None, {}
    for l in lines[1:]:
        w = l.split()
        if not w:
            continue
        if w[0] in ("Atoms", "Velocities", "Hertzmorph"):
            section = w[0]
            continue
        if section is None:
            continue
        i = int(w[0])
        v = [float(x) for x in w[1:]]
        row = rows.setdefault(i, [0.0] * 10)
        if section == "Atoms":
            row[0:3] = v[3:6]
        elif section == "Velocities":
            row[3:6] = v[0:3]
        else:
            row[6:10] = v[2:6]
    return lines[0], rows


def dump_state(path):
    lines = open(path).read().splitlines()
    start = max(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS")) + 1
    return {int(l.split()[0]): [float(x) for x in l.split()[1:]] for l in lines[start:]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lmp", required=True)
    ap.add_argument("--harness", required=True)
    ap.add_argument("--deck", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--cache", required=True, help="the harness's bed cache (the first run builds the bed)")
    ap.add_argument("--mpirun", default="", help="launcher, ';'-separated (e.g. mpirun;-np;2)")
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--particles", type=int, default=1000)
    ap.add_argument("--shape", default="P3")
    ap.add_argument("--box", type=float, default=0.1, help="the bed's floor side, m")
    ap.add_argument("--seed", type=int, default=2, help="the bed's seed")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    data = os.path.join(a.out, "bed.data")
    h = json.loads(run([a.harness, "bench", "bed", "--shape", a.shape, "--particles", str(a.particles), "--steps",
                        str(a.steps), "--box", repr(a.box), "--seed", str(a.seed),
                        "--repeat", "1", "--json", "--cache", a.cache, "--export-lammps", data], a.out))
    title, harness_state = data_state(data + ".after")
    m = re.search(r"after (\d+) steps .*kinetic_energy (\S+) J strain_energy (\S+) J body_contacts (\d+) "
                  r"wall_contacts (\d+)$", title)
    if not m or int(m.group(1)) != a.steps:
        sys.exit(f"bed.data.after: unexpected title {title!r}")
    harness_ke, harness_strain = float(m.group(2)), float(m.group(3))
    harness_body, harness_wall = int(m.group(4)), int(m.group(5))
    mat = h["material"]
    variables = {
        "data": data, "convention": h["convention"], "E": repr(mat["young_modulus"]),
        "nu": repr(mat["poisson_ratio"]), "mu": repr(mat["friction"]), "bn": repr(mat["normal_damping_ratio"]),
        "bs": repr(mat["shear_damping_ratio"]), "skin": repr(0.1 * h["equivalent_diameter"]),
        "width": repr(h["box_width"]), "dt": repr(h["timestep"]), "steps": str(a.steps),
        "thermo": str(max(1, a.steps // 10)), "out": "lammps_state.txt",
    }
    cmd = [x for x in a.mpirun.split(";") if x] + [a.lmp, "-in", a.deck, "-log", "log.lammps", "-screen", "none"]
    for k, v in variables.items():
        cmd += ["-var", k, v]
    run(cmd, a.out)
    log = open(os.path.join(a.out, "log.lammps")).read()
    s = re.search(r"^HM_STATE (\S+) (\S+) (\S+) (\S+) (\S+)$", log, re.M)
    if not s:
        sys.exit("no HM_STATE line in the LAMMPS log")
    lmp_ke = float(s.group(1)) + float(s.group(2))
    lmp_body, lmp_wall = int(float(s.group(3))), int(float(s.group(4)))
    lmp_pe = float(s.group(5))  # thermo pe: the pair's strain energy and the walls' (fix_modify energy yes)
    lmp_state = dump_state(os.path.join(a.out, "lammps_state.txt"))
    if set(lmp_state) != set(harness_state) or len(lmp_state) != a.particles:
        sys.exit(f"the runs have different bodies ({len(lmp_state)} in LAMMPS, {len(harness_state)} in the harness)")
    size = h["equivalent_diameter"]
    worst_x = max(abs(p - q) for i in lmp_state for p, q in zip(lmp_state[i][0:3], harness_state[i][0:3])) / size
    worst_v = max(abs(p - q) for i in lmp_state for p, q in zip(lmp_state[i][3:6], harness_state[i][3:6]))
    # q and -q are one orientation
    worst_q = max(min(max(abs(p - q) for p, q in zip(lmp_state[i][6:10], harness_state[i][6:10])),
                      max(abs(p + q) for p, q in zip(lmp_state[i][6:10], harness_state[i][6:10]))) for i in lmp_state)
    speed = max(math.sqrt(sum(x * x for x in harness_state[i][3:6])) for i in harness_state)
    rel_ke = abs(lmp_ke - harness_ke) / harness_ke
    rel_pe = abs(lmp_pe - harness_strain) / harness_strain
    ok = True
    print(f"{a.particles} {a.shape}, {a.steps} steps of {h['timestep']:g} s; largest speed at the end {speed:.3e} m/s")
    for label, value, tol in (("kinetic energy (rel)", rel_ke, 1e-6), ("pe / strain energy", rel_pe, 1e-6),
                              ("position / D_e", worst_x, 1e-9),
                              ("velocity m/s", worst_v, 1e-6 * max(speed, 1e-3)), ("quaternion", worst_q, 1e-9)):
        good = value <= tol
        ok &= good
        print(f"{label:22s} difference {value:.3e} (tolerance {tol:.1e}) {'ok' if good else 'FAIL'}")
    print(f"kinetic energy         lammps {lmp_ke:.15e} harness {harness_ke:.15e} J")
    print(f"pe and strain energy   lammps {lmp_pe:.15e} harness {harness_strain:.15e} J")
    ok &= harness_strain > 0.0  # a loaded bed stores energy
    for label, p, q in (("body-body contacts", lmp_body, harness_body), ("body-wall contacts", lmp_wall, harness_wall)):
        good = p == q
        ok &= good
        print(f"{label:22s} lammps {p} harness {q} {'ok' if good else 'FAIL'}")
    ok &= harness_body > a.particles  # a packed bed: more contacts than bodies
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
