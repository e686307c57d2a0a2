"""The hertzmorph styles in a LAMMPS instance made from Python (Debian's python3-lammps):

    from lammps import lammps
    import hertzmorph_lammps
    lmp = lammps()
    hertzmorph_lammps.register(lmp)   # pair_style hertzmorph, fix hertzmorph/nve, ... (docs/lammps.md)
    lmp.file("deck.lmp")

The styles live in libhertzmorph_lammps.so, found next to this file (the build copies both into
build/lib: PYTHONPATH=build/lib) or at $HERTZMORPH_LAMMPS_LIBRARY. `clear` removes them from the
instance: call register(lmp) again after it. Runs on any number of ranks (mpirun -np 2 python3 ...).
"""
import ctypes
import os

_library = None


def library_path():
    """The shared library's path: $HERTZMORPH_LAMMPS_LIBRARY, else libhertzmorph_lammps.so beside this file."""
    return os.environ.get("HERTZMORPH_LAMMPS_LIBRARY") or os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                                        "libhertzmorph_lammps.so")


def register(lmp):
    """Registers the hertzmorph styles into lmp (a lammps.lammps instance); raises RuntimeError if it cannot."""
    global _library
    if _library is None:
        path = library_path()
        if not os.path.isfile(path):
            raise RuntimeError(f"hertzmorph_lammps: {path} not found; build the target hertzmorph_lammps, or set "
                               f"HERTZMORPH_LAMMPS_LIBRARY to the library")
        _library = ctypes.CDLL(path, mode=ctypes.RTLD_GLOBAL)
        _library.hertzmorph_lammps_register.argtypes = [ctypes.c_void_p]
        _library.hertzmorph_lammps_register.restype = ctypes.c_int
    handle = getattr(lmp, "lmp", None)
    if handle is None or _library.hertzmorph_lammps_register(handle) != 0:
        raise RuntimeError("hertzmorph_lammps: the styles could not be registered (give a lammps.lammps instance)")
