#!/usr/bin/env python3
"""A sweep of the critical-state ratio M against the particles' aspect ratio, written in Python on
hertzmorph.triaxial: the periodic triaxial test (the command line's defaults: quick scale, 400 kPa,
mu_prep 0.1, to 25 % axial strain) on custom ellipsoids of aspect ratio Omega and sphericity index
S = Omega^2 (the P series' line) at D_e = 6.3 mm, for each Omega and seed.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/sweep_m.py [--omegas 1,0.67,0.5,0.4,0.33]
        [--seeds 1] [--particles 500] [--strain 0.25] [--threads 0] [--kernel fast] [--out sweep_m]

Each run is a run directory OUT/omega_<Omega>_seed_<seed> (resumed from its checkpoint if it was
interrupted, kept if finished: run the script again to continue a sweep). Prints a table and writes
OUT/sweep.json and OUT/sweep_m.png (matplotlib, where it imports). A run at the defaults takes
minutes (docs/performance.md); --particles 150 --strain 0.02 is a quick look (about 30 s a run).
"""
import argparse
import json
import os
import statistics

import hertzmorph as hm


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--omegas", default="1,0.67,0.5,0.4,0.33", help="aspect ratios, comma-separated, each in (0, 1]")
    ap.add_argument("--seeds", type=int, default=1, help="seeds 1..N for each aspect ratio")
    ap.add_argument("--particles", type=int, default=None, help="bodies per sample (default: the quick scale's 500)")
    ap.add_argument("--strain", type=float, default=None, help="final axial strain (default: the command line's 0.25)")
    ap.add_argument("--threads", type=int, default=None, help="engine threads (default: every core)")
    ap.add_argument("--kernel", default=None, help="contact-law kernel (default: the command line's)")
    ap.add_argument("--out", default="sweep_m", help="output directory")
    a = ap.parse_args()
    try:
        omegas = [float(w) for w in a.omegas.split(",")]
    except ValueError:
        ap.error(f"--omegas = '{a.omegas}': give numbers separated by commas")
    if a.seeds < 1:
        ap.error(f"--seeds = {a.seeds}; valid range is [1, inf)")
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for omega in omegas:
        for seed in range(1, a.seeds + 1):
            out = os.path.join(a.out, f"omega_{omega:g}_seed_{seed}")
            summary_path = os.path.join(out, "summary.json")
            print(f"Omega {omega:g}, seed {seed}: {out}", flush=True)
            if os.path.isfile(summary_path):
                with open(summary_path) as f:
                    run = json.load(f)
            elif os.path.isfile(os.path.join(out, "checkpoint.hmc")):
                run = hm.resume_triaxial(out, threads=a.threads, progress=True)
            else:
                run = hm.triaxial(aspect_ratio=omega, sphericity=omega * omega, equivalent_diameter=0.0063, seed=seed,
                                  particles=a.particles, strain=a.strain, threads=a.threads, kernel=a.kernel, out=out,
                                  vtu=False, plots=False, progress=True)
            print()
            rows.append({"aspect_ratio": omega, "sphericity": omega * omega, "seed": seed,
                         "critical_state_ratio": run["critical_state_ratio"],
                         "peak_deviatoric_stress": run["peak"]["deviatoric_stress"], "kernel": run["kernel"],
                         "hertzmorph_revision": run["hertzmorph_revision"], "out": out})
    print(f"{'Omega':>6} {'S':>6} {'runs':>4} {'M mean':>8} {'M sd':>7} {'peak q (kPa)':>13}")
    table = []
    for omega in omegas:
        ms = [r["critical_state_ratio"] for r in rows if r["aspect_ratio"] == omega]
        qs = [r["peak_deviatoric_stress"] / 1e3 for r in rows if r["aspect_ratio"] == omega]
        sd = statistics.stdev(ms) if len(ms) > 1 else float("nan")
        table.append({"aspect_ratio": omega, "runs": len(ms), "M_mean": statistics.fmean(ms), "M_sd": sd,
                      "peak_q_kPa_mean": statistics.fmean(qs)})
        print(f"{omega:6.2f} {omega * omega:6.3f} {len(ms):4d} {statistics.fmean(ms):8.3f} {sd:7.3f} "
              f"{statistics.fmean(qs):13.0f}")
    with open(os.path.join(a.out, "sweep.json"), "w") as f:
        json.dump({"hertzmorph_version": hm.__version__, "runs": rows, "table": table}, f, indent=1)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print(f"wrote {a.out}/sweep.json (no matplotlib: no figure)")
        return
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.plot([r["aspect_ratio"] for r in rows], [r["critical_state_ratio"] for r in rows], "o", mfc="none", label="runs")
    ax.plot([t["aspect_ratio"] for t in table], [t["M_mean"] for t in table], "-", label="mean")
    ax.set_xlabel("aspect ratio Omega (S = Omega^2)")
    ax.set_ylabel("critical-state ratio M = q/p")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "sweep_m.png"), dpi=110)
    print(f"wrote {a.out}/sweep.json and sweep_m.png")


if __name__ == "__main__":
    main()
