"""Clumps against exact ellipsoids at the same overlap: `harness twoparticle` for P3 tip to tip,
side by side and tip to side, exact and as bubble-packed clumps (the ellipsoid's curvature, the
article's way, and the pebble's, PFC's), at overlaps from the article's 5 um to a 400 kPa
triaxial's median (12 um) and 90th percentile (25 um). Prints a markdown table: the pebble contacts
touching at the end of the approach, the first one's R_m, and the summed normal (Hertz) force
against the exact ellipsoids' at the same overlap (signed).

Usage:  python3 scripts/clump_vs_exact.py [HARNESS] [--spheres N]   (default build/bin/harness, 20)
"""
import json
import subprocess
import sys

args = sys.argv[1:]
spheres = "20"
if "--spheres" in args:
    k = args.index("--spheres")
    spheres = args[k + 1]
    del args[k:k + 2]
harness = args[0] if args else "build/bin/harness"
configs = [("tip to tip", []), ("side by side", ["--rotate-lower", "y:90", "--rotate-upper", "y:90"]),
           ("tip to side", ["--rotate-upper", "y:90"])]
geometries = [("exact", ["--geometry", "exact"]),
              (f"clump {spheres}, ellipsoid curvature", ["--geometry", "clump", "--spheres", spheres]),
              (f"clump {spheres}, pebble curvature", ["--geometry", "clump", "--spheres", spheres, "--curvature", "pebble"])]
print("| overlap (µm) | configuration | geometry | pebble contacts | R_m (mm) | F_H (N) | F_H against exact |")
print("|---|---|---|---|---|---|---|")
for overlap in ("5e-6", "12e-6", "25e-6"):
    for name, turn in configs:
        exact_force = None
        for label, geometry in geometries:
            p = subprocess.run([harness, "twoparticle", "--shape", "P3", "--overlap", overlap, *turn, *geometry, "--json"],
                               capture_output=True, text=True)
            try:
                j = json.loads(p.stdout)
            except json.JSONDecodeError:  # no contact formed: the clumps' ridges are deeper than the approach
                print(f"| {float(overlap) * 1e6:.0f} | {name} | {label} | 0 | – | – | no contact |")
                continue
            n = j["normal"]
            force = n["hertz"]["dem"]
            if exact_force is None:
                exact_force = force
            contacts = j["geometry"].get("contacts_at_overlap", 1)
            print(f"| {float(overlap) * 1e6:.0f} | {name} | {label} | {contacts} | {1e3 * n['R_m']:.4f} | {force:.3f} | "
                  f"{100 * (force / exact_force - 1):+.1f} % |")
