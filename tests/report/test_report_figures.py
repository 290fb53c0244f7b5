#!/usr/bin/python3
"""The report's figures are drawn for people (ctest report_figures).

make_report.py runs on a small synthetic run (fields, load curves, a phase map with every phase,
the MCA's automaton table) and every figure it saves is inspected before it is written:

- legible at page width: every text in it at make_report.MIN_FONT_PT (8 pt) or more, and the
  saved PNG no wider than the page (make_report.PAGE_WIDTH_PX, the style's max-width), so the
  browser shows it at its own size and the 8 pt are 12 px on the page (at 110 dpi). The phase maps
  and the MCA's own map are drawn this way too, not embedded as 2600 px pictures whose text a
  page-width view shrinks to 4 px;
- σ_int colour scales start at 0 (σ_int ≥ 0), MCA and FE on one scale; the signed difference
  has its own symmetric scale;
- every axis that divides by σ_t(NiCr) states its value from the material record (700 MPa here:
  an unusual 733 MPa is used so that a hard-coded 700 cannot pass);
- no issue numbers in the page's text; the Versions table shows the build block;
- cermet-study's Fig. 6 plots (plot_sweep.py) state σ_t on their normalised axes too.
Exact comparisons: limits and labels are set, not computed. On the report script before this
test (main at 5946ef3) it fails: the shared scale started at −179 MPa, the load-curve figure was
1222 px wide, the phase and MCA maps were embedded pictures, no axis named 733 MPa.
"""
import json
import os
import re
import shutil
import struct
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "pipelines", "report"))
import make_report  # noqa: E402
import matplotlib.text  # noqa: E402
import h5py  # noqa: E402

SIGMA_T = 733.0
FAILURES = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        FAILURES.append(what)


def write_csv(path, columns, comment=None):
    names = list(columns)
    n = len(columns[names[0]])
    with open(path, "w") as f:
        if comment:
            f.write(f"# {comment}\n")
        f.write(",".join(names) + "\n")
        for k in range(n):
            f.write(",".join(f"{columns[c][k]:.9g}" for c in names) + "\n")


