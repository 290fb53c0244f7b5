#!/usr/bin/python3
"""Figures, tables and README of the seed paper's study from its part folders (run_paper_study.py).

Writes into --results: fig6a.png, fig6b.png (strength, critical angle, fracture energy against the
interface strength ratio, mean and 95 % CI over seeds, every seed as a dot), fig7_ratio0.7.png and
fig7_ratio2.5.png (crack patterns of seed 1 at the snapshot angles, one row), fig8.png (sigma_int
in the central part at the comparison angle, narrow vs wide, one colour scale), load_curves.png
(every point's load curve, mean and min-max band over seeds), hardening_slope.png, resolution.png
(the resolution part's metrics against the automaton size, every seed joined), per-part run
and statistics tables (<part>_runs.csv, <part>_stats.csv; sweep_stats.csv is Fig. 6's) and
README.md (tier, commands, versions, wall time and automaton-steps of every part, the claims).
The intervals come from cermet-study's sweep_stats.csv (docs/theory/statistics.md); nothing here
computes a statistic that the tool reports.
"""
import argparse
import configparser
import csv
import json
import math
import os
import platform
import shutil
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.tri as mtri  # noqa: E402
import numpy as np  # noqa: E402

METRICS = [("strength_normalized", "normalized strength σ_f/σ_t^NiCr"),
           ("critical_angle_deg", "critical bending angle α_c (°)"),
           ("fracture_energy_normalized_deg", "fracture energy (normalized stress · °)")]


def num(text):
    try:
        x = float(text)
        return x if math.isfinite(x) else math.nan
    except (TypeError, ValueError):
        return math.nan


def read_csv(path):
    with open(path, newline="") as f:
        lines = [ln for ln in f if not ln.startswith("#")]
    return list(csv.DictReader(lines))


class Part:
    """One part folder: its per-run rows, its per-point statistics and its varied keys."""

    def __init__(self, name, folder):
        self.name, self.folder = name, folder
        self.runs = read_csv(os.path.join(folder, "sweep.csv"))
        stats = os.path.join(folder, "sweep_stats.csv")
        self.stats = read_csv(stats) if os.path.isfile(stats) else []
        header = list(self.runs[0].keys()) if self.runs else []
        self.axes = header[1:header.index("seed")] if "seed" in header else []

    def points(self):
        """Distinct combinations of the varied values, in plan order."""
        seen = []
        for r in self.runs:
            key = tuple(r[a] for a in self.axes)
            if key not in seen:
                seen.append(key)
        return seen

    def runs_at(self, point):
        return [r for r in self.runs if tuple(r[a] for a in self.axes) == tuple(point)]

    def stat_at(self, point):
        for s in self.stats:
            if tuple(s.get(a) for a in self.axes) == tuple(point):
                return s
        return None

    def label(self, point):
        return ", ".join(f"{a.split('.')[-1]}={v}" for a, v in zip(self.axes, point))


def save(fig, out, name, dpi):
    fig.savefig(os.path.join(out, name), dpi=dpi)
    plt.close(fig)


def finish(fig, out, name, title):
    """A figure's title, layout and file (130 dpi): the common end of the one-row panel figures."""
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    save(fig, out, name, 130)


def interval(stat, metric):
    """(mean, low, high) of a metric at a point from sweep_stats.csv; low/high nan if undefined."""
    if stat is None:
        return math.nan, math.nan, math.nan
    m = num(stat.get(f"{metric}_mean"))
    lo, hi = num(stat.get(f"{metric}_ci95_low")), num(stat.get(f"{metric}_ci95_high"))
    return m, lo, hi


