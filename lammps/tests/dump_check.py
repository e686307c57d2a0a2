#!/usr/bin/env python3
"""Runs lammps/examples/bed10k.lmp (optionally for fewer steps) and checks that its dumps are what
OVITO and ParaView read: LAMMPS `dump custom` text (ITEM: TIMESTEP / NUMBER OF ATOMS / BOX BOUNDS /
ATOMS with named columns) and `dump local` text (ITEM: NUMBER OF ENTRIES / ENTRIES).

Checked for every snapshot: the header items in order, the atom count (10,000) and one row per atom
with every id once, the columns id type x y z vx vy vz and the quaternion w x y z and semi-axes
a b c (c_body[1..7]), unit quaternions, the semi-axes of the deck's shape (Omega 0.5, S 0.4,
D_e 4 mm), finite numbers, positions inside the box; for the contacts dump its columns and one row
per entry. With --existing DIR it only checks the dumps already in DIR."""
import argparse
import math
import os
import subprocess
import sys

BODY_COLUMNS = ["id", "type", "x", "y", "z", "vx", "vy", "vz"] + [f"c_body[{k}]" for k in range(1, 8)]
CONTACT_COLUMNS = [f"c_contacts[{k}]" for k in (1, 2, 3, 4, 5, 9, 10, 11)]
ATOMS = 10000


def fail(message):
    sys.exit(f"FAIL: {message}")


def snapshots(path, count_item, columns_item):
    """[(timestep, count, bounds, columns, rows)] of a LAMMPS text dump."""
    lines = open(path).read().splitlines()
    out, k = [], 0
    while k < len(lines):
        if lines[k] != "ITEM: TIMESTEP":
            fail(f"{path}: line {k + 1}: expected 'ITEM: TIMESTEP', found {lines[k][:60]!r}")
        step = int(lines[k + 1])
        if lines[k + 2] != count_item:
            fail(f"{path}: line {k + 3}: expected {count_item!r}")
        count = int(lines[k + 3])
        if not lines[k + 4].startswith("ITEM: BOX BOUNDS"):
            fail(f"{path}: line {k + 5}: expected 'ITEM: BOX BOUNDS'")
        bounds = [tuple(map(float, lines[k + 5 + d].split()[:2])) for d in range(3)]
        if not lines[k + 8].startswith(columns_item):
            fail(f"{path}: line {k + 9}: expected {columns_item!r}")
        columns = lines[k + 8][len(columns_item):].split()
        rows = [[float(x) for x in l.split()] for l in lines[k + 9:k + 9 + count]]
        if len(rows) != count or any(len(r) != len(columns) for r in rows):
            fail(f"{path}: step {step}: {len(rows)} rows for {count}, or a row without {len(columns)} values")
        out.append((step, count, bounds, columns, rows))
        k += 9 + count
    return out


def check(directory):
    bodies = snapshots(os.path.join(directory, "bed10k.dump"), "ITEM: NUMBER OF ATOMS", "ITEM: ATOMS")
    contacts = snapshots(os.path.join(directory, "bed10k_contacts.dump"), "ITEM: NUMBER OF ENTRIES", "ITEM: ENTRIES")
    if len(bodies) < 2:
        fail(f"bed10k.dump has {len(bodies)} snapshot(s); expected the first and at least one more")
    # The dump's numbers have LAMMPS's default 6 significant digits: tolerances 1e-5.
    for step, count, bounds, columns, rows in bodies:
        if columns != BODY_COLUMNS:
            fail(f"bed10k.dump step {step}: columns {columns}, expected {BODY_COLUMNS}")
        if count != ATOMS:
            fail(f"bed10k.dump step {step}: {count} atoms, expected {ATOMS}")
        ids = sorted(int(r[0]) for r in rows)
        if ids != list(range(1, ATOMS + 1)):
            fail(f"bed10k.dump step {step}: the ids are not 1..{ATOMS} once each")
        worst_norm = 0.0
        for r in rows:
            if not all(math.isfinite(v) for v in r):
                fail(f"bed10k.dump step {step}: atom {int(r[0])} has a non-finite value")
            for d in range(3):
                # Periodic x and y: LAMMPS wraps positions when it rebuilds the neighbour lists, so
                # between rebuilds a body may be up to the skin (0.5 mm) outside.
                lo, hi = bounds[d]
                slack = 5e-4 if d < 2 else 0.0
                if not lo - slack <= r[2 + d] <= hi + slack:
                    fail(f"bed10k.dump step {step}: atom {int(r[0])} is outside the box along {'xyz'[d]}")
            q = r[8:12]
            worst_norm = max(worst_norm, abs(math.sqrt(sum(x * x for x in q)) - 1.0))
            a, b, c = r[12:15]
            # The deck's shape: aspect ratio a/c = Omega = 0.5, volume (4/3) pi a b c = pi D_e^3 / 6 (D_e 4 mm).
            if not (0 < a <= b <= c) or abs(a / c - 0.5) > 1e-5 or abs(a * b * c / 0.002 ** 3 - 1.0) > 1e-5:
                fail(f"bed10k.dump step {step}: atom {int(r[0])}: semi-axes {a, b, c} are not the deck's shape")
        if worst_norm > 1e-5:
            fail(f"bed10k.dump step {step}: a quaternion's norm differs from 1 by {worst_norm:.2e}")
        print(f"bed10k.dump step {step:6d}: {count} atoms, {len(columns)} columns, |q| - 1 within {worst_norm:.1e}")
    for step, count, bounds, columns, rows in contacts:
        if columns != CONTACT_COLUMNS:
            fail(f"bed10k_contacts.dump step {step}: columns {columns}, expected {CONTACT_COLUMNS}")
        for r in rows:
            if not all(math.isfinite(v) for v in r) or not (1 <= r[0] < r[1] <= ATOMS):
                fail(f"bed10k_contacts.dump step {step}: bad row {r}")
    print(f"bed10k_contacts.dump: {len(contacts)} snapshots, {sum(s[1] for s in contacts)} contact rows in all")
    if [s[0] for s in contacts] != [s[0] for s in bodies]:
        fail("the two dumps have different timesteps")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lmp")
    ap.add_argument("--deck")
    ap.add_argument("--out", required=True)
    ap.add_argument("--mpirun", default="", help="launcher, ';'-separated")
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--existing", action="store_true", help="only check the dumps already in --out")
    a = ap.parse_args()
    if not a.existing:
        os.makedirs(a.out, exist_ok=True)
        cmd = [x for x in a.mpirun.split(";") if x] + [a.lmp, "-in", a.deck, "-log", "log.lammps", "-screen", "none",
                                                      "-var", "steps", str(a.steps)]
        p = subprocess.run(cmd, cwd=a.out, capture_output=True, text=True)
        if p.returncode != 0:
            fail(f"({p.returncode}) {' '.join(cmd)}\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}")
    check(a.out)
    print("ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
