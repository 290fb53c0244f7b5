#!/usr/bin/python3
"""cermet-pipeline's report: report.html (and figures/*.png) from report.json.

    /usr/bin/python3 make_report.py OUT/report/report.json OUT/report

report.json (written by the pipeline's report stage) holds every number and the paths of the data
files behind the pictures. The HTML embeds its pictures (base64 PNG) and uses no external script,
style sheet or font, so it opens offline and can travel alone. Run with Debian's /usr/bin/python3
(python3-matplotlib, python3-numpy). Without matplotlib the HTML still comes with every table and
no plots, and the script exits with 4 (cermet's "no matplotlib" code).
"""
import base64
import html
import io
import json
import os
import platform
import sys

NO_MATPLOTLIB = 4

# Every figure is drawn for the page it is shown on: saved at FIGURE_DPI no wider than the page's
# content (the style's max-width), so the browser shows it at its own size and never shrinks its
# text; every text in it at MIN_FONT_PT or more (8 pt at 110 dpi = 12 px on the page).
PAGE_WIDTH_PX = 1150
FIGURE_DPI = 110
FIGURE_WIDTH_IN = 10.0  # 1100 px
MIN_FONT_PT = 8

try:
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    matplotlib.rcParams.update({"font.size": 10, "legend.fontsize": 9, "axes.titlesize": 10,
                                "xtick.labelsize": 9, "ytick.labelsize": 9})
    HAVE_PLOTS = True
except ImportError:  # tables only
    HAVE_PLOTS = False


def esc(x):
    return html.escape(str(x))


def fmt(v, digits=4):
    if v is None:
        return "–"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, float)):
        if isinstance(v, int):
            return str(v)
        return f"{v:.{digits}g}"
    return esc(v)


def get(d, *path, default=None):
    for p in path:
        if not isinstance(d, dict) or p not in d:
            return default
        d = d[p]
    return d


def read_csv(path):
    """Numeric CSV with a header line; '#' lines skipped. Returns {column: array}."""
    with open(path) as f:
        lines = [l for l in f if l.strip() and not l.startswith("#")]
    names = [n.strip() for n in lines[0].split(",")]
    rows = []
    for l in lines[1:]:
        cells = l.rstrip("\n").split(",")
        rows.append([float(c) if c.strip() else float("nan") for c in cells])
    data = np.array(rows, dtype=float) if rows else np.zeros((0, len(names)))
    return {n: data[:, k] for k, n in enumerate(names)}


class Figures:
    """Saves every figure as figures/<name>.png and hands back an <img> with it embedded."""

    def __init__(self, out_dir):
        self.dir = os.path.join(out_dir, "figures")
        os.makedirs(self.dir, exist_ok=True)
        self.made = []

    @staticmethod
    def embed_file(path, alt, width=None):
        with open(path, "rb") as f:
            data = base64.b64encode(f.read()).decode("ascii")
        style = f' style="max-width:{width}"' if width else ""
        return f'<img alt="{esc(alt)}" src="data:image/png;base64,{data}"{style}>'

    def save(self, fig, name, alt):
        path = os.path.join(self.dir, name + ".png")
        fig.savefig(path, dpi=FIGURE_DPI, bbox_inches="tight")
        plt.close(fig)
        self.made.append(path)
        return self.embed_file(path, alt)


def comparison_grid(d):
    """The comparison grid of a fields.csv: shape, x, y, the not-compared mask and the extent."""
    shape = (int(d["j"].max()) + 1, int(d["i"].max()) + 1)
    x = d["x_um"].reshape(shape)
    y = d["y_um"].reshape(shape)
    masked = d["compared"].reshape(shape) == 0
    extent = [x.min() - 0.5 * (x[0, 1] - x[0, 0]), x.max() + 0.5 * (x[0, 1] - x[0, 0]), 0, y.max() + 0.5 * (y[1, 0] - y[0, 0])]
    return shape, x, y, masked, extent


