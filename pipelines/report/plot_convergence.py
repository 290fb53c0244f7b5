#!/usr/bin/env python3
"""Error against cost from a cermet-study convergence study (convergence.csv).

Each run's relative error against the reference (largest over the metrics, and each metric) is
plotted against its wall time (or automaton-steps), log-log, with the tolerance as a line, the
reference's cost as a vertical line and the chosen setting starred. Writes convergence.png and
convergence.svg into --out-dir. Exit code 4: matplotlib is missing.

  /usr/bin/python3 plot_convergence.py --csv DIR/convergence.csv --tolerance 0.05 --out-dir DIR
"""
import argparse
import csv
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("plot_convergence.py: matplotlib is missing (apt install python3-matplotlib)", file=sys.stderr)
    sys.exit(4)

METRICS = {
    "strength_normalized": ("strength", "o"),
    "critical_angle_deg": ("critical angle", "s"),
    "fracture_energy_normalized_deg": ("fracture energy", "^"),
}
SHORT = {"mca.automaton_size_um": "d", "mca.time_step_safety": "k"}


def number(text):
    try:
        return float(text)
    except ValueError:
        return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv", required=True)
    ap.add_argument("--tolerance", type=float, required=True)
    ap.add_argument("--axes", required=True, help="comma-separated varied keys")
    ap.add_argument("--cost", default="wall_time_s", help="wall_time_s or automaton_steps")
    ap.add_argument("--chosen", type=int, default=-1, help="index of the chosen run")
    ap.add_argument("--out-dir", required=True)
    a = ap.parse_args()
    matplotlib.rcParams["svg.hashsalt"] = "cermet"
    axes = a.axes.split(",")
    with open(a.csv, newline="") as f:
        rows = list(csv.DictReader(f))

    fig, ax = plt.subplots(figsize=(6.8, 4.6))
    floor = a.tolerance / 100  # smaller errors (and exact zeros) are drawn here (log axis)
    for metric, (label, marker) in METRICS.items():
        xs, ys = [], []
        for r in rows:
            c, e = number(r[a.cost]), number(r["error_" + metric])
            if r["is_reference"] == "true" or c is None or e is None:
                continue
            xs.append(c)
            ys.append(max(e, floor))
        ax.scatter(xs, ys, marker=marker, facecolors="none", edgecolors="grey", s=28, label=label)
    # A run that misses an event the reference has (or invents one) has an infinite error: drawn
    # as a cross above everything else.
    finite = [number(r["max_error"]) for r in rows if number(r["max_error"]) is not None]
    ceiling = max([a.tolerance * 3] + [2 * e for e in finite])
    missing = [(number(r[a.cost]), r) for r in rows
               if r["status"] == "complete" and r["is_reference"] != "true"
               and number(r["max_error"]) is None and number(r[a.cost]) is not None]
    if missing:
        ax.scatter([m[0] for m in missing], [ceiling] * len(missing), marker="x", color="tab:blue",
                   s=50, label="misses the reference's critical angle (error inf)")
        for c, r in missing:
            tag = " ".join(f"{SHORT.get(k, k)}={r[k]}" for k in axes)
            ax.annotate(tag, (c, ceiling), fontsize=7, xytext=(3, -10), textcoords="offset points")
    xs, ys = [], []
    for r in rows:
        c, e = number(r[a.cost]), number(r["max_error"])
        if r["is_reference"] == "true":
            if c is not None:
                ax.axvline(c, color="tab:purple", linestyle=":", label="reference cost")
            continue
        if c is None or e is None:
            continue
        xs.append(c)
        ys.append(max(e, floor))
        tag = " ".join(f"{SHORT.get(k, k)}={r[k]}" for k in axes)
        ax.annotate(tag, (c, max(e, floor)), fontsize=7, xytext=(3, 3), textcoords="offset points")
        if int(r["index"]) == a.chosen:
            ax.scatter([c], [max(e, floor)], marker="*", s=200, color="tab:orange", zorder=5,
                       label="cheapest within tolerance")
    ax.plot(xs, ys, "o", color="tab:blue", label="largest error")
    ax.axhline(a.tolerance, color="tab:red", linestyle="--", label=f"tolerance {a.tolerance:g}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time, s" if a.cost == "wall_time_s" else "automaton-steps")
    ax.set_ylabel("relative error against the reference")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("What accuracy costs in time", fontsize=10)
    fig.tight_layout()
    fig.savefig(f"{a.out_dir}/convergence.png", dpi=150)
    fig.savefig(f"{a.out_dir}/convergence.svg", metadata={"Date": None})
    plt.close(fig)


if __name__ == "__main__":
    main()
