"""Filling a box by pouring (issue 31, finding 2): lammps/examples/pour_settle_shear.lmp at a small
size (60 P3 in a 40 mm box) on 1 and 2 ranks. Before, `fix pour` stopped with "atom 2:
aspect_ratio = 0": inserted atoms had no shape. Checked on each run:
  - all 60 bodies inserted (HM_POURED 60), and none born inside another: the run meets no overlap
    error, and pour's diameter 13.8 mm is at least 4 c - D_e = 4 x 5.0004 - 6.3 = 13.70 mm
    (pair_coeff ... shape 0.5 0.25 0.0063: c = D_e / 2^(1/3)), which a smaller one is refused for
    (lammps_refusals, pour_diameter_too_small);
  - settled below the insertion slab (its bottom at 20 mm): 60 bodies of pi/6 D_e^3 = 1.309e-7 m^3
    fill 7.9e-6 m^3, a 40 x 40 mm floor 4.9 mm high at a solid fraction of 0.5, so the highest
    centre stays below 20 mm, and still (kinetic energy below 1e-6 J a body);
  - sheared: averaged over the shearing's steps, the lid, moving along +x, touches the bed (a mean
    contact count of at least 1) and the bed drags it back (mean f_x < 0), pressed on (mean f_z > 0);
  - every body's mass that of its ellipsoid at 2500 kg/m^3 (pi/6 D_e^3 rho = 3.2725e-4 kg).
Usage: pour.py --lmp HERTZMORPH_LMP --deck DECK --out DIR [--mpirun "mpirun;...;-np;2"]
"""
import argparse
import math
import os
import re
import subprocess
import sys

from common import launcher

ARGS = ["-var", "n", "60", "-var", "half", "0.02", "-var", "settle_steps", "100000",
        "-var", "shear_steps", "20000"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lmp", required=True)
    ap.add_argument("--deck", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--mpirun", default="")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    mass_check = os.path.join(a.out, "masses.txt")
    if os.path.exists(mass_check):
        os.remove(mass_check)
    cmd = launcher(a.mpirun) + [a.lmp, "-in", a.deck, "-log", os.path.join(a.out, "log.lammps"), "-echo", "none"] + ARGS
    p = subprocess.run(cmd + ["-var", "masses", "1"], cwd=a.out, capture_output=True, text=True)
    text = p.stdout + p.stderr
    failures = []
    if p.returncode != 0 or "ERROR" in text:
        failures.append(f"exit {p.returncode}:\n{text[-3000:]}")
    poured = re.search(r"^HM_POURED (\d+)", p.stdout, re.M)
    settled = re.search(r"^HM_SETTLED (\d+) (\S+) (\S+)", p.stdout, re.M)
    sheared = re.search(r"^HM_SHEARED (\d+) (\S+) (\S+) (\S+)", p.stdout, re.M)
    if not poured or int(poured.group(1)) != 60:
        failures.append(f"poured {poured.group(1) if poured else 'nothing'}, expected 60")
    if not settled or not float(settled.group(2)) < 0.020 or not float(settled.group(3)) < 1e-6:
        failures.append(f"not settled below 20 mm and still: {settled.groups() if settled else None}")
    fx, fz, touching = (float(x) for x in sheared.groups()[1:]) if sheared else (0.0, 0.0, 0.0)
    if not (touching >= 1.0 and fx < 0.0 and fz > 0.0):
        failures.append(f"the lid was not dragged back (mean f_x < 0, mean f_z > 0, contacts): {sheared.groups() if sheared else None}")

    expected = math.pi / 6.0 * 0.0063 ** 3 * 2500.0
    try:
        lines = open(mass_check).read().splitlines()
        at = lines.index(next(l for l in lines if l.startswith("ITEM: ATOMS")))
        masses = [float(x) for x in lines[at + 1:]]
        if len(masses) != 60 or any(abs(m / expected - 1.0) > 1e-12 for m in masses):
            failures.append(f"masses not {expected:.6g} kg: {masses[:5]} ... ({len(masses)})")
    except (OSError, ValueError) as e:
        failures.append(f"no masses written: {e}")
    for f in failures:
        print("FAIL " + f)
    if not failures:
        print(f"ok   {' '.join(launcher(a.mpirun)) or 'one rank'}: {poured.group(0)}; {settled.group(0)}; {sheared.group(0)}")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
