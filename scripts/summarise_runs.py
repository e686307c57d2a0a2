"""A markdown table of triaxial runs, grouped: M, peak q, porosity and the critical-state slopes.

Usage:  python3 scripts/summarise_runs.py [--title TITLE] "LABEL=GLOB" (split at the last "=") ...

Each GLOB names run directories (their summary.json); each group is one row, mean ± standard
deviation over its runs. Printed on stdout.
"""
import glob
import json
import math
import os
import sys


def stats(values):
    n = len(values)
    if n == 0:
        return "-"
    mean = sum(values) / n
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1)) if n > 1 else 0.0
    return mean, sd


def pm(values, fmt):
    s = stats(values)
    return s if s == "-" else (fmt + " ± " + fmt).format(*s)


def main(argv):
    args = argv[1:]
    title = None
    if len(args) >= 2 and args[0] == "--title":
        title, args = args[1], args[2:]
    if not args or any("=" not in a for a in args):
        print(__doc__, file=sys.stderr)
        return 2
    lines = []
    if title:
        lines += [f"# {title}", ""]
    lines += ["| runs | n | particles | porosity at shearing | peak q (kPa) | strain at peak (%) | M | window (%) | "
              "d(q/p)/dε_a | dε_v/dε_a | levelled | inertial number max | wall time (s) |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for arg in args:
        label, pattern = arg.rsplit("=", 1)  # a label may hold "=", a path pattern here does not
        runs = []
        for d in sorted(glob.glob(pattern)):
            path = os.path.join(d, "summary.json")
            if os.path.isfile(path):
                with open(path) as f:
                    runs.append(json.load(f))
        if not runs:
            lines.append(f"| {label} | 0 | - | - | - | - | - | - | - | - | - | - | - |")
            continue
        cs = [r.get("critical_state", {}) for r in runs]
        window = runs[0]["critical_state_window"]
        lines.append(
            f"| {label} | {len(runs)} | {runs[0]['sample']['particles']} | "
            f"{pm([r['sample']['porosity_initial'] for r in runs], '{:.3f}')} | "
            f"{pm([r['peak']['deviatoric_stress'] / 1e3 for r in runs], '{:.0f}')} | "
            f"{pm([100 * r['peak']['axial_strain'] for r in runs], '{:.1f}')} | "
            f"{pm([r['critical_state_ratio'] for r in runs], '{:.3f}')} | "
            f"{100 * window[0]:.0f}-{100 * window[1]:.0f} | "
            f"{pm([c['stress_ratio_slope'] for c in cs if 'stress_ratio_slope' in c], '{:.2f}')} | "
            f"{pm([c['volumetric_strain_slope'] for c in cs if 'volumetric_strain_slope' in c], '{:.3f}')} | "
            f"{sum(1 for c in cs if c.get('levelled'))}/{len(runs)} | "
            f"{max(r['inertial_number_max'] for r in runs):.2g} | "
            f"{pm([r['wall_time'] for r in runs], '{:.0f}')} |")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
