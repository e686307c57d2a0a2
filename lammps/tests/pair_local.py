"""single() for LAMMPS's compute pair/local (issue 31, energies): two P1 spheres (D_e = 6.3 mm)
1e-5 m inside each other, at rest, classical Hertz (`convention hertz`); `run 0`, then compute
pair/local's energy, force and p1..p9 of the pair, dumped, against the hand calculation:
F = (4/3) E* sqrt(R*) delta^(3/2) with E* = E / (2 (1 - nu^2)), R* = R / 2; the strain energy
(2/5) F delta; the force on the lower atom along -x. On one rank and on two, where the pair
straddles the ranks' boundary (x = 0): one row, the same numbers.
Usage: pair_local.py --lmp HERTZMORPH_LMP --out DIR [--mpirun "mpirun;--oversubscribe"]
"""
import argparse
import math
import os
import subprocess
import sys

from common import BOX_DECK, launcher

E, NU, D, DELTA = 7e10, 0.25, 0.0063, 1e-5
DECK = BOX_DECK + """create_atoms 1 single {xa} 0 0 units box
create_atoms 1 single {xb} 0 0 units box
pair_style hertzmorph convention hertz
pair_coeff 1 1 young_modulus {E} poisson_ratio {nu} friction 0.3 shape 1 1 {D} density 2650
fix nve all hertzmorph/nve
compute pl all pair/local dist eng force p1 p2 p3 p4 p5 p6 p7 p8 p9
dump d all local 1 pairs.txt c_pl[*]
dump_modify d format float %.17g
run 0
"""


def rows(path):
    out, on = [], False
    for line in open(path):
        if line.startswith("ITEM: ENTRIES"):
            on = True
            continue
        if line.startswith("ITEM:"):
            on = False
        elif on:
            out.append([float(v) for v in line.split()])
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lmp", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--mpirun", default="")
    a = ap.parse_args()
    r_star, e_star = D / 4, E / (2 * (1 - NU * NU))
    force = 4 / 3 * e_star * math.sqrt(r_star) * DELTA ** 1.5
    want = {"dist": D - DELTA, "eng": 0.4 * force * DELTA, "p4 (F_H)": force, "p8 (overlap)": DELTA,
            "p9 (R_m)": D / 2}
    ok = True
    for ranks in (1, 2):
        folder = os.path.join(a.out, f"np{ranks}")
        os.makedirs(folder, exist_ok=True)
        with open(os.path.join(folder, "in.lmp"), "w") as f:
            f.write(DECK.format(xa=-(D - DELTA) / 2, xb=(D - DELTA) / 2, E=E, nu=NU, D=D))
        cmd = launcher(a.mpirun) + (["-np", str(ranks)] if a.mpirun else []) + [a.lmp, "-in", "in.lmp", "-echo", "none"]
        if ranks == 2 and not a.mpirun:
            continue
        p = subprocess.run(cmd, cwd=folder, capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit(f"FAILED: {' '.join(cmd)} exited {p.returncode}\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}")
        got = rows(os.path.join(folder, "pairs.txt"))
        if len(got) != 1:
            print(f"np{ranks}: {len(got)} rows of compute pair/local, expected 1 FAIL")
            ok = False
            continue
        dist, eng, pair_force, fx, fy, fz, hertz, dashpot, shear, shear_dashpot, overlap, radius = got[0][:12]
        values = {"dist": dist, "eng": eng, "p4 (F_H)": hertz, "p8 (overlap)": overlap, "p9 (R_m)": radius}
        for name, w in want.items():
            rel = abs(values[name] - w) / w
            good = rel <= 1e-9
            ok &= good
            print(f"np{ranks}: {name:13s} {values[name]:.15e} by hand {w:.15e} rel {rel:.1e} {'ok' if good else 'FAIL'}")
        # The force on atom 1 (the lower x) is -F along x; compute pair/local's `force` (r times single's
        # fforce) is F, positive: repulsive.
        good = abs(fx + force) <= 1e-9 * force and abs(fy) + abs(fz) + dashpot + shear + shear_dashpot == 0.0 and \
            abs(pair_force - force) <= 1e-9 * force
        ok &= good
        print(f"np{ranks}: force on atom 1 ({fx:.6e}, {fy:.1e}, {fz:.1e}) N, pair/local force {pair_force:.6e} N "
              f"{'ok' if good else 'FAIL'}")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
