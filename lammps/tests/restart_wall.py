"""Restarts with walls (issue 31, finding 6): a moving `fix hertzmorph/wall` restarts where it was,
and a wall given again under another ID says that its contacts start afresh.
  - moving: command_order.py's two-body deck on a floor that rises at 0.1 m/s and slides at
    0.02 m/s (0.3 mm up over the 3,000 steps); run 1,500 steps, write_restart, read_restart, the
    same commands, 1,500 more: the final state must be the uninterrupted run's bits. Before, the
    floor restarted at the input's point, 0.15 mm below where it was.
  - the same wall command with another point after read_restart: taken as given, with a WARNING
    naming where the restart's wall was.
  - renamed: a P3 standing just above a fixed floor; after read_restart the floor given again under another
    ID: a WARNING that its 1 wall contact in the history belongs to no hertzmorph/wall now (before:
    silently dropped).
Usage: restart_wall.py --lmp HERTZMORPH_LMP --out DIR
"""
import argparse
import os
import re
import sys

from command_order import ATOMS, PAIR, READ, RESTART, RUN
from common import ATOM_FIX, BOX_DECK, run_deck

FLOOR = "fix floor all hertzmorph/wall 0 0 0 0 0 1 friction 0.3 velocity 0.02 0 0.1\n"
FIXES = "fix nve all hertzmorph/nve\n" + FLOOR
STEP = "neighbor 0.001 bin\ntimestep 1e-6\n"
RESTING = ATOMS.replace("create_atoms 1 single 0.001 0 0.0165 units box\n", "").replace("0 0 0.0055", "0 0 0.0050504") \
    .replace("velocity all set 0 0 -0.5 units box\n", "")
REST_FLOOR = "fix {id} all hertzmorph/wall 0 0 0 0 0 1 friction 0.3\n"
END = RUN[RUN.index("variable z1"):]


def state(p):
    lines = [line for line in p.stdout.splitlines() if line.startswith("HM_STATE")]
    return lines[-1] if lines else None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lmp", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    failures = []
    restart = os.path.join(a.out, "half.restart")
    resting = os.path.join(a.out, "resting.restart")
    decks = {
        "uninterrupted": BOX_DECK + ATOM_FIX + ATOMS + PAIR + FIXES + RUN,
        "first_half": BOX_DECK + ATOM_FIX + ATOMS + PAIR + FIXES + STEP + "run 1500\n" + RESTART.format(restart=restart),
        "second_half": READ.format(restart=restart) + PAIR + FIXES + STEP + "run 1500\n" + END,
        "moved_point": READ.format(restart=restart) + PAIR + "fix nve all hertzmorph/nve\n" +
                       FLOOR.replace("0 0 0 0 0 1", "0 0 -0.001 0 0 1") + STEP + "run 10\n" + END,
        # a P3 standing still 0.05 mm above a fixed floor, within the detection margin (0.05 x its
        # shortest semi-axis, 0.125 mm): the floor's contact is in the history when the restart is written
        "resting": BOX_DECK + ATOM_FIX + RESTING + PAIR + "fix nve all hertzmorph/nve\n" + REST_FLOOR.format(id="floor") +
                   STEP + "run 10\n" + RESTART.format(restart=resting),
        "renamed": READ.format(restart=resting) + PAIR + "fix nve all hertzmorph/nve\n" + REST_FLOOR.format(id="ground") +
                   STEP + "run 10\n",
    }
    results = {}
    for name, deck in decks.items():
        code, p = run_deck(a.lmp, a.out, name, deck)
        results[name] = (code, state(p), p.stdout + p.stderr)
        if code != 0:
            failures.append(f"{name}: exit {code}\n{(p.stdout + p.stderr)[-2000:]}")
    if not failures:
        if results["second_half"][1] != results["uninterrupted"][1]:
            failures.append(f"the restarted run ends in {results['second_half'][1]}, the uninterrupted one in "
                            f"{results['uninterrupted'][1]}")
        if not re.search(r"WARNING: fix hertzmorph/wall floor: the restart's wall was given at \(0, 0, 0\) and had "
                         r"moved to \(\S+, 0, \S+\); this command gives another point", results["moved_point"][2]):
            failures.append("no WARNING naming the restart's wall position:\n" + results["moved_point"][2][-1500:])
        if not re.search(r"WARNING: fix hertzmorph/wall: 1 wall contacts in the history belong to no fix "
                         r"hertzmorph/wall now", results["renamed"][2]):
            failures.append("no WARNING for the renamed wall's contacts:\n" + results["renamed"][2][-1500:])
    for f in failures:
        print("FAIL " + f)
    if not failures:
        print("ok   the moving floor restarted where it was:", results["second_half"][1])
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
