#!/usr/bin/python3
"""The MCA snapshots and the FE fields of one pipeline run open together in ParaView
(docs/theory/fe-output.md): one time axis (the bending angle in degrees), SI units in every array
name, FE point data on shared nodes, the sampled grid with its coordinates and an XDMF file,
equivalent plastic strain never negative, both solvers in one coordinate frame.

    check_paraview.py PIPELINE_OUT [--angle DEG] [--require-paraview]

The files are read with h5py and the XDMF as XML; where ParaView's Python (python3-paraview) is
installed the three XDMF files are also opened with ParaView's own reader and played at the
comparison angle. Exit 0 when every check passes, 1 with one line per failure otherwise."""
import os
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


# Units: SI, stated in the names. An array name may not carry a non-SI unit.
NON_SI = ("MPa", "_um", "_GPa", "_us", "_mm")


def si_names(names, where):
    bad = [n for n in names if any(u in n for u in NON_SI)]
    check(not bad, f"{where}: SI units in every array name (non-SI: {bad})")


def xdmf_times(path):
    root = ET.parse(path).getroot()
    info = {i.get("Name"): i.get("Value") for i in root.iter("Information")}
    times = []
    for grid in root.iter("Grid"):
        t = grid.find("Time")
        if t is not None and grid.get("GridType") == "Uniform":
            times.append((grid.get("Name"), float(t.get("Value")), grid))
    return info.get("time_axis"), times


