#!/usr/bin/python3
"""Compares the results of a serial and an MPI run of cermet-fe: every number under results
(except timings, rank counts and file lists) must agree to a relative 1e-6 of its own size (or of
the largest value of its list, for arrays such as the residual histories). The runs differ only in
the AMG preconditioner's partition, and the Newton and CG tolerances (1e-10, 1e-12) bound the
difference far below 1e-6; Newton residual histories are skipped (they are at round-off level).
Also compares the sample files (samples.csv / grid.csv) column by column."""
import csv
import json
import math
import os
import sys

SKIP = {"timings", "mpi_ranks", "fields", "newton", "source", "output", "file"}
REL = 1e-6
worst = [0.0, ""]


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def scale_of(v):
    """Largest magnitude among the numbers of v."""
    if is_number(v):
        return abs(v)
    if isinstance(v, list):
        return max([scale_of(x) for x in v] + [0.0])
    if isinstance(v, dict):
        return max([scale_of(x) for k, x in v.items() if k not in SKIP] + [0.0])
    return 0.0


def compare(a, b, path, scale):
    """Numbers are compared relative to `scale`: their own size, or that of their list, but at
    least 1e-6 of their siblings' (a stress component near zero is judged against the others)."""
    if isinstance(a, dict):
        siblings = max([abs(v) for k, v in a.items() if is_number(v) and k not in SKIP] + [0.0])
        for k in a:
            if k in SKIP:
                continue
            if k not in b:
                raise SystemExit(f"{path}/{k} missing in the MPI run")
            compare(a[k], b[k], f"{path}/{k}", max(scale_of(a[k]), 1e-6 * siblings))
    elif isinstance(a, list):
        if len(a) != len(b):
            raise SystemExit(f"{path}: {len(a)} vs {len(b)} entries")
        list_scale = scale_of(a) if all(is_number(x) for x in a) else 0.0
        for i, (x, y) in enumerate(zip(a, b)):
            compare(x, y, f"{path}/{i}", max(list_scale, scale))
    elif isinstance(a, bool) or isinstance(a, str) or a is None:
        if a != b and not isinstance(a, str):
            raise SystemExit(f"{path}: {a} vs {b}")
    else:
        s = max(scale, abs(a), 1e-300)
        d = abs(a - b) / s
        if d > worst[0]:
            worst[:] = [d, path]
        if d > REL:
            raise SystemExit(f"{path}: serial {a!r} vs MPI {b!r} (relative {d:.2e})")


# --skip-columns a,b: sample-file columns left out (the RVE's ux_um/uy_um: a known defect, see
# tests/fe/CMakeLists.txt).
args = [a for a in sys.argv[1:] if not a.startswith("--skip-columns=")]
skip_columns = set()
for a in sys.argv[1:]:
    if a.startswith("--skip-columns="):
        skip_columns |= set(a.split("=", 1)[1].split(","))
serial = json.load(open(os.path.join(args[0], "summary.json")))
mpi = json.load(open(os.path.join(args[1], "summary.json")))
if mpi.get("mpi_ranks") != 2:
    raise SystemExit("the MPI run did not use 2 ranks")
compare(serial["results"], mpi["results"], "results", 0.0)
for name in ["samples.csv", "grid.csv"]:
    fa, fb = os.path.join(args[0], name), os.path.join(args[1], name)
    if not os.path.exists(fa):
        continue
    ra, rb = list(csv.DictReader(open(fa))), list(csv.DictReader(open(fb)))
    if len(ra) != len(rb):
        raise SystemExit(f"{name}: {len(ra)} vs {len(rb)} rows")
    for col in ra[0]:
        if col in skip_columns:
            continue
        xs = [float(r[col]) for r in ra]
        ys = [float(r[col]) for r in rb]
        s = max([abs(x) for x in xs if not math.isnan(x)] + [1e-300])
        for x, y in zip(xs, ys):
            if math.isnan(x) and math.isnan(y):
                continue
            d = abs(x - y) / s
            if d > worst[0]:
                worst[:] = [d, f"{name}:{col}"]
            if d > REL:
                raise SystemExit(f"{name} column {col}: {x} vs {y} (relative {d:.2e})")
print(f"serial and 2-rank runs agree; largest relative difference {worst[0]:.2e} at {worst[1]}")