def plot_metric(ax, parts, metric, label):
    fig6 = parts.get("fig6")
    series = []
    if fig6:
        series.append((fig6, lambda p: True, "narrow", "C0", "o", 0.0))
    if "wide_linear" in parts:
        wl = parts["wide_linear"]
        for i, w in enumerate(sorted({r["interface.width_um"] for r in wl.runs}, key=float)):
            series.append((wl, (lambda w: lambda p: p[wl.axes.index("interface.width_um")] == w)(w),
                           f"wide, linear {w} µm", f"C{i + 1}", "s", 0.03 * (i + 1)))
    if "wide_power" in parts:
        series.append((parts["wide_power"], lambda p: True, "wide, power p = 2, 0.8 µm", "C5",
                       "D", -0.03))
    for part, keep, name, colour, marker, dx in series:
        ri = part.axes.index("interface.strength_ratio") if "interface.strength_ratio" in part.axes \
            else None
        if ri is None:
            continue
        xs, ms, los, his = [], [], [], []
        for p in part.points():
            if not keep(p):
                continue
            x = num(p[ri]) + dx
            for r in part.runs_at(p):
                y = num(r.get(metric))
                bound = metric == "critical_angle_deg" and math.isnan(y)
                if bound:  # no failure by the angle limit: the final angle is a lower bound
                    y = num(r.get("final_angle_deg"))
                ax.plot([x], [y], "^" if bound else ".", color=colour, alpha=0.35, ms=5,
                        mfc="none" if bound else colour)
            m, lo, hi = interval(part.stat_at(p), metric)
            xs.append(x), ms.append(m), los.append(lo), his.append(hi)
        xs, ms, los, his = map(np.array, (xs, ms, los, his))
        if len(xs) == 0:
            continue
        err = np.array([ms - los, his - ms])
        err = np.where(np.isfinite(err), err, 0.0)
        ax.errorbar(xs, ms, yerr=err, fmt=marker + "-" if part is fig6 else marker, color=colour,
                    capsize=3, label=name, ms=5)
    ax.set_xlabel("interface strength σ_t^bound / σ_t^NiCr")
    ax.set_ylabel(label)
    ax.grid(alpha=0.3)


def seeds_note(parts):
    n = {p.name: len({r["seed"] for r in p.runs}) for p in parts.values()}
    return ", ".join(f"{k}: {v}" for k, v in n.items() if k in ("fig6", "wide_linear",
                                                                  "wide_power"))


def fig6(parts, tier_text, out):
    note = (f"mean and 95 % CI (Student t) over seeds ({seeds_note(parts)}); dots: single seeds; "
            f"open triangles: no failure by the angle limit (final angle, a lower bound)")
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.3))
    for ax, (m, lab) in zip(axes, METRICS[:2]):
        plot_metric(ax, parts, m, lab)
    axes[0].legend(fontsize=7)
    fig.suptitle("Fig. 6a — strength and critical angle vs interface strength\n" + tier_text,
                 fontsize=9)
    fig.text(0.5, 0.005, note, ha="center", fontsize=7)
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    save(fig, out, "fig6a.png", 130)
    fig, ax = plt.subplots(figsize=(6, 4.3))
    plot_metric(ax, parts, *METRICS[2])
    ax.legend(fontsize=7)
    fig.suptitle("Fig. 6b — fracture energy vs interface strength\n" + tier_text, fontsize=9)
    fig.text(0.5, 0.005, note, ha="center", fontsize=6)
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    save(fig, out, "fig6b.png", 130)


# Phase and pair-type codes of the snapshots (mixture/include/cermet/mixture/phase_map.hpp,
# pair_strength.hpp).
PHASE_COLOURS = {0: "#d9d9d9", 1: "#4d4d4d", 2: "#7f7f7f", 3: "#a6a6a6"}
PAIR_TYPES = {0: ("binder", "#e41a1c"), 1: ("TiC", "#ff7f00"), 2: ("interface", "#377eb8"),
              3: ("transition zone", "#984ea3")}