def stress_maps(figs, kind, fields_csv, l_um):
    """MCA and FE σ_int on one colour scale from 0 (σ_int is never negative), then MCA − FE inside
    the compared region on its own symmetric scale."""
    d = read_csv(fields_csv)
    shape, x, y, masked, extent = comparison_grid(d)
    mca = d["mca_MPa"].reshape(shape)
    fe = d["fe_MPa"].reshape(shape)
    diff = d["difference_MPa"].reshape(shape)
    # The scale spans what is compared (the load points' contact peaks outside the contour would
    # leave the rest of the map in the bottom colours); higher values show in the top colour.
    inside = ~masked if np.any(~masked) else np.ones_like(masked)
    vmax = float(np.nanmax([np.nanmax(mca[inside]), np.nanmax(fe[inside])]))
    beyond = float(np.nanmax([np.nanmax(mca), np.nanmax(fe)])) > vmax
    fig, axes = plt.subplots(2, 1, figsize=(FIGURE_WIDTH_IN, 5.0), constrained_layout=True)
    for ax, field, title in zip(axes, [mca, fe], ["MCA", "FE"]):
        im = ax.imshow(field, origin="lower", extent=extent, vmin=0.0, vmax=vmax, cmap="viridis", aspect="equal")
        ax.contour(x, y, masked.astype(float), levels=[0.5], colors="white", linewidths=0.8)
        ax.set_title(f"{title}: σ_int smoothed at ℓ = {l_um:g} μm ({kind} interfaces)")
        ax.set_ylabel("y (μm)")
    axes[-1].set_xlabel("x (μm)")
    fig.colorbar(im, ax=axes, label="σ_int (MPa), one scale for both, from 0", shrink=0.9,
                 extend="max" if beyond else "neither")
    one_scale = figs.save(fig, f"sigma_int_{kind}", f"sigma_int maps, {kind}")

    lim = float(np.nanmax(np.abs(np.where(masked, np.nan, diff)))) if np.any(~masked) else 1.0
    fig, ax = plt.subplots(figsize=(FIGURE_WIDTH_IN, 2.8), constrained_layout=True)
    im = ax.imshow(np.where(masked, np.nan, diff), origin="lower", extent=extent, vmin=-lim, vmax=lim, cmap="RdBu_r", aspect="equal")
    ax.contour(x, y, masked.astype(float), levels=[0.5], colors="k", linewidths=0.6)
    ax.set_title(f"MCA − FE inside the compared region, own symmetric scale ({kind} interfaces)")
    ax.set_xlabel("x (μm)")
    ax.set_ylabel("y (μm)")
    fig.colorbar(im, ax=ax, label="MCA − FE (MPa)")
    zoom = figs.save(fig, f"sigma_int_difference_{kind}", f"difference map, {kind}")
    return one_scale, zoom


def plastic_maps(figs, kind, fields_csv, plastic, l_um):
    """Both solvers' smoothed equivalent plastic strain on one colour scale from 0, with each
    zone's outline (smoothed value above the comparison's threshold): the plastic zones that the
    intersection-over-union check compares."""
    d = read_csv(fields_csv)
    if "mca_eq_plastic_strain" not in d or "fe_eq_plastic_strain" not in d:
        return ""
    shape, x, y, masked, extent = comparison_grid(d)
    mca = d["mca_eq_plastic_strain"].reshape(shape)
    fe = d["fe_eq_plastic_strain"].reshape(shape)
    threshold = get(plastic, "compared_region", "threshold_eq_plastic_strain", default=2e-4)
    inside = ~masked if np.any(~masked) else np.ones_like(masked)
    vmax = float(np.nanmax([np.nanmax(mca[inside]), np.nanmax(fe[inside])]))
    vmax = vmax if vmax > 0 else 1e-3
    beyond = float(np.nanmax([np.nanmax(mca), np.nanmax(fe)])) > vmax
    fig, axes = plt.subplots(2, 1, figsize=(FIGURE_WIDTH_IN, 5.0), constrained_layout=True)
    for ax, field, title in zip(axes, [mca, fe], ["MCA", "FE"]):
        im = ax.imshow(field, origin="lower", extent=extent, vmin=0.0, vmax=vmax, cmap="magma", aspect="equal")
        ax.contour(x, y, masked.astype(float), levels=[0.5], colors="white", linewidths=0.8)
        ax.contour(x, y, np.nan_to_num(field), levels=[threshold], colors="cyan", linewidths=0.8)
        ax.set_title(f"{title}: equivalent plastic strain smoothed at ℓ = {l_um:g} μm ({kind}); cyan: > {threshold:g}")
        ax.set_ylabel("y (μm)")
    axes[-1].set_xlabel("x (μm)")
    fig.colorbar(im, ax=axes, label="ε̄_p, one scale for both, from 0", shrink=0.9,
                 extend="max" if beyond else "neither")
    return figs.save(fig, f"eq_plastic_strain_{kind}", f"equivalent plastic strain maps, {kind}")


