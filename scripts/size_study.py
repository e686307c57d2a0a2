"""The sample-size study's table and figure (issue 13), from the campaigns of scripts/size_study.sh.

Usage:  python3 scripts/size_study.py STUDY_DIR OUT_DIR

STUDY_DIR holds one `harness campaign` directory per size, n<N>/ (its <sample>/rep<k>/summary.json).
Writes OUT_DIR/size_study.md (the table), size_study.json (every run's numbers) and, with
matplotlib, size_study.png (M and peak q against the particle count), each atomically.
The question it answers: at what size do M and the peak stop moving, within their scatter?
"""
import glob
import json
import math
import os
import re
import sys

sys.dont_write_bytecode = True


def atomic_write(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def stats(values):
    n = len(values)
    if n == 0:
        return None
    mean = sum(values) / n
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1)) if n > 1 else 0.0
    return {"mean": mean, "sd": sd, "n": n}


def pm(s, fmt):
    return "-" if s is None else (fmt + " ± " + fmt).format(s["mean"], s["sd"])


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    study, out = argv[1], argv[2]
    runs = []
    for path in sorted(glob.glob(os.path.join(study, "n*", "*", "rep*", "summary.json"))):
        size_dir = path.split(os.sep)[-4]
        if not re.fullmatch(r"n\d+", size_dir):
            continue
        with open(path) as f:
            s = json.load(f)
        cs = s.get("critical_state", {})
        runs.append({
            "sample": s["sample"]["name"], "particles": s["sample"]["particles"], "seed": s["sample"]["seed"],
            "porosity_initial": s["sample"]["porosity_initial"],
            "peak_deviatoric_stress": s["peak"]["deviatoric_stress"],
            "peak_axial_strain": s["peak"]["axial_strain"],
            "critical_state_ratio": s["critical_state_ratio"],
            "stress_ratio_slope": cs.get("stress_ratio_slope"),
            "volumetric_strain_slope": cs.get("volumetric_strain_slope"),
            "levelled": cs.get("levelled"),
            "lateral_stress_error_max": s["lateral_stress_error_max"],
            "inertial_number_max": s["inertial_number_max"],
            "wall_time": s["wall_time"], "threads": s.get("threads"),
            "hertzmorph_version": s["hertzmorph_version"],
        })
    if not runs:
        print(f"size_study: no runs under {study}/n*/", file=sys.stderr)
        return 2
    groups = {}
    for r in runs:
        groups.setdefault((r["sample"], r["particles"]), []).append(r)
    rows = []
    md = ["# Sample-size study: Shape1 and Shape5, periodic cell, dense (compaction at friction 0)", "",
          "Made by `scripts/size_study.sh` (one `harness campaign --samples Shape1,Shape5 --particles N "
          "--prep-friction 0 --boundary periodic --replicates 3` per size). Mean ± standard deviation over the seeds; "
          "M is the mean q/p over the last 5 % of axial strain (20-25 %); \"levelled\" counts the runs whose q/p "
          "and volume had levelled off there (summary.json's critical_state). Wall time: one run on the threads "
          f"in its summary.json ({sorted(set(r['threads'] for r in runs))}), this 2-core VM, with other work on the "
          "other core.", "",
          "| sample | particles | seeds | porosity at shearing | peak q (kPa) | M | levelled | d(q/p)/dε_a | dε_v/dε_a | wall time per run (s) |",
          "|---|---|---|---|---|---|---|---|---|---|"]
    for (sample, n), rs in sorted(groups.items()):
        st = {k: stats([r[k] for r in rs if r[k] is not None]) for k in
              ("porosity_initial", "peak_deviatoric_stress", "critical_state_ratio", "stress_ratio_slope",
               "volumetric_strain_slope", "wall_time")}
        levelled = sum(1 for r in rs if r["levelled"])
        rows.append({"sample": sample, "particles": n, "seeds": [r["seed"] for r in rs], **st, "levelled_runs": levelled})
        peak = {"mean": st["peak_deviatoric_stress"]["mean"] / 1e3, "sd": st["peak_deviatoric_stress"]["sd"] / 1e3}
        md.append(f"| {sample} | {n} | {len(rs)} | {pm(st['porosity_initial'], '{:.3f}')} | {pm(peak, '{:.0f}')} | "
                  f"{pm(st['critical_state_ratio'], '{:.3f}')} | {levelled}/{len(rs)} | "
                  f"{pm(st['stress_ratio_slope'], '{:.2f}')} | {pm(st['volumetric_strain_slope'], '{:.3f}')} | "
                  f"{pm(st['wall_time'], '{:.0f}')} |")
    os.makedirs(out, exist_ok=True)
    atomic_write(os.path.join(out, "size_study.md"), "\n".join(md) + "\n")
    atomic_write(os.path.join(out, "size_study.json"), json.dumps({"groups": rows, "runs": runs}, indent=2) + "\n")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("size_study: matplotlib missing; the figure is not made", file=sys.stderr)
        return 0
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for sample, marker in (("Shape1", "o"), ("Shape5", "s")):
        g = sorted((r for r in rows if r["sample"] == sample), key=lambda r: r["particles"])
        if not g:
            continue
        n = [r["particles"] for r in g]
        for ax, key, scale in ((axes[0], "critical_state_ratio", 1.0), (axes[1], "peak_deviatoric_stress", 1e-3)):
            ax.errorbar(n, [r[key]["mean"] * scale for r in g], yerr=[r[key]["sd"] * scale for r in g],
                        marker=marker, capsize=3, label=sample)
        for r in runs:
            if r["sample"] == sample:
                axes[0].plot(r["particles"], r["critical_state_ratio"], marker, color="grey", alpha=0.4, ms=3)
                axes[1].plot(r["particles"], r["peak_deviatoric_stress"] * 1e-3, marker, color="grey", alpha=0.4, ms=3)
    axes[0].axhspan(0.77, 0.94, color="green", alpha=0.1, label="spheres, mu = 0.3 (literature)")
    for ax, label in ((axes[0], "M (q/p, last 5 %)"), (axes[1], "peak q (kPa)")):
        ax.set_xscale("log")
        ax.set_xlabel("particles")
        ax.set_ylabel(label)
        ax.legend(fontsize=8)
    fig.suptitle("Sample size: periodic cell, dense, 400 kPa, mean ± sd over seeds (grey: each run)")
    fig.tight_layout()
    tmp = os.path.join(out, "size_study.png.tmp")
    fig.savefig(tmp, format="png", dpi=110)
    os.replace(tmp, os.path.join(out, "size_study.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
