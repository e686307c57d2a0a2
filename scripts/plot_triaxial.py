"""Plot one hertzmorph triaxial test in the manner of the article's Figs 8-12.

Usage:  python3 scripts/plot_triaxial.py DIR

DIR is the output directory of one `harness triaxial` run; the script reads
DIR/history.csv, DIR/summary.json and, where present, DIR/contacts_start.csv
and DIR/contacts_end.csv, and writes into DIR, each atomically (temporary file
in DIR, then os.replace), these PNG figures:
  fig8_stress_strain.png    deviatoric stress q and volumetric strain against axial strain,
                            peak marked, critical-state window shaded
  fig9_force_chains.png     contact force network before and after shearing, projected on x-z
                            (needs contacts_start.csv and/or contacts_end.csv)
  fig10_force_cdf.png       CDFs of the normal and tangential contact forces, F/<F>, at the end
                            (contacts_end.csv, else the summary's contact_force_cdf)
  fig11_contact_forces.png  mean normal and tangential contact force, strong-contact percentage
  fig12_fabric.png          fabric anisotropy Delta (history and the summary's snapshots)
  stress_check.png          wall and contact-average principal stresses against the confining pressure
Strain plots use the rows of history.csv whose stage is "shearing". The data are
SI (Pa, N, m, strains as fractions, compression positive); the plots use kPa,
N, mm and %. A missing contacts file only skips what needs it (with a warning
on stderr). Exit codes: 0 ok, 1 matplotlib missing, 2 bad arguments or an
unreadable/invalid input file.

The readers (read_history, read_contacts, read_json, force_cdf) and save() are
also used by plot_campaign.py; they raise InputError rather than exit.
"""
import csv
import io
import json
import os
import sys
import tempfile

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection
    from matplotlib.colors import LinearSegmentedColormap, Normalize
    import numpy as np
except ImportError:
    print(f"plot_triaxial: matplotlib (with numpy) is not available to {sys.executable} "
          "(try /usr/bin/python3 with Debian's python3-matplotlib)", file=sys.stderr)
    sys.exit(1)

PROG = "plot_triaxial"
DPI = 110
PNG_BUDGET = 140_000  # bytes; figures are kept under this where possible
# The columns the figures use (history.csv and the contacts files have more; those are not needed).
HISTORY_COLUMNS = ["stage", "axial_strain", "volumetric_strain", "sigma1_wall", "sigma3_wall", "sigma1_contact",
                   "sigma3_contact", "deviatoric_stress", "fabric_anisotropy", "mean_normal_force",
                   "mean_tangential_force", "strong_contact_fraction"]
CONTACT_COLUMNS = ["x1", "z1", "x2", "z2", "normal_force", "tangential_force"]
# Darker for stronger: the upper 75 % of matplotlib's Greys.
CHAIN_CMAP = LinearSegmentedColormap.from_list("chains", plt.cm.Greys(np.linspace(0.25, 1.0, 64)))


class InputError(Exception):
    """An input file that is missing, unreadable or not in the expected form."""


def warn(msg, prog=PROG):
    print(f"{prog}: warning: {msg}", file=sys.stderr)


def fail(msg, prog=PROG):
    print(f"{prog}: {msg}", file=sys.stderr)
    sys.exit(2)


