#!/usr/bin/env python3
"""The harness against stock LAMMPS on the same periodic triaxial shearing (scripts/peer_triaxial.sh).

  peer_triaxial.py log LAMMPS_LOG [--pressure P] [--window W]    one LAMMPS run's figures as JSON
  peer_triaxial.py report DIR OUT_STEM                            the table (OUT_STEM.md, .json)

A LAMMPS log of bench/peers/triaxial_periodic.lmp: thermo rows `step time lx ly lz sxx syy szz cpu`
(SI; stresses compressive > 0). Axial strain eps_a = 1 - lz/lz0 (engineering, as the harness's),
volumetric eps_v = 1 - V/V0, p = (sxx + syy + szz)/3, q = szz - (sxx + syy)/2 (Eq 30's p and q with
sigma_1 = szz and sigma_3 the mean lateral stress). M: the mean q/p over the last W of axial strain
(the harness's critical_state_ratio over its window: the last 5 % up to 25 %). The lateral error:
the largest |sigma_ii / P - 1| of x and y over the shearing (the harness's lateral_stress_error_max).
"""
import argparse
import json
import math
import os
import statistics
import sys


def read_rows(path):
    rows, inside = [], False
    with open(path) as f:
        for line in f:
            words = line.split()
            if words[:2] == ["Step", "Time"]:
                inside = True
                continue
            if inside and words and words[0] == "Loop":
                inside = False
                continue
            if inside and len(words) == 9:
                try:
                    rows.append([float(w) for w in words])
                except ValueError:
                    pass
    if not rows:
        sys.exit(f"peer_triaxial.py: no thermo rows in {path}")
    return rows


def figures(path, pressure, window):
    rows = read_rows(path)
    lx0, ly0, lz0 = rows[0][2:5]
    v0 = lx0 * ly0 * lz0
    strain, volumetric, ratio, q_values, lateral_error = [], [], [], [], 0.0
    for step, time, lx, ly, lz, sxx, syy, szz, cpu in rows:
        strain.append(1.0 - lz / lz0)
        volumetric.append(1.0 - lx * ly * lz / v0)
        p = (sxx + syy + szz) / 3.0
        q = szz - 0.5 * (sxx + syy)
        ratio.append(q / p)
        q_values.append(q)
        if step > rows[0][0]:  # the first row is the sample as read, before the servo acts
            lateral_error = max(lateral_error, abs(sxx / pressure - 1.0), abs(syy / pressure - 1.0))
    final = strain[-1]
    inside = [i for i, e in enumerate(strain) if e >= final - window]
    peak = max(range(len(q_values)), key=lambda i: q_values[i])
    n = len(inside)
    xs = [strain[i] for i in inside]
    mean_x = sum(xs) / n

    def slope(ys):
        mean_y = sum(ys) / n
        sxx_ = sum((x - mean_x) ** 2 for x in xs)
        return sum((x - mean_x) * (y - mean_y) for x, y in zip(xs, ys)) / sxx_ if sxx_ > 0 else 0.0

    return {
        "log": os.path.abspath(path),
        "final_axial_strain": final,
        "critical_state_ratio": statistics.fmean(ratio[i] for i in inside),
        "critical_state_window": [final - window, final],
        "stress_ratio_slope": slope([ratio[i] for i in inside]),
        "dilatancy_slope": slope([volumetric[i] for i in inside]),
        "peak_deviatoric_stress": q_values[peak],
        "peak_axial_strain": strain[peak],
        "lateral_stress_error_max": lateral_error,
        "cpu_time": rows[-1][8],
    }


def mean_sd(values, spec=".3f"):
    if not values:
        return "-"
    sd = statistics.stdev(values) if len(values) > 1 else 0.0
    mean = float(f"{statistics.fmean(values):{spec}}") + 0.0  # no "-0"
    return f"{mean:{spec}} ± {sd:{spec}}"


def finished_runs(directory, files):
    """The run directories under `directory` that hold every file of `files` ({key: name}), each as
    {key: the file's JSON, ..., "run": the directory's name}, sorted by name."""
    runs = []
    for name in sorted(os.listdir(directory)):
        paths = {k: os.path.join(directory, name, f) for k, f in files.items()}
        if all(os.path.exists(p) for p in paths.values()):
            loaded = {}
            for k, p in paths.items():
                with open(p) as f:
                    loaded[k] = json.load(f)
            loaded["run"] = name
            runs.append(loaded)
    if not runs:
        sys.exit(f"no finished runs ({', '.join(files.values())}) under {directory}")
    return runs


def protocol(directory):
    """The harness run's shearing as LAMMPS reruns it: closing speed (m/s), timestep (s), and the steps
    to its final axial strain from the length L_z of its shearing_start.data."""
    with open(os.path.join(directory, "summary.json")) as f:
        s = json.load(f)
    with open(os.path.join(directory, "shearing_start.data")) as f:
        zlo, zhi = next(map(float, line.split()[:2]) for line in f if line.rstrip().endswith("zlo zhi"))
    speed, dt = s["loading"]["closing_speed"], s["timestep"]
    return speed, dt, math.ceil(s["inputs"]["final_axial_strain"] * (zhi - zlo) / speed / dt)


