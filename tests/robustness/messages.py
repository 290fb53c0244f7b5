#!/usr/bin/env python3
"""Error messages a user can act on (docs/theory/file-contract.md section 3): one line of at most
300 bytes, control bytes escaped, the key named, the nearest key suggested; inputs that are fine
(a byte-order mark, a subnormal number) are not refused as malformed; a study leaves nothing in
the system temp folder.

  messages.py --bin build/bin
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SCENES = REPO / "data" / "scenes"
TINY = SCENES / "study_tiny.ini"
PATCH = SCENES / "patch_test.ini"


def run(bin_dir, program, args, work, timeout=60, env_extra=None):
    out = work / "out"
    shutil.rmtree(out, ignore_errors=True)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    env.update(env_extra or {})
    p = subprocess.run([str(bin_dir / program), "--quiet"] + [str(a) for a in args] +
                       (["--out", str(out)] if "--out" not in args else []),
                       capture_output=True, timeout=timeout, env=env, cwd=work)
    return p.returncode, p.stderr, out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True, type=Path)
    a = ap.parse_args()
    bin_dir = a.bin.resolve()
    work = Path(tempfile.mkdtemp(prefix="cermet_messages_"))
    problems = []

    def expect(name, program, args, code, contains=(), absent=(), **kw):
        rc, err, out = run(bin_dir, program, args, work, **kw)
        lines = [ln for ln in err.split(b"\n") if ln]
        text = err.decode("utf-8", "replace")
        if rc != code:
            problems.append("%s: exit %d, expected %d: %s" % (name, rc, code, text[:400]))
            return
        if code != 0:
            if len(lines) != 1:
                problems.append("%s: %d stderr lines: %s" % (name, len(lines), text[:400]))
            elif len(lines[0]) > 300:
                problems.append("%s: a message of %d bytes" % (name, len(lines[0])))
            elif any(b < 0x20 for b in lines[0]):
                problems.append("%s: control bytes in the message" % name)
        for c in contains:
            if c not in text:
                problems.append("%s: message lacks %r: %s" % (name, c, text[:400]))
        for c in absent:
            if c in text:
                problems.append("%s: message has %r: %s" % (name, c, text[:400]))
        print("ok   " if not problems or not problems[-1].startswith(name) else "FAIL ", name,
              "|", text.strip()[:160])

    mca = "cermet-mca"
    expect("typo of a key", mca, ["--scene", PATCH, "--set", "mca.automaton_sise_um=0.3"], 2,
           ["did you mean mca.automaton_size_um?"])
    expect("typo of a section", mca, ["--scene", PATCH, "--set", "mcaa.automaton_size_um=0.3"], 2,
           ["unknown section [mcaa]; did you mean [mca]?"])
    expect("a 1 MB value", mca, ["--scene", PATCH, "--set", "mca.automaton_size_um=" + "9" * 100000],
           2, ["mca.automaton_size_um", "out of range"])
    expect("a 1 MB key", mca, ["--scene", PATCH, "--set", "mca." + "k" * 100000 + "=1"], 2,
           ["unknown key"])
    expect("a value with a newline and an escape sequence", mca,
           ["--scene", PATCH, "--set", "mca.automaton_size_um=1\n2\x1b[31m"], 2,
           ["'1\\n2\\x1B[31m' is not a number"])
    expect("overflow is out of range", mca, ["--scene", PATCH, "--set", "mca.automaton_size_um=1e999"],
           2, ["1e999 is out of range", "(0, 100] um"], ["not a number"])
    expect("a subnormal is a number", mca,
           ["--scene", PATCH, "--set", "mca.automaton_size_um=4.9e-324"], 2, [], ["not a number"])
    expect("--set without its value", mca, ["--scene", PATCH, "--set"], 2,
           ["--set: no section.key=value after it"], ["positional"])
    expect("--set followed by an option", mca, ["--scene", PATCH, "--set", "--threads", "1"], 2,
           ["--set: no section.key=value after it"], ["positional"])
    expect("a missing material file names its key", mca,
           ["--scene", TINY, "--set", "materials.binder=/nonexistent/NiCr.ini"], 2,
           ["materials.binder", "/nonexistent/NiCr.ini"])
    expect("a folder as the phase map names its key", mca,
           ["--scene", TINY, "--set", "mca.phase_map=/tmp"], 2, ["mca.phase_map", "/tmp"])
    expect("a device as the image ends at once", mca,
           ["--scene", TINY, "--set", "import.image=/dev/zero"], 2,
           ["import.image", "not a regular file"], timeout=20)
    bom = work / "bom.ini"
    bom.write_bytes(b"\xef\xbb\xbf" + PATCH.read_bytes())
    expect("a UTF-8 byte-order mark is accepted", mca,
           ["--scene", bom, "--set", "mca.max_steps=20"], 0)
    expect("cermet-fe names the phase-map key", "cermet-fe",
           ["--scene", SCENES / "fe_rve.ini", "--set", "fe.phase_map=/tmp"], 2, ["fe.phase_map"])

    # A study's plot step leaves nothing in the temp folder.
    tmp = work / "tmp"
    tmp.mkdir()
    rc, err, out = run(bin_dir, "cermet-study",
                       ["sweep", "--scene", TINY, "--vary", "interface.strength_ratio=1",
                        "--set", "mca.max_steps=50"], work, timeout=300,
                       env_extra={"TMPDIR": str(tmp)})
    left = sorted(p.name for p in tmp.iterdir())
    print("study: exit %d, temp folder %s" % (rc, left or "empty"))
    if rc != 0:
        problems.append("study: exit %d: %s" % (rc, err.decode("utf-8", "replace")[-300:]))
    if left:
        problems.append("study left %s in the temp folder" % left)

    shutil.rmtree(work, ignore_errors=True)
    for p in problems:
        print("FAIL " + p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