def plastic_table(comparison):
    rows = []
    for kind, b in comparison.get("bending", {}).items():
        p = b.get("plastic")
        if not isinstance(p, dict):
            continue
        for region in ("compared_region", "whole_specimen"):
            z = p.get(region, {})
            rows.append([esc(kind), esc(region.replace("_", " ")), fmt(z.get("area_fraction_mca")), fmt(z.get("area_fraction_fe")),
                         fmt(z.get("intersection_over_union")), fmt(z.get("grid_points"))])
    if not rows:
        return "<p>No plastic strain in the compared runs (elastic comparison).</p>"
    return table(["interfaces", "region", "plastic area fraction MCA", "FE", "intersection over union", "grid points"], rows)


def load_difference_table(comparison):
    rows = []
    for kind, b in comparison.get("bending", {}).items():
        lc = b.get("load_curve", {})
        rows.append([esc(kind), fmt(lc.get("angle_deg")), fmt(lc.get("mca_force_N_per_m")), fmt(lc.get("fe_force_N_per_m")),
                     fmt(lc.get("relative_difference_at_angle")), fmt(lc.get("max_difference_over_force_at_angle"))])
    return table(["interfaces", "angle (°)", "MCA force (N/m)", "FE force (N/m)", "(MCA − FE)/FE", "max |MCA − FE| / F_FE, second half"], rows)


# Greys of the phases as cermet-structure draws them (mixture/src/mixture/phase_map_png.cpp, the
# paper's Figs. 2-4): binder 205, TiC 0, secondary TiC 30, transition from 60 at c = 1 to the
# binder's grey at c = 0, void 255 (the nano-hardened binder's darkening is not drawn here).
PHASE_STYLE = [("binder", "NiCr binder", 205 / 255), ("tic", "TiC", 0.0), ("tic_secondary", "secondary TiC", 30 / 255),
               ("transition", "transition (c = 1 … 0)", None), ("void", "void", 1.0)]
TRANSITION_DARKEST = 60 / 255


def phase_map_figure(figs, name, title, h5_path):
    """The phase map from its HDF5 file (rows bottom to top), drawn for the page, with each
    phase's share of the pixels in the legend. None when h5py is missing."""
    try:
        import h5py
    except ImportError:
        return None
    with h5py.File(h5_path, "r") as f:
        phase = np.asarray(f["phase"])
        c = np.asarray(f["tic_fraction"], dtype=float)
        pixel_um = float(f.attrs["pixel_size_m"]) * 1e6
    grey = np.ones(phase.shape)
    for code, (_, _, level) in enumerate(PHASE_STYLE):
        if level is not None:
            grey[phase == code] = level
    tr = phase == 3
    grey[tr] = TRANSITION_DARKEST + (PHASE_STYLE[0][2] - TRANSITION_DARKEST) * (1.0 - np.clip(c[tr], 0, 1))
    ny, nx = phase.shape
    w_um, h_um = nx * pixel_um, ny * pixel_um
    height_in = min(6.0, FIGURE_WIDTH_IN * h_um / w_um + 1.3)
    fig, ax = plt.subplots(figsize=(FIGURE_WIDTH_IN, height_in), constrained_layout=True)
    ax.imshow(grey, origin="lower", extent=[0, w_um, 0, h_um], cmap="gray", vmin=0, vmax=1,
              interpolation="nearest", aspect="equal")
    handles = []
    for code, (_, label, level) in enumerate(PHASE_STYLE):
        share = float(np.mean(phase == code))
        if share == 0:
            continue
        colour = str(level if level is not None else 0.5 * (TRANSITION_DARKEST + PHASE_STYLE[0][2]))
        handles.append(Patch(facecolor=colour, edgecolor="k", linewidth=0.5, label=f"{label}: {100 * share:.3g} %"))
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.3 if h_um / w_um < 0.5 else -0.1),
              ncol=min(len(handles), 5), frameon=False)
    ax.set_title(title)
    ax.set_xlabel("x (μm)")
    ax.set_ylabel("y (μm)")
    return figs.save(fig, name, title)