def snapshot_angles(folder):
    """[(group, bending angle in deg)] of a run's snapshots.h5: the exact angle each snapshot
    records (attribute bending_angle_deg), or for older runs, which carry their time only, the
    angle interpolated in time from series.csv."""
    import h5py
    with h5py.File(os.path.join(folder, "snapshots.h5"), "r") as f:
        groups = sorted(f.keys())
        if all("bending_angle_deg" in f[g].attrs for g in groups):
            return [(g, float(f[g].attrs["bending_angle_deg"])) for g in groups]
        times_us = [f[g].attrs["time_s"] * 1e6 for g in groups]
    rows = read_csv(os.path.join(folder, "series.csv"))
    t = np.array([num(q["time_us"]) for q in rows])
    alpha = np.array([num(q["bending_angle_deg"]) for q in rows])
    return [(g, float(np.interp(tg, t, alpha))) for g, tg in zip(groups, times_us)]


def draw_cracks(ax, folder, group, panel_width_in, half_width_um=30.0):
    """The central part of one snapshot: automata by phase, broken pairs by type."""
    import h5py
    with h5py.File(os.path.join(folder, "snapshots.h5"), "r") as f:
        g = f[group]
        xy = g["position_m"][:, :2] * 1e6
        phase = g["phase"][:]
        cracks = g["crack_position_m"][:, :2] * 1e6
        types = g["crack_pair_type"][:]
    centre = 0.5 * (xy[:, 0].min() + xy[:, 0].max())
    keep = np.abs(xy[:, 0] - centre) <= half_width_um
    colours = np.array([PHASE_COLOURS.get(int(q), "#ffffff") for q in phase[keep]])
    # Squares one automaton wide: the spacing from the area per automaton, in points.
    span = np.ptp(xy[keep, 0]) * np.ptp(xy[keep, 1])
    size_pt = panel_width_in * 72.0 / (2.0 * half_width_um) * math.sqrt(span / max(keep.sum(), 1))
    ax.scatter(xy[keep, 0], xy[keep, 1], s=size_pt ** 2, c=colours, marker="s", linewidths=0)
    ck = np.abs(cracks[:, 0] - centre) <= half_width_um if len(cracks) else np.zeros(0, bool)
    for code, (name, colour) in PAIR_TYPES.items():
        sel = ck & (types == code)
        if sel.any():
            ax.scatter(cracks[sel, 0], cracks[sel, 1], s=max(2.5, 0.6 * size_pt ** 2), c=colour,
                       linewidths=0,
                       label=f"broken {name}")
    ax.set_xlim(centre - half_width_um, centre + half_width_um)
    ax.set_aspect("equal")
    ax.set_xticks([]), ax.set_yticks([])


def fig7(parts, out):
    made = []
    fig6p = parts.get("fig6")
    if not fig6p:
        return made
    ri = fig6p.axes.index("interface.strength_ratio")
    for ratio in ("0.7", "2.5"):
        runs = [r for r in fig6p.runs if num(r[fig6p.axes[ri]]) == float(ratio) and r["seed"] == "1"]
        if not runs:
            continue
        folder = os.path.join(fig6p.folder, runs[0]["run_dir"])
        if not os.path.isfile(os.path.join(folder, "snapshots.h5")):
            continue
        shots = [(g, a) for g, a in snapshot_angles(folder) if a > 0.05]
        if len(shots) > 1 and shots[-1][1] - shots[-2][1] < 0.05:  # final state = last angle
            shots.pop(-2)
        if not shots:
            continue
        fig, axes = plt.subplots(1, len(shots), figsize=(2.9 * len(shots), 1.75))
        for i, (ax, (g, a)) in enumerate(zip(np.atleast_1d(axes), shots)):
            draw_cracks(ax, folder, g, 2.9 * 0.9)
            ax.set_title(f"α = {a:.2f}°" + (" (end)" if i == len(shots) - 1 else ""), fontsize=8)
        handles, labels = [], []
        for ax in np.atleast_1d(axes):
            for h, lab in zip(*ax.get_legend_handles_labels()):
                if lab not in labels:
                    handles.append(h), labels.append(lab)
        if handles:
            fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=7,
                       markerscale=4, frameon=False)
        fig.suptitle(f"Fig. 7 — fracture of the central part (|x − W/2| ≤ 30 µm), σ_t^bound = "
                     f"{ratio} σ_t^NiCr, narrow interfaces, seed 1; TiC dark, NiCr light",
                     fontsize=9)
        fig.tight_layout(rect=(0, 0.1, 1, 0.93))
        name = f"fig7_ratio{ratio}.png"
        save(fig, out, name, 170)
        made.append(name)
    return made


