#!/usr/bin/env python3
"""A killed cermet-pipeline takes its children with it (pipelines/pipeline/jobs.hpp).

  SIGTERM, SIGINT  forwarded to the running child; the pipeline waits for it and then ends by the
                   same signal: when the pipeline's exit is seen, the child is already gone.
  SIGKILL          cannot be caught; the child has PR_SET_PDEATHSIG = SIGTERM and must be gone
                   within a second (before, children ran on for 0.5-2.6 s, once into a rerun).

This script makes itself a child subreaper, so that an orphaned child is reparented to it and
its end can be seen (and reaped) here rather than by the container's init.

  killed_pipeline.py --bin build/bin
"""
import argparse
import ctypes
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
PR_SET_CHILD_SUBREAPER = 36


def children(pid):
    try:
        text = Path("/proc/%d/task/%d/children" % (pid, pid)).read_text()
    except OSError:
        return []
    return [int(x) for x in text.split()]


def comm(pid):
    try:
        return Path("/proc/%d/comm" % pid).read_text().strip()
    except OSError:
        return ""


def alive(pid):
    """Running (not a zombie, not gone); reaps it if it is a zombie of ours."""
    try:
        state = Path("/proc/%d/stat" % pid).read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    if state == "Z":
        try:
            os.waitpid(pid, os.WNOHANG)
        except ChildProcessError:
            pass
        return False
    return True


def start_and_find_child(bin_dir, out):
    # The MCA stage of the tiny scene runs for seconds: long enough to be caught running.
    cmd = [str(bin_dir / "cermet-pipeline"), "--quiet", "--scene",
           str(REPO / "data" / "scenes" / "study_tiny.ini"), "--set",
           "pipeline.stages=mixture,structure,mca", "--set", "pipeline.rve=false", "--set",
           "pipeline.multiscale=false", "--out", str(out)]
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and p.poll() is None:
        for c in children(p.pid):
            if comm(c).startswith("cermet-mca"):
                time.sleep(0.3)  # well inside its run
                return p, c
        time.sleep(0.01)
    p.kill()
    p.wait()
    raise RuntimeError("no cermet-mca child seen (pipeline exit %s)" % p.returncode)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True, type=Path)
    a = ap.parse_args()
    bin_dir = a.bin.resolve()
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.prctl(PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0) != 0:
        print("cannot become a child subreaper: skipped")
        return 77
    work = Path(tempfile.mkdtemp(prefix="cermet_killed_pipeline_"))
    problems = []
    try:
        for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGKILL):
            p, child = start_and_find_child(bin_dir, work / sig.name)
            t0 = time.monotonic()
            os.kill(p.pid, sig)
            try:
                rc = p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
                rc = p.wait()
                problems.append("%s: the pipeline did not end within 30 s" % sig.name)
            ended = time.monotonic() - t0
            if sig == signal.SIGKILL:
                # The death signal reaches the child at once; its default action ends it.
                deadline = time.monotonic() + 1.0
                while alive(child) and time.monotonic() < deadline:
                    time.sleep(0.005)
                gone = not alive(child)
                print("%s: pipeline killed; child %s %.3f s later" %
                      (sig.name, "gone" if gone else "STILL RUNNING", time.monotonic() - t0))
                if not gone:
                    problems.append("SIGKILL: the cermet-mca child outlived the pipeline by > 1 s")
                    os.kill(child, signal.SIGKILL)
            else:
                gone = not alive(child)
                print("%s: pipeline exit %d after %.3f s; child %s at that moment" %
                      (sig.name, rc, ended, "gone" if gone else "STILL RUNNING"))
                if rc != -sig:
                    problems.append("%s: the pipeline ended with %d, not by the signal" % (sig.name, rc))
                if not gone:
                    problems.append("%s: the cermet-mca child still ran when the pipeline ended"
                                    % sig.name)
                    os.kill(child, signal.SIGKILL)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    for pr in problems:
        print("FAIL " + pr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
