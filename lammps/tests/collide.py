#!/usr/bin/env python3
"""The harness's `collide` impact in LAMMPS (hertzmorph-lmp) against the harness (relative 1e-10).

For each case runs `harness collide --a A --b B --velocity V --angle DEG --json`, then the same
impact in LAMMPS (lammps/tests/collide.lmp) with the harness's shapes, material, timestep and step
count, and the harness's set-up (collide.cpp): B at rest at the origin (or the wall z = 0), A above
it with its lowest point a gap of 1e-3 x its shortest semi-axis above B's highest, moving at
V (sin a, 0, -cos a). Derives from LAMMPS's output what the harness reports and compares:
  max_normal_force        the largest over the steps of the normal force (the contact force along
                          that step's contact normal; for the wall -f_floor[3])
  restitution_normal      -(v_A - v_B).n after / before, n the normal at first contact (B to A)
  restitution_tangential  (v_A - v_B).t after / |tangential part before|
  rebound spin of A       omega_y (the impact is in the x-z plane)"""
import argparse
import json
import math
import os
import re
import sys

import common
from common import run

# (a, b, speed m/s, angle degrees): two ellipsoids tip on tip at 30 degrees (friction, rotation), and
# the same ellipsoid onto the wall at 30 degrees.
CASES = [("P3", "P3", 1.0, 30.0), ("P3", "wall", 1.0, 30.0)]
TOLERANCE = 1e-10


def dot(u, v):
    return sum(x * y for x, y in zip(u, v))


def local_blocks(path):
    """dump local: {timestep: [rows]}"""
    blocks, step, lines = {}, None, open(path).read().splitlines()
    k = 0
    while k < len(lines):
        if lines[k] == "ITEM: TIMESTEP":
            step = int(lines[k + 1])
            count = int(lines[k + 3])
            header = next(i for i in range(k, len(lines)) if lines[i].startswith("ITEM: ENTRIES"))
            blocks[step] = [[float(x) for x in l.split()] for l in lines[header + 1:header + 1 + count]]
            k = header + 1 + count
        else:
            k += 1
    return blocks


def thermo(log):
    """Rows of the thermo block of the (single) run: {step: [values]}"""
    lines = log.splitlines()
    start = next(i for i, l in enumerate(lines) if l.split()[:1] == ["Step"])
    rows = {}
    for l in lines[start + 1:]:
        if l.startswith("Loop time"):
            break
        v = l.split()
        rows[int(v[0])] = [float(x) for x in v[1:]]
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lmp", required=True)
    ap.add_argument("--harness", required=True)
    ap.add_argument("--deck", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--mpirun", default="", help="launcher, ';'-separated (e.g. mpirun;-np;2)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    launcher = common.launcher(a.mpirun)
    worst = 0.0
    ok = True
    for body_a, body_b, speed, angle in CASES:
        name = f"{body_a}-{body_b}-{angle:g}"
        h = json.loads(run([a.harness, "collide", "--a", body_a, "--b", body_b, "--velocity", repr(speed),
                            "--angle", repr(angle), "--json"], a.out))
        wall = body_b == "wall"
        sa = h["a"]
        axes_a = sa["semi_axes"]
        m = h["material"]
        # collide.cpp: unturned bodies, so the half widths along z are the c semi-axes.
        gap = 1e-3 * min(axes_a)
        top_of_b = 0.0 if wall else math.sqrt(h["b"]["semi_axes"][2] ** 2)
        za = top_of_b + math.sqrt(axes_a[2] ** 2) + gap
        if not wall and (h["b"]["aspect_ratio"], h["b"]["sphericity"], h["b"]["equivalent_diameter"]) != \
                (sa["aspect_ratio"], sa["sphericity"], sa["equivalent_diameter"]):
            sys.exit("the deck gives both bodies one shape (atom type 1)")
        rad = angle * math.pi / 180.0
        v_before = [speed * math.sin(rad), 0.0, -speed * math.cos(rad)]
        variables = {
            "wall": "1" if wall else "0", "za": repr(za), "de": repr(sa["equivalent_diameter"]),
            "rho": repr(m["density"]), "omega": repr(sa["aspect_ratio"]), "sphericity": repr(sa["sphericity"]),
            "vx": repr(v_before[0]), "vz": repr(v_before[2]), "convention": h["convention"],
            "E": repr(m["young_modulus"]), "nu": repr(m["poisson_ratio"]), "mu": repr(m["friction"]),
            "bn": repr(m["normal_damping_ratio"]), "bs": repr(m["shear_damping_ratio"]), "dt": repr(h["dt"]),
            "steps": str(h["steps"]), "out": name,
        }
        cmd = launcher + [a.lmp, "-in", a.deck, "-log", f"log.{name}", "-screen", "none"]
        for k, v in variables.items():
            cmd += ["-var", k, v]
        run(cmd, a.out)
        log = open(os.path.join(a.out, f"log.{name}")).read()
        final = re.search(r"^HM_FINAL" + r" (\S+)" * 7 + "$", log, re.M)
        if not final:
            sys.exit(f"{name}: no HM_FINAL line in the LAMMPS log")
        f = [float(x) for x in final.groups()]
        va, vb, spin = f[0:3], ([0.0] * 3 if wall else f[3:6]), f[6]
        if wall:
            forces = {step: -row[1] for step, row in thermo(log).items() if row[0] > 0 or row[1] != 0.0}
            normal = [0.0, 0.0, 1.0]
        else:
            blocks = local_blocks(os.path.join(a.out, name + ".contacts"))
            # columns: tag1 tag2 normal(3) force on end 2 (3) overlap
            forces = {step: sum(dot(r[2:5], r[5:8]) for r in rows) for step, rows in blocks.items() if rows}
            first = min(forces)
            normal = blocks[first][0][2:5]
        if not forces:
            sys.exit(f"{name}: the bodies never touched in LAMMPS")
        max_force = max(forces.values())
        rel_before = v_before
        rel_after = [p - q for p, q in zip(va, vb)]
        restitution_n = -dot(rel_after, normal) / dot(rel_before, normal)
        tangential = [x - dot(rel_before, normal) * y for x, y in zip(rel_before, normal)]
        tnorm = math.sqrt(dot(tangential, tangential))
        restitution_t = dot(rel_after, [x / tnorm for x in tangential]) / tnorm
        pairs = [("max_normal_force", max_force, h["max_normal_force"]),
                 ("restitution_normal", restitution_n, h["restitution_normal"]),
                 ("restitution_tangential", restitution_t, h["restitution_tangential"]),
                 ("rebound omega_y of A", spin, h["rebound_angular_velocity"]["a"][1])]
        for label, lmp_value, harness_value in pairs:
            rel = abs(lmp_value - harness_value) / abs(harness_value)
            worst = max(worst, rel)
            status = "ok" if rel <= TOLERANCE else "FAIL"
            ok &= rel <= TOLERANCE
            print(f"{name:14s} {label:22s} lammps {lmp_value:.15e} harness {harness_value:.15e} rel {rel:.2e} {status}")
        print(f"{name:14s} {h['steps']} steps of {h['dt']:.6g} s, {len(forces)} in contact")
    print(f"largest relative difference {worst:.3e} (tolerance {TOLERANCE:g})")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