def read_csv_columns(path, required, text_columns=()):
    """Numeric columns of a CSV file with a header row, as {name: np.array}; text columns stay lists of str."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            # Lines starting with '#' (the provenance line hertzmorph writes first) are comments.
            reader = csv.reader(line for line in f if not line.startswith("#"))
            header = next(reader, None)
            if header is None:
                raise InputError(f"{path!r} is empty")
            header = [h.strip() for h in header]
            missing = [c for c in required if c not in header]
            if missing:
                raise InputError(f"{path!r} lacks the column(s) {', '.join(missing)}")
            index = {c: header.index(c) for c in required}
            data = {c: [] for c in required}
            for line, row in enumerate(reader, start=2):
                if not row or all(not cell.strip() for cell in row):
                    continue
                if len(row) < len(header):
                    raise InputError(f"{path!r} line {line}: {len(row)} fields, expected {len(header)}")
                for c, i in index.items():
                    cell = row[i].strip()
                    if c in text_columns:
                        data[c].append(cell)
                    else:
                        try:
                            data[c].append(float(cell))
                        except ValueError:
                            raise InputError(f"{path!r} line {line}: column {c} is not a number: {cell!r}") from None
    except OSError as e:
        raise InputError(f"cannot read {path!r}: {e.strerror or e}") from None
    except (UnicodeDecodeError, csv.Error) as e:
        raise InputError(f"cannot parse {path!r}: {e}") from None
    return {c: (v if c in text_columns else np.asarray(v, dtype=float)) for c, v in data.items()}


def read_history(path):
    """history.csv as columns; adds 'shearing', a boolean mask of the shearing rows."""
    h = read_csv_columns(path, HISTORY_COLUMNS, text_columns=("stage",))
    h["shearing"] = np.array([s == "shearing" for s in h["stage"]], dtype=bool)
    return h


def shearing_rows(h):
    """The shearing rows of a history, as a dict of arrays (text columns dropped)."""
    m = h["shearing"]
    return {c: v[m] for c, v in h.items() if isinstance(v, np.ndarray) and c != "shearing"}


def read_contacts(path):
    return read_csv_columns(path, CONTACT_COLUMNS)


def read_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            value = json.load(f)
    except OSError as e:
        raise InputError(f"cannot read {path!r}: {e.strerror or e}") from None
    except ValueError as e:  # JSONDecodeError, UnicodeDecodeError
        raise InputError(f"{path!r} is not valid JSON: {e}") from None
    if not isinstance(value, dict):
        raise InputError(f"{path!r} does not hold a JSON object")
    return value


def force_cdf(forces):
    """Empirical CDF of forces normalised by their mean: (sorted F/<F>, P(F' <= F)); None if empty or mean 0."""
    f = np.sort(np.asarray(forces, dtype=float))
    if f.size == 0 or not np.isfinite(f).all() or f.mean() <= 0.0:
        return None
    return f / f.mean(), np.arange(1, f.size + 1) / f.size


def summary_cdf(points):
    """The summary's [[F, P], ...] as normalised arrays; the mean is integrated from the quantiles."""
    try:
        f = np.array([float(p[0]) for p in points])
        p = np.array([float(p[1]) for p in points])
    except (TypeError, ValueError, IndexError):
        return None
    if f.size == 0:
        return None
    mean = f[0] * p[0] + np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(p))
    return (f / mean, p) if mean > 0.0 else None


def png_bytes(fig, budget=PNG_BUDGET):
    """The figure as PNG bytes, reduced to a colour palette (no visible change for line plots, several times
    smaller); dense figures (force networks) get fewer colours, then a lower dpi, until under `budget` bytes.
    Falls back to matplotlib's own RGBA PNG if Pillow fails."""
    try:
        from PIL import Image
        no_dither = getattr(getattr(Image, "Dither", Image), "NONE", 0)
    except ImportError:
        Image = None
    data = b""
    dpis = (DPI, 0.8 * DPI, 0.65 * DPI)
    for dpi in dpis:
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=dpi)
        data = buf.getvalue()
        if Image is None:
            if len(data) <= budget:
                break
            continue
        try:
            rgb = Image.open(io.BytesIO(data)).convert("RGB")
            for colors in (256, 64, 32) if dpi != dpis[-1] else (256, 64, 32, 16):
                small = io.BytesIO()
                rgb.quantize(colors=colors, dither=no_dither).save(small, format="PNG", optimize=True)
                if small.tell() < len(data):
                    data = small.getvalue()
                if len(data) <= budget:
                    return data
        except Exception:  # any Pillow problem: keep matplotlib's own PNG
            pass
    return data


def save(fig, out_dir, name):
    """Writes fig as out_dir/name atomically: a temporary file in out_dir, then os.replace."""
    data = png_bytes(fig)
    fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".png", dir=out_dir)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; give the usual permissions
        os.replace(tmp, os.path.join(out_dir, name))
    except BaseException:
        os.unlink(tmp)
        raise
    finally:
        plt.close(fig)
    print(f"wrote {os.path.join(out_dir, name)}")


# ---------------------------------------------------------------------------------------------------------------
# The figures of one run.

def run_label(summary):
    sample = summary.get("sample") or {}
    name = sample.get("name", "?")
    n = sample.get("particles")
    parts = f"{name}, {int(n)} particles" if isinstance(n, (int, float)) else name
    inputs = summary.get("inputs") or {}
    p = summary.get("confining_pressure")
    extra = [f"$\\sigma_3$ = {p / 1e3:.0f} kPa" if isinstance(p, (int, float)) else None,
             f"convention {inputs['convention']}" if "convention" in inputs else None,
             f"geometry {inputs['geometry']}" if "geometry" in inputs else None]
    extra = [e for e in extra if e]
    return parts + (f" ({', '.join(extra)})" if extra else "")


def critical_window(summary):
    w = summary.get("critical_state_window")
    if isinstance(w, (list, tuple)) and len(w) == 2 and all(isinstance(x, (int, float)) for x in w) and w[1] > w[0]:
        return 100.0 * w[0], 100.0 * w[1]
    return None


