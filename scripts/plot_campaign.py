"""Plot a hertzmorph triaxial campaign (Shape1-5, Size1-5, replicates) against the article's Section 4.

Usage:  python3 scripts/plot_campaign.py DIR

DIR is the output directory of `harness campaign`: DIR/campaign.json and the run
directories DIR/NAME/rep<k>/ (history.csv, summary.json, contacts_end.csv). The
run directories are found as DIR/NAME/rep<replicate>, not from the "directory"
recorded in campaign.json (which may be relative to where the campaign ran).
Writes into DIR, each atomically (temporary file in DIR, then os.replace):
  campaign_fig8_stress_strain.png  q against axial strain, every run (replicate 1 solid, others thin),
                                   Shape1-5 | Size1-5
  campaign_fig10_force_cdf.png     CDFs of F_n/<F_n> and F_t/<F_t> at the end of shearing, from each
                                   sample's first replicate's contacts_end.csv (normally rep1), Shape | Size
  campaign_fig11_contacts.png      mean contact force and strong-contact percentage per sample
                                   (mean +- sd bars), against the article's trend
  campaign_fig12_fabric.png        fabric anisotropy Delta at the snapshot strains (mean +- sd over the
                                   replicates' summary.json), Shape | Size
  campaign_table2_3.png            M (Table 2) and K_mor (Table 3): ours (mean +- sd) and the article's
A sample with no completed run (n = 0) is left out of the plots. A run whose
files are missing or unreadable is skipped with a warning on stderr. Exit codes:
0 ok, 1 matplotlib missing, 2 bad arguments or an unreadable/invalid campaign.json.
"""
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch
    import numpy as np
except ImportError:
    print(f"plot_campaign: matplotlib (with numpy) is not available to {sys.executable} "
          "(try /usr/bin/python3 with Debian's python3-matplotlib)", file=sys.stderr)
    sys.exit(1)

sys.dont_write_bytecode = True  # leave no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_triaxial as tx  # noqa: E402  (the readers and the atomic PNG writer)

PROG = "plot_campaign"
GROUPS = [("Shape", [f"Shape{i}" for i in range(1, 6)]), ("Size", [f"Size{i}" for i in range(1, 6)])]
ORDER = GROUPS[0][1] + GROUPS[1][1]
COLOURS = [plt.cm.viridis(x) for x in np.linspace(0.0, 0.85, 5)]  # index 0-4 within a group
GROUP_COLOUR = {"Shape": "tab:blue", "Size": "tab:orange"}
XPOS = {name: i + (1 if i >= 5 else 0) for i, name in enumerate(ORDER)}  # a gap between the groups


def warn(msg):
    tx.warn(msg)


def fail(msg):
    tx.fail(msg)


def stat(sample, key):
    """(mean, sd, n) of a {"mean","sd","n"} entry; n = 0 if absent or malformed."""
    s = sample.get(key)
    if not isinstance(s, dict):
        return 0.0, 0.0, 0
    try:
        n = int(s.get("n") or 0)
        mean = float(s.get("mean") if s.get("mean") is not None else float("nan"))
        sd = float(s.get("sd") if s.get("sd") is not None else 0.0)
    except (TypeError, ValueError):
        return 0.0, 0.0, 0
    return (mean, sd, n) if n > 0 and np.isfinite(mean) else (0.0, 0.0, 0)


def completed(sample):
    """Whether a sample has a completed run (campaign.json lists only completed runs; n counts them)."""
    if not runs_of(sample):
        return False
    return stat(sample, "particles")[2] > 0 if "particles" in sample else True


def runs_of(sample):
    runs = sample.get("runs")
    if not isinstance(runs, list):
        return []
    out = []
    for r in runs:
        if isinstance(r, dict) and isinstance(r.get("replicate"), (int, float)):
            out.append(r)
    return sorted(out, key=lambda r: r["replicate"])


def run_dir(root, name, run):
    return os.path.join(root, name, f"rep{int(run['replicate'])}")


def sample_label(sample, group):
    p = sample.get("particle") if isinstance(sample.get("particle"), dict) else {}
    name = sample["name"]
    try:
        if group == "Shape" and "aspect_ratio" in p:
            return f"{name} ($\\Omega$ = {float(p['aspect_ratio']):.2f})"
        if group == "Size" and "equivalent_diameter" in p:
            return f"{name} ($D_e$ = {1e3 * float(p['equivalent_diameter']):.1f} mm)"
    except (TypeError, ValueError):
        pass
    return name


