#!/usr/bin/env python3
"""The two-particle test in LAMMPS (hertzmorph-lmp) against the harness (relative 1e-10).

Runs `harness twoparticle --shape S --convention C --json` for each case, then the same sequence
in LAMMPS (lammps/tests/twoparticle.lmp) with the harness's shape, material, timesteps and step
counts, and compares the DEM forces at the end of each stage: the Hertz and normal dashpot forces
and R_m after the approach, the elastic and dashpot shear forces after the slide."""
import argparse
import json
import os
import re
import sys

import common
from common import run

CASES = [("P3", "paper"), ("P5", "hertz"), ("P1", "paper"), ("P4", "elliptic")]
TOLERANCE = 1e-10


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
    for shape, convention in CASES:
        h = json.loads(run([a.harness, "twoparticle", "--shape", shape, "--convention", convention, "--json"], a.out))
        axes = h["shape"]["semi_axes"]
        c = max(axes)
        if c != axes[2]:
            sys.exit(f"{shape}: the test deck puts body z along the pair; the longest semi-axis is not c: {axes}")
        m = h["material"]
        run_info = h["run"]
        tang = h["tangential"]
        dts = tang["displacement"] / (tang["velocity"] * run_info["shear_steps"])
        variables = {
            "z0": repr(2.0 * c + 1e-6), "de": repr(h["shape"]["equivalent_diameter"]),
            "rho": repr(m["density"]), "omega": repr(h["shape"]["aspect_ratio"]),
            "sphericity": repr(h["shape"]["sphericity"]), "convention": convention,
            "E": repr(m["young_modulus"]), "nu": repr(m["poisson_ratio"]), "mu": repr(m["friction"]),
            "bn": repr(m["normal_damping_ratio"]), "bs": repr(m["shear_damping_ratio"]),
            "dtn": repr(run_info["timestep"]), "nsteps": str(run_info["normal_steps"]),
            "vn": repr(h["normal"]["velocity"]), "dts": repr(dts), "ssteps": str(run_info["shear_steps"]),
            "vs": repr(tang["velocity"]),
        }
        cmd = launcher + [a.lmp, "-in", a.deck, "-log", f"log.{shape}.{convention}", "-screen", "none"]
        for k, v in variables.items():
            cmd += ["-var", k, v]
        run(cmd, a.out)
        log = open(os.path.join(a.out, f"log.{shape}.{convention}")).read()
        normal = re.search(r"^HM_NORMAL (\S+) (\S+) (\S+) (\S+)$", log, re.M)
        shear = re.search(r"^HM_SHEAR (\S+) (\S+)$", log, re.M)
        if not normal or not shear:
            sys.exit(f"{shape} {convention}: no HM_NORMAL/HM_SHEAR lines in the LAMMPS log")
        hertz, dashpot, overlap, radius = map(float, normal.groups())
        elastic, shear_dashpot = map(float, shear.groups())
        pairs = [("F_H", hertz, h["normal"]["hertz"]["dem"]),
                 ("F_dn", dashpot, h["normal"]["dashpot"]["dem"]),
                 ("R_m", radius, h["normal"]["R_m"]),
                 ("overlap", overlap, h["normal"]["overlap_measured"]),
                 ("F_s", elastic, tang["elastic"]["dem"]),
                 ("F_ds", shear_dashpot, tang["dashpot"]["dem"])]
        for name, lmp_value, harness_value in pairs:
            rel = abs(lmp_value - harness_value) / abs(harness_value)
            worst = max(worst, rel)
            status = "ok" if rel <= TOLERANCE else "FAIL"
            print(f"{shape:3s} {convention:8s} {name:8s} lammps {lmp_value:.15e} harness {harness_value:.15e} "
                  f"rel {rel:.2e} {status}")
    print(f"largest relative difference {worst:.3e} (tolerance {TOLERANCE:g})")
    return 0 if worst <= TOLERANCE else 1


if __name__ == "__main__":
    sys.exit(main())
