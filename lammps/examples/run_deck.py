#!/usr/bin/env python3
"""A LAMMPS deck with the hertzmorph styles, driven from Python (Debian's python3-lammps):

    PYTHONPATH=build/lib /usr/bin/python3 lammps/examples/run_deck.py DECK [-var NAME VALUE ...] [-log FILE]
    PYTHONPATH=build/lib mpirun -np 2 /usr/bin/python3 lammps/examples/run_deck.py DECK

The same as `hertzmorph-lmp -in DECK ...`, to the bit: the instance is LAMMPS's own (`lammps()`, with
the remaining arguments as its command line), hertzmorph_lammps.register adds the styles, then the
deck runs through lmp.file. Afterwards the script reads LAMMPS's state back into Python, as a user's
own analysis would: the number of atoms and the kinetic energy (lmp.get_natoms, get_thermo).
"""
import sys

from lammps import lammps

import hertzmorph_lammps


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    lmp = lammps(cmdargs=argv[2:])
    hertzmorph_lammps.register(lmp)
    lmp.file(argv[1])
    if lmp.extract_setting("world_rank") == 0:
        print(f"HM_PYTHON atoms {lmp.get_natoms()} ke {lmp.get_thermo('ke'):.17g}")
    # close() and MPI_Finalize: without the latter mpirun reports rank 0 as ending improperly.
    lmp.finalize()


if __name__ == "__main__":
    main(sys.argv)