class Campaign:
    def __init__(self, root, report):
        self.root = root
        self.report = report
        self.samples = {}
        for s in report["samples"]:
            if isinstance(s, dict) and isinstance(s.get("name"), str):
                self.samples[s["name"]] = s
        self._history, self._summary, self._contacts = {}, {}, {}

    def present(self, name):
        """The sample, if it has at least one completed run; else None."""
        s = self.samples.get(name)
        return s if s is not None and completed(s) else None

    def _load(self, cache, key, reader, path):
        if key not in cache:
            try:
                cache[key] = reader(path)
            except tx.InputError as e:
                warn(f"{e}; that run is left out of the figures that need it")
                cache[key] = None
        return cache[key]

    def _dir(self, name, run):
        """A sample that shares another's runs (Size3 = Shape3: "runs_of") reads them there."""
        owner = self.samples.get(name, {}).get("runs_of")
        return run_dir(self.root, owner if isinstance(owner, str) and owner else name, run)

    def history(self, name, run):
        d = self._dir(name, run)
        h = self._load(self._history, d, tx.read_history, os.path.join(d, "history.csv"))
        return tx.shearing_rows(h) if h is not None else None

    def summary(self, name, run):
        d = self._dir(name, run)
        return self._load(self._summary, d, tx.read_json, os.path.join(d, "summary.json"))

    def contacts_end(self, name, run):
        d = self._dir(name, run)
        return self._load(self._contacts, d, tx.read_contacts, os.path.join(d, "contacts_end.csv"))


def title_info(report):
    bits = [f"scale {report.get('scale', '?')}", f"convention {report.get('convention', '?')}"]
    spheres = report.get("clump_spheres")
    bits.append(f"clumps of {spheres}" if isinstance(spheres, (int, float)) and spheres > 0 else "exact ellipsoids")
    bits.append(f"{report.get('completed', '?')}/{report.get('runs', '?')} runs")
    return ", ".join(bits)


def fig8(c, out_dir):
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), layout="constrained", sharey=True)
    drawn = 0
    for ax, (group, names), letter in zip(axes, GROUPS, "ab"):
        for i, name in enumerate(names):
            s = c.present(name)
            if s is None:
                continue
            labelled = False
            for run in runs_of(s):
                h = c.history(name, run)
                if h is None or not h["axial_strain"].size:
                    continue
                first = not labelled
                ax.plot(100.0 * h["axial_strain"], h["deviatoric_stress"] / 1e3, color=COLOURS[i],
                        lw=1.6 if first else 0.8, alpha=1.0 if first else 0.45,
                        label=sample_label(s, group) if first else None)
                labelled = True
                drawn += 1
        ax.set(xlabel="Axial strain $\\varepsilon_a$ (%)")
        ax.set_xlim(left=0)
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
        ax.set_title(f"({letter}) {group}1-5", fontsize=11)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8, loc="lower right")
    axes[0].set_ylabel("Deviatoric stress $q$ (kPa)")
    if not drawn:
        plt.close(fig)
        warn("campaign_fig8_stress_strain.png not made: no readable history.csv")
        return
    r = c.report
    ratios = []
    art = r.get("article") if isinstance(r.get("article"), dict) else {}
    for key, label in (("peak_ratio_shape5_shape1", "Shape5/Shape1"), ("peak_ratio_size5_size1", "Size5/Size1")):
        v = r.get(key)
        if isinstance(v, (int, float)) and v > 0:
            a = art.get(key)
            a = f" (article {a[0]:g}-{a[1]:g})" if isinstance(a, list) and len(a) == 2 else ""
            ratios.append(f"{label} {v:.2f}{a}")
    sub = f"\npeak q ratio: {'; '.join(ratios)}" if ratios else ""
    fig.suptitle(f"Stress-strain curves, replicate 1 solid, others thin ({title_info(r)}){sub}", fontsize=10)
    tx.save(fig, out_dir, "campaign_fig8_stress_strain.png")


