"""The periodic triaxial deck (issue 31): lammps/examples/triaxial_periodic.lmp shears the harness's
own sample (`harness triaxial --sample Shape3 --particles 120 --boundary periodic --strain 0.02`,
its shearing_start.data) at the harness's closing speed and timestep, on 1 and 2 ranks. Checked:
  - the axial length closes at the closing speed: L_z = L_z0 - V n dt at the end (fix deform);
  - the lateral stresses held at the confining 400 kPa within 0.5 % after the first 1,000 steps
    (fix press/berendsen on the contacts' virial), as the harness's cell servo holds them;
  - the mean stress at step 0 within 1 % of the harness's at the start of shearing: the same
    centres and orientations give the same normal forces; the data file carries no shear springs;
  - q/p at 1 % and 2 % axial strain within 3 % of the harness's (its history.csv, interpolated in
    strain): the same law, the same loading. Without the cell's affine rate in each contact's
    relative velocity (fix deform ... remap x maps the centres, the velocities are fluctuations),
    the tangential springs miss the affine motion and q/p falls 8 % below the harness's here;
  - 1 and 2 ranks agree to rounding: every stress printed over the first 7,000 steps to 1e-8
    relative (the thermo's 10 digits), q/p at the end to 1e-4 (rounding grown through the contacts).
Usage: triaxial.py --lmp HERTZMORPH_LMP --harness HARNESS --deck DECK --out DIR --mpirun "mpirun;...;-np;2"
"""
import argparse
import csv
import json
import math
import os
import sys

from common import launcher, run

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from peer_triaxial import read_rows as thermo_rows  # noqa: E402  (the deck's thermo rows, as the hand script reads them)

PRESSURE = 4.0e5  # Pa, the harness's confining stress (its default) and the deck's


def ratio(row):
    sxx, syy, szz = row[5:8]
    return (szz - 0.5 * (sxx + syy)) / ((sxx + syy + szz) / 3.0)


def at_strain(points, strain):
    """Linear interpolation of (strain, value) points at strain."""
    for (e0, v0), (e1, v1) in zip(points, points[1:]):
        if e0 <= strain <= e1:
            return v0 + (v1 - v0) * (strain - e0) / (e1 - e0)
    sys.exit(f"FAILED: strain {strain} outside {points[0][0]}..{points[-1][0]}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lmp", required=True)
    ap.add_argument("--harness", required=True)
    ap.add_argument("--deck", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--mpirun", required=True)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    sample = os.path.join(a.out, "harness")
    run([a.harness, "triaxial", "--sample", "Shape3", "--particles", "120", "--boundary", "periodic", "--strain", "0.02",
         "--seed", "1", "--no-vtu", "--no-plots", "--no-progress", "--overwrite", "--out", sample], a.out)
    with open(os.path.join(sample, "summary.json")) as f:
        summary = json.load(f)
    speed, dt = summary["loading"]["closing_speed"], summary["timestep"]
    with open(os.path.join(sample, "history.csv")) as f:
        history = [r for r in csv.DictReader(line for line in f if not line.startswith("#")) if r["stage"] == "shearing"]
    harness_curve = [(float(r["axial_strain"]), float(r["stress_ratio"])) for r in history]
    harness_p0 = float(history[0]["mean_stress"])
    data = os.path.join(sample, "shearing_start.data")
    lz0 = next(float(l.split()[1]) - float(l.split()[0]) for l in open(data) if l.rstrip().endswith("zlo zhi"))
    steps = math.ceil(0.02 * lz0 / speed / dt)
    failures, end_ratio, early = [], {}, {}
    for ranks in (1, 2):
        log = os.path.join(a.out, f"np{ranks}.log")
        mpi = launcher(a.mpirun) + ["-np", "2"] if ranks == 2 else []
        run(mpi + [a.lmp, "-in", a.deck, "-var", "data", data, "-var", "closing_speed", repr(speed), "-var", "timestep",
                   repr(dt), "-var", "steps", str(steps), "-var", "every", "1000", "-log", log, "-screen", "none"], a.out)
        rows = thermo_rows(log)
        tag = f"{ranks} rank(s)"
        lz_expected = lz0 - speed * steps * dt
        if abs(rows[-1][4] / lz_expected - 1.0) > 1e-9:  # thermo prints 10 digits
            failures.append(f"{tag}: L_z at the end {rows[-1][4]!r} m, expected L_z0 - V n dt = {lz_expected!r} m")
        lateral = max(abs(r[k] / PRESSURE - 1.0) for r in rows if r[0] >= 1000 for k in (5, 6))
        if lateral > 0.005:
            failures.append(f"{tag}: lateral stress off 400 kPa by {100 * lateral:.3f} % (bound 0.5 %)")
        p0 = sum(rows[0][5:8]) / 3.0
        if abs(p0 / harness_p0 - 1.0) > 0.01:
            failures.append(f"{tag}: mean stress at step 0 {p0:.1f} Pa against the harness's {harness_p0:.1f} Pa (bound 1 %)")
        curve = [(1.0 - r[4] / lz0, ratio(r)) for r in rows]
        for strain in (0.01, 0.02):
            mine, theirs = at_strain(curve, strain), at_strain(harness_curve, strain)
            print(f"{tag}: q/p at {100 * strain:.0f} % strain {mine:.5f}, the harness's {theirs:.5f}")
            if abs(mine / theirs - 1.0) > 0.03:
                failures.append(f"{tag}: q/p at {100 * strain:.0f} % strain {mine:.5f} against the harness's {theirs:.5f} "
                                "(bound 3 %)")
        end_ratio[ranks] = ratio(rows[-1])
        early[ranks] = [r[5:8] for r in rows if r[0] <= 7000]
    worst = max(abs(y / x - 1.0) for a1, a2 in zip(early[1], early[2]) for x, y in zip(a1, a2))
    if len(early[1]) != len(early[2]) or worst > 1e-8:
        failures.append(f"1 and 2 ranks: the stresses of the first 7,000 steps differ by {worst:.3g} relative (bound 1e-8)")
    if abs(end_ratio[2] / end_ratio[1] - 1.0) > 1e-4:
        failures.append(f"q/p at the end: 1 rank {end_ratio[1]!r}, 2 ranks {end_ratio[2]!r} (bound 1e-4 relative)")
    if failures:
        sys.exit("FAILED:\n" + "\n".join(failures))
    print(f"triaxial_periodic: {steps} steps on 1 and 2 ranks; q/p at the end {end_ratio[1]:.6f} / {end_ratio[2]:.6f}")


if __name__ == "__main__":
    main()