def mca_map_figure(figs, kind, csv_path, angle_deg):
    """cermet-mca's own automaton values of σ_int at the comparison angle (no smoothing), one
    hexagon per automaton at its current position, on a scale from 0."""
    d = read_csv(csv_path)
    x, y, s = d["x_um"], d["y_um"], d["sigma_int_MPa"]
    row_y = np.unique(np.round(d["y_ref_um"], 6))
    size_um = (row_y[1] - row_y[0]) * 2 / np.sqrt(3) if len(row_y) > 1 else 1.0  # rows √3/2·d apart
    w_um = float(x.max() - x.min()) + size_um
    h_um = float(y.max() - y.min()) + size_um
    # The axis takes ~85 % of the width (the colour bar the rest): height to match, plus the text.
    fig, ax = plt.subplots(figsize=(FIGURE_WIDTH_IN, min(6.0, 0.85 * FIGURE_WIDTH_IN * h_um / w_um + 1.1)), constrained_layout=True)
    ax.set_xlim(x.min() - size_um, x.max() + size_um)
    ax.set_ylim(y.min() - size_um, y.max() + size_um)
    ax.set_aspect("equal")
    # Marker size in points²: the automaton's width in points at the axis' scale (approximate
    # before layout: the axis spans ~88 % of the figure's width).
    pts_per_um = 0.88 * FIGURE_WIDTH_IN * 72.0 / (w_um + 2 * size_um)
    # Top of the scale at the 99.5th percentile: the few automata under the mandrel would otherwise
    # leave the specimen in the bottom colours; they show in the top colour.
    top = float(np.nanpercentile(s, 99.5))
    sc = ax.scatter(x, y, c=s, s=(1.15 * size_um * pts_per_um) ** 2, marker="h", linewidths=0,
                    cmap="viridis", vmin=0.0, vmax=top)
    fig.colorbar(sc, ax=ax, label="σ_int (MPa), from 0", shrink=0.9,
                 extend="max" if float(np.nanmax(s)) > top else "neither")
    ax.set_title(f"cermet-mca's automaton values at α = {angle_deg:.3g}° ({kind} interfaces, not smoothed)"
                 if angle_deg is not None else f"cermet-mca's automaton values ({kind} interfaces, not smoothed)")
    ax.set_xlabel("x (μm)")
    ax.set_ylabel("y (μm)")
    return figs.save(fig, f"mca_sigma_int_{kind}", f"MCA automaton map, {kind}")


def normalising_stress_text(rep):
    """'σ_t(NiCr) = 700 MPa' from the binder's material record, for every normalised axis."""
    mats = rep.get("materials") or {}
    b = mats.get("binder") or {}
    st = b.get("tensile_strength_MPa")
    name = b.get("name") or "NiCr"
    return f"σ_t({name}) = {st:g} MPa" if isinstance(st, (int, float)) else f"σ_t({name})"


def load_curves(figs, files, sigma_t_text):
    fig, ax = plt.subplots(1, 2, figsize=(FIGURE_WIDTH_IN, 4.0), constrained_layout=True)
    for kind, f in files.items():
        if not isinstance(f, dict):
            continue
        if f.get("mca_series_csv"):
            s = read_csv(f["mca_series_csv"])
            ax[0].plot(s["bending_angle_deg"], s["normalized_stress"], label=f"MCA {kind}")
        if f.get("fe_load_curve_csv"):
            c = read_csv(f["fe_load_curve_csv"])
            ax[0].plot(c["bending_angle_deg"], c["normalized_stress"], "o--", label=f"FE {kind}")
        if f.get("mca_stiffness_series_csv"):
            s = read_csv(f["mca_stiffness_series_csv"])
            ax[1].plot(s["deflection_um"], s["force_N_per_m"], label=f"MCA elastic {kind}")
        if f.get("fe_beam_load_curve_csv"):
            c = read_csv(f["fe_beam_load_curve_csv"])
            ax[1].plot(c["deflection_um"], c["force_N_per_m"], "o--", label=f"FE homogeneous beam ({kind} RVE)")
    ax[0].set_xlabel("bending angle α (°)")
    ax[0].set_ylabel(f"σ_f / σ_t(NiCr),  {sigma_t_text}")
    ax[0].set_title("pre-fracture load curves")
    ax[1].set_xlabel("mandrel deflection (μm)")
    ax[1].set_ylabel("force per thickness (N/m)")
    ax[1].set_title("initial bending stiffness (multiscale loop)")
    for a in ax:
        a.grid(alpha=0.3)
        a.legend()
    return figs.save(fig, "load_curves", "load curves")


