"""Decks that would run silently wrong are refused with an ERROR that says why (issue 33, class 8;
issue 31, findings 3 and 7).

Each case is a small deck run by hertzmorph-lmp in a folder of its own; it must exit non-zero with
an ERROR line matching the case's pattern, and its control (the same deck with the one defect
mended) must run. The defects, each accepted before:
  - fix hertzmorph/nve under another pair style with the orientation never set: ran with a zero
    quaternion (no body turned) and omega = 0 whatever the angular momentum;
  - fix hertzmorph/wall at z = -1e400: a wall at -inf;
  - an orientation quaternion of norm 1e-320: called "not finite and non-zero";
  - stock styles that treat every atom as a sphere of D_e/2, beside ellipsoids: fix nve/sphere
    (orientations frozen), fix wall/gran (a sphere against the wall), compute contact/atom (152
    sphere overlaps against 1 contact), compute erotate/sphere (a sphere's inertia);
  - `set ... omega` on an atom fix hertzmorph/nve integrates: overwritten from the angular momentum
    at set-up; an angular momentum of 1e400 (inf): a NaN orientation after one step;
  - fix pour inserting atoms with a diameter below 4 c - D_e = 13.70 mm for a P3 (D_e 6.3 mm,
    c = D_e / 2^(1/3) = 5.0004 mm): its overlap test would let them be born inside each other;
  - two bodies inside each other at step 0: blamed on the timestep; a velocity of 1e400: reported as
    "Non-numeric atom coords" (or, in contact, "narrow phase did not converge").
Usage: refusals.py --lmp HERTZMORPH_LMP --out DIR
"""
import argparse
import os
import re
import sys

from common import ATOM_FIX, BOX_DECK, run_deck

BASE = BOX_DECK + ATOM_FIX + """create_atoms 1 single 0 0 0 units box
set group all diameter 0.0063
set group all density 2650
set group all d2_hm_shape[1] 0.5
set group all d2_hm_shape[2] 0.25
set group all d2_hm_angmom[3] 1e-9
timestep 1e-6
"""
HERTZMORPH_PAIR = """pair_style hertzmorph
pair_coeff 1 1 young_modulus 7e10 poisson_ratio 0.25 friction 0.3
fix nve all hertzmorph/nve
"""
ORIENTED = BASE + "set group all d2_hm_quat[1] 1.0\n"
PAIR_ONLY = "pair_style hertzmorph\npair_coeff 1 1 young_modulus 7e10 poisson_ratio 0.25 friction 0.3\n"
# Two P3 along z (c = 5 mm along the body z axis): 4 mm apart they are inside each other, 20 mm apart free.
TWO = ORIENTED + "create_atoms 1 single 0 0 {z} units box\nset atom 2 diameter 0.0063\nset atom 2 density 2650\n" \
      "set atom 2 d2_hm_shape[1] 0.5\nset atom 2 d2_hm_shape[2] 0.25\nset atom 2 d2_hm_quat[1] 1.0\n"
POUR = BOX_DECK.replace("atom_modify map array", "atom_modify map hash") + ATOM_FIX + \
    "pair_style hertzmorph\npair_coeff 1 1 young_modulus 7e10 poisson_ratio 0.25 shape 0.5 0.25 0.0063 density 2500\n" \
    "fix grav all gravity 9.81 vector 0 0 -1\nfix nve all hertzmorph/nve\ntimestep 1e-6\n" \
    "region slab block -0.03 0.03 -0.03 0.03 0.0 0.04 units box\nfix ins all pour 20 1 7 region slab diam one {d}\nrun 10\n"
