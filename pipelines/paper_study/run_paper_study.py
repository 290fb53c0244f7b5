#!/usr/bin/env python3
"""The seed paper's study, end to end: every part of data/scenes/paper/study.ini as one
`cermet-study sweep` (complete runs with the same inputs are reused, so an interrupted study
resumes where it stopped), then the paper's claims (`cermet-study claims`) and the figures,
tables and README (paper_figures.py) in the results folder.

Standard library only (the figures run under /usr/bin/python3, which has numpy and matplotlib).
Exit codes: 0 done (claims may still be "not reproduced": they are results), 2 bad input,
3 a part or the report failed.
"""
import argparse
import configparser
import json
import os
import shlex
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))


def fail(code, message):
    print(f"run_paper_study: {message}", file=sys.stderr)
    sys.exit(code)


def split_list(text):
    """'a=1; b=2' -> ['a=1', 'b=2'] (';' separates entries, blanks dropped)."""
    return [t.strip() for t in (text or "").split(";") if t.strip()]


def load_study(path):
    if not os.path.isfile(path):
        fail(2, f"{path}: study definition not found")
    cfg = configparser.ConfigParser(interpolation=None, inline_comment_prefixes=None)
    cfg.optionxform = str
    try:
        cfg.read(path)
    except configparser.Error as e:
        fail(2, f"{path}: {str(e).splitlines()[0]}")
    tiers = {s[5:]: cfg[s] for s in cfg.sections() if s.startswith("tier.")}
    parts = {s[5:]: cfg[s] for s in cfg.sections() if s.startswith("part.")}
    if not tiers or not parts:
        fail(2, f"{path}: needs [tier.*] and [part.*] sections")
    return tiers, parts


def substitute(text, tier, where):
    """'{key}' in a part's text takes the tier's value of key (e.g. the resolution sizes)."""
    out = text
    while "{" in out:
        i, j = out.index("{"), out.find("}", out.index("{"))
        if j < 0:
            fail(2, f"{where}: unclosed '{{'")
        key = out[i + 1:j]
        if key not in tier:
            fail(2, f"{where}: '{{{key}}}' is not a key of the tier")
        out = out[:i] + tier[key].replace(" ", "") + out[j + 1:]
    return out


