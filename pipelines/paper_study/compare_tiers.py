#!/usr/bin/env python3
"""Two study tiers side by side: per point and metric, each tier's mean with its 95 % interval
(from cermet-study's sweep_stats.csv) and whether the two intervals overlap.

    compare_tiers.py A_STATS.csv B_STATS.csv --key interface.strength_ratio \
        [--labels "d = 0.6 um" "d = 0.3 um"] > table.md

Points present in both tables are compared; the table is Markdown. Overlapping intervals mean
the tiers' difference is not resolved by these seeds (docs/theory/statistics.md), not that the
tiers agree.
"""
import argparse
import csv
import sys

METRICS = [
    ("strength_normalized", "strength σ_f/σ_t(NiCr)"),
    ("critical_angle_deg", "critical angle (°)"),
    ("fracture_energy_normalized_deg", "fracture energy (σ_f/σ_t · °)"),
    ("interface_share", "interface share of breaks"),
]


def read(path, key):
    with open(path, newline="") as f:
        return {row[key]: row for row in csv.DictReader(f)}


def interval(row, metric):
    try:
        m = float(row[f"{metric}_mean"])
        lo, hi = float(row[f"{metric}_ci95_low"]), float(row[f"{metric}_ci95_high"])
        n = int(float(row[f"{metric}_n"]))
    except (KeyError, ValueError):
        return None
    return m, lo, hi, n


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--key", default="interface.strength_ratio")
    ap.add_argument("--labels", nargs=2, default=["A", "B"])
    args = ap.parse_args()
    a, b = read(args.a, args.key), read(args.b, args.key)
    points = [p for p in a if p in b]
    if not points:
        sys.exit(f"compare_tiers.py: no {args.key} value in both {args.a} and {args.b}")
    la, lb = args.labels
    print(f"| {args.key} | metric | {la}: mean [95 % CI] (n) | {lb}: mean [95 % CI] (n) | "
          f"{lb} / {la} | intervals |")
    print("|---|---|---|---|---|---|")
    for p in sorted(points, key=float):
        for metric, name in METRICS:
            ia, ib = interval(a[p], metric), interval(b[p], metric)
            if ia is None or ib is None:
                continue
            ratio = ib[0] / ia[0] if ia[0] != 0 else float("nan")
            overlap = "overlap" if ia[1] <= ib[2] and ib[1] <= ia[2] else "**apart**"
            print(f"| {p} | {name} | {ia[0]:.3g} [{ia[1]:.3g}, {ia[2]:.3g}] ({ia[3]}) | "
                  f"{ib[0]:.3g} [{ib[1]:.3g}, {ib[2]:.3g}] ({ib[3]}) | {ratio:.2f} | {overlap} |")


if __name__ == "__main__":
    main()