def rve_curves(figs, files):
    fig, ax = plt.subplots(figsize=(6, 3.8), constrained_layout=True)
    any_curve = False
    for kind, f in files.items():
        if not isinstance(f, dict):
            continue
        if f.get("mca_rve_series_csv"):
            s = read_csv(f["mca_rve_series_csv"])
            ax.plot(s["axial_strain"], s["stress_grips_MPa"], label=f"MCA uniaxial, {kind} window")
            any_curve = True
        if f.get("fe_rve_curve_csv"):
            c = read_csv(f["fe_rve_curve_csv"])
            ax.plot(c["strain_xx"], c["stress_xx_MPa"], "o--", label=f"FE periodic RVE, {kind} window")
            any_curve = True
    if not any_curve:
        plt.close(fig)
        return ""
    ax.set_xlabel("axial strain")
    ax.set_ylabel("axial stress (MPa)")
    ax.set_title("RVE: effective stress-strain curves")
    ax.grid(alpha=0.3)
    ax.legend()
    return figs.save(fig, "rve_curves", "RVE curves")


def mixing_plot(figs, path):
    m = read_csv(path)
    fig, ax = plt.subplots(figsize=(6, 3.4), constrained_layout=True)
    ax.plot(m["tic_fraction"], m["E_GPa"], label="E (GPa)")
    ax.plot(m["tic_fraction"], m["yield_stress_MPa"] / 10, label="σ_y / 10 (MPa)")
    ax.plot(m["tic_fraction"], m["tensile_strength_MPa"] / 10, label="σ_t / 10 (MPa)")
    ax.set_xlabel("local TiC fraction c")
    ax.set_title("graded-zone properties (linear mixture)")
    ax.grid(alpha=0.3)
    ax.legend()
    return figs.save(fig, "mixing", "mixing law")


def table(headers, rows, cls=""):
    out = [f'<table class="{cls}"><tr>' + "".join(f"<th>{esc(h)}</th>" for h in headers) + "</tr>"]
    for r in rows:
        out.append("<tr>" + "".join(f"<td>{c}</td>" for c in r) + "</tr>")
    out.append("</table>")
    return "\n".join(out)


def checks_table(checks):
    rows = []
    for c in checks:
        ok = c.get("passed")
        badge = '<span class="pass">within</span>' if ok else '<span class="fail">outside</span>'
        rows.append([esc(c["name"]), fmt(c.get("value")), esc(c.get("relation", "")), fmt(c.get("tolerance")), badge, esc(c.get("why", ""))])
    return table(["metric", "value", "", "tolerance", "", "why this tolerance"], rows, "checks")


def bending_tables(comparison):
    out = []
    bending = comparison.get("bending", {})
    for kind, b in bending.items():
        s = b.get("sigma_int", {})
        p = b.get("sigma_int_fe_at_automata", {})
        rows = [
            ["relative L2 ‖MCA − FE‖ / ‖FE‖", fmt(s.get("relative_l2")), fmt(p.get("relative_l2"))],
            ["Pearson correlation", fmt(s.get("pearson")), fmt(p.get("pearson"))],
            ["mean σ_int MCA / FE (MPa)", f'{fmt(s.get("mean_mca_MPa"))} / {fmt(s.get("mean_fe_MPa"))}', f'{fmt(p.get("mean_mca_MPa"))} / {fmt(p.get("mean_fe_MPa"))}'],
            ["max σ_int MCA / FE (MPa)", f'{fmt(s.get("max_mca_MPa"))} / {fmt(s.get("max_fe_MPa"))}', f'{fmt(p.get("max_mca_MPa"))} / {fmt(p.get("max_fe_MPa"))}'],
            ["rms / max |difference| (MPa)", f'{fmt(s.get("rms_difference_MPa"))} / {fmt(s.get("max_abs_difference_MPa"))}', f'{fmt(p.get("rms_difference_MPa"))} / {fmt(p.get("max_abs_difference_MPa"))}'],
            ["compared grid points", fmt(s.get("points")), fmt(p.get("points"))],
        ]
        ang = b.get("angles_deg", {})
        sm = b.get("smoothing", {})
        out.append(f"<h3>{esc(kind)} interfaces — α = {fmt(ang.get('mca'))}° (MCA), {fmt(ang.get('fe'))}° (FE); ℓ = {fmt(sm.get('length_um'))} μm = {fmt(sm.get('length_d'))} d</h3>")
        out.append(table(["metric", "FE on its grid (checked)", "FE at the automaton centres (diagnostic)"], rows))
        sens = b.get("sensitivity", [])
        if sens:
            out.append("<p>Smoothing sensitivity (not checked):</p>")
            out.append(table(["ℓ (μm)", "ℓ / d", "relative L2", "Pearson"], [[fmt(x["smoothing_length_um"]), fmt(x["smoothing_length_d"]), fmt(x["relative_l2"]), fmt(x["pearson"])] for x in sens]))
        big = s.get("largest_differences", [])
        if big:
            out.append("<p>Largest differences (distinct places, at least 4ℓ apart):</p>")
            out.append(table(["x (μm)", "y (μm)", "MCA (MPa)", "FE (MPa)", "MCA − FE", "nearest cylinder", "distance (μm)"], [[fmt(e["x_um"]), fmt(e["y_um"]), fmt(e["mca_MPa"]), fmt(e["fe_MPa"]), fmt(e["difference_MPa"]), esc(e["nearest_cylinder"]), fmt(e["distance_to_cylinder_um"])] for e in big]))
    return "\n".join(out)