def part_plan(name, part, tier, tier_name, scene_dir):
    where = f"study.ini [part.{name}]"
    seeds = part.get("seeds") or tier.get(part.get("seeds_key", "seeds")) or tier.get("seeds")
    try:
        seeds = int(seeds)
    except (TypeError, ValueError):
        fail(2, f"{where}: seeds '{seeds}' is not an integer (tier {tier_name})")
    if not 1 <= seeds <= 100:
        fail(2, f"{where}: seeds {seeds} outside [1, 100]")
    scene = os.path.normpath(os.path.join(scene_dir, part.get("scene", "bending.ini")))
    varies = [substitute(v, tier, where) for v in split_list(part.get("vary"))]
    varied = {v.split("=", 1)[0].strip() for v in varies}
    # A key the part varies overrides the tier's fixed value of it (the resolution part varies the
    # automaton size that a tier fixes for every other part).
    sets = [s for s in split_list(tier.get("set")) + split_list(part.get("set"))
            if s.split("=", 1)[0].strip() not in varied]
    if not varies:
        fail(2, f"{where}: 'vary' is empty")
    return {"scene": scene, "set": sets, "vary": varies, "seeds": seeds,
            "describe": part.get("describe", "")}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--study", default=os.path.join(SOURCE, "data/scenes/paper/study.ini"))
    ap.add_argument("--tier", default="screening", help="a [tier.*] of the study definition")
    ap.add_argument("--parts", default="", help="comma-separated parts (default: all)")
    ap.add_argument("--bin-dir", default=os.path.join(SOURCE, "build/bin"))
    ap.add_argument("--runs", default="", help="run folders (default: out/paper-study/TIER)")
    ap.add_argument("--results", default=os.path.join(SOURCE, "data/results/paper-study"))
    ap.add_argument("--ranks", type=int, default=1, help="MPI ranks (1: no mpirun)")
    ap.add_argument("--report-only", action="store_true", help="no runs: claims and figures")
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args()

    tiers, parts = load_study(a.study)
    if a.tier not in tiers:
        fail(2, f"--tier: '{a.tier}' is not one of {', '.join(sorted(tiers))} ({a.study})")
    tier = tiers[a.tier]
    chosen = [p.strip() for p in a.parts.split(",") if p.strip()] or list(parts)
    for p in chosen:
        if p not in parts:
            fail(2, f"--parts: '{p}' is not one of {', '.join(parts)} ({a.study})")
    if a.ranks < 1:
        fail(2, f"--ranks: {a.ranks} (accepted: 1 or more)")
    study_bin = os.path.join(a.bin_dir, "cermet-study")
    if not os.access(study_bin, os.X_OK):
        fail(2, f"--bin-dir: {study_bin} is not an executable (build cermet-study first)")
    runs = a.runs or os.path.join(SOURCE, "out/paper-study", a.tier)
    launch = []
    if a.ranks > 1:
        mpirun = shutil.which("mpirun") or shutil.which("mpiexec")
        if not mpirun:
            fail(2, "--ranks: more than 1 rank needs mpirun on PATH")
        launch = [mpirun, "-np", str(a.ranks)]

    plans = {p: part_plan(p, parts[p], tier, a.tier, os.path.dirname(a.study)) for p in chosen}
    os.makedirs(runs, exist_ok=True)
    log_path = os.path.join(runs, "parts.json")
    log = {}
    if os.path.isfile(log_path):
        with open(log_path) as f:
            log = json.load(f)
    failed = []
    for name, plan in plans.items():
        out = os.path.join(runs, name)
        cmd = launch + [study_bin, "sweep", "--scene", plan["scene"]]
        for s in plan["set"]:
            cmd += ["--set", s]
        for v in plan["vary"]:
            cmd += ["--vary", v]
        cmd += ["--seeds", str(plan["seeds"]), "--out", out, "--no-plots"]
        # A run one part shares with another (the resolution part's coarsest size is a wide
        # point) is copied, not rerun.
        for other in plans:
            if other != name and os.path.isdir(os.path.join(runs, other, "runs")):
                cmd += ["--reuse-from", os.path.join(runs, other)]
        if a.quiet:
            cmd.append("--quiet")
        entry = {"command": " ".join(shlex.quote(c) for c in cmd), "seeds": plan["seeds"],
                 "describe": plan["describe"], "ranks": a.ranks}
        if a.report_only:
            # The runs' own record (command, ranks) stays: this invocation ran nothing.
            logged = log.get(name, {})
            entry = {**logged, **entry, "command": logged.get("command", entry["command"]),
                     "ranks": logged.get("ranks", entry["ranks"])}
        else:
            if not a.quiet:
                print(f"== part {name}: {plan['describe']}", file=sys.stderr)
            t0 = time.time()
            rc = subprocess.run(cmd).returncode
            # Wall time over every invocation: a resumed part adds its new share (a rerun that
            # only reuses runs adds seconds).
            took = time.time() - t0 + log.get(name, {}).get("wall_time_s", 0.0)
            entry.update({"exit_code": rc, "wall_time_s": took,
                          "finished_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())})
            if rc != 0:
                failed.append(f"{name} (exit {rc})")
        log[name] = entry
        tmp = log_path + ".tmp"
        with open(tmp, "w") as f:
            json.dump(log, f, indent=1)
        os.replace(tmp, log_path)

    present = [p for p in plans if os.path.isfile(os.path.join(runs, p, "sweep.csv"))]
    os.makedirs(a.results, exist_ok=True)
    # Part folders as seen from the repository root when they lie inside it: claims.md names them.
    def shown(path):
        path = os.path.abspath(path)
        return os.path.relpath(path, SOURCE) if path.startswith(SOURCE + os.sep) else path

    claims_cmd = [study_bin, "claims", "--out", os.path.abspath(a.results)]
    for p in present:
        claims_cmd += ["--part", f"{p}={shown(os.path.join(runs, p))}"]
    if a.quiet:
        claims_cmd.append("--quiet")
    if subprocess.run(claims_cmd, cwd=SOURCE).returncode != 0:
        failed.append("claims")
    fig_cmd = ["/usr/bin/python3", os.path.join(HERE, "paper_figures.py"), "--runs", runs,
               "--results", a.results, "--study", a.study, "--tier", a.tier,
               "--parts", ",".join(present)]
    if subprocess.run(fig_cmd).returncode != 0:
        failed.append("figures")
    if failed:
        fail(3, "failed: " + ", ".join(failed) + f" (runs in {runs})")
    if not a.quiet:
        print(f"run_paper_study: results in {a.results}", file=sys.stderr)


if __name__ == "__main__":
    main()
