#!/usr/bin/env python3
"""Rate evidence from a cermet-study rate study (rate.csv, elastic_linearity.csv).

Four panels against the mandrel speed (log scale): normalized strength, critical bending angle,
fracture energy — one line per group of the other varied keys, the bar at the fastest speed the
seed standard deviation measured there — and the elastic load curve's largest deviation from a
straight line over 0.1-1 deg together with the kinetic-to-external-work ratio at the peak.
Writes rate.png and rate.svg into --out-dir. Exit code 4: matplotlib is missing.

  /usr/bin/python3 plot_rate.py --rate DIR/rate.csv --elastic DIR/elastic_linearity.csv \
      --group bending.start --group interface.strength_ratio --out-dir DIR
"""
import argparse
import csv
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import NullFormatter, ScalarFormatter
except ImportError:
    print("plot_rate.py: matplotlib is missing (apt install python3-matplotlib)", file=sys.stderr)
    sys.exit(4)

METRICS = [
    ("strength_normalized", r"strength $\sigma_f^{max}/\sigma_t^{NiCr}$"),
    ("critical_angle_deg", "critical bending angle, deg"),
    ("fracture_energy_normalized_deg", r"fracture energy, $\sigma_f/\sigma_t^{NiCr}$ x deg"),
]
STYLES = ["-", "--", ":", "-."]


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def read(path):
    if not path or not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return [row for row in csv.DictReader(f)]


def speed_axis(ax, speeds):
    ax.set_xscale("log")
    if speeds:
        ax.set_xticks(sorted(speeds))
    ax.xaxis.set_major_formatter(ScalarFormatter())
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("mandrel speed, m/s")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rate", required=True)
    ap.add_argument("--elastic")
    ap.add_argument("--group", action="append", default=[])
    ap.add_argument("--out-dir", required=True)
    ap.add_argument("--note", default="")
    ap.add_argument("--sigma-t-MPa", type=float,
                    help="the binder's tensile strength the normalised axes divide by (stated on them)")
    args = ap.parse_args()
    rows = read(args.rate)
    groups = {}
    for r in rows:
        key = tuple(r.get(g, "") for g in args.group)
        groups.setdefault(key, []).append(r)
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    for (m, label), ax in zip(METRICS, axes.flat):
        for n, (key, rs) in enumerate(sorted(groups.items())):
            pts = sorted((number(r["speed_m_per_s"]), number(r[m]), number(r[m + "_seed_std"]))
                         for r in rs)
            xs = [p[0] for p in pts if p[1] is not None]
            ys = [p[1] for p in pts if p[1] is not None]
            name = ", ".join(f"{g.split('.')[-1]}={v}" for g, v in zip(args.group, key)) or "scene"
            line, = ax.plot(xs, ys, STYLES[(n // 10) % len(STYLES)], marker="o", label=name)
            if pts and pts[-1][1] is not None and pts[-1][2] is not None:
                ax.errorbar([pts[-1][0]], [pts[-1][1]], yerr=[pts[-1][2]], color=line.get_color(),
                            capsize=4)
        speed_axis(ax, {number(r["speed_m_per_s"]) for r in rows})
        # Normalised metrics state the stress they divide by.
        by = f", $\\sigma_t^{{NiCr}}$ = {args.sigma_t_MPa:g} MPa" if args.sigma_t_MPa and "sigma_t" in label else ""
        ax.set_ylabel(label + by)
        ax.grid(True, which="both", alpha=0.3)
    axes.flat[0].legend(fontsize=7)
    ax = axes.flat[3]
    elastic = read(args.elastic)
    by_start = {}
    for r in elastic:
        by_start.setdefault(r.get("bending.start", "scene"), []).append(r)
    for n, (start, rs) in enumerate(sorted(by_start.items())):
        pts = sorted((number(r["bending.velocity_m_per_s"]), number(r["load_linearity_max_deviation"]))
                     for r in rs)
        pts = [p for p in pts if p[1] is not None]
        ax.plot([p[0] for p in pts], [100 * p[1] for p in pts], STYLES[n % len(STYLES)], marker="s",
                label=f"elastic, start={start}: largest deviation from a line, %")
    kin = {}
    for r in rows:
        v, k = number(r["speed_m_per_s"]), number(r.get("kinetic_to_external_work_at_peak"))
        if v is not None and k is not None:
            kin.setdefault(v, []).append(k)
    if kin:
        xs = sorted(kin)
        ax.plot(xs, [100 * max(kin[x]) for x in xs], "k:", marker="^",
                label="kinetic / external work at the peak (largest), %")
    speed_axis(ax, {number(r["speed_m_per_s"]) for r in rows})
    ax.set_ylabel("%")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.suptitle("Loading-rate evidence" + (f" ({args.note})" if args.note else ""), fontsize=10)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(args.out_dir, f"rate.{ext}"), dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main())