def fig8(parts, out):
    part = parts.get("fig8")
    if not part:
        return False
    ki = part.axes.index("interface.kind")
    fields = {}
    for kind in ("narrow", "wide"):
        runs = [r for r in part.runs if r[part.axes[ki]] == kind and r["seed"] == "1"]
        if not runs:
            return False
        folder = os.path.join(part.folder, runs[0]["run_dir"])
        path = os.path.join(folder, "stress_at_comparison_angle.csv")
        if not os.path.isfile(path):
            return False
        rows = read_csv(path)
        with open(path) as f:
            first = f.readline().strip("# \n")
        x = np.array([num(r["x_um"]) for r in rows])
        y = np.array([num(r["y_um"]) for r in rows])
        xr = np.array([num(r["x_ref_um"]) for r in rows])
        s = np.array([num(r["sigma_int_MPa"]) for r in rows])
        centre = 0.5 * (xr.min() + xr.max())
        keep = np.abs(xr - centre) <= 30.0
        fields[kind] = (x[keep], y[keep], s[keep], first, num(runs[0].get(
            "gradient_path_max_median_MPa_per_um")))
    vmax = float(np.nanpercentile(np.concatenate([f[2] for f in fields.values()]), 99.5))
    fig, axes = plt.subplots(2, 1, figsize=(9, 5.2))
    for ax, (kind, (x, y, s, first, g)) in zip(axes, fields.items()):
        tri = mtri.Triangulation(x, y)
        # Drop the long triangles of the Delaunay hull: the field lives on the automata only.
        e = np.array([max(np.hypot(x[a] - x[b], y[a] - y[b]) for a, b in ((t[0], t[1]),
                      (t[1], t[2]), (t[2], t[0]))) for t in tri.triangles])
        tri.set_mask(e > 2.5 * np.median(e))
        im = ax.tripcolor(tri, s, shading="gouraud", cmap="jet", vmin=0.0, vmax=vmax)
        ax.set_aspect("equal")
        ax.set_title(f"({'a' if kind == 'narrow' else 'b'}) {kind} interfaces — {first}; median "
                     f"of the paths' largest |dσ_int/dn| {g:.1f} MPa/µm", fontsize=8)
        ax.set_ylabel("y (µm)")
    axes[-1].set_xlabel("x (µm)")
    fig.colorbar(im, ax=list(axes), label="stress intensity σ_int (MPa)", shrink=0.9)
    fig.suptitle("Fig. 8 — stress intensity in the central part (|x − W/2| ≤ 30 µm), seed 1, "
                 "fracture off", fontsize=9)
    save(fig, out, "fig8.png", 140)
    return True