def fig10(c, out_dir):
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), layout="constrained", sharex="col", sharey=True)
    drawn = 0
    for row, (group, names) in enumerate(GROUPS):
        for i, name in enumerate(names):
            s = c.present(name)
            if s is None:
                continue
            for run in runs_of(s):  # normally rep1; the next replicate if its contacts_end.csv is unusable
                e = c.contacts_end(name, run)
                if e is None:
                    continue
                rep = int(run["replicate"])
                label = sample_label(s, group) + ("" if rep == 1 else f", rep{rep}")
                for col, column in enumerate(("normal_force", "tangential_force")):
                    cdf = tx.force_cdf(e[column])
                    if cdf is not None:
                        axes[row, col].step(cdf[0], cdf[1], where="post", color=COLOURS[i], lw=1.4, label=label)
                        drawn += 1
                break
    for row, (group, _) in enumerate(GROUPS):
        for col, (kind, sym) in enumerate((("Normal", "n"), ("Tangential", "t"))):
            ax = axes[row, col]
            ax.axvline(1.0, color="0.5", lw=0.8, ls=":")
            ax.set_title(f"({'abcd'[2 * row + col]}) {kind} force, {group}1-5", fontsize=10)
            ax.set(ylim=(0, 1.02))
            ax.set_xlim(left=0)
            ax.grid(alpha=0.3)
            if row == 1:
                ax.set_xlabel(f"$F_{sym} / \\langle F_{sym} \\rangle$ (-)")
            if col == 0:
                ax.set_ylabel("Cumulative probability (-)")
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=7, loc="lower right")
    if not drawn:
        plt.close(fig)
        warn("campaign_fig10_force_cdf.png not made: no readable contacts_end.csv")
        return
    fig.suptitle(f"Contact force CDFs at the end of shearing, replicate 1 ({title_info(c.report)})", fontsize=10)
    tx.save(fig, out_dir, "campaign_fig10_force_cdf.png")


def bar_panel(ax, c, key, scale, ylabel):
    """Bars (mean +- sd) at XPOS for the samples with runs; 'n = 0' noted where none."""
    for group, names in GROUPS:
        for name in names:
            s = c.samples.get(name)
            mean, sd, n = stat(s, key) if s is not None and c.present(name) is not None else (0.0, 0.0, 0)
            x = XPOS[name]
            if n == 0:
                ax.text(x, 0.0, "n = 0", ha="center", va="bottom", fontsize=7, color="0.4", rotation=90)
                continue
            ax.bar(x, scale * mean, width=0.7, color=GROUP_COLOUR[group], alpha=0.8,
                   yerr=scale * sd if n > 1 else None, capsize=3, ecolor="0.2")
    ax.set_xticks([XPOS[n] for n in ORDER], ORDER, rotation=45, fontsize=8)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3, axis="y")


def fig11(c, out_dir):
    if not any(c.present(n) for n in ORDER):
        warn("campaign_fig11_contacts.png not made: no sample has a completed run")
        return
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4.2), layout="constrained")
    bar_panel(ax, c, "mean_contact_force", 1.0, "Mean normal contact force $\\langle F_n \\rangle$ (N)")
    ax.set_title("(a) Mean contact force", fontsize=11)
    bar_panel(bx, c, "strong_contact_percent", 1.0, "Strong contacts, $F_n > \\langle F_n \\rangle$ (%)")
    art = c.report.get("article") if isinstance(c.report.get("article"), dict) else {}
    s1 = art.get("strong_contact_percent_shape1", 40.0)
    s5 = art.get("strong_contact_percent_shape5_at_least", 60.0)
    bx.plot([XPOS["Shape1"]], [s1], "D", color="k", mfc="none", ms=8, mew=1.5, label=f"article: ~{s1:g} % (spheres)")
    bx.plot([XPOS["Shape5"]], [s5], "^", color="k", mfc="none", ms=9, mew=1.5, label=f"article: > {s5:g} % (Shape5)")
    bx.set_ylim(0, 100)
    bx.legend(fontsize=8, loc="upper right")
    bx.set_title("(b) Strong contact fraction", fontsize=11)
    ax.legend(handles=[Patch(color=GROUP_COLOUR[g], alpha=0.8, label=f"{g}1-5") for g, _ in GROUPS], fontsize=8,
              loc="upper left")
    fig.suptitle(f"Contact forces in the critical state, mean $\\pm$ sd over replicates ({title_info(c.report)})\n"
                 f"article: strong contacts ~{s1:g} % for spheres (Shape1), rising to > {s5:g} % for Shape5",
                 fontsize=10)
    tx.save(fig, out_dir, "campaign_fig11_contacts.png")


def fabric_series(c, name, s):
    """[(strain %, mean Delta, sd, n)] over the replicates' summary fabric snapshots, matched at 0.1 % strain."""
    points = {}
    for run in runs_of(s):
        summary = c.summary(name, run)
        snaps = summary.get("fabric_anisotropy") if summary is not None else None
        if not isinstance(snaps, list):
            continue
        for p in snaps:
            if isinstance(p, dict) and isinstance(p.get("axial_strain"), (int, float)) \
                    and isinstance(p.get("value"), (int, float)):
                key = round(1000.0 * p["axial_strain"])
                points.setdefault(key, []).append((100.0 * p["axial_strain"], p["value"]))
    out = []
    for key in sorted(points):
        e, v = np.array(points[key]).T
        out.append((float(e.mean()), float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else 0.0, v.size))
    return out


