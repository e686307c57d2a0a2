#!/usr/bin/env python3
"""The article's Figs 3-6 from Python: the two-particle test's forces against the particle's aspect
ratio (P1-P5, Figs 3 and 5) and size (S1-S5, Figs 4 and 6), the analytic curves of Eqs 13-26 from
hertzmorph.twoparticle_theory and the DEM points from hertzmorph.validate(), both conventions.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/figs3_6.py [OUT.png]

The core is five lines: the theory along a line of shapes, and the DEM run of every library shape.

    import numpy as np, hertzmorph as hm
    omegas = np.linspace(0.33, 1.0, 60)                                     # the P series: S = Omega^2
    theory = [hm.twoparticle_theory(w, w * w, 0.0063, "paper") for w in omegas]
    dem = {(c["shape"]["name"], c["convention"]): c for c in hm.validate()["cases"]}
    forces = [t["hertz_force"] for t in theory]                             # Fig 3's curve, N

Writes OUT.png (default figs3_6.png): four panels, lines the theory, markers the DEM.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hertzmorph as hm  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "figs3_6.png"
report = hm.validate()
dem = {(c["shape"]["name"], c["convention"]): c for c in report["cases"]}
omegas = np.linspace(0.33, 1.0, 60)       # aspect ratio, with S = Omega^2 as the P series
diameters = np.linspace(0.0036, 0.0090, 60)  # m, at Omega 0.5, S 0.25 as the S series
styles = {"paper": "tab:blue", "hertz": "tab:red"}
panels = [  # (axis, x values, theory at x, library shapes, x of a shape, forces, title)
    ("normal", omegas, lambda x, c: hm.twoparticle_theory(x, x * x, 0.0063, c), ["P1", "P2", "P3", "P4", "P5"],
     lambda s: s["aspect_ratio"], (("hertz_force", "normal", "hertz", "F_H (Eq 15)"),
                                   ("normal_dashpot_force", "normal", "dashpot", "F_dn (Eq 19)")), "Fig 3: normal, shape"),
    ("normal", diameters, lambda x, c: hm.twoparticle_theory(0.5, 0.25, x, c), ["S1", "S2", "S3", "S4", "S5"],
     lambda s: s["equivalent_diameter"], (("hertz_force", "normal", "hertz", "F_H (Eq 15)"),
                                          ("normal_dashpot_force", "normal", "dashpot", "F_dn (Eq 19)")), "Fig 4: normal, size"),
    ("tangential", omegas, lambda x, c: hm.twoparticle_theory(x, x * x, 0.0063, c), ["P1", "P2", "P3", "P4", "P5"],
     lambda s: s["aspect_ratio"], (("shear_elastic_force", "tangential", "elastic", "F_s (Eq 23)"),
                                   ("shear_dashpot_force", "tangential", "dashpot", "F_ds (Eq 26)")), "Fig 5: tangential, shape"),
    ("tangential", diameters, lambda x, c: hm.twoparticle_theory(0.5, 0.25, x, c), ["S1", "S2", "S3", "S4", "S5"],
     lambda s: s["equivalent_diameter"], (("shear_elastic_force", "tangential", "elastic", "F_s (Eq 23)"),
                                          ("shear_dashpot_force", "tangential", "dashpot", "F_ds (Eq 26)")), "Fig 6: tangential, size"),
]
fig, axes = plt.subplots(2, 2, figsize=(11, 8))
for ax, (_, xs, theory, names, x_of, forces, title) in zip(axes.T.flat, panels):
    for convention, colour in styles.items():
        curves = [theory(x, convention) for x in xs]
        for (key, section, dem_key, label), line in zip(forces, ("-", "--")):
            ax.plot(xs, [c[key] for c in curves], line, color=colour, label=f"{label}, {convention}")
            points = [dem[(n, convention)] for n in names if (n, convention) in dem]
            ax.plot([x_of(p["shape"]) for p in points], [p[section][dem_key]["dem"] for p in points], "o",
                    color=colour, mfc="none")
    ax.set_title(title)
    ax.set_xlabel("aspect ratio Omega (S = Omega^2)" if xs is omegas else "equivalent diameter D_e (m)")
    ax.set_ylabel("force (N)")
    ax.legend(fontsize=7)
fig.suptitle(f"two-particle test: lines Eqs 13-26, circles DEM (hertzmorph {hm.__version__}, kernel {report['kernel']})")
fig.tight_layout()
fig.savefig(out, dpi=110)
worst = report["max_rel_error"]
print(f"wrote {out}; the DEM against the theory: largest relative error {worst:.2e} (tolerance {report['tolerance']})")
sys.exit(0 if report["passed"] else 1)
