"""What the LAMMPS front end's test scripts share."""
import os
import subprocess
import sys

# The start of the small inline decks (refusals.py, command_order.py): SI units, a 0.1 m box with
# fixed boundaries, newton off (the pair style's requirement), and the per-atom fix's command.
BOX_DECK = """units si
atom_style sphere
atom_modify map array
boundary f f f
newton off
region box block -0.05 0.05 -0.05 0.05 -0.05 0.05 units box
create_box 1 box
"""
ATOM_FIX = "fix HERTZMORPH_ATOM all property/atom d2_hm_shape 2 d2_hm_quat 4 d2_hm_angmom 3 ghost yes\n"


def run_deck(lmp, folder, name, deck):
    """Writes deck to folder/name.lmp, runs it there (log folder/name.log) and returns the exit code
    and the completed process."""
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, name + ".lmp")
    with open(path, "w") as f:
        f.write(deck)
    p = subprocess.run([lmp, "-in", path, "-log", os.path.join(folder, name + ".log"), "-echo", "none"],
                       cwd=folder, capture_output=True, text=True)
    return p.returncode, p


def run(cmd, cwd):
    """Runs cmd in cwd and returns its stdout; on a non-zero exit, stops the test with both outputs."""
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"FAILED ({p.returncode}): {' '.join(cmd)}\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}")
    return p.stdout


def launcher(mpirun):
    """The MPI launcher given as ';'-separated words ('' for none)."""
    return [x for x in mpirun.split(";") if x]
