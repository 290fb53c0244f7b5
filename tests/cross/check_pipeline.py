#!/usr/bin/python3
"""Assertions on a cermet-pipeline run (tests/cross).

  check_pipeline.py checks SUMMARY PATTERN   every comparison check whose name contains PATTERN
                                             passed (at least one must match)
  check_pipeline.py offline SUMMARY          report.html embeds its pictures and loads nothing
                                             from outside
  check_pipeline.py reused SUMMARY STAGES    exactly the comma-separated STAGES ran; the others
                                             were reused
"""
import json
import os
import re
import sys


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def main():
    mode, summary_path = sys.argv[1], sys.argv[2]
    summary = json.load(open(summary_path))
    if mode == "checks":
        pattern = sys.argv[3]
        matched = [c for c in summary.get("checks", []) if pattern in c["name"]]
        if not matched:
            fail(f"no check named like '{pattern}' in {summary_path}")
        bad = False
        for c in matched:
            status = "ok  " if c["passed"] else "FAIL"
            print(f"{status} {c['name']}: {c['value']} {c['relation']} {c['tolerance']}  ({c['why']})")
            bad |= not c["passed"]
        sys.exit(1 if bad else 0)
    if mode == "offline":
        html_path = summary.get("report", "")
        if not html_path or not os.path.exists(html_path):
            fail(f"no report.html named in {summary_path}")
        html = open(html_path, encoding="utf-8").read()
        external = re.findall(r'(?:src|href)\s*=\s*["\'](?!data:|#)([^"\']+)["\']', html)
        external = [e for e in external if not e.startswith(("report.json", "./"))]
        if external:
            fail(f"{html_path} loads external resources: {external[:5]}")
        if "<img" not in html and "<svg" not in html:
            fail(f"{html_path} has no pictures")
        print(f"ok   {html_path}: {len(html) // 1024} KiB, every picture embedded")
        return
    if mode == "reused":
        expected_run = set(s for s in sys.argv[3].split(",") if s)
        ran = {s for s, r in summary["stages"].items() if not r["reused"]}
        if ran != expected_run:
            fail(f"stages run: {sorted(ran)}, expected {sorted(expected_run)}")
        print(f"ok   ran {sorted(ran)}, reused the rest")
        return
    fail(f"unknown mode {mode}")


main()