def gradient_table(comparison):
    r = comparison.get("interface_gradient_ratio")
    bending = comparison.get("bending", {})
    any_g = next(iter(bending.values()), {}).get("interface_gradient", {})
    h = any_g.get("length_scale_um")
    mca = any_g.get("mca", {})
    path = mca.get("path_um", [None, None])
    intro = (f"<p>One operator (docs/theory/interface-gradient.md): straight paths along the outward normal of every "
             f"particle's c = 1 surface, from s = {fmt(path[0])} to {fmt(path[1])} μm (through a graded zone of up to "
             f"{fmt(mca.get('zone_width_um'))} μm into pure binder), the central difference of σ_int over "
             f"h = {fmt(h)} μm along them; per path its largest |∂σ_int/∂n|. The same map, paths and h for both fields; "
             f"the native rows use each solver's own resolution.</p>")
    labels = {
        "mca": "MCA field (checked)",
        "fe": "FE field on its grid (checked)",
        "fe_at_automata": "FE field sampled at the automaton centres (diagnostic)",
        "mca_native": "MCA run's own record, h = automaton size",
        "fe_native": "FE run's own record, h = its resolution",
        "mca_path_mean": "MCA field, mean of the paths' mean |∂σ_int/∂n|",
        "fe_path_mean": "FE field, mean of the paths' mean |∂σ_int/∂n|",
    }
    rows = []
    if r:
        for key, label in labels.items():
            v = r.get(key, {})
            rows.append([esc(label), fmt(v.get("narrow")), fmt(v.get("wide")), fmt(v.get("ratio_narrow_to_wide"))])
        return intro + table(["interface gradient (MPa/μm): median of path maxima unless named", "narrow", "wide", "narrow / wide"], rows)
    for kind, b in bending.items():
        g = b.get("interface_gradient", {})
        rows.append([esc(kind)] + [fmt(get(g, key, "path_max_MPa_per_um", "median")) for key in ("mca", "fe", "fe_at_automata")] + [fmt(get(g, "mca", "paths"))])
    return intro + table(["interfaces", "MCA field", "FE field", "FE at automata", "paths"], rows)


def rve_table(comparison):
    rve = comparison.get("rve")
    if not rve:
        return ""
    rows = []
    for kind, v in rve.items():
        if kind.startswith("hardening_slope_ratio"):
            continue
        e = v.get("youngs_modulus_GPa", {})
        h = v.get("hardening_slope_GPa", {})
        rows.append([esc(kind), fmt(e.get("mca")), fmt(e.get("fe")), fmt(e.get("relative_difference")), fmt(h.get("mca")), fmt(h.get("fe")), fmt(h.get("relative_difference"))])
    out = table(["window", "E MCA (GPa)", "E FE (GPa)", "MCA/FE − 1", "hardening MCA (GPa)", "hardening FE (GPa)", "MCA/FE − 1"], rows)
    ratio = rve.get("hardening_slope_ratio_wide_to_narrow")
    if ratio:
        out += f"<p>Hardening slope wide / narrow: MCA {fmt(ratio.get('mca'))}, FE {fmt(ratio.get('fe'))} (paper: +30–40 %; reported, not checked).</p>"
    return out


def multiscale_table(comparison):
    ms = comparison.get("multiscale")
    if not ms:
        return ""
    rows = []
    for kind, v in ms.items():
        rows.append([esc(kind), fmt(get(v, "mca", "slope_N_per_m_per_um")), fmt(get(v, "fe_homogeneous", "slope_N_per_m_per_um")), fmt(v.get("ratio_fe_to_mca")), fmt(get(v, "effective_medium", "E_GPa")), fmt(get(v, "effective_medium", "poisson_ratio")), fmt(get(v, "beam", "height_um")), esc(get(v, "beam", "height_rule", default=""))])
    return table(["RVE", "MCA stiffness (N/m per μm)", "FE beam (N/m per μm)", "FE / MCA", "E_eff (GPa)", "ν_eff", "beam height (μm)", "height rule"], rows)