def fig8(s, summary, out_dir):
    eps = 100.0 * s["axial_strain"]
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
    ax.plot(eps, s["deviatoric_stress"] / 1e3, "-", color="tab:blue", lw=1.5, label="$q = \\sigma_1 - \\sigma_3$")
    bx.plot(eps, 100.0 * s["volumetric_strain"], "-", color="tab:green", lw=1.5)
    window = critical_window(summary)
    if window:
        m = summary.get("critical_state_ratio")
        label = "critical-state window" + (f" (M = {m:.3f})" if isinstance(m, (int, float)) else "")
        for a in (ax, bx):
            a.axvspan(*window, color="0.85", alpha=0.6, lw=0, label=label if a is ax else None)
        inside = (eps >= window[0] - 1e-9) & (eps <= window[1] + 1e-9)
        if inside.any():
            q_cs = float(np.mean(s["deviatoric_stress"][inside])) / 1e3
            ax.plot(window, [q_cs, q_cs], ":", color="0.3", lw=1.2, label=f"mean q in window = {q_cs:.0f} kPa")
    peak = summary.get("peak") or {}
    if isinstance(peak.get("deviatoric_stress"), (int, float)) and isinstance(peak.get("axial_strain"), (int, float)):
        pe, pq = 100.0 * peak["axial_strain"], peak["deviatoric_stress"] / 1e3
        ax.plot([pe], [pq], "*", color="tab:red", ms=12, label=f"peak q = {pq:.0f} kPa at {pe:.2f} %")
    ax.set(xlabel="Axial strain $\\varepsilon_a$ (%)", ylabel="Deviatoric stress $q$ (kPa)")
    ax.set_title("(a) Deviatoric stress", fontsize=11)
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=8, loc="lower right")
    bx.axhline(0.0, color="0.5", lw=0.8)
    bx.set(xlabel="Axial strain $\\varepsilon_a$ (%)", ylabel="Volumetric strain $\\varepsilon_v$ (%, compression +)")
    bx.set_title("(b) Volumetric strain", fontsize=11)
    for a in (ax, bx):
        a.set_xlim(left=0)
        a.grid(alpha=0.3)
    fig.suptitle(f"Stress-strain response: {run_label(summary)}", fontsize=11)
    save(fig, out_dir, "fig8_stress_strain.png")


def chain_panel(ax, c, fmax, title):
    f = c["normal_force"]
    order = np.argsort(f)  # strongest drawn last, on top
    seg = np.stack([np.column_stack([c["x1"], c["z1"]]), np.column_stack([c["x2"], c["z2"]])], axis=1)[order] * 1e3
    r = f[order] / fmax
    ax.add_collection(LineCollection(seg, linewidths=0.2 + 3.0 * r, colors=CHAIN_CMAP(r), capstyle="round"))
    ax.set_title(title, fontsize=10)


def fig9(contacts, s, out_dir, summary):
    (start, start_path), (end, end_path) = contacts
    present = [c for c in (start, end) if c is not None and c["normal_force"].size]
    fmax = max((float(c["normal_force"].max()) for c in present), default=0.0)
    if fmax <= 0.0:
        warn("fig9_force_chains.png not made: no load-bearing contacts")
        return
    # A fixed layout: the constrained layout engine misplaces equal-aspect shared axes here.
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.6), sharex=True, sharey=True)
    fig.subplots_adjust(left=0.07, right=0.87, bottom=0.11, top=0.83, wspace=0.12)
    final = 100.0 * s["axial_strain"][-1] if s["axial_strain"].size else float("nan")
    for ax, c, path, when in zip(axes, (start, end), (start_path, end_path),
                                 ("(a) before shearing", f"(b) after shearing, $\\varepsilon_a$ = {final:.1f} %")):
        if c is None:
            ax.text(0.5, 0.5, "no data", transform=ax.transAxes, ha="center", va="center", color="0.4")
            ax.set_title(f"{when}\n{os.path.basename(path)} missing", fontsize=10)
        else:
            chain_panel(ax, c, fmax, f"{when}\n{c['normal_force'].size} contacts, max $F_n$ = "
                        f"{c['normal_force'].max():.1f} N")
        ax.set(xlabel="x (mm)")
    xs = np.concatenate([np.concatenate([c["x1"], c["x2"]]) for c in present]) * 1e3
    zs = np.concatenate([np.concatenate([c["z1"], c["z2"]]) for c in present]) * 1e3
    pad = 0.04 * max(xs.max() - xs.min(), zs.max() - zs.min(), 1e-9)
    axes[0].set(xlim=(xs.min() - pad, xs.max() + pad), ylim=(zs.min() - pad, zs.max() + pad))
    for ax in axes:
        ax.set_aspect("equal", adjustable="box")
    axes[0].set_ylabel("z (mm), axial direction")
    sm = plt.cm.ScalarMappable(norm=Normalize(0.0, fmax), cmap=CHAIN_CMAP)
    fig.colorbar(sm, cax=fig.add_axes([0.9, 0.17, 0.015, 0.6]), label="Normal contact force $F_n$ (N)")
    fig.suptitle(f"Force chains (x-z projection, width $\\propto F_n$): {run_label(summary)}", fontsize=11)
    save(fig, out_dir, "fig9_force_chains.png")


