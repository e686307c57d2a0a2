"""Scripting from Python (issue 31): Debian's python3-lammps drives a deck with the hertzmorph styles
(lammps/examples/run_deck.py: `lammps()`, hertzmorph_lammps.register, lmp.file), on the ranks
--mpirun gives, and it must end in the bits of the same deck run by hertzmorph-lmp on those ranks:
command_order.py's two-body deck (the pair style, the integrator and the floor, 3,000 steps; its
HM_STATE and HM_KE lines, 17 digits). Python reads the state back too (HM_PYTHON: atoms and kinetic
energy), which must be the deck's own.
Usage: python_driver.py --lmp HERTZMORPH_LMP --python /usr/bin/python3 --example run_deck.py --lib DIR
       --out DIR [--mpirun "mpirun;...;-np;2"]
"""
import argparse
import os
import re
import subprocess
import sys

from command_order import ATOMS, FIXES, PAIR, RUN
from common import ATOM_FIX, BOX_DECK, launcher

DECK = BOX_DECK + ATOM_FIX + ATOMS + PAIR + FIXES + RUN + 'print "HM_KE $(ke:%.17g)"\n'


def run(cmd, cwd, env=None):
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, env=env)
    return p.returncode, p.stdout + p.stderr


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lmp", required=True)
    ap.add_argument("--python", required=True)
    ap.add_argument("--example", required=True)
    ap.add_argument("--lib", required=True, help="the folder of libhertzmorph_lammps.so and hertzmorph_lammps.py")
    ap.add_argument("--out", required=True)
    ap.add_argument("--mpirun", default="")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    deck = os.path.join(a.out, "two_body.lmp")
    with open(deck, "w") as f:
        f.write(DECK)
    env = dict(os.environ, PYTHONPATH=a.lib + os.pathsep + os.environ.get("PYTHONPATH", ""))
    mpi = launcher(a.mpirun)
    code_l, text_l = run(mpi + [a.lmp, "-in", deck, "-log", "plain.log", "-echo", "none"], a.out)
    code_p, text_p = run(mpi + [a.python, a.example, deck, "-log", "python.log", "-echo", "none"], a.out, env)
    failures = []
    if code_l != 0:
        failures.append(f"hertzmorph-lmp exited {code_l}:\n{text_l[-2000:]}")
    if code_p != 0:
        failures.append(f"the Python driver exited {code_p}:\n{text_p[-2000:]}")
    state = lambda t: [l for l in t.splitlines() if l.startswith(("HM_STATE", "HM_KE"))]
    plain, python = state(text_l), state(text_p)
    if not failures and (len(plain) != 2 or plain != python):
        failures.append(f"the states differ: hertzmorph-lmp {plain}, Python {python}")
    m = re.search(r"^HM_PYTHON atoms (\d+) ke (\S+)$", text_p, re.M)
    if not failures and (not m or int(m.group(1)) != 2 or m.group(2) != plain[1].split()[1]):
        failures.append(f"Python read back {m.group(0) if m else 'nothing'}, the deck printed {plain[1]}")
    for f in failures:
        print("FAIL " + f)
    if not failures:
        print(f"ok   {' '.join(mpi) or 'one rank'}: {plain[0]}; {m.group(0)}")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
