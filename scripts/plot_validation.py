"""Plot the hertzmorph two-particle validation in the manner of the article's Figs 3-6.

Usage:  python3 scripts/plot_validation.py DIR/validation.json OUT_DIR

Reads the report written by `harness validate --out DIR` and writes, each
atomically (temporary file in OUT_DIR, then os.replace), four PNG figures:
  fig3_normal_vs_shape.png       Hertz (Eq 15) and normal dashpot (Eq 19) force vs aspect ratio (P1-P5)
  fig4_normal_vs_size.png        the same vs equivalent diameter (S1-S5)
  fig5_tangential_vs_shape.png   tangential elastic (Eq 23) and dashpot (Eq 26) force vs aspect ratio
  fig6_tangential_vs_size.png    the same vs equivalent diameter
DEM results are markers, theory curves are lines, one colour per force
convention ("paper", "hertz"). Exit codes: 0 ok, 1 matplotlib missing,
2 bad arguments or an unreadable/invalid report.
"""
import json
import os
import sys
import tempfile

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print(f"plot_validation: matplotlib is not available to {sys.executable} "
          "(try /usr/bin/python3 with Debian's python3-matplotlib)", file=sys.stderr)
    sys.exit(1)

STYLE = {"paper": ("tab:blue", "o"), "hertz": ("tab:red", "s")}  # colour, DEM marker
PANELS = {  # (section, quantity) in a case -> curve key, y label, equation
    "normal": [(("normal", "hertz"), "hertz", "Hertz normal force $F_H$ (N)", "Eq 15"),
               (("normal", "dashpot"), "normal_dashpot", "Normal dashpot force $F_{dn}$ (N)", "Eq 19")],
    "tangential": [(("tangential", "elastic"), "shear_elastic", "Tangential elastic force $F_s$ (N)", "Eq 23"),
                   (("tangential", "dashpot"), "shear_dashpot", "Tangential dashpot force $F_{ds}$ (N)", "Eq 26")],
}
AXES = {  # x choice -> names, curve list key, x value of a case/curve point, x label
    "shape": (["P1", "P2", "P3", "P4", "P5"], "against_aspect_ratio",
              lambda p: p["aspect_ratio"], "Aspect ratio $\\Omega$ (-)"),
    "size": (["S1", "S2", "S3", "S4", "S5"], "against_equivalent_diameter",
             lambda p: 1e3 * p["equivalent_diameter"], "Equivalent diameter $D_e$ (mm)"),
}


def fail(msg):
    print(f"plot_validation: {msg}", file=sys.stderr)
    sys.exit(2)


def select(cases, names, conv):
    """Cases of one convention named in `names`, in that order; any present name is used."""
    by_name = {c["shape"]["name"]: c for c in cases if c["convention"] == conv}
    return [by_name[n] for n in names if n in by_name]


def panel(ax, report, x_choice, spec, letter):
    names, curve_key, xval, xlabel = AXES[x_choice]
    (section, quantity), ckey, ylabel, eq = spec
    worst, labels = 0.0, {}
    for conv, (colour, marker) in STYLE.items():
        curve = report.get("theory_curves", {}).get(conv, {}).get(curve_key, [])
        if curve:
            ax.plot([xval(p) for p in curve], [p[ckey] for p in curve], "-" if conv == "paper" else "--",
                    color=colour, lw=1.4, label=f"theory ({conv})")
        sel = select(report["cases"], names, conv)
        if sel:  # hollow markers, so coinciding conventions stay visible
            ax.plot([xval(c["shape"]) for c in sel], [c[section][quantity]["dem"] for c in sel], marker,
                    color=colour, mfc="none", ms=8 if conv == "paper" else 11, mew=1.5, label=f"DEM ({conv})")
            worst = max([worst] + [abs(c[section][quantity]["rel_error"]) for c in sel])
            for c in sel:
                top_y = max(d[section][quantity]["dem"] for d in report["cases"]
                            if d["shape"]["name"] == c["shape"]["name"])
                labels[c["shape"]["name"]] = (xval(c["shape"]), top_y)
    for name, xy in labels.items():  # particle names above the highest marker at each x
        ax.annotate(name, xy, textcoords="offset points", xytext=(0, 9), ha="center", fontsize=7, color="0.35")
    ax.set_title(f"({letter}) {ylabel.split(' $')[0]}, {eq}", fontsize=11)
    ax.set(xlabel=xlabel, ylabel=ylabel)
    ax.grid(alpha=0.3)
    ax.margins(y=0.12)
    ax.text(0.98, 0.03, f"max rel. error {worst:.1e}", transform=ax.transAxes, ha="right", va="bottom",
            fontsize=8, bbox=dict(boxstyle="round", fc="white", ec="0.7"))
    ax.legend(fontsize=8, loc="upper left")
    shape_cases = select(report["cases"], names, "paper") or select(report["cases"], names, "hertz")
    if x_choice == "shape" and shape_cases:  # sphericity S on a secondary axis at the particles
        top = ax.secondary_xaxis("top")
        top.set_xticks([c["shape"]["aspect_ratio"] for c in shape_cases],
                       [f"{c['shape']['sphericity']:.2f}" for c in shape_cases], fontsize=8)
        top.set_xlabel("Sphericity $S$ (-)", fontsize=9)


def save(fig, out_dir, name):
    fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".png", dir=out_dir)
    try:
        with os.fdopen(fd, "wb") as f:
            fig.savefig(f, format="png", dpi=150)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; give the usual permissions
        os.replace(tmp, os.path.join(out_dir, name))
    except BaseException:
        os.unlink(tmp)
        raise
    plt.close(fig)
    print(f"wrote {os.path.join(out_dir, name)}")


def main(argv):
    if len(argv) != 3:
        fail("usage: plot_validation.py DIR/validation.json OUT_DIR")
    report_path, out_dir = argv[1], argv[2]
    if not os.path.isdir(out_dir):
        fail(f"output directory {out_dir!r} does not exist")
    try:
        with open(report_path, encoding="utf-8") as f:
            report = json.load(f)
        cases = report["cases"]
        if not isinstance(cases, list) or not all(isinstance(c, dict) and "shape" in c for c in cases):
            raise ValueError("'cases' is not a list of case objects")
    except (OSError, ValueError, KeyError, TypeError) as e:
        fail(f"cannot read validation report {report_path!r}: {e!r}")
    try:
        shapes = select(cases, AXES["shape"][0], "paper") or select(cases, AXES["shape"][0], "hertz")
        d_e = f" ($D_e$ = {1e3 * shapes[0]['shape']['equivalent_diameter']:.1f} mm)" if shapes else ""
        figures = [("fig3_normal_vs_shape.png", "normal", "shape", "Normal force against particle shape" + d_e),
                   ("fig4_normal_vs_size.png", "normal", "size", "Normal force against particle size"),
                   ("fig5_tangential_vs_shape.png", "tangential", "shape",
                    "Tangential force against particle shape" + d_e),
                   ("fig6_tangential_vs_size.png", "tangential", "size", "Tangential force against particle size")]
        for name, kind, x_choice, title in figures:
            fig, axes = plt.subplots(1, 2, figsize=(11, 4.6), layout="constrained")
            for ax, spec, letter in zip(axes, PANELS[kind], "ab"):
                panel(ax, report, x_choice, spec, letter)
            fig.suptitle(title)
            save(fig, out_dir, name)
    except (KeyError, TypeError, ValueError) as e:
        fail(f"invalid validation report {report_path!r}: missing or bad field {e!r}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
