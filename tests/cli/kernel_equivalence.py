"""The fast kernel against the reference (batch) through the command line: `harness validate --json`
(20 two-particle cases) and `harness collide --json` (pairs, a wall, spins, clumps) under both
kernels agree in every number to 1e-9 relative, and each output names its kernel and version.

An error measure (a key ending in rel_error: the DEM against the closed form, about 1e-6) is the
difference of two close numbers, so its rounding is relative to the numbers it compares: it is
held to 1e-12 absolute instead.

usage: kernel_equivalence.py HARNESS OUT_DIR
"""
import json
import subprocess
import sys

harness, out_dir = sys.argv[1], sys.argv[2]
TOLERANCE, ERROR_TOLERANCE = 1e-9, 1e-12
IGNORED = {"kernel", "kernel_version", "wall_time", "hertzmorph_revision"}
failures = []


def compare(x, y, path, key=""):
    if isinstance(x, dict):
        if set(x) != set(y):
            failures.append(f"{path}: keys differ: {sorted(set(x) ^ set(y))}")
            return
        for k in x:
            if k not in IGNORED:
                compare(x[k], y[k], f"{path}.{k}", k)
    elif isinstance(x, list):
        if len(x) != len(y):
            failures.append(f"{path}: lengths {len(x)} and {len(y)}")
            return
        for i, (p, q) in enumerate(zip(x, y)):
            compare(p, q, f"{path}[{i}]", key)
    elif isinstance(x, bool) or not isinstance(x, (int, float)):
        if x != y:
            failures.append(f"{path}: {x!r} and {y!r}")
    else:
        difference = abs(x - y)
        bound = ERROR_TOLERANCE if key.endswith("rel_error") else TOLERANCE * max(abs(x), abs(y))
        if difference > bound:
            failures.append(f"{path}: {x!r} and {y!r} differ by {difference:.3g} (bound {bound:.3g})")


def run(arguments, kernel):
    out = subprocess.run([harness, *arguments, "--json", "--kernel", kernel], check=True, capture_output=True, text=True)
    report = json.loads(out.stdout)
    found = (report.get("kernel"), report.get("kernel_version"))
    if found[0] != kernel or not isinstance(found[1], int):
        failures.append(f"{' '.join(arguments)}: the output names kernel {found}, expected {kernel} and a version")
    return report


cases = [
    ["validate", "--no-plots", "--out", out_dir],
    ["collide", "--a", "P3", "--b", "P3", "--angle", "30"],
    ["collide", "--a", "P3", "--b", "P3", "--angle", "45", "--rotate-a", "y:30", "--spin-a", "100,0,50"],
    ["collide", "--a", "P5", "--b", "wall", "--angle", "20", "--spin-a", "0,200,0"],
    ["collide", "--a", "P2", "--b", "P4", "--angle", "60", "--geometry", "clump", "--spheres", "5"],
    ["collide", "--a", "P1", "--b", "P1", "--angle", "40", "--spin-b", "0,0,300"],
]
for arguments in cases:
    compare(run(arguments, "batch"), run(arguments, "fast"), " ".join(arguments[:1]))
    if failures:
        break
for failure in failures[:20]:
    print(failure)
print(f"{len(cases)} commands compared: {'FAILED' if failures else 'all within the bounds'}")
sys.exit(1 if failures else 0)
