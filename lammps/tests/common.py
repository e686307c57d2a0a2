"""What the LAMMPS front end's test scripts share."""
import subprocess
import sys


def run(cmd, cwd):
    """Runs cmd in cwd and returns its stdout; on a non-zero exit, stops the test with both outputs."""
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"FAILED ({p.returncode}): {' '.join(cmd)}\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}")
    return p.stdout


def launcher(mpirun):
    """The MPI launcher given as ';'-separated words ('' for none)."""
    return [x for x in mpirun.split(";") if x]
