"""Plot the Pareto fronts of `harness bench suite`: error against cost, each point labelled with its settings.

Usage:  python3 scripts/plot_bench.py BENCH_JSON OUT_DIR

Writes into OUT_DIR, each atomically (temporary file, then os.replace), one figure per section
present in BENCH_JSON:
  bench_impacts.png    contact duration, maximum overlap and restitution errors against wall seconds
                       per impact, labelled with the steps per contact time
  bench_narrow.png     depth error against ns per pair, warm and cold start, labelled with the
                       lambda tolerance
  bench_geometry.png   Eq 15 force error against seconds per step of the pair, exact and clumps
                       (labelled with the pebble count), tip to tip and side by side
  bench_triaxial.png   peak q and stress-ratio errors against wall seconds, labelled with I and N
The non-dominated points of each series (lower error for no more cost) are joined by a line.
Errors of exactly zero are drawn at 1e-16. Exit codes: 0 ok, 1 matplotlib missing, 2 bad input.
"""
import json
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.stderr.write("plot_bench.py: matplotlib is missing (Debian: apt install python3-matplotlib)\n")
    sys.exit(1)

FLOOR = 1e-16


def floor(value):
    return max(float(value), FLOOR)


def pareto(points):
    """The non-dominated (cost, error) points, by increasing cost."""
    front, best = [], float("inf")
    for cost, error in sorted(points):
        if error < best:
            front.append((cost, error))
            best = error
    return front


def series(ax, points, cost_key, error_key, label_key, name, marker, label_format="{}"):
    xs = [p[cost_key] for p in points]
    ys = [floor(p[error_key]) for p in points]
    ax.scatter(xs, ys, marker=marker, label=name, zorder=3)
    for p, x, y in zip(points, xs, ys):
        ax.annotate(label_format.format(p[label_key]), (x, y), textcoords="offset points", xytext=(4, 3), fontsize=7)
    front = pareto(list(zip(xs, ys)))
    ax.plot([c for c, _ in front], [e for _, e in front], linewidth=0.8, alpha=0.7)


def save(fig, path):
    temporary = path + ".tmp.png"
    fig.savefig(temporary, dpi=120, bbox_inches="tight")
    plt.close(fig)
    os.replace(temporary, path)


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    try:
        with open(argv[1]) as f:
            bench = json.load(f)
        results = bench["results"]
    except (OSError, ValueError, KeyError) as e:
        sys.stderr.write(f"plot_bench.py: cannot read {argv[1]}: {e}\n")
        return 2
    out = argv[2]
    title = f"hertzmorph {bench.get('version', '?')} on {bench.get('machine', '?')}"

    if "impacts" in results:
        fig, ax = plt.subplots(figsize=(7, 5))
        points = results["impacts"]
        for key, name, marker in (("contact_duration_error", "contact duration", "o"),
                                  ("max_overlap_error", "maximum overlap", "s"),
                                  ("restitution_error", "restitution", "^")):
            series(ax, points, "seconds", key, "steps_per_contact", name, marker)
        ax.set(xscale="log", yscale="log", xlabel="wall seconds per impact (median)",
               ylabel="relative error against the Hertz closed form",
               title="Impacts: two 6.3 mm spheres at 1 m/s, labels = steps per contact time")
        ax.legend()
        fig.suptitle(title, fontsize=8)
        save(fig, os.path.join(out, "bench_impacts.png"))

    if "narrow" in results:
        fig, ax = plt.subplots(figsize=(7, 5))
        for start, marker in (("warm", "o"), ("cold", "s")):
            points = [p for p in results["narrow"] if p["start"] == start]
            series(ax, points, "ns_per_pair", "depth_error", "lambda_tolerance", f"{start} start", marker, "{:.0e}")
        ax.set(xscale="linear", yscale="log", xlabel="ns per pair (median)",
               ylabel="relative depth error against a 1e-15 reference",
               title="Narrow phase: 1,024 P3 pairs at 2.5 um overlap, labels = lambda tolerance")
        ax.legend()
        fig.suptitle(title, fontsize=8)
        save(fig, os.path.join(out, "bench_narrow.png"))

    if "geometry" in results:
        fig, ax = plt.subplots(figsize=(7, 5))
        markers = iter("osv^D<>")
        for orientation in ("tip", "side"):
            for curvature in ("ellipsoid", "pebble"):
                points = [p for p in results["geometry"] if p["orientation"] == orientation and
                          (p["curvature"] == curvature or p["geometry"] == "exact")]
                if not points:
                    continue
                series(ax, points, "seconds_per_step", "hertz_force_error", "spheres",
                       f"{orientation}, clump curvature: {curvature}", next(markers))
        ax.set(xscale="log", yscale="log", xlabel="wall seconds per step of the pair (median)",
               ylabel="relative error of the Eq 15 force",
               title="Geometry: P3 pair, exact (label 0) against clumps (label = pebbles)")
        ax.legend(fontsize=7)
        fig.suptitle(title, fontsize=8)
        save(fig, os.path.join(out, "bench_geometry.png"))

    if "triaxial" in results:
        fig, ax = plt.subplots(figsize=(7, 5))
        points = [dict(p, label=f"I={p['inertial_number']:.1e}, N={p['particles']}") for p in results["triaxial"]
                  if not p.get("reference")]
        series(ax, points, "seconds", "peak_error", "label", "peak q", "o")
        series(ax, points, "seconds", "stress_ratio_error", "label", "mean q/p, 1-6 %", "s")
        ax.set(xscale="log", yscale="log", xlabel="wall seconds",
               ylabel="relative error against the reference (I = 2.5e-4, N = 100)",
               title="Triaxial: P3 to 6 % axial strain")
        ax.legend()
        fig.suptitle(title, fontsize=8)
        save(fig, os.path.join(out, "bench_triaxial.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