def fig10(contacts, summary, out_dir):
    (start, _), (end, _) = contacts
    kinds = [("normal_force", "normal", "(a) Normal contact force", "$F_n / \\langle F_n \\rangle$ (-)"),
             ("tangential_force", "tangential", "(b) Tangential contact force", "$F_t / \\langle F_t \\rangle$ (-)")]
    curves = []
    for column, key, _, _ in kinds:
        if end is not None:
            curves.append((force_cdf(end[column]), "end of shearing (contacts_end.csv)"))
        else:
            curves.append((summary_cdf((summary.get("contact_force_cdf") or {}).get(key, [])),
                           "end of shearing (summary.json)"))
    if all(c is None for c, _ in curves):
        warn("fig10_force_cdf.png not made: neither contacts_end.csv nor the summary's contact_force_cdf is usable")
        return
    if end is None:
        warn("contacts_end.csv missing: fig10_force_cdf.png uses the summary's contact_force_cdf")
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
    for ax, (column, _, title, xlabel), (cdf, label) in zip(axes, kinds, curves):
        if start is not None:
            c0 = force_cdf(start[column])
            if c0 is not None:
                ax.step(c0[0], c0[1], where="post", color="0.6", lw=1.2, ls="--", label="before shearing")
        if cdf is not None:
            ax.step(cdf[0], cdf[1], where="post", color="tab:blue", lw=1.6, label=label)
            strong = 100.0 * float(np.mean(cdf[0] > 1.0)) if end is not None else None
            if strong is not None:
                ax.text(0.97, 0.05, f"$F > \\langle F \\rangle$: {strong:.1f} % of contacts", transform=ax.transAxes, ha="right",
                        va="bottom", fontsize=8, bbox=dict(boxstyle="round", fc="white", ec="0.7"))
        ax.axvline(1.0, color="0.5", lw=0.8, ls=":")
        ax.set(xlabel=xlabel, ylabel="Cumulative probability (-)", ylim=(0, 1.02))
        ax.set_xlim(left=0)
        ax.set_title(title, fontsize=11)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="center right")
    fig.suptitle(f"Contact force distributions: {run_label(summary)}", fontsize=11)
    save(fig, out_dir, "fig10_force_cdf.png")


def fig11(s, summary, out_dir):
    eps = 100.0 * s["axial_strain"]
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
    ax.plot(eps, s["mean_normal_force"], "-", color="tab:blue", lw=1.5, label="normal $\\langle F_n \\rangle$")
    ax.plot(eps, s["mean_tangential_force"], "-", color="tab:orange", lw=1.5, label="tangential $\\langle F_t \\rangle$")
    ax.set(xlabel="Axial strain $\\varepsilon_a$ (%)", ylabel="Mean contact force (N)")
    ax.set_ylim(bottom=0)
    ax.set_title("(a) Mean contact forces", fontsize=11)
    ax.legend(fontsize=8)
    bx.plot(eps, 100.0 * s["strong_contact_fraction"], "-", color="tab:purple", lw=1.5)
    sf = summary.get("strong_contact_fraction")
    window = critical_window(summary)
    if isinstance(sf, (int, float)) and window:
        bx.plot(window, [100.0 * sf] * 2, ":", color="0.3", lw=1.2,
                label=f"critical-state mean {100.0 * sf:.1f} %")
        bx.legend(fontsize=8)
    bx.set(xlabel="Axial strain $\\varepsilon_a$ (%)", ylabel="Strong contacts, $F_n > \\langle F_n \\rangle$ (%)")
    bx.set_ylim(0, 100)
    bx.set_title("(b) Strong contact fraction", fontsize=11)
    for a in (ax, bx):
        a.set_xlim(left=0)
        a.grid(alpha=0.3)
    fig.suptitle(f"Contact forces during shearing: {run_label(summary)}", fontsize=11)
    save(fig, out_dir, "fig11_contact_forces.png")