CASES = [
    # name, deck with the defect, the same deck mended, the ERROR expected
    ("nve_orientation_never_set",
     BASE + "pair_style zero 0.01\npair_coeff * *\nfix nve all hertzmorph/nve\nrun 10\n",
     BASE + "set group all d2_hm_quat[1] 1.0\npair_style zero 0.01\npair_coeff * *\nfix nve all hertzmorph/nve\nrun 10\n",
     r"ERROR.*fix hertzmorph/nve: atom 1: d2_hm_quat = \(0, 0, 0, 0\) was never set"),
    ("wall_at_minus_infinity",
     BASE + "set group all d2_hm_quat[1] 1.0\n" + HERTZMORPH_PAIR + "fix floor all hertzmorph/wall 0 0 -1e400 0 0 1\nrun 10\n",
     BASE + "set group all d2_hm_quat[1] 1.0\n" + HERTZMORPH_PAIR + "fix floor all hertzmorph/wall 0 0 -0.04 0 0 1\nrun 10\n",
     r"ERROR.*fix hertzmorph/wall: point = \(0, 0, -1e400\) is not finite"),
    ("quaternion_norm_1e-320",
     BASE + "set group all d2_hm_quat[1] 1e-320\n" + HERTZMORPH_PAIR + "run 10\n",
     BASE + "set group all d2_hm_quat[1] 2.0\n" + HERTZMORPH_PAIR + "run 10\n",
     # 1e-320 is subnormal: it prints as the double it is, 9.99988867182683e-321
     r"ERROR.*atom 1: d2_hm_quat = \(9\.999\d*e-321, 0, 0, 0\) has norm 9\.999\d*e-321: not an orientation"),
    ("nve_sphere_on_ellipsoids",
     ORIENTED + PAIR_ONLY + "fix nve all nve/sphere\nrun 10\n",
     ORIENTED + PAIR_ONLY + "fix nve all hertzmorph/nve\nrun 10\n",
     r"ERROR.*fix nve nve/sphere integrates each atom as a sphere.*use fix ID group hertzmorph/nve instead"),
    ("wall_gran_on_ellipsoids",
     ORIENTED + HERTZMORPH_PAIR + "fix w all wall/gran hooke 1000.0 NULL 50.0 NULL 0.5 0 zplane -0.04 NULL\nrun 10\n",
     ORIENTED + HERTZMORPH_PAIR + "fix w all hertzmorph/wall 0 0 -0.04 0 0 1\nrun 10\n",
     r"ERROR.*fix w wall/gran meets each atom as a sphere of radius D_e/2.*use fix ID group hertzmorph/wall"),
    ("contact_atom_on_ellipsoids",
     ORIENTED + HERTZMORPH_PAIR + "compute c all contact/atom\nrun 10\n",
     ORIENTED + HERTZMORPH_PAIR + "compute c all hertzmorph/contacts\nrun 10\n",
     r"ERROR.*compute c contact/atom counts overlaps of spheres.*use compute ID all hertzmorph/contacts"),
    ("erotate_sphere_on_ellipsoids",
     ORIENTED + HERTZMORPH_PAIR + "compute e all erotate/sphere\nrun 10\n",
     ORIENTED + HERTZMORPH_PAIR + "compute e all hertzmorph/body\nrun 10\n",
     r"ERROR.*compute e erotate/sphere sums the rotational energy with a sphere's moment of inertia"),
    # P3 about z: I_zz = m (a^2 + b^2) / 5 = 3.4695e-4 kg x 2 (2.5 mm)^2 / 5 = 8.67e-10 kg m^2, so
    # omega_z = 3 rad/s is L_z = 2.60e-9 kg m^2/s.
    ("set_omega_overwritten",
     ORIENTED + "set atom 1 omega 0 0 3\n" + HERTZMORPH_PAIR + "run 10\n",
     ORIENTED + "set atom 1 d2_hm_angmom[3] 2.602446645181218e-09\n" + HERTZMORPH_PAIR + "run 10\n",
     r"ERROR.*atom 1: omega = \(0, 0, 3\) rad/s was set outside the integrator.*d2_hm_angmom\[1\.\.3\] to "
     r"\(0, 0, 2\.60\d*e-09\) kg m\^2/s"),
    ("angular_momentum_infinite",
     ORIENTED + "set atom 1 d2_hm_angmom[3] 1e400\n" + HERTZMORPH_PAIR + "run 10\n",
     ORIENTED + "set atom 1 d2_hm_angmom[3] 1e-8\n" + HERTZMORPH_PAIR + "run 10\n",
     r"ERROR.*fix hertzmorph/nve: atom 1: d2_hm_angmom = \(0, 0, inf\) kg m\^2/s is not finite"),
    ("pour_diameter_too_small",
     POUR.format(d=0.0063),
     POUR.format(d=0.0138),
     r"ERROR.*atom 1 of type 1 was inserted with diameter 0\.0063 m, less than the 0\.01370\d* m at which the "
     r"inserting fix's overlap test holds"),
    ("born_overlapping",
     TWO.format(z=0.004) + HERTZMORPH_PAIR + "run 10\n",
     TWO.format(z=0.02) + HERTZMORPH_PAIR + "run 10\n",
     r"ERROR.*step 0: atoms 1 and 2: overlap .* they overlap at the start of the run, before any step.*not the timestep"),
    ("born_inside_the_wall",
     ORIENTED + HERTZMORPH_PAIR + "fix floor all hertzmorph/wall 0 0 -0.003 0 0 1\nrun 10\n",
     ORIENTED + HERTZMORPH_PAIR + "fix floor all hertzmorph/wall 0 0 -0.04 0 0 1\nrun 10\n",
     r"ERROR.*fix hertzmorph/wall floor: step 0: atom 1: overlap .* it is inside the wall at the start of the run, "
     r"before any step.*not the timestep"),
    ("velocity_infinite",
     ORIENTED + "set atom 1 vx 1e400\n" + HERTZMORPH_PAIR + "run 10\n",
     ORIENTED + "set atom 1 vx 0.1\n" + HERTZMORPH_PAIR + "run 10\n",
     r"ERROR.*step 0: atom 1: its velocity v = \(inf, 0, 0\) is not finite: the run went unstable"),
]


def run(lmp, folder, name, deck):
    code, p = run_deck(lmp, folder, name, deck)
    return code, p.stdout + p.stderr


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lmp", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    failures = 0
    for name, defect, mended, pattern in CASES:
        folder = os.path.join(a.out, name)
        code, text = run(a.lmp, folder, "defect", defect)
        if code == 0 or not re.search(pattern, text):
            failures += 1
            print(f"FAIL {name}: exit {code}, expected non-zero and /{pattern}/:\n{text[-2000:]}")
        code, text = run(a.lmp, folder, "mended", mended)
        if code != 0 or "ERROR" in text:
            failures += 1
            print(f"FAIL {name}: the mended deck did not run (exit {code}):\n{text[-2000:]}")
        else:
            print(f"ok   {name}")
    print(f"refusals: {len(CASES)} cases, {failures} failure(s)")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