def main():
    out = sys.argv[1]
    require_paraview = "--require-paraview" in sys.argv
    # The comparison angle of the scene (bending.comparison_angle_deg).
    angle = float(sys.argv[sys.argv.index("--angle") + 1]) if "--angle" in sys.argv else 3.5
    mca = os.path.join(out, "mca", "bending_narrow")
    fe = os.path.join(out, "fe", "bending_narrow")

    # --- MCA snapshots: the bending angle is the time axis ------------------------------------
    axis, snaps = xdmf_times(os.path.join(mca, "snapshots.xdmf"))
    automata = [s for s in snaps if not s[0].endswith("_cracks")]
    times = [t for _, t, _ in automata]
    check(axis == "bending_angle_deg", f"MCA snapshots: time axis {axis}")
    check(all(b > a for a, b in zip(times, times[1:])), f"MCA snapshot times increase: {times}")
    check(any(abs(t - angle) < 1e-9 for t in times), f"MCA has a snapshot at {angle} deg")
    with h5py.File(os.path.join(mca, "snapshots.h5"), "r") as f:
        groups = sorted(f.keys())
        si_names(list(f[groups[0]].keys()), "MCA snapshots.h5")
        for g, (_, shown, grid) in zip(groups, automata):
            exact = f[g].attrs["bending_angle_deg"]
            # A scheduled snapshot is the first observation at or past its angle; observations
            # come every few hundred steps, a few thousandths of a degree at 3.5 deg: 0.02 deg
            # is ~0.5 % of the angle and still far below the 1 deg between scheduled snapshots.
            check(shown - 1e-9 <= exact <= shown + 0.02,
                  f"MCA {g}: exact angle {exact:.5f} deg within [shown, shown + 0.02] of {shown}")
            field = {a.get("Name") for a in grid.findall("Attribute") if a.get("Center") == "Grid"}
            check("bending_angle_deg" in field, f"MCA {g}: bending_angle_deg as field data")
        mca_ref = f[groups[0]]["reference_position_m"][:, :2]

    # --- FE fields: same time axis, shared nodes, SI, plastic strain >= 0 ---------------------
    _, steps = xdmf_times(os.path.join(fe, "bending.xdmf"))
    fe_times = [t for _, t, _ in steps]
    check(abs(fe_times[-1] - angle) < 1e-9, f"FE last field at {fe_times[-1]} deg = {angle}")
    pvd = ET.parse(os.path.join(fe, "bending.pvd")).getroot()
    pvd_times = [float(d.get("timestep")) for d in pvd.iter("DataSet")]
    check(np.allclose(pvd_times, fe_times), f"FE PVD times {pvd_times} = XDMF times")
    h5s = sorted(n for n in os.listdir(fe) if n.startswith("bending_") and n.endswith(".h5"))
    with h5py.File(os.path.join(fe, h5s[-1]), "r") as f:
        si_names(list(f.keys()), f"FE {h5s[-1]}")
        nodes = f["nodes"][:]
        # Shared nodes: no two nodes at the same place (coordinates rounded to 1 nm, far below
        # the 0.2 um node spacing of 0.4 um Q2 cells).
        unique = np.unique(np.round(nodes / 1e-9).astype(np.int64), axis=0)
        check(len(unique) == len(nodes), f"FE nodes shared: {len(nodes)} nodes, {len(unique)} "
              "distinct")
        check(f["plastic_strain"].shape[0] == len(nodes), "FE point data on the nodes")
        eps = f["plastic_strain"][:]
        check(eps.min() >= 0, f"FE plastic_strain min {eps.min():.3g} >= 0 (max {eps.max():.3g})")
        fe_lo, fe_hi = nodes.min(0), nodes.max(0)

    # --- The sampled grid: SI, coordinates, XDMF ----------------------------------------------
    with h5py.File(os.path.join(fe, "grid.h5"), "r") as g:
        si_names(list(g.keys()), "FE grid.h5")
        x, y = g["x_m"][:], g["y_m"][:]
        check(g["stress_intensity_Pa"].shape == (len(y), len(x)), "grid.h5 (ny, nx) with x_m, y_m")
        eps = g["plastic_strain"][:]
        check(np.nanmin(eps) >= 0, f"grid plastic_strain min {np.nanmin(eps):.3g} >= 0")
        check(abs(g.attrs["time_value"] - angle) < 1e-9, "grid.h5 time_value = comparison angle")
        grid_names = set(g.keys())
    axis, gsteps = xdmf_times(os.path.join(fe, "grid.xdmf"))
    check(axis == "bending_angle_deg" and abs(gsteps[0][1] - angle) < 1e-9, "grid.xdmf time")
    refs = [d.text.split(":/")[1] for d in gsteps[0][2].iter("DataItem") if d.get("Format") == "HDF"]
    check(refs and all(r in grid_names for r in refs), "grid.xdmf names datasets of grid.h5")

    # --- One frame: the automata's lattice sites lie inside the FE mesh, each edge within one
    # lattice spacing (0.6 um at the default d) of the mesh's.
    lo, hi = mca_ref.min(0), mca_ref.max(0)
    fe_lo, fe_hi = fe_lo[:2], fe_hi[:2]
    check(np.all(lo >= fe_lo - 1e-12) and np.all(hi <= fe_hi + 1e-12)
          and np.all(lo - fe_lo < 1e-6) and np.all(fe_hi - hi < 1e-6),
          f"one frame: MCA sites {lo}..{hi} m, FE mesh {fe_lo}..{fe_hi} m")

    # --- ParaView itself ----------------------------------------------------------------------
    try:
        from paraview import simple as pv
        from paraview import servermanager as sm
    except ImportError:
        check(not require_paraview, "ParaView's Python importable (python3-paraview)")
        pv = None
    if pv is not None:
        readers = {
            "mca": pv.XDMFReader(FileNames=[os.path.join(mca, "snapshots.xdmf")]),
            "fe": pv.XDMFReader(FileNames=[os.path.join(fe, "bending.xdmf")]),
            "grid": pv.XDMFReader(FileNames=[os.path.join(fe, "grid.xdmf")]),
        }
        bounds = {}
        for name, r in readers.items():
            r.UpdatePipelineInformation()
            check(any(abs(t - angle) < 1e-9 for t in r.TimestepValues),
                  f"ParaView {name}: time steps {list(r.TimestepValues)} contain {angle}")
            r.UpdatePipeline(angle)
            data = sm.Fetch(r)
            block = data.GetBlock(0) if data.IsA("vtkMultiBlockDataSet") else data
            bounds[name] = block.GetBounds()
            pd = block.GetPointData()
            arrays = [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())]
            si_names(arrays, f"ParaView {name} point arrays")
            eps = pd.GetArray("plastic_strain")
            check(eps is not None and eps.GetRange()[0] >= 0,
                  f"ParaView {name}: plastic_strain range {eps.GetRange() if eps else None}")
            if name == "mca":
                fd = block.GetFieldData().GetArray("bending_angle_deg")
                check(fd is not None and angle <= fd.GetValue(0) <= angle + 0.02,
                      f"ParaView mca: field bending_angle_deg {fd.GetValue(0) if fd else None}")
        # The grid's nodes are sample centres, inside the mesh by half a spacing.
        gb, fb = bounds["grid"], bounds["fe"]
        check(fb[0] < gb[0] < gb[1] < fb[1] and fb[2] < gb[2] < gb[3] < fb[3],
              f"ParaView: grid bounds {gb[:4]} inside the FE mesh {fb[:4]}")
    print("paraview:", "opened" if pv is not None else "not installed (h5py and XML checks only)")
    if failures:
        print(f"{len(failures)} check(s) failed")
        sys.exit(1)


if __name__ == "__main__":
    main()