def runs_table(runs):
    rows = []
    for stage, rs in runs.items():
        for name, d in (rs or {}).items():
            if not d:
                continue
            size = d.get("automata") or d.get("dofs")
            size_txt = f'{size} {"automata" if d.get("automata") else "DoFs"}' if size else "–"
            rows.append([esc(stage), esc(name), esc(d.get("program", "")), fmt(d.get("wall_time_s")), size_txt, fmt(d.get("steps") or d.get("newton_iterations")), esc(d.get("version", ""))])
    return table(["stage", "run", "program", "wall time (s)", "size", "steps / Newton its.", "version"], rows)


def versions_of(rep):
    """The build block every program's summary.json carries (cermet, commit, deal.II, HDF5, Boost,
    compiler), then the Python side that drew this page."""
    build = rep.get("build") or {}
    commit = build.get("git_commit") or "unknown"
    if build.get("source_modified"):
        commit += " (with local changes)"
    versions = {"cermet": rep.get("version"), "git commit": commit}
    for key in ("deal.II", "HDF5", "Boost", "compiler", "build_type"):
        if key in build:
            versions[key.replace("_", " ")] = build[key]
    versions["python"] = platform.python_version()
    if HAVE_PLOTS:
        versions.update({"numpy": np.__version__, "matplotlib": matplotlib.__version__})
    return versions


