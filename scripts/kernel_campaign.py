#!/usr/bin/env python3
"""The table of scripts/kernel_campaign.sh: for each sample run under both kernels, the critical-state
ratio M of every seed, the mean and its standard error per kernel, their difference and twice its
standard error sqrt(se_batch^2 + se_fast^2); the difference is "within" when it is at most that.
Also the peak deviatoric stress, the same way. Reads OUT/<kernel>/<sample>/<sample>/rep*/summary.json;
writes DOCS/kernels.md and DOCS/kernels.json.

Usage: scripts/kernel_campaign.py OUT DOCS
"""
import glob
import json
import math
import os
import statistics
import sys

KERNELS = ("batch", "fast")


def runs(out, kernel, sample):
    found = []
    for path in sorted(glob.glob(os.path.join(out, kernel, sample, sample, "rep*", "summary.json"))):
        with open(path) as f:
            j = json.load(f)
        if j.get("kernel") != kernel:
            sys.exit(f"kernel_campaign.py: {path} ran kernel {j.get('kernel')}, expected {kernel}")
        found.append({"replicate": int(os.path.basename(os.path.dirname(path))[3:]), "seed": j["inputs"]["seed"],
                      "M": j["critical_state_ratio"], "peak_q_kPa": j["peak"]["deviatoric_stress"] / 1e3,
                      "kernel_version": j["kernel_version"], "revision": j["hertzmorph_revision"],
                      "wall_time_s": j["wall_time"]})
    return found


def stats(values):
    n = len(values)
    mean = statistics.fmean(values)
    sd = statistics.stdev(values) if n > 1 else float("nan")
    return {"n": n, "mean": mean, "sd": sd, "se": sd / math.sqrt(n)}


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    out, docs = sys.argv[1:]
    samples = sorted({os.path.basename(p) for k in KERNELS for p in glob.glob(os.path.join(out, k, "*"))
                      if os.path.isdir(p)})
    table = []
    for sample in samples:
        per = {k: runs(out, k, sample) for k in KERNELS}
        if not all(per.values()):
            print(f"kernel_campaign.py: {sample}: runs under {', '.join(k for k in KERNELS if not per[k])} missing; "
                  "left out", file=sys.stderr)
            continue
        seeds = {k: [r["seed"] for r in per[k]] for k in KERNELS}
        row = {"sample": sample, "runs": per, "same_seeds": seeds["batch"] == seeds["fast"]}
        for quantity in ("M", "peak_q_kPa"):
            s = {k: stats([r[quantity] for r in per[k]]) for k in KERNELS}
            difference = s["fast"]["mean"] - s["batch"]["mean"]
            bound = 2.0 * math.sqrt(s["batch"]["se"] ** 2 + s["fast"]["se"] ** 2)
            row[quantity] = {"batch": s["batch"], "fast": s["fast"], "difference": difference,
                             "twice_standard_error": bound, "within": abs(difference) <= bound}
        table.append(row)
    if not table:
        sys.exit(f"kernel_campaign.py: no sample under both kernels in {out}")
    revisions = sorted({r["revision"] for row in table for k in KERNELS for r in row["runs"][k]})
    versions = {k: sorted({r["kernel_version"] for row in table for r in row["runs"][k]}) for k in KERNELS}
    lines = ["# The fast kernel against the reference, over a campaign", "",
             "`scripts/kernel_campaign.sh`: the dense periodic campaign (500 particles, compaction at friction 0, "
             "shearing at 0.3 to 25 % axial strain) under `batch` (reference) and `fast`, the same seeds for both. "
             f"Revision {', '.join(revisions)}; kernel versions: batch {versions['batch']}, fast {versions['fast']}. "
             "Mean ± standard error over the seeds; the difference of the means is within when it is at most "
             "2 √(se_batch² + se_fast²).", "",
             "| sample | seeds | M batch | M fast | difference | 2 se | within | peak q batch (kPa) | peak q fast (kPa) | difference | 2 se | within |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for row in table:
        m, q = row["M"], row["peak_q_kPa"]
        lines.append(
            f"| {row['sample']} | {m['batch']['n']} + {m['fast']['n']}{'' if row['same_seeds'] else ' (seeds differ)'} | "
            f"{m['batch']['mean']:.3f} ± {m['batch']['se']:.3f} | {m['fast']['mean']:.3f} ± {m['fast']['se']:.3f} | "
            f"{m['difference']:+.3f} | {m['twice_standard_error']:.3f} | {'yes' if m['within'] else 'no'} | "
            f"{q['batch']['mean']:.0f} ± {q['batch']['se']:.0f} | {q['fast']['mean']:.0f} ± {q['fast']['se']:.0f} | "
            f"{q['difference']:+.1f} | {q['twice_standard_error']:.1f} | {'yes' if q['within'] else 'no'} |")
    lines += ["", "Per seed (M batch / fast):", ""]
    for row in table:
        pairs = ", ".join(f"{b['M']:.3f} / {f['M']:.3f}" for b, f in zip(row["runs"]["batch"], row["runs"]["fast"]))
        lines.append(f"- {row['sample']}: {pairs}")
    os.makedirs(docs, exist_ok=True)
    with open(os.path.join(docs, "kernels.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(docs, "kernels.json"), "w") as f:
        json.dump({"revisions": revisions, "kernel_versions": versions, "samples": table}, f, indent=1)
    print("\n".join(lines))
    print(f"wrote {os.path.join(docs, 'kernels.md')} and kernels.json")


if __name__ == "__main__":
    main()