def load_curves(parts, out):
    shown = [p for p in parts.values() if p.runs]
    if not shown:
        return False
    fig, axes = plt.subplots(len(shown), 1, figsize=(8, 2.8 * len(shown)), squeeze=False)
    for ax, part in zip(axes[:, 0], shown):
        for i, p in enumerate(part.points()):
            curves = []
            for r in part.runs_at(p):
                path = os.path.join(part.folder, r["run_dir"], "series.csv")
                if r.get("status") != "complete" or not os.path.isfile(path):
                    continue
                rows = read_csv(path)
                a = np.array([num(q["bending_angle_deg"]) for q in rows])
                s = np.array([num(q["normalized_stress"]) for q in rows])
                curves.append((a, s))
            if not curves:
                continue
            end = max(c[0].max() for c in curves)
            grid = np.linspace(0.0, end, 300)
            ys = np.array([np.where(grid <= c[0].max(), np.interp(grid, c[0], c[1]), np.nan)
                           for c in curves])
            # Mean and min-max band while every seed's curve runs; past the first seed's end
            # the seeds are drawn alone (a mean over fewer seeds would jump where one ends).
            allin = np.all(np.isfinite(ys), axis=0)
            colour = f"C{i % 10}"
            ax.plot(grid[allin], ys[:, allin].mean(axis=0), color=colour, lw=1.3,
                    label=f"{part.label(p)} (n={len(curves)})")
            if len(curves) > 1:
                ax.fill_between(grid[allin], ys[:, allin].min(axis=0), ys[:, allin].max(axis=0),
                                color=colour, alpha=0.2, lw=0)
            for y in ys:
                tail = np.isfinite(y) & ~allin
                ax.plot(grid[tail], y[tail], color=colour, lw=0.5, alpha=0.6)
        ax.set_title(f"part {part.name}: mean over seeds and min-max band while all seeds run; "
                     "then each seed alone (thin)", fontsize=8)
        ax.set_ylabel("σ / σ_t^NiCr")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, ncol=2)
    axes[-1, 0].set_xlabel("bending angle α (°)")
    fig.tight_layout()
    save(fig, out, "load_curves.png", 120)
    return True


def hardening(parts, out):
    part = parts.get("fig8")
    if not part:
        return False
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6))
    for ax, metric, lab in ((axes[0], "hardening_slope_per_deg", "hardening slope (1/°)"),
                            (axes[1], "initial_slope_per_deg", "initial slope (1/°)")):
        for i, p in enumerate(part.points()):
            ys = [num(r.get(metric)) for r in part.runs_at(p)]
            ax.plot([i] * len(ys), ys, ".", color="gray", alpha=0.6)
            m, lo, hi = interval(part.stat_at(p), metric)
            err = [[m - lo if math.isfinite(lo) else 0], [hi - m if math.isfinite(hi) else 0]]
            ax.errorbar([i], [m], yerr=err, fmt="o", color=f"C{i}", capsize=4)
        ax.set_xticks(range(len(part.points())))
        ax.set_xticklabels([part.label(p) for p in part.points()], fontsize=8)
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
    finish(fig, out, "hardening_slope.png", "Slopes of the bending load curve, pre-fracture state "
           "(fracture off) — mean and 95 % CI over seeds")
    return True


def resolution(parts, out):
    """resolution.png: each metric of the `resolution` part against the automaton size d, every
    seed's runs joined by a thin line (the same structure at every d), the means with their 95 %
    intervals, and the first-order line through the origin that a criterion without a length
    scale predicts for the post-peak metrics (value ∝ d), drawn through the finest size's mean."""
    part = parts.get("resolution")
    key = "mca.automaton_size_um"
    if not part or key not in part.axes:
        return False
    di = part.axes.index(key)
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.6))
    for ax, (metric, lab) in zip(axes, METRICS):
        by_seed = {}
        for p in part.points():
            for r in part.runs_at(p):
                by_seed.setdefault(r["seed"], []).append((num(p[di]), num(r.get(metric))))
        for seed, xy in sorted(by_seed.items()):
            xy.sort()
            ax.plot([x for x, _ in xy], [y for _, y in xy], ".-", color="gray", alpha=0.5, lw=0.8,
                    label="each seed" if seed == min(by_seed) else None)
        xs, ms, los, his = [], [], [], []
        for p in part.points():
            m, lo, hi = interval(part.stat_at(p), metric)
            xs.append(num(p[di])), ms.append(m), los.append(lo), his.append(hi)
        xs, ms, los, his = map(np.array, (xs, ms, los, his))
        err = np.where(np.isfinite([ms - los, his - ms]), [ms - los, his - ms], 0.0)
        ax.errorbar(xs, ms, yerr=err, fmt="o", color="C3", capsize=4, label="mean, 95 % CI")
        if metric != "strength_normalized" and len(xs) and np.isfinite(ms[np.argmin(xs)]):
            x0 = xs[np.argmin(xs)]
            line = np.linspace(0.0, xs.max(), 20)
            ax.plot(line, ms[np.argmin(xs)] * line / x0, ":", color="C0",
                    label="∝ d through the finest mean")
        ax.set_xlim(0.0, 1.1 * xs.max())
        ax.set_ylim(bottom=0.0)
        ax.set_xlabel("automaton size d (µm)")
        ax.set_ylabel(lab, fontsize=8)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    finish(fig, out, "resolution.png", "Part resolution: one point against the automaton size — "
           "every seed, and mean with 95 % CI over seeds")
    return True


SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def relative(text):
    """Paths inside the repository as written from its root (the README is committed)."""
    return os.path.normpath(text).replace(SOURCE + os.sep, "") if os.path.exists(text) else \
        text.replace(SOURCE + os.sep, "")


def part_cost(part, log_entry):
    complete = [r for r in part.runs if r.get("status") == "complete"]
    steps = sum(num(r.get("steps")) * num(r.get("automata")) for r in complete
                if math.isfinite(num(r.get("steps"))))
    run_wall = sum(num(r.get("wall_time_s")) for r in complete
                   if math.isfinite(num(r.get("wall_time_s"))))
    return {"runs": len(part.runs), "complete": len(complete),
            "seeds": len({r["seed"] for r in part.runs}), "automaton_steps": steps,
            "run_wall_time_s": run_wall, "part_wall_time_s": log_entry.get("wall_time_s"),
            "ranks": log_entry.get("ranks"), "command": relative(log_entry.get("command", ""))}


def versions(parts):
    cermet = set()
    for p in parts.values():
        for r in p.runs[:1]:
            path = os.path.join(p.folder, r["run_dir"], "summary.json")
            if os.path.isfile(path):
                with open(path) as f:
                    cermet.add(json.load(f).get("version", "?"))
    return {"cermet": sorted(cermet), "python": platform.python_version(),
            "numpy": np.__version__, "matplotlib": matplotlib.__version__}