def synthetic_run(root):
    files = {}
    # σ_int fields on a 52 x 10 grid; the difference is signed (what once pulled the shared scale
    # below 0).
    nx, ny = 52, 10
    j, i = np.mgrid[0:ny, 0:nx]
    x, y = 2.5 * i + 1.25, 2.4 * j + 1.2
    mca = 300 + 200 * np.sin(x / 20) * (y / 24)
    fe = mca * 0.9 + 40
    fields = os.path.join(root, "fields.csv")
    write_csv(fields, {"i": i.ravel(), "j": j.ravel(), "x_um": x.ravel(), "y_um": y.ravel(),
                       "mca_MPa": mca.ravel(), "fe_MPa": fe.ravel(),
                       "difference_MPa": (mca - fe).ravel() - 150,
                       "compared": ((x > 10) & (x < 120)).ravel().astype(float)})
    a = np.linspace(0, 3.5, 30)
    series = os.path.join(root, "series.csv")
    write_csv(series, {"bending_angle_deg": a, "normalized_stress": 0.2 * a})
    fe_curve = os.path.join(root, "load_curve.csv")
    write_csv(fe_curve, {"bending_angle_deg": a[::5], "normalized_stress": 0.21 * a[::5],
                         "deflection_um": a[::5], "force_N_per_m": 100 * a[::5]})
    stiff = os.path.join(root, "stiffness.csv")
    write_csv(stiff, {"deflection_um": a, "force_N_per_m": 95 * a})
    # A 1300 x 240 phase map (0.1 um pixels) with every phase.
    pm_nx, pm_ny = 1300, 240
    pj, pi = np.mgrid[0:pm_ny, 0:pm_nx]
    phase = np.zeros((pm_ny, pm_nx), np.uint8)
    r = np.hypot((pi % 100) - 50, (pj % 80) - 40)
    phase[r < 20] = 1
    c = np.zeros((pm_ny, pm_nx), np.float32)
    zone = (r >= 20) & (r < 26)
    phase[zone] = 3
    c[zone] = (26 - r[zone]) / 6
    phase[(pi % 100 < 4) & (pj % 80 < 4)] = 2
    phase[(pi > 600) & (pi < 640) & (pj > 100) & (pj < 130)] = 4
    h5 = os.path.join(root, "phase_map.h5")
    with h5py.File(h5, "w") as f:
        f["phase"] = phase
        f["tic_fraction"] = c
        f.attrs["pixel_size_m"] = 1e-7
    # The MCA's automaton table at the comparison angle (d = 0.6 um).
    d = 0.6
    rows = []
    for row in range(int(24 / (0.5 * np.sqrt(3) * d))):
        for col in range(int(130 / d) - (row & 1)):
            rows.append((0.3 + (col + 0.5 * (row & 1)) * d, 0.26 + row * 0.5 * np.sqrt(3) * d))
    xy = np.array(rows)
    comp = os.path.join(root, "stress_at_comparison_angle.csv")
    write_csv(comp, {"x_ref_um": xy[:, 0], "y_ref_um": xy[:, 1], "x_um": xy[:, 0], "y_um": xy[:, 1],
                     "sigma_int_MPa": 400 + 300 * np.sin(xy[:, 0] / 10), "sxx_MPa": xy[:, 0] * 0,
                     "syy_MPa": xy[:, 0] * 0, "sxy_MPa": xy[:, 0] * 0, "phase": xy[:, 0] * 0,
                     "tic_fraction": xy[:, 0] * 0, "particle_id": xy[:, 0] * 0 - 1},
              comment="state at bending angle 3.5 deg (bending.comparison_angle_deg)")
    files["narrow"] = {"fields_csv": fields, "mca_series_csv": series, "fe_load_curve_csv": fe_curve,
                       "mca_stiffness_series_csv": stiff, "fe_beam_load_curve_csv": fe_curve,
                       "phase_map_h5": h5, "phase_map_png": None, "mca_comparison_csv": comp}
    rep = {
        "title": "synthetic", "version": "0.1.0+test",
        "build": {"version": "0.1.0", "git_commit": "abc1234", "source_modified": False,
                  "deal.II": "9.4.1", "HDF5": "1.10.8", "Boost": "1.74.0", "compiler": "GNU 12.2.0",
                  "build_type": "Release"},
        "materials": {"binder": {"name": "NiCr", "tensile_strength_MPa": SIGMA_T}},
        "runs": {"mca": {"bending_narrow": {"program": "cermet-mca", "comparison_angle_deg": 3.5}}},
        "comparison": {"bending": {"narrow": {"smoothing": {"length_um": 1.2, "length_d": 2}}},
                       "checks": []},
        "checks": [{"name": "relative L2", "value": 0.1, "relation": "<=", "tolerance": 0.3,
                    "passed": True, "why": "the smoothing length's share of the field"}],
        "files": files,
    }
    path = os.path.join(root, "report.json")
    with open(path, "w") as f:
        json.dump(rep, f)
    return path


def png_width(path):
    with open(path, "rb") as f:
        head = f.read(24)
    return struct.unpack(">I", head[16:20])[0]


def sweep_labels_state_sigma_t(root):
    """cermet-study's Fig. 6 plots (plot_sweep.py) state σ_t on every normalised axis when given
    --sigma-t-MPa: a two-point synthetic sweep_stats.csv, the figures inspected before saving."""
    import plot_sweep
    stats = os.path.join(root, "sweep_stats.csv")
    cols = {"interface.strength_ratio": [0.5, 2.5], "specimen_failed_mean": [1, 1]}
    for m, v in (("strength_normalized", 0.8), ("critical_angle_deg", 2.0), ("fracture_energy_normalized_deg", 1.5)):
        cols.update({f"{m}_mean": [v, 2 * v], f"{m}_ci95_low": [0.9 * v, 1.8 * v],
                     f"{m}_ci95_high": [1.1 * v, 2.2 * v], f"{m}_n": [3, 3]})
    write_csv(stats, cols)
    labels = []
    original = plot_sweep.save

    def inspecting_save(fig, out_dir, name):
        for ax in fig.axes:
            labels.extend(l for l in (ax.get_xlabel(), ax.get_ylabel()) if "sigma_t" in l)
        original(fig, out_dir, name)

    plot_sweep.save = inspecting_save
    sys.argv = ["plot_sweep.py", "--stats", stats, "--x", "interface.strength_ratio",
                "--out-dir", root, "--sigma-t-MPa", f"{SIGMA_T:g}"]
    plot_sweep.main()
    check(len(labels) >= 3, f"fig6: {len(labels)} normalised axes found")
    for label in labels:
        check(f"{SIGMA_T:g} MPa" in label, f"fig6 axis '{label}' states σ_t = {SIGMA_T:g} MPa")


