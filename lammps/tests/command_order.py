"""Every command order LAMMPS accepts works (issue 31, finding 1): `fix hertzmorph/nve` and
`fix hertzmorph/wall` given before `pair_style hertzmorph`, with no explicit `fix HERTZMORPH_ATOM`,
in a fresh deck and after `read_restart`. Both exited 139 (the fixes' constructors called add_fix
while LAMMPS was inside add_fix). Each order must run and end in exactly the state of the usual
order (pair style first, the per-atom fix explicit): the same commands, so the same bits; the run
split by write_restart / read_restart ends in the uninterrupted run's bits too.
Usage: command_order.py --lmp HERTZMORPH_LMP --out DIR
"""
import argparse
import os
import sys

from common import ATOM_FIX, BOX_DECK, run_deck

HEAD = BOX_DECK
ATOMS = """create_atoms 1 single 0 0 0.0055 units box
create_atoms 1 single 0.001 0 0.0165 units box
set group all diameter 0.0063
set group all density 2650
set group all d2_hm_shape[1] 0.5
set group all d2_hm_shape[2] 0.25
set group all d2_hm_quat[1] 1.0
velocity all set 0 0 -0.5 units box
"""
PAIR = "pair_style hertzmorph\npair_coeff 1 1 young_modulus 7e10 poisson_ratio 0.25 friction 0.3\n"
FIXES = "fix nve all hertzmorph/nve\nfix floor all hertzmorph/wall 0 0 0 0 0 1 friction 0.3\n"
RUN = """neighbor 0.001 bin
timestep 1e-6
run 3000
variable z1 equal z[1]
variable z2 equal z[2]
variable v1 equal vz[1]
variable v2 equal vz[2]
variable x2 equal x[2]
print "HM_STATE $(v_z1:%.17g) $(v_z2:%.17g) $(v_v1:%.17g) $(v_v2:%.17g) $(v_x2:%.17g)"
"""
RESTART = "write_restart {restart}\n"
# After read_restart the styles are given again, in either order.
READ = "read_restart {restart}\nnewton off\n"

DECKS = {
    # the usual order: the per-atom fix, the atoms, the pair style, then the fixes
    "usual": HEAD + ATOM_FIX + ATOMS + PAIR + FIXES + RUN,
    # the fixes first, before the atoms and the pair style, no explicit per-atom fix
    "fixes_first": HEAD + FIXES.replace("fix floor", "fix floor") + ATOMS + PAIR + RUN,
    # the integrator alone before the atoms; the wall after the pair style
    "nve_first": HEAD + "fix nve all hertzmorph/nve\n" + ATOMS + PAIR +
                 "fix floor all hertzmorph/wall 0 0 0 0 0 1 friction 0.3\n" + RUN,
}


def run(lmp, folder, name, deck):
    code, p = run_deck(lmp, folder, name, deck)
    state = [line for line in p.stdout.splitlines() if line.startswith("HM_STATE")]
    return code, state[-1] if state else None, p.stdout[-2000:] + p.stderr[-2000:]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lmp", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    failures = 0
    results = {}
    for name, deck in DECKS.items():
        code, state, text = run(a.lmp, a.out, name, deck)
        results[name] = state
        if code != 0 or state is None:
            failures += 1
            print(f"FAIL {name}: exit {code}, no final state:\n{text}")
    # After read_restart: the first half written by the usual deck, the second read back with the
    # fixes given before the pair style (and no explicit per-atom fix), against the uninterrupted run.
    restart = os.path.join(a.out, "half.restart")
    half = RUN.replace("run 3000", "run 1500")
    first = HEAD + ATOM_FIX + ATOMS + PAIR + FIXES + half.split("variable")[0] + RESTART.format(restart=restart)
    code, _, text = run(a.lmp, a.out, "restart_write", first)
    if code != 0:
        failures += 1
        print(f"FAIL restart_write: exit {code}:\n{text}")
    second = READ.format(restart=restart) + FIXES + PAIR + "neighbor 0.001 bin\ntimestep 1e-6\nrun 1500\n" + \
        RUN[RUN.index("variable z1"):]
    code, state, text = run(a.lmp, a.out, "restart_fixes_first", second)
    results["restart_fixes_first"] = state
    if code != 0 or state is None:
        failures += 1
        print(f"FAIL restart_fixes_first: exit {code}:\n{text}")
    for name in ("fixes_first", "nve_first", "restart_fixes_first"):
        if results.get(name) and results.get("usual") and results[name] != results["usual"]:
            failures += 1
            print(f"FAIL {name}: final state {results[name]} differs from the usual order's {results['usual']}")
    print("states:", *(f"{k}: {v}" for k, v in results.items()), sep="\n  ")
    print(f"command_order: {len(DECKS) + 1} decks, {failures} failure(s)")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