def readme(parts, tier, tier_name, log, figures, out, study_path):
    costs = {n: part_cost(p, log.get(n, {})) for n, p in parts.items()}
    total_steps = sum(c["automaton_steps"] for c in costs.values())
    total_run = sum(c["run_wall_time_s"] for c in costs.values())
    total_part = sum(c["part_wall_time_s"] or 0 for c in costs.values())
    v = versions(parts)
    lines = [f"# The seed paper's study — tier `{tier_name}`", "",
             f"Tier: {tier.get('describe', '')}.", "",
             "Regenerate (reuses every complete run in the run folders):", "", "```sh",
             f"cmake --build build --target paper-study    # CERMET_PAPER_TIER={tier_name}",
             f"# or: pipelines/paper_study/run_paper_study.py --tier {tier_name} --ranks 2",
             "```", "",
             f"Study definition: `{relative(study_path)}`; "
             "statistics: `docs/theory/statistics.md`; claims: `docs/theory/paper-claims.md`.", "",
             "## Cost of every part", "",
             "| part | runs (complete) | seeds | automaton-steps | run time (core-s) | part wall, all invocations (s) | ranks |",
             "|---|---|---|---|---|---|---|"]
    for n, c in costs.items():
        pw = f"{c['part_wall_time_s']:.0f}" if c["part_wall_time_s"] else "–"
        lines.append(f"| {n} | {c['runs']} ({c['complete']}) | {c['seeds']} | "
                     f"{c['automaton_steps']:.3g} | {c['run_wall_time_s']:.0f} | {pw} | "
                     f"{c['ranks'] or '–'} |")
    lines += [f"| **all** | {sum(c['runs'] for c in costs.values())} | | {total_steps:.3g} | "
              f"{total_run:.0f} ({total_run / 3600:.2f} core-h) | {total_part:.0f} | |", "",
              "Commands of the parts:", "", "```sh"]
    lines += [relative(c["command"]) for c in costs.values() if c["command"]]
    lines += ["```", "", "## Figures and tables", ""]
    lines += [f"- `{f}`" for f in figures]
    lines += [f"- `{n}_runs.csv`, `{n}_stats.csv`: every run, and mean/std/95 % CI per point"
              for n in parts]
    if os.path.isfile(os.path.join(out, "notes.md")):
        lines.append("- `notes.md`: the reading of these results claim by claim, with the likely "
                     "reasons where a claim does not come out (written by hand, dated)")
    lines += ["- `sweep_stats.csv`: Fig. 6's statistics (= `fig6_stats.csv`)",
              "- `claims.md`, `claims.json`: the paper's claims, one by one", "",
              "## Versions", "",
              f"cermet {', '.join(v['cermet'])}; python {v['python']}, numpy {v['numpy']}, "
              f"matplotlib {v['matplotlib']}; made {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}.",
              ""]
    claims = os.path.join(out, "claims.md")
    if os.path.isfile(claims):
        with open(claims) as f:
            lines += ["## The paper's claims", "", f.read().split("\n", 1)[-1]]
    return "\n".join(lines) + "\n", {"parts": costs, "automaton_steps": total_steps,
                                     "run_wall_time_s": total_run, "versions": v}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", required=True)
    ap.add_argument("--results", required=True)
    ap.add_argument("--study", required=True)
    ap.add_argument("--tier", required=True)
    ap.add_argument("--parts", default="")
    a = ap.parse_args()
    cfg = configparser.ConfigParser(interpolation=None, inline_comment_prefixes=None)
    cfg.optionxform = str
    cfg.read(a.study)
    tier = cfg[f"tier.{a.tier}"]
    names = [p for p in a.parts.split(",") if p]
    parts = {n: Part(n, os.path.join(a.runs, n)) for n in names
             if os.path.isfile(os.path.join(a.runs, n, "sweep.csv"))}
    log = {}
    if os.path.isfile(os.path.join(a.runs, "parts.json")):
        with open(os.path.join(a.runs, "parts.json")) as f:
            log = json.load(f)
    os.makedirs(a.results, exist_ok=True)
    tier_text = f"tier {a.tier}: {tier.get('describe', '')}"
    tier_text = tier_text if len(tier_text) < 130 else tier_text[:127] + "…"
    figures = []
    if "fig6" in parts:
        fig6(parts, tier_text, a.results)
        figures += ["fig6a.png", "fig6b.png"]
    figures += fig7(parts, a.results)
    if fig8(parts, a.results):
        figures.append("fig8.png")
    if load_curves(parts, a.results):
        figures.append("load_curves.png")
    if hardening(parts, a.results):
        figures.append("hardening_slope.png")
    if resolution(parts, a.results):
        figures.append("resolution.png")
    for n, p in parts.items():
        shutil.copyfile(os.path.join(p.folder, "sweep.csv"), os.path.join(a.results, f"{n}_runs.csv"))
        if p.stats:
            shutil.copyfile(os.path.join(p.folder, "sweep_stats.csv"),
                            os.path.join(a.results, f"{n}_stats.csv"))
    if "fig6" in parts and parts["fig6"].stats:
        shutil.copyfile(os.path.join(parts["fig6"].folder, "sweep_stats.csv"),
                        os.path.join(a.results, "sweep_stats.csv"))
    text, summary = readme(parts, tier, a.tier, log, figures, a.results, a.study)
    claims_json = os.path.join(a.results, "claims.json")
    if os.path.isfile(claims_json):
        with open(claims_json) as f:
            summary["claims"] = json.load(f)
    summary.update({"tier": a.tier, "tier_describe": tier.get("describe", ""), "figures": figures})
    for name, content in (("README.md", text), ("summary.json", json.dumps(summary, indent=1))):
        tmp = os.path.join(a.results, f".{name}.tmp")
        with open(tmp, "w") as f:
            f.write(content)
        os.replace(tmp, os.path.join(a.results, name))
    print(f"paper_figures: {len(figures)} figures, {len(parts)} parts -> {a.results}",
          file=sys.stderr)


if __name__ == "__main__":
    main()