def report(directory, stem):
    runs = finished_runs(directory, {"x": "peer_x.json", "v": "peer_v.json", "harness": "summary.json"})
    table = [
        "| run | particles | seed | M harness | M LAMMPS remap x | M LAMMPS remap v | peak q harness (kPa) | peak q remap x | peak q remap v | lateral error harness / x / v (%) | wall time (s): harness (preparation and shearing) / x / v (shearing) |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    out = []
    for r in runs:
        h, x, v = r["harness"], r["x"], r["v"]
        table.append(
            f"| {r['run']} | {h['inputs']['particles']} | {h['inputs']['seed']} | {h['critical_state_ratio']:.3f} | "
            f"{x['critical_state_ratio']:.3f} | {v['critical_state_ratio']:.3f} | "
            f"{h['peak']['deviatoric_stress'] / 1e3:.0f} | {x['peak_deviatoric_stress'] / 1e3:.0f} | "
            f"{v['peak_deviatoric_stress'] / 1e3:.0f} | {100 * h['lateral_stress_error_max']:.2f} / "
            f"{100 * x['lateral_stress_error_max']:.2f} / {100 * v['lateral_stress_error_max']:.2f} | "
            f"{h['wall_time']:.0f} / {x['cpu_time']:.0f} / {v['cpu_time']:.0f} |")
        out.append({"run": r["run"], "seed": h["inputs"]["seed"], "sample": h["inputs"]["sample"],
                    "convention": h["inputs"]["convention"], "particles": h["inputs"]["particles"],
                    "harness": {"critical_state_ratio": h["critical_state_ratio"],
                                "peak_deviatoric_stress": h["peak"]["deviatoric_stress"],
                                "lateral_stress_error_max": h["lateral_stress_error_max"],
                                "wall_time": h["wall_time"], "hertzmorph_version": h["hertzmorph_version"]},
                    "lammps_remap_x": x, "lammps_remap_v": v})
    for particles in sorted({r["harness"]["inputs"]["particles"] for r in runs}):
        group = [r for r in runs if r["harness"]["inputs"]["particles"] == particles]
        m = {k: [r[k]["critical_state_ratio"] for r in group] for k in ("harness", "x", "v")}
        q = {"harness": [r["harness"]["peak"]["deviatoric_stress"] / 1e3 for r in group],
             "x": [r["x"]["peak_deviatoric_stress"] / 1e3 for r in group],
             "v": [r["v"]["peak_deviatoric_stress"] / 1e3 for r in group]}
        table.append(f"| mean ± sd | {particles} | {len(group)} seeds | {mean_sd(m['harness'])} | {mean_sd(m['x'])} | "
                     f"{mean_sd(m['v'])} | {mean_sd(q['harness'], '.0f')} | {mean_sd(q['x'], '.0f')} | "
                     f"{mean_sd(q['v'], '.0f')} | | |")
        table.append(f"| harness − LAMMPS, paired | {particles} | | | {mean_sd([h - l for h, l in zip(m['harness'], m['x'])])} | "
                     f"{mean_sd([h - l for h, l in zip(m['harness'], m['v'])])} | | "
                     f"{mean_sd([h - l for h, l in zip(q['harness'], q['x'])], '.0f')} | "
                     f"{mean_sd([h - l for h, l in zip(q['harness'], q['v'])], '.0f')} | | |")
    with open(stem + ".md.tmp", "w") as f:
        f.write("\n".join(table) + "\n")
    with open(stem + ".json.tmp", "w") as f:
        json.dump({"runs": out, "units": "SI (stresses Pa, times s)",
                   "made_by": "scripts/peer_triaxial.sh (bench/peers/triaxial_periodic.lmp)"}, f, indent=2)
        f.write("\n")
    os.replace(stem + ".md.tmp", stem + ".md")
    os.replace(stem + ".json.tmp", stem + ".json")
    print("\n".join(table))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    one = sub.add_parser("log")
    one.add_argument("log")
    one.add_argument("--pressure", type=float, default=4.0e5)
    one.add_argument("--window", type=float, default=0.05)
    steps = sub.add_parser("protocol", help="closing speed, timestep and steps of a harness run directory")
    steps.add_argument("directory")
    many = sub.add_parser("report")
    many.add_argument("directory")
    many.add_argument("stem")
    a = parser.parse_args()
    if a.command == "protocol":
        print("{:.17g} {:.17g} {}".format(*protocol(a.directory)))
    elif a.command == "log":
        if not (a.pressure > 0 and a.window > 0):
            sys.exit(f"peer_triaxial.py: --pressure {a.pressure} and --window {a.window} must be > 0")
        print(json.dumps(figures(a.log, a.pressure, a.window), indent=2))
    else:
        report(a.directory, a.stem)


if __name__ == "__main__":
    main()
