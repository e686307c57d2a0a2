#!/usr/bin/env python3
"""np 1 against np 2 (and the restart round trip): the same deck, the state compared after N steps.

Runs lammps/tests/bed_ranks.lmp with `mpirun -np 1` and `-np 2` and compares every body's position,
velocity and orientation and the totals (kinetic energy, rotational energy, contact count, floor
force). The two runs differ only in the order forces are summed, so the state agrees to round-off
grown over the run; the tolerance (1e-9 of the body size on positions, relative 1e-7 on the
totals) would be exceeded by any real difference (a lost or doubled contact, a history lost at
migration, a pair computed from different inputs on two ranks)."""
import argparse
import os
import re
import sys

import common
from common import run


def state(path):
    rows = {}
    with open(path) as f:
        lines = f.read().splitlines()
    # the last snapshot of the dump
    start = max(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS")) + 1
    for l in lines[start:]:
        v = l.split()
        rows[int(v[0])] = [float(x) for x in v[1:]]
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lmp", required=True)
    ap.add_argument("--mpirun", required=True, help="launcher, ';'-separated")
    ap.add_argument("--deck", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--steps", type=int, default=10000)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    launcher = common.launcher(a.mpirun)
    totals, states = {}, {}
    for ranks in (1, 2):
        out = f"state.np{ranks}.txt"
        cmd = launcher + ["-np", str(ranks), a.lmp, "-in", a.deck, "-log", f"log.np{ranks}", "-screen", "none",
                          "-var", "steps", str(a.steps), "-var", "out", out]
        run(cmd, a.out)
        log = open(os.path.join(a.out, f"log.np{ranks}")).read()
        m = re.search(r"^HM_STATE (\S+) (\S+) (\S+) (\S+)$", log, re.M)
        if not m:
            sys.exit(f"np {ranks}: no HM_STATE line in the log")
        totals[ranks] = [float(x) for x in m.groups()]
        states[ranks] = state(os.path.join(a.out, out))
    size = 0.004
    worst_x = max(abs(p - q) for i in states[1] for p, q in zip(states[1][i][:3], states[2][i][:3])) / size
    worst_v = max(abs(p - q) for i in states[1] for p, q in zip(states[1][i][3:6], states[2][i][3:6]))
    worst_q = max(abs(p - q) for i in states[1] for p, q in zip(states[1][i][6:], states[2][i][6:]))
    names = ["kinetic energy", "rotational energy", "contacts", "floor force"]
    ok = set(states[1]) == set(states[2]) and len(states[1]) > 100
    print(f"bodies {len(states[1])}, steps {a.steps}")
    for k, name in enumerate(names):
        t1, t2 = totals[1][k], totals[2][k]
        rel = abs(t1 - t2) / max(abs(t1), 1e-300)
        good = rel <= 1e-7
        ok &= good
        print(f"{name:18s} np1 {t1:.15e} np2 {t2:.15e} rel {rel:.2e} {'ok' if good else 'FAIL'}")
    ok &= totals[1][2] > 30  # the bed must actually be packed: many contacts at once
    for name, value, tol in (("position / D_e", worst_x, 1e-9), ("velocity m/s", worst_v, 1e-7),
                             ("quaternion", worst_q, 1e-9)):
        good = value <= tol
        ok &= good
        print(f"largest difference in {name:15s} {value:.3e} (tolerance {tol:g}) {'ok' if good else 'FAIL'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
