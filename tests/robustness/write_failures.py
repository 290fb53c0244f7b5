#!/usr/bin/env python3
"""An output that cannot be written ends a run with exit 4, one line and nothing committed
(docs/theory/file-contract.md section 3).

  injected  every program whose run writes HDF5 through the checked layer, with the n-th write
            made to fail (CERMET_TEST_HDF5_FAIL_AFTER=n) at several n: exit 4, one stderr line
            naming the file, no summary.json, no HDF5 diagnostics, no crash at exit.
  full_disk a real full disk: cermet-mca, cermet-structure and cermet-fe (deal.II's own VTU and
            HDF5 output included) with --out on tmpfs mounts of a few
            sizes between 16 and 512 kB (root only: the test reports itself skipped, exit 77,
            when it cannot mount). Exit 4, or 0 when everything fitted; never a signal (SIGSEGV
            in HDF5's exit-time cleanup was what a full disk gave before), never exit 1, never a
            complete-looking summary beside a truncated file.

  write_failures.py injected --bin build/bin
  write_failures.py full_disk --bin build/bin
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SCENES = REPO / "data" / "scenes"
SKIP = 77

# 600 x 300 pixels: a phase map of about 100 kB, so that several of the tmpfs sizes are too small.
STRUCTURE_SCENE = "[specimen]\nwidth_um = 60\nheight_um = 30\n[structure]\npixel_um = 0.1\n"


def run(cmd, env_extra=None, timeout=600):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    env.update(env_extra or {})
    p = subprocess.run([str(c) for c in cmd], capture_output=True, timeout=timeout, env=env)
    return p.returncode, p.stderr.decode("utf-8", "replace")


def check_failed_run(name, rc, err, out, expect_file, problems):
    lines = [ln for ln in err.splitlines() if ln.strip()]
    if rc != 4:
        problems.append("%s: exit %d, expected 4; stderr: %s" % (name, rc, err[-600:]))
        return
    if len(lines) != 1:
        problems.append("%s: %d stderr lines, expected 1: %s" % (name, len(lines), err[:600]))
    elif "output error" not in lines[0] or expect_file not in lines[0] or len(lines[0]) > 300:
        problems.append("%s: message does not name the output error and %s in <= 300 bytes: %s"
                        % (name, expect_file, lines[0]))
    if (out / "summary.json").exists():
        problems.append("%s: a summary.json after a failed write" % name)


def injected(bin_dir, work):
    structure_scene = work / "structure.ini"
    structure_scene.write_text(STRUCTURE_SCENE)
    cases = [
        # program, arguments, the n-th checked HDF5 write that fails, the file it names
        ("cermet-structure", ["--scene", structure_scene], [1, 3, 9, 13], "phase_map.h5"),
        ("cermet-mca", ["--scene", SCENES / "patch_test.ini"], [1, 2, 20, 45], "snapshots.h5"),
        # (cermet-fe writes its field files through the checked layer too; the first is the
        # first load step's.)
        ("cermet-fe", ["--scene", SCENES / "fe_rve.ini"], [1, 5], "rve_0000.h5"),
        ("cermet-pipeline", ["--scene", SCENES / "study_tiny.ini", "--set",
                             "pipeline.stages=mixture,structure", "--set", "pipeline.rve=false", "--set",
                             "pipeline.multiscale=false"], [2], "phase_map.h5"),
    ]
    problems, count = [], 0
    for program, args, fail_after, expect in cases:
        for n in fail_after:
            out = work / ("%s_%d" % (program, n))
            rc, err = run([bin_dir / program, "--quiet"] + args + ["--out", out],
                          {"CERMET_TEST_HDF5_FAIL_AFTER": str(n)})
            check_failed_run("%s (write %d fails)" % (program, n), rc, err, out, expect, problems)
            count += 1
    # The same runs without the injection succeed: the failures above are the injection's.
    rc, err = run([bin_dir / "cermet-structure", "--quiet", "--scene", structure_scene, "--out",
                   work / "structure_ok"])
    if rc != 0 or not (work / "structure_ok" / "summary.json").exists():
        problems.append("cermet-structure without injection: exit %d %s" % (rc, err[-300:]))
    print("injected write failures: %d runs" % count)
    return problems


def full_disk(bin_dir, work):
    mnt = work / "disk"
    mnt.mkdir()
    probe = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=16k", "tmpfs", str(mnt)],
                           capture_output=True)
    if probe.returncode != 0:
        print("cannot mount a tmpfs (not root?): skipped")
        return None
    subprocess.run(["umount", str(mnt)], check=True)
    structure_scene = work / "structure.ini"
    structure_scene.write_text(STRUCTURE_SCENE)
    problems, outcomes = [], []
    cases = [("cermet-mca", ["--scene", SCENES / "patch_test.ini"]),
             ("cermet-structure", ["--scene", structure_scene]),
             ("cermet-fe", ["--scene", SCENES / "fe_rve.ini"])]
    for size_k in (16, 48, 96, 160, 208, 236, 512):
        for program, args in cases:
            subprocess.run(["mount", "-t", "tmpfs", "-o", "size=%dk" % size_k, "tmpfs", str(mnt)],
                           check=True)
            try:
                out = mnt / "out"
                rc, err = run([bin_dir / program, "--quiet"] + args + ["--out", out])
                name = "%s on %d kB" % (program, size_k)
                outcomes.append("%s: exit %d" % (name, rc))
                if rc == 0:
                    json.loads((out / "summary.json").read_text())  # complete and readable
                else:
                    lines = [ln for ln in err.splitlines() if ln.strip()]
                    if rc != 4:
                        problems.append("%s: exit %d, expected 4 or 0; stderr: %s"
                                        % (name, rc, err[-600:]))
                    elif len(lines) != 1 or len(lines[0]) > 300 or "output error" not in lines[0]:
                        problems.append("%s: not one output-error line: %s" % (name, err[:600]))
                    if (out / "summary.json").exists():
                        problems.append("%s: a summary.json after a failed write" % name)
                    leftovers = [p.name for p in out.iterdir()] if out.exists() else []
                    if leftovers:
                        problems.append("%s: failed run left %s" % (name, leftovers))
            finally:
                subprocess.run(["umount", str(mnt)], check=True)
    print("full disk: " + "; ".join(outcomes))
    if not any(o.endswith("exit 4") for o in outcomes):
        problems.append("no size made a run fail: the test did not test the full disk")
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mode", choices=["injected", "full_disk"])
    ap.add_argument("--bin", required=True, type=Path)
    a = ap.parse_args()
    work = Path(tempfile.mkdtemp(prefix="cermet_write_failures_"))
    try:
        problems = (injected if a.mode == "injected" else full_disk)(a.bin.resolve(), work)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    if problems is None:
        return SKIP
    for p in problems:
        print("FAIL " + p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