def main():
    root = tempfile.mkdtemp(prefix="cermet_report_")
    try:
        report_json = synthetic_run(root)
        seen = []
        original = make_report.Figures.save

        def inspecting_save(self, fig, name, alt):
            texts = [t for t in fig.findobj(matplotlib.text.Text) if t.get_visible() and t.get_text().strip()]
            smallest = min(t.get_fontsize() for t in texts)
            check(smallest >= make_report.MIN_FONT_PT,
                  f"{name}: smallest text {smallest:g} pt >= {make_report.MIN_FONT_PT} pt")
            info = {"name": name, "labels": [], "colour": []}
            for ax in fig.axes:
                info["labels"] += [ax.get_xlabel(), ax.get_ylabel()]
                for im in ax.images + [c for c in ax.collections if c.get_array() is not None]:
                    cb = getattr(im, "colorbar", None)
                    info["colour"].append((cb.ax.get_ylabel() if cb else "", im.get_clim()))
            html = original(self, fig, name, alt)
            width = png_width(self.made[-1])
            check(width <= make_report.PAGE_WIDTH_PX,
                  f"{name}: {width} px wide, within the page's {make_report.PAGE_WIDTH_PX} px")
            seen.append(info)
            return html

        make_report.Figures.save = inspecting_save
        out_dir = os.path.join(root, "report")
        os.makedirs(out_dir)
        sys.argv = ["make_report.py", report_json, out_dir]
        rc = make_report.main()
        check(rc == 0, f"make_report exit code {rc}")
        names = [s["name"] for s in seen]
        for must in ("phase_map_narrow", "mca_sigma_int_narrow", "sigma_int_narrow", "load_curves"):
            check(must in names, f"figure {must} drawn for the page")

        sigma_scales = [(s["name"], label, clim) for s in seen for label, clim in s["colour"]
                        if label.startswith("σ_int")]
        check(len(sigma_scales) >= 2, f"{len(sigma_scales)} σ_int colour scales found")
        for name, label, clim in sigma_scales:
            check(clim[0] == 0.0, f"{name}: σ_int scale starts at {clim[0]:g}")
        shared = [clim for s in seen if s["name"] == "sigma_int_narrow" for _, clim in s["colour"]]
        check(len(shared) >= 2 and all(c == shared[0] for c in shared) and shared[0][0] == 0.0,
              f"MCA and FE maps on one scale from 0: {shared}")
        diff = [clim for s in seen if s["name"] == "sigma_int_difference_narrow" for _, clim in s["colour"]]
        check(bool(diff) and diff[0][0] == -diff[0][1], "the difference on a symmetric scale")

        normalised = [l for s in seen for l in s["labels"] if "σ_t" in l or "sigma_t" in l]
        check(bool(normalised), "a normalised axis exists")
        for label in normalised:
            check(f"{SIGMA_T:g} MPa" in label, f"axis '{label}' states σ_t = {SIGMA_T:g} MPa")

        with open(os.path.join(out_dir, "report.html"), encoding="utf-8") as f:
            page = f.read()
        text = re.sub(r"<style>.*?</style>", " ", page, flags=re.S)
        text = re.sub(r"<[^>]+>", " ", re.sub(r'src="data:[^"]*"', "", text))
        hits = re.findall(r"\bissues?\s*#?\s*\d+|#\d+\b", text, flags=re.IGNORECASE)
        check(not hits, f"no issue numbers in the page's text ({hits[:3]})")
        check("9.4.1" in text and "1.10.8" in text and "abc1234" in text,
              "the Versions table shows deal.II, HDF5 and the commit")
        sweep_labels_state_sigma_t(root)
    finally:
        if os.environ.get("CERMET_KEEP_REPORT_TEST"):
            print(f"kept {root}")
        else:
            shutil.rmtree(root, ignore_errors=True)
    if FAILURES:
        print(f"{len(FAILURES)} check(s) failed")
        return 1
    print("report_figures: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