def main():
    if len(sys.argv) != 3:
        print("usage: make_report.py REPORT_JSON OUT_DIR", file=sys.stderr)
        return 2
    with open(sys.argv[1]) as f:
        rep = json.load(f)
    out_dir = sys.argv[2]
    figs = Figures(out_dir) if HAVE_PLOTS else None
    comparison = rep.get("comparison") or {}
    files = rep.get("files", {})
    kinds = {k: v for k, v in files.items() if k in ("narrow", "wide")}
    body = []
    body.append(f"<h1>{esc(rep.get('title', 'cermet report'))}</h1>")
    body.append(f"<p class='meta'>cermet {esc(rep.get('version'))} · generated {esc(rep.get('generated_utc'))} · scene {esc(rep.get('scene_file'))} · outputs {esc(rep.get('out_dir'))}</p>")
    if not HAVE_PLOTS:
        body.append("<p class='fail'>matplotlib is not available to this Python: tables only (apt install python3-matplotlib).</p>")

    checks = rep.get("checks", [])
    body.append("<h2>Checks</h2>")
    if checks:
        n_ok = sum(1 for c in checks if c.get("passed"))
        body.append(f"<p>{n_ok} of {len(checks)} metrics within their tolerance. A metric outside is reported as it is; the tolerances are fixed in advance, not tuned.</p>")
        body.append(checks_table(checks))
    else:
        body.append("<p>No comparison in this run.</p>")

    body.append("<h2>Structures</h2>")
    for kind, f in kinds.items():
        for key, label in (("phase_map", "specimen"), ("rve_map", "RVE window")):
            h5, png = f.get(key + "_h5"), f.get(key + "_png")
            drawn = None
            if figs and h5 and os.path.exists(h5):
                drawn = phase_map_figure(figs, f"{key}_{kind}", f"{kind} interfaces: {label}", h5)
            if drawn:
                body.append(drawn)
            elif png and os.path.exists(png):  # no h5py: cermet-structure's own picture, full width
                body.append(f"<figure>{Figures.embed_file(png, label)}<figcaption>{esc(kind)} interfaces, {label}</figcaption></figure>")
    for kind, s in (rep.get("structure") or {}).items():
        st = s.get("structure") if isinstance(s, dict) else None
        if st:
            body.append(f"<p>{esc(kind)}: TiC fraction {fmt(get(st, 'tic_fraction', 'achieved'))}, {fmt(get(st, 'particles', 'count'))} particles.</p>")
    if figs and files.get("mixing_csv"):
        body.append(mixing_plot(figs, files["mixing_csv"]))

    body.append("<h2>Stress intensity at the pre-fracture angle (Fig. 8)</h2>")
    any_b = next(iter(comparison.get("bending", {}).values()), {})
    sm = any_b.get("smoothing", {})
    reg = any_b.get("region", {})
    body.append(f"<p>Both fields are smoothed with one Gaussian kernel (standard deviation ℓ = {fmt(sm.get('length_um'))} μm = {fmt(sm.get('length_d'))} d, normalised weights) onto one grid of {fmt(get(sm, 'grid', 'spacing_um'))} μm; the MCA value is an automaton average, the FE value a point value. Compared: inside the specimen, at least {fmt(reg.get('clearance_um'))} μm from every support and mandrel surface (white/black contour).</p>")
    for kind, f in kinds.items():
        if figs and f.get("fields_csv"):
            one, zoom = stress_maps(figs, kind, f["fields_csv"], sm.get("length_um", 0))
            body.append(one)
            body.append(zoom)
    for k, f in kinds.items():
        if figs and f.get("mca_comparison_csv"):
            angle = get(rep, "runs", "mca", f"bending_{k}", "comparison_angle_deg")
            body.append(mca_map_figure(figs, k, f["mca_comparison_csv"], angle))
        elif f.get("mca_stress_png"):
            body.append(f"<figure>{Figures.embed_file(f['mca_stress_png'], 'MCA stress map')}<figcaption>cermet-mca's own map, {esc(k)} interfaces</figcaption></figure>")
    body.append(bending_tables(comparison))
    body.append("<h3>Plastic zones</h3>")
    body.append("<p>Each solver's equivalent plastic strain, smoothed with the σ_int kernel; a grid point is plastic where the smoothed value exceeds the threshold (cyan outline). The check compares the two zones inside the compared region by intersection over union.</p>")
    for kind, f in kinds.items():
        b = comparison.get("bending", {}).get(kind, {})
        if figs and f.get("fields_csv") and isinstance(b.get("plastic"), dict):
            body.append(plastic_maps(figs, kind, f["fields_csv"], b["plastic"], sm.get("length_um", 0)))
    body.append(plastic_table(comparison))
    body.append("<h3>Interface gradients, narrow vs wide</h3>")
    body.append(gradient_table(comparison))

    body.append("<h2>Load curves</h2>")
    if figs:
        body.append(load_curves(figs, kinds, normalising_stress_text(rep)))
    body.append(load_difference_table(comparison))
    body.append("<h2>RVE and the multiscale loop</h2>")
    if figs:
        body.append(rve_curves(figs, kinds))
    body.append(rve_table(comparison))
    body.append(multiscale_table(comparison))

    sweep = files.get("sweep")
    if sweep:
        body.append("<h2>Interface study (Fig. 6)</h2>")
        body.append(f"<p>From the sweep in {esc(sweep.get('dir'))} (sweep.csv).</p>")
        for key in ("fig6a_png", "fig6b_png"):
            if sweep.get(key):
                body.append(Figures.embed_file(sweep[key], key))

    body.append("<h2>Runs</h2>")
    body.append(runs_table(rep.get("runs", {})))
    body.append("<h2>Stages</h2>")
    body.append(table(["stage", "inputs hash", "reused", "wall time (s)", "version"], [[esc(s), esc(v.get("hash")), fmt(v.get("reused")), fmt(v.get("wall_time_s")), esc(v.get("version"))] for s, v in rep.get("stages", {}).items()]))
    body.append("<h2>Inputs</h2><p>The resolved scene (every key, defaults included):</p>")
    body.append(f"<pre>{esc(rep.get('scene_resolved_ini', ''))}</pre>")
    body.append("<h2>Versions</h2>" + table(["component", "version"], [[esc(k), esc(v)] for k, v in versions_of(rep).items()]))

    style = """
body { font-family: sans-serif; max-width: PAGE_WIDTHpx; margin: 1em auto; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1em; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 3px 7px; text-align: left; vertical-align: top; }
th { background: #f0f0f0; }
.pass { color: #176317; font-weight: bold; } .fail { color: #a31515; font-weight: bold; }
.meta { color: #666; font-size: 0.85em; } pre { background: #f7f7f7; padding: 0.6em; font-size: 0.8em; overflow-x: auto; }
figure { margin: 0 0 1em; } img { max-width: 100%; } figcaption { font-size: 0.85em; color: #555; }
"""
    style = style.replace("PAGE_WIDTH", str(PAGE_WIDTH_PX))
    page = f"<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'><title>{esc(rep.get('title', 'cermet report'))}</title><style>{style}</style></head><body>\n" + "\n".join(body) + "\n</body></html>\n"
    tmp = os.path.join(out_dir, "report.html.tmp")
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(page)
    os.replace(tmp, os.path.join(out_dir, "report.html"))
    return 0 if HAVE_PLOTS else NO_MATPLOTLIB


if __name__ == "__main__":
    sys.exit(main())
