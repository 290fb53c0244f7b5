#!/usr/bin/python3
"""Checks that cermet-fe runs left complete outputs: summary.json with status complete, the
ParaView records (PVD, XDMF) naming files that exist, the grid (CSV + HDF5 with the expected
datasets) and, for bending, load_curve.csv and the samples at the given points."""
import json
import os
import sys
import xml.etree.ElementTree as ET

import h5py


def check(cond, what):
    if not cond:
        print("FAIL:", what)
        sys.exit(1)


for out in sys.argv[1:]:
    summary = json.load(open(os.path.join(out, "summary.json")))
    check(summary["status"] == "complete", f"{out}: status")
    results = summary["results"]
    bending = "bending" in results
    base = "bending" if bending else "rve"
    # PVD: every referenced .pvtu exists, and each .pvtu's pieces exist.
    pvd = ET.parse(os.path.join(out, base + ".pvd")).getroot()
    for ds in pvd.iter("DataSet"):
        pvtu = os.path.join(out, ds.get("file"))
        check(os.path.exists(pvtu), f"{pvtu} missing")
        for piece in ET.parse(pvtu).getroot().iter("Piece"):
            check(os.path.exists(os.path.join(out, piece.get("Source"))), f"piece of {pvtu}")
    xdmf = open(os.path.join(out, base + ".xdmf")).read()
    check(".h5:" in xdmf, f"{out}: xdmf names no HDF5 data")
    with h5py.File(os.path.join(out, "grid.h5")) as g:
        for name in ["stress_intensity_Pa", "dstress_intensity_dx_Pa_per_m", "stress_zz_Pa",
                     "ux_m", "plastic_strain", "x_m", "y_m"]:
            check(name in g, f"grid.h5 lacks {name}")
        check(g["stress_intensity_Pa"].shape == (len(g["y_m"]), len(g["x_m"])),
              "grid dataset is 2D (ny, nx)")
        # The limited DG field is nowhere negative (docs/theory/fe-output.md section 2).
        check(not (g["plastic_strain"][:] < 0).any(), "grid plastic_strain >= 0")
    check(os.path.exists(os.path.join(out, "grid.xdmf")), "grid.xdmf")
    check(os.path.exists(os.path.join(out, "grid.csv")), "grid.csv")
    check(not any(n.startswith(".staging") for n in os.listdir(out)), f"{out}: staging folder left")
    if bending:
        check(os.path.exists(os.path.join(out, "load_curve.csv")), "load_curve.csv")
        check(os.path.exists(os.path.join(out, "samples.csv")), "samples.csv")
        check(results["bending"]["postprocess"]["sample_points"]["found"] > 0, "samples found")
        g = results["bending"]["postprocess"]["interface_gradient"]
        check(g["paths"] > 0, "interface-gradient paths")
        check(os.path.exists(os.path.join(out, g["output"])), "interface_gradients.csv")
    else:
        check("hardening_slope_ratio_compare_to_main" in results["rve"], "narrow vs wide ratio")
    print(out, "complete")
