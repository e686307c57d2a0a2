#!/usr/bin/env python3
"""The table of scripts/lammps_triaxial.sh: per seed, the harness's M and peak q beside the LAMMPS
front end's on 1 and 2 ranks (each run's figures from scripts/peer_triaxial.py's reading of its log).

  lammps_triaxial.py DIR OUT_STEM      writes OUT_STEM.md and OUT_STEM.json
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from peer_triaxial import finished_runs, mean_sd  # noqa: E402


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    directory, stem = sys.argv[1:]
    runs = finished_runs(directory, {"harness": "summary.json", "np1": "lammps_np1.json", "np2": "lammps_np2.json"})
    table = ["| run | particles | seed | M harness | M LAMMPS 1 rank | M LAMMPS 2 ranks | peak q (kPa) harness / 1 / 2 | "
             "lateral error (%) harness / 1 / 2 | wall time (s): harness (all stages) / 1 / 2 (shearing) |",
             "|---|---|---|---|---|---|---|---|---|"]
    out = []
    for r in runs:
        h, a, b = r["harness"], r["np1"], r["np2"]
        for log in (a, b):  # the log as a path inside DIR, not this machine's
            log["log"] = os.path.relpath(log["log"], os.path.abspath(directory))
        table.append(f"| {r['run']} | {h['inputs']['particles']} | {h['inputs']['seed']} | {h['critical_state_ratio']:.3f} | "
                     f"{a['critical_state_ratio']:.3f} | {b['critical_state_ratio']:.3f} | "
                     f"{h['peak']['deviatoric_stress'] / 1e3:.0f} / {a['peak_deviatoric_stress'] / 1e3:.0f} / "
                     f"{b['peak_deviatoric_stress'] / 1e3:.0f} | {100 * h['lateral_stress_error_max']:.2f} / "
                     f"{100 * a['lateral_stress_error_max']:.2f} / {100 * b['lateral_stress_error_max']:.2f} | "
                     f"{h['wall_time']:.0f} / {a['cpu_time']:.0f} / {b['cpu_time']:.0f} |")
        out.append({"run": r["run"], "seed": h["inputs"]["seed"], "sample": h["inputs"]["sample"],
                    "particles": h["inputs"]["particles"], "convention": h["inputs"]["convention"],
                    "harness": {"critical_state_ratio": h["critical_state_ratio"],
                                "peak_deviatoric_stress": h["peak"]["deviatoric_stress"],
                                "lateral_stress_error_max": h["lateral_stress_error_max"], "wall_time": h["wall_time"],
                                "kernel": h["kernel"], "hertzmorph_version": h["hertzmorph_version"],
                                "hertzmorph_revision": h["hertzmorph_revision"]},
                    "lammps_np1": a, "lammps_np2": b})
    m = {k: [r[k]["critical_state_ratio"] for r in runs] for k in ("harness", "np1", "np2")}
    table.append(f"| mean ± sd | | {len(runs)} seeds | {mean_sd(m['harness'])} | {mean_sd(m['np1'])} | {mean_sd(m['np2'])} | | | |")
    table.append(f"| harness − LAMMPS, paired | | | | {mean_sd([x - y for x, y in zip(m['harness'], m['np1'])])} | "
                 f"{mean_sd([x - y for x, y in zip(m['harness'], m['np2'])])} | | | |")
    for suffix, text in ((".md", "\n".join(table) + "\n"),
                         (".json", json.dumps({"runs": out, "units": "SI (stresses Pa, times s)",
                                               "made_by": "scripts/lammps_triaxial.sh (lammps/examples/triaxial_periodic.lmp)"},
                                              indent=2) + "\n")):
        with open(stem + suffix + ".tmp", "w") as f:
            f.write(text)
        os.replace(stem + suffix + ".tmp", stem + suffix)
    print("\n".join(table))


if __name__ == "__main__":
    main()
