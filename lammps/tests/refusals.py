"""Decks that would run silently wrong are refused with an ERROR that says why (issue 33, class 8).

Each case is a small deck run by hertzmorph-lmp in a folder of its own; it must exit non-zero with
an ERROR line matching the case's pattern, and its control (the same deck with the one defect
mended) must run. The defects, each accepted before:
  - fix hertzmorph/nve under another pair style with the orientation never set: ran with a zero
    quaternion (no body turned) and omega = 0 whatever the angular momentum;
  - fix hertzmorph/wall at z = -1e400: a wall at -inf;
  - an orientation quaternion of norm 1e-320: called "not finite and non-zero".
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
