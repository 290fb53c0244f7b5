#!/usr/bin/env python3
"""Fig. 6 of the seed paper from a cermet-study sweep (sweep_stats.csv).

fig6a: normalized strength (left axis) and critical bending angle (right axis) against the first
varied key; fig6b: fracture energy against it. Markers are the mean over the structure seeds, bars
its 95 % Student-t interval (the table's <metric>_ci95_low/_ci95_high columns; no bar where a point
has fewer than two seeds, docs/theory/statistics.md). Further varied keys give one line style
each. Writes PNG and SVG into --out-dir. Exit code 4: matplotlib is missing.

  /usr/bin/python3 plot_sweep.py --stats DIR/sweep_stats.csv --x interface.strength_ratio --out-dir DIR
"""
import argparse
import csv
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("plot_sweep.py: matplotlib is missing (apt install python3-matplotlib)", file=sys.stderr)
    sys.exit(4)

LABELS = {
    "interface.strength_ratio": r"interface strength ratio $\sigma_t^{bound}/\sigma_t^{NiCr}$",
    "interface.kind": "interface",
    "interface.width_um": "interface width, um",
    "mca.automaton_size_um": "automaton size d, um",
}
STYLES = ["-", "--", ":", "-."]


def sigma_t_text(value):
    """', σ_t^NiCr = 700 MPa' for the labels of normalised axes (empty when not given)."""
    return "" if value is None else rf", $\sigma_t^{{NiCr}}$ = {value:g} MPa"


def number(text):
    try:
        return float(text)
    except ValueError:
        return None


def series(rows, metric):
    """mean, ci95_low, ci95_high of a metric per row (None where the table has no value)."""
    return [tuple(number(r.get(f"{metric}_{s}", "")) for s in ("mean", "ci95_low", "ci95_high"))
            for r in rows]


def draw(ax, xs, stats, colour, marker, style, label):
    """Means as markers (joined by `style`), 95 % intervals as bars where they are defined."""
    pts = [(x, s) for x, s in zip(xs, stats) if s[0] is not None]
    if not pts:
        return
    ax.plot([p[0] for p in pts], [p[1][0] for p in pts], color=colour, marker=marker,
            linestyle=style, label=label)
    bars = [(x, m, lo, hi) for x, (m, lo, hi) in pts if lo is not None and hi is not None]
    if bars:
        ax.errorbar([b[0] for b in bars], [b[1] for b in bars],
                    yerr=[[b[1] - b[2] for b in bars], [b[3] - b[1] for b in bars]],
                    color=colour, linestyle="none", capsize=3)


def seeds_text(rows, metrics):
    """What the markers and bars are, with the seed counts the table gives for `metrics`."""
    ns = sorted({int(n) for r in rows for m in metrics
                 if (n := number(r.get(f"{m}_n", ""))) is not None and n > 0})
    if not ns:
        return "no complete runs"
    if ns[-1] < 2:
        return "mean of 1 seed, no interval"
    seeds = f"{ns[0]} seeds" if len(ns) == 1 else f"{ns[0]}-{ns[-1]} seeds per point"
    text = f"mean and 95 % CI over {seeds}"
    return text + ("; no bar at n = 1" if ns[0] < 2 else "")


def draw_bounds(ax, xs, rows, colour, label, value, show):
    """Hollow up-triangles where the value is only a lower bound (the specimen had not failed by
    the angle limit): `value(row)` gives the bound, `show(row)` says whether the row is one."""
    pts = [(x, value(r)) for x, r in zip(xs, rows) if show(r) and value(r) is not None]
    if pts:
        ax.scatter([p[0] for p in pts], [p[1] for p in pts], marker="^", s=60, facecolors="none",
                   edgecolors=colour, label=label, zorder=4)


def unfailed(r):
    f = number(r.get("specimen_failed_mean", ""))
    return f is not None and f < 1.0