def fig12(c, out_dir):
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), layout="constrained", sharey=True)
    drawn = 0
    for ax, (group, names), letter in zip(axes, GROUPS, "ab"):
        for i, name in enumerate(names):
            s = c.present(name)
            if s is None:
                continue
            series = fabric_series(c, name, s)
            if not series:
                continue
            e, v, sd, _ = zip(*series)
            ax.errorbar(e, v, yerr=sd, fmt="-o", color=COLOURS[i], ms=4, lw=1.3, capsize=2,
                        label=sample_label(s, group))
            drawn += 1
        ax.set(xlabel="Axial strain $\\varepsilon_a$ (%)")
        ax.set_xlim(left=0)
        ax.grid(alpha=0.3)
        ax.set_title(f"({letter}) {group}1-5", fontsize=11)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8, loc="upper left")
    axes[0].set_ylabel("Fabric anisotropy $\\Delta$ (-)")
    axes[0].set_ylim(bottom=0)
    if not drawn:
        plt.close(fig)
        warn("campaign_fig12_fabric.png not made: no readable summary.json fabric snapshots")
        return
    fig.suptitle(f"Fabric anisotropy at the snapshot strains, mean $\\pm$ sd over replicates ({title_info(c.report)})",
                 fontsize=10)
    tx.save(fig, out_dir, "campaign_fig12_fabric.png")


def table_panel(ax, c, key, article_key, ylabel):
    for group, names in GROUPS:
        xs = [XPOS[n] for n in names]
        art = [c.samples.get(n, {}).get(article_key) for n in names]
        pts = [(x, a) for x, a in zip(xs, art) if isinstance(a, (int, float))]
        if pts:
            ax.plot(*zip(*pts), "--o", color="0.35", mfc="none", ms=8, mew=1.3, lw=1.0,
                    label="article" if group == "Shape" else None)
        ours = []
        for n, x in zip(names, xs):
            mean, sd, k = stat(c.samples[n], key) if c.present(n) is not None else (0.0, 0.0, 0)
            if k:
                ours.append((x, mean, sd))
        if ours:
            x, m, sd = zip(*ours)
            ax.errorbar(x, m, yerr=sd, fmt="s", color=GROUP_COLOUR[group], ms=7, capsize=3, lw=1.3,
                        label=f"ours, {group}1-5")
    ax.set_xticks([XPOS[n] for n in ORDER], ORDER, rotation=45, fontsize=8)
    ax.set_ylabel(ylabel)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8, loc="upper left")
        return True
    return False


def table2_3(c, out_dir):
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4.2), layout="constrained")
    drawn = table_panel(ax, c, "critical_state_ratio", "critical_state_ratio_article",
                        "Critical-state ratio $M = q/p$ (-)")
    ax.set_title("(a) Table 2: critical-state ratio M", fontsize=11)
    drawn |= table_panel(bx, c, "stress_concentration_factor", "stress_concentration_factor_article",
                         "Stress concentration factor $K_{mor}$ (-)")
    if not drawn:
        plt.close(fig)
        warn("campaign_table2_3.png not made: neither our values nor the article's are in campaign.json")
        return
    bx.set_title("(b) Table 3: stress concentration factor $K_{mor}$", fontsize=11)
    fig.suptitle(f"Ours (mean $\\pm$ sd over replicates) against the article ({title_info(c.report)})", fontsize=10)
    tx.save(fig, out_dir, "campaign_table2_3.png")


def main(argv):
    if len(argv) != 2:
        fail("usage: plot_campaign.py DIR")
    out_dir = argv[1]
    if not os.path.isdir(out_dir):
        fail(f"campaign directory {out_dir!r} does not exist")
    path = os.path.join(out_dir, "campaign.json")
    try:
        report = tx.read_json(path)
    except tx.InputError as e:
        fail(str(e))
    if not isinstance(report.get("samples"), list) or not all(isinstance(s, dict) and isinstance(s.get("name"), str)
                                                            for s in report["samples"]):
        fail(f"invalid campaign report {path!r}: 'samples' is not a list of objects with a name")
    c = Campaign(out_dir, report)
    unknown = [n for n in c.samples if n not in ORDER]
    if unknown:
        warn(f"{path!r}: sample(s) {', '.join(unknown)} are not Shape1-5/Size1-5 and are not plotted")
    if not any(c.present(n) for n in ORDER):
        warn(f"{path!r}: no sample has a completed run; the figures will be empty or skipped")
    try:
        fig8(c, out_dir)
        fig10(c, out_dir)
        fig11(c, out_dir)
        fig12(c, out_dir)
        table2_3(c, out_dir)
    except (KeyError, TypeError, ValueError, AttributeError) as e:
        fail(f"invalid campaign report {path!r}: missing or bad field {e!r}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
