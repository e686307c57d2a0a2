"""compute hertzmorph/energy (issue 31, energies) against the energy balance: three P1 spheres, one
thrown obliquely onto another and a third rolling into it, all on a floor (fix hertzmorph/wall), no
gravity, 30,000 steps of 2e-7 s. The total, translational and rotational kinetic energy plus the
contacts' stored strain energy plus the work dissipated by slip and by the dashpots, is the initial
kinetic energy:
  - frictionless and undamped (Hertz, a potential force): to relative 1e-6 at every output, with
    contacts that stored energy on the way (the strain energy above 1 % of the total at some output;
    measured 1e-7, velocity Verlet's O(dt^2) mid-contact, 2e-12 between contacts);
  - frictionless, damping ratio 0.1: the dashpots' work is the loss to relative 1e-3 (it is summed
    as -F_d . du per step, first order in dt: measured 2e-4);
  - friction 0.3, damping 0.1: slip and dashpot work both above 5 % of the initial energy and the
    balance within relative 1e-2 (measured 5e-3: the incremental Mindlin spring, whose stiffness
    follows the overlap, is not derived from a potential, and slip is counted at the mean force);
Usage: energy.py --lmp HERTZMORPH_LMP --out DIR
"""
import argparse
import sys

from common import BOX_DECK, run_deck

DECK = BOX_DECK + """create_atoms 1 single 0 0 0 units box
create_atoms 1 single 0.002 0 0.0064 units box
create_atoms 1 single 0.0075 0 0.0005 units box
pair_style hertzmorph convention {convention}
pair_coeff 1 1 young_modulus 1e8 poisson_ratio 0.3 friction {mu} normal_damping {beta} shear_damping {beta} &
  shape {omega} {sphericity} 0.0063 density 2650 orientation random 7
velocity all set 0 0 0 units box
set atom 2 vx 0.5
set atom 2 vz -1.0
set atom 3 vx -0.3
neighbor 0.001 bin
neigh_modify delay 0 every 1 check yes
fix nve all hertzmorph/nve
fix floor all hertzmorph/wall 0 0 {floor} 0 0 1 friction {mu}
compute en all hertzmorph/energy
compute body all hertzmorph/body
thermo_style custom step ke c_body c_en[1] c_en[2] c_en[3]
thermo_modify format float %.17g
thermo 500
timestep 2e-7
run 30000
"""


def rows(log):
    out, on = [], False
    for line in open(log):
        p = line.split()
        if p[:1] == ["Step"]:
            on = True
            continue
        if on and len(p) == 6 and p[0].isdigit():
            out.append([float(v) for v in p[1:]])
        elif on and p[:1] == ["Loop"]:
            on = False
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lmp", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    ok = True
    # (name, convention, mu, beta, omega, sphericity, floor z: the shortest semi-axis below atom 1)
    cases = [("undamped", "hertz", 0.0, 0.0, 1, 1, -0.00315), ("damped", "hertz", 0.0, 0.1, 1, 1, -0.00315),
             ("friction", "hertz", 0.3, 0.1, 1, 1, -0.00315)]
    for name, convention, mu, beta, omega, sphericity, floor in cases:
        code, p = run_deck(a.lmp, a.out, name, DECK.format(convention=convention, mu=mu, beta=beta, omega=omega,
                                                           sphericity=sphericity, floor=floor))
        if code != 0:
            sys.exit(f"FAILED: {name} exited {code}\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}")
        r = rows(f"{a.out}/{name}.log")
        if len(r) < 50:
            sys.exit(f"FAILED: {name}: {len(r)} thermo rows in {a.out}/{name}.log")
        start = r[0][0] + r[0][1]
        worst = max(abs(sum(x) - start) / start for x in r)
        strain = max(x[2] for x in r) / start
        slip, dashpot = r[-1][3] / start, r[-1][4] / start
        bound = {"undamped": 1e-6, "damped": 1e-3, "friction": 1e-2}[name]
        good = worst <= bound and strain > 0.01
        if name == "undamped":
            good &= slip == 0.0 and dashpot == 0.0
        if name == "damped":
            good &= slip == 0.0 and dashpot > 0.05
        if name == "friction":
            good &= slip > 0.05 and dashpot > 0.05
        ok &= good
        print(f"{name:12s} balance {worst:.2e} (bound {bound:g}); largest strain {strain:.3f}, slip {slip:.3f}, "
              f"dashpot {dashpot:.3f} of the initial energy {'ok' if good else 'FAIL'}")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