def save(fig, out_dir, name):
    fig.tight_layout()
    fig.savefig(f"{out_dir}/{name}.png", dpi=150)
    fig.savefig(f"{out_dir}/{name}.svg", metadata={"Date": None})
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stats", required=True)
    ap.add_argument("--x", required=True, help="the varied key on the x axis")
    ap.add_argument("--group", action="append", default=[], help="further varied keys")
    ap.add_argument("--out-dir", required=True)
    ap.add_argument("--note", default="", help="subtitle (scene, resolution, seeds)")
    ap.add_argument("--sigma-t-MPa", type=float,
                    help="the binder's tensile strength the normalised axes divide by (stated on them)")
    a = ap.parse_args()
    by = sigma_t_text(a.sigma_t_MPa)
    matplotlib.rcParams["svg.hashsalt"] = "cermet"  # reproducible SVG ids

    with open(a.stats, newline="") as f:
        rows = list(csv.DictReader(f))
    categorical = any(number(r[a.x]) is None for r in rows)
    categories = []
    for r in rows:
        if r[a.x] not in categories:
            categories.append(r[a.x])
    groups = {}
    for r in rows:
        groups.setdefault(tuple(r[g] for g in a.group), []).append(r)

    def xs_of(group_rows):
        if categorical:
            return [categories.index(r[a.x]) for r in group_rows]
        return [float(r[a.x]) for r in group_rows]

    def finish_x(ax):
        label = LABELS.get(a.x, a.x)
        ax.set_xlabel(label + (by if "sigma_t^{NiCr}" in label else ""))
        if categorical:
            ax.set_xticks(range(len(categories)), categories)
            ax.set_xlim(-0.5, len(categories) - 0.5)
        ax.grid(True, alpha=0.3)

    def group_label(key, prefix):
        return prefix + ("" if not key else " (" + ", ".join(f"{g}={v}" for g, v in zip(a.group, key)) + ")")

    # (a) strength and critical angle
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax2 = ax.twinx()
    for i, (key, grows) in enumerate(groups.items()):
        order = sorted(range(len(grows)), key=lambda k: xs_of(grows)[k])
        grows = [grows[k] for k in order]
        xs = xs_of(grows)
        # Categories (narrow, wide) are not a continuum: markers only.
        style = "none" if categorical else STYLES[i % len(STYLES)]
        draw(ax, xs, series(grows, "strength_normalized"), "tab:blue", "o", style,
             group_label(key, "strength"))
        draw(ax2, xs, series(grows, "critical_angle_deg"), "tab:red", "s", style,
             group_label(key, "critical angle"))
        draw_bounds(ax2, xs, grows, "tab:red", group_label(key, "not reached: >= final angle"),
                    lambda r: number(r.get("final_angle_deg_mean", "")),
                    lambda r: number(r.get("critical_angle_deg_mean", "")) is None)
    finish_x(ax)
    ax.set_ylim(bottom=0)
    ax2.set_ylim(bottom=0)
    ax.set_ylabel(r"normalized strength $\sigma_f^{max}/\sigma_t^{NiCr}$" + by, color="tab:blue")
    ax2.set_ylabel("critical bending angle, deg", color="tab:red")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, loc="upper left", fontsize=8)
    ax.set_title("Fig. 6a: strength and critical angle ("
                 + seeds_text(rows, ["strength_normalized", "critical_angle_deg"]) + ")"
                 + (f"\n{a.note}" if a.note else ""), fontsize=9)
    save(fig, a.out_dir, "fig6a")

    # (b) fracture energy
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for i, (key, grows) in enumerate(groups.items()):
        order = sorted(range(len(grows)), key=lambda k: xs_of(grows)[k])
        grows = [grows[k] for k in order]
        draw(ax, xs_of(grows), series(grows, "fracture_energy_normalized_deg"), "tab:green", "D",
             "none" if categorical else STYLES[i % len(STYLES)], group_label(key, "fracture energy"))
        draw_bounds(ax, xs_of(grows), grows, "tab:green",
                    group_label(key, "not failed by the angle limit: lower bound"),
                    lambda r: number(r.get("fracture_energy_normalized_deg_mean", "")), unfailed)
    finish_x(ax)
    ax.set_ylim(bottom=0)
    ax.set_ylabel(r"fracture energy, $\sigma_f/\sigma_t^{NiCr}$ x deg" + by)
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title("Fig. 6b: fracture energy ("
                 + seeds_text(rows, ["fracture_energy_normalized_deg"]) + ")"
                 + (f"\n{a.note}" if a.note else ""), fontsize=9)
    save(fig, a.out_dir, "fig6b")


if __name__ == "__main__":
    main()
