#!/usr/bin/python3
"""End to end: run_paper_study.py on the miniature study (paper_smoke_study.ini) writes every figure and
table it promises, its statistics agree with a hand computation from its own run table, its
cost table adds up, and bad input exits 2. Usage: test_paper_study.py BIN_DIR WORK_DIR."""
import csv
import json
import math
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
DRIVER = os.path.join(SOURCE, "pipelines/paper_study/run_paper_study.py")
T975_DOF1 = 12.7062  # Student t_{0.975, 1} (printed tables): 2 seeds per point


def run(args):
    return subprocess.run([sys.executable, DRIVER] + args, capture_output=True, text=True)


def main():
    bin_dir, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    runs, results = os.path.join(work, "runs"), os.path.join(work, "results")
    study = os.path.join(HERE, "paper_smoke_study.ini")
    common = ["--study", study, "--bin-dir", bin_dir, "--runs", runs, "--results", results]

    # Bad input: one line naming the option, exit 2, nothing written.
    for bad in (["--tier", "nonsense"], ["--tier", "smoke", "--parts", "fig9"]):
        r = run(common + bad + ["--quiet"])
        assert r.returncode == 2, (bad, r.returncode, r.stderr)
        assert len(r.stderr.strip().splitlines()) == 1 and "--" in r.stderr, r.stderr
    assert not os.path.exists(results), "a rejected study wrote its results folder"

    r = run(common + ["--tier", "smoke", "--quiet"])
    assert r.returncode == 0, r.stderr[-3000:]
    for f in ("fig6a.png", "fig6b.png", "fig8.png", "load_curves.png", "hardening_slope.png",
              "resolution.png",
              "fig7_ratio2.5.png", "claims.md", "claims.json", "README.md", "summary.json",
              "sweep_stats.csv", "fig6_runs.csv", "fig8_stats.csv"):
        assert os.path.isfile(os.path.join(results, f)) and os.path.getsize(
            os.path.join(results, f)) > 0, f"missing {f}"

    # The tool's 95 % interval at each Fig. 6 point equals t_{0.975,1} s / sqrt(2) computed here
    # from the run table (tolerance 1e-4 relative: the t value's printed rounding).
    with open(os.path.join(results, "fig6_runs.csv")) as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(results, "sweep_stats.csv")) as f:
        stats = list(csv.DictReader(f))
    assert len(stats) == 2, stats
    for st in stats:
        v = [float(q["strength_normalized"]) for q in rows
             if q["interface.strength_ratio"] == st["interface.strength_ratio"]]
        assert len(v) == 2
        s = abs(v[0] - v[1]) / math.sqrt(2.0)
        half = T975_DOF1 * s / math.sqrt(2.0)
        got = float(st["strength_normalized_ci95_half"])
        assert abs(got - half) <= 1e-4 * max(half, 1e-12), (got, half)

    # The cost table adds up: automaton-steps of all parts = sum of steps x automata of the runs.
    with open(os.path.join(results, "summary.json")) as f:
        summary = json.load(f)
    total = 0.0
    for part in ("fig6", "fig8", "resolution"):
        with open(os.path.join(results, f"{part}_runs.csv")) as f:
            total += sum(float(q["steps"]) * float(q["automata"]) for q in csv.DictReader(f))
    assert abs(summary["automaton_steps"] - total) <= 1e-9 * total, (summary["automaton_steps"],
                                                                      total)
    assert summary["claims"], "no claims in summary.json"

    # Rerun: every run is reused (nothing recomputed), the results are rewritten the same way.
    r = run(common + ["--tier", "smoke"])
    assert r.returncode == 0, r.stderr[-3000:]
    assert "reused" in r.stderr or "reusing" in r.stderr, r.stderr[-2000:]
    # A report of the runs on disk keeps their own record: a --report-only invocation on another
    # rank count ran nothing, so the cost table still names the ranks the parts ran on.
    r = run(common + ["--tier", "smoke", "--report-only", "--ranks", "3", "--quiet"])
    assert r.returncode == 0, r.stderr[-3000:]
    with open(os.path.join(runs, "parts.json")) as f:
        logged = json.load(f)
    assert all(e["ranks"] == 1 for e in logged.values()), logged
    print("paper-study smoke: ok")


if __name__ == "__main__":
    main()