def fig12(s, summary, out_dir):
    fig, ax = plt.subplots(figsize=(6, 4), layout="constrained")
    ax.plot(100.0 * s["axial_strain"], s["fabric_anisotropy"], "-", color="tab:blue", lw=1.3, label="history")
    snaps = summary.get("fabric_anisotropy") or []
    pts = [(100.0 * p["axial_strain"], p["value"]) for p in snaps
           if isinstance(p, dict) and isinstance(p.get("axial_strain"), (int, float))
           and isinstance(p.get("value"), (int, float))]
    if pts:
        ax.plot(*zip(*pts), "o", color="tab:red", mfc="none", ms=8, mew=1.5, label="snapshots (summary.json)")
    ax.set(xlabel="Axial strain $\\varepsilon_a$ (%)", ylabel="Fabric anisotropy $\\Delta$ (-)")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=min(0.0, float(np.nanmin(s["fabric_anisotropy"])) if s["fabric_anisotropy"].size else 0.0))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"Fabric anisotropy during shearing\n{run_label(summary)}", fontsize=9)
    save(fig, out_dir, "fig12_fabric.png")


def stress_check(s, summary, out_dir):
    eps = 100.0 * s["axial_strain"]
    every = max(1, eps.size // 40)  # at most ~40 contact-stress markers per curve
    fig, ax = plt.subplots(figsize=(6, 4), layout="constrained")
    ax.plot(eps, s["sigma1_wall"] / 1e3, "-", color="tab:blue", lw=1.8, label="$\\sigma_1$ walls")
    ax.plot(eps, s["sigma1_contact"] / 1e3, "o", color="tab:blue", mfc="none", ms=4, markevery=every,
            label="$\\sigma_1$ contacts")
    ax.plot(eps, s["sigma3_wall"] / 1e3, "-", color="tab:red", lw=1.8, label="$\\sigma_3$ walls")
    ax.plot(eps, s["sigma3_contact"] / 1e3, "s", color="tab:red", mfc="none", ms=4, markevery=every,
            label="$\\sigma_3$ contacts")
    p = summary.get("confining_pressure")
    if isinstance(p, (int, float)):
        ax.axhline(p / 1e3, color="0.3", ls="--", lw=1.0, label=f"confining pressure {p / 1e3:.0f} kPa")
    d = summary.get("wall_contact_stress_difference_max")
    if isinstance(d, (int, float)):
        ax.text(0.97, 0.5, f"max |contact/wall - 1| = {100.0 * d:.2g} %", transform=ax.transAxes, ha="right",
                va="center", fontsize=8, bbox=dict(boxstyle="round", fc="white", ec="0.7"))
    ax.set(xlabel="Axial strain $\\varepsilon_a$ (%)", ylabel="Principal stress (kPa)")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right", ncol=2)
    ax.set_title(f"Wall and contact-average principal stresses\n{run_label(summary)}", fontsize=9)
    save(fig, out_dir, "stress_check.png")


def main(argv):
    if len(argv) != 2:
        fail("usage: plot_triaxial.py DIR")
    out_dir = argv[1]
    if not os.path.isdir(out_dir):
        fail(f"run directory {out_dir!r} does not exist")
    try:
        history = read_history(os.path.join(out_dir, "history.csv"))
        summary = read_json(os.path.join(out_dir, "summary.json"))
    except InputError as e:
        fail(str(e))
    contacts = []
    for name in ("contacts_start.csv", "contacts_end.csv"):
        path = os.path.join(out_dir, name)
        if not os.path.exists(path):
            warn(f"{path!r} missing: the figures that need it are skipped or partial")
            contacts.append((None, path))
            continue
        try:
            contacts.append((read_contacts(path), path))
        except InputError as e:
            fail(str(e))
    s = shearing_rows(history)
    try:
        if s["axial_strain"].size:
            fig8(s, summary, out_dir)
        else:
            warn(f"{os.path.join(out_dir, 'history.csv')!r} has no shearing rows: the strain plots are skipped")
        if contacts[0][0] is None and contacts[1][0] is None:
            warn("fig9_force_chains.png not made: neither contacts file exists")
        else:
            fig9(contacts, s, out_dir, summary)
        fig10(contacts, summary, out_dir)
        if s["axial_strain"].size:
            fig11(s, summary, out_dir)
            fig12(s, summary, out_dir)
            stress_check(s, summary, out_dir)
    except (KeyError, TypeError, ValueError, AttributeError) as e:
        fail(f"invalid summary {os.path.join(out_dir, 'summary.json')!r}: missing or bad field {e!r}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
