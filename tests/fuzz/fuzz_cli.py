#!/usr/bin/env python3
"""Fuzz harness of the five programs' input contract (docs/theory/file-contract.md section 3).

Each case runs one program on a mutated input -- a scene, a material file, a phase map (HDF5), a
micrograph (PGM/PNG) or a command line -- and checks what a user is promised for any input:

  * the exit code is 0, 2 or 3 (1 is a defect, a signal is a crash), and it ends within the
    timeout (no hang);
  * on failure the message is one line of at most 300 bytes without control bytes, and it is the
    only error line;
  * exit 2 leaves no output: --out is absent or empty;
  * exit 0 leaves a summary.json that parses as JSON.

Every run is made cheap by cost caps appended after the mutation (a few steps, small specimens),
so a case that is valid runs in seconds. The mutations are random but reproducible from --seed.

  tests/fuzz/fuzz_cli.py --bin build/bin --cases 500             # the full run (not in ctest)
  tests/fuzz/fuzz_cli.py --bin build/bin --cases 12 --seed 1     # the ctest subset (fuzz_quick)

Exit status: 0 if every case kept the contract, 1 otherwise (the failures are listed, each with
the command that reproduces it).
"""
import argparse
import json
import os
import random
import shlex
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "data"
MAX_MESSAGE_BYTES = 300
ALLOWED_EXIT = {0, 2, 3}

# Values a hostile or careless user may type. Subnormals, signs, overflow, words, empty, bytes.
HOSTILE_VALUES = [
    "", "0", "-0", "-1", "1e999", "-1e999", "4.9e-324", "2.2e-308", "nan", "NaN", "inf", "-inf",
    "1e308", "0x10", "1,5", "1.5.5", "true", "maybe", "9999999999999999999999", "-2147483649",
    "2147483648", "1e-300", "3e9", "  7  ", "'3'", "\"3\"", "1 2", "0.5e", "e5", "+", ".", "--1",
    "\u00b5m", "\u0000", "\x01\x02", "\x1b[31mred", "a" * 5000, "7" * 400, "1/0", "/dev/zero",
    "/dev/urandom", "/tmp", "/nonexistent/file.ini", "../../../../etc/passwd", "%s%s%n",
    "narrow", "wide", "graded", "bending", "patch", "tension", "plane_strain", "plane_stress",
    "0.5,2.5", "1,,2", ",", "1e-12", "1e12", "12345678901234567890.5",
]


def hostile_value(rng):
    v = rng.choice(HOSTILE_VALUES)
    if rng.random() < 0.15:
        v = "".join(chr(rng.randrange(1, 0x250)) for _ in range(rng.randrange(1, 40)))
    return v


class Case:
    def __init__(self, program, kind, args, files=None, note=""):
        self.program = program
        self.kind = kind
        self.args = args
        self.files = files or {}  # name -> bytes, written into the case folder
        self.note = note


# ----------------------------------------------------------------------------- mutations ----

def mutate_ini(text, rng, keys):
    """One to three random edits of an INI text (bytes out)."""
    lines = text.split("\n")
    for _ in range(rng.randrange(1, 4)):
        op = rng.randrange(14)
        k = rng.randrange(len(lines)) if lines else 0
        if op == 0 and lines:  # a value replaced
            line = lines[k]
            if "=" in line:
                lines[k] = line.split("=", 1)[0] + "= " + hostile_value(rng)
            else:
                lines.insert(k, rng.choice(keys).split(".", 1)[-1] + " = " + hostile_value(rng))
        elif op == 1 and lines:
            del lines[k]
        elif op == 2 and lines:
            lines.insert(k, lines[k])  # a key given twice
        elif op == 3 and lines and "=" in lines[k]:  # a typo in a key
            key, val = lines[k].split("=", 1)
            key = list(key.strip())
            if key:
                j = rng.randrange(len(key))
                r = rng.randrange(3)
                if r == 0:
                    del key[j]
                elif r == 1:
                    key.insert(j, rng.choice("abcdefghijklmnopqrstuvwxyz_"))
                else:
                    key[j] = rng.choice("abcdefghijklmnopqrstuvwxyz")
            lines[k] = "".join(key) + " =" + val
        elif op == 4:  # a section header damaged or unknown
            lines.insert(k, rng.choice(["[mcaa]", "[", "[]", "[ mca", "[specimen]]", "[x.y]",
                                        "[" + "s" * 300 + "]"]))
        elif op == 5:  # garbage bytes as a line
            # Raw bytes, invalid UTF-8 included (surrogateescape writes them as they are).
            lines.insert(k, "".join(chr(b if b < 0x80 else 0xDC00 + b)
                                    for b in (rng.randrange(256) for _ in range(rng.randrange(1, 60)))))
        elif op == 6:
            lines[0:0] = ["\ufeff"] if rng.random() < 0.5 else []
            if lines:
                lines[0] = "\ufeff" + lines[0]
        elif op == 7:  # truncated file
            joined = "\n".join(lines)
            joined = joined[: rng.randrange(len(joined) + 1)]
            lines = joined.split("\n")
        elif op == 8:  # a very long line or value
            lines.insert(k, "key_" + "k" * rng.choice([100, 5000]) + " = " + "v" * rng.choice([10, 200000]))
        elif op == 9:
            lines = [ln + "\r" for ln in lines]  # CRLF
        elif op == 10:  # a key that exists in the schema, set to something hostile
            key = rng.choice(keys)
            sec, name = key.split(".", 1)
            lines += ["[" + sec + "]", name + " = " + hostile_value(rng)]
        elif op == 11:  # a line without '='
            lines.insert(k, rng.choice(["just words", "key", "= value", "==", "key == 3"]))
        elif op == 12:  # a key outside any section
            lines.insert(0, "orphan = 1")
        else:  # a comment marker inside a value
            if lines and "=" in lines[k]:
                lines[k] += rng.choice([" # comment", ";x", "#x", " ; x"])
    out = "\n".join(lines)
    return out.encode("utf-8", "surrogateescape")


def mutate_bytes(data, rng):
    """Byte flips, truncation, zeroed blocks, appended garbage."""
    b = bytearray(data)
    for _ in range(rng.randrange(1, 4)):
        op = rng.randrange(5)
        if not b:
            b += os.urandom(16)
        if op == 0:
            for _ in range(rng.randrange(1, 32)):
                b[rng.randrange(len(b))] = rng.randrange(256)
        elif op == 1:
            del b[rng.randrange(len(b)):]
        elif op == 2:
            s = rng.randrange(len(b))
            e = min(len(b), s + rng.randrange(1, 512))
            b[s:e] = bytes(e - s)
        elif op == 3:
            b += bytes(rng.randrange(256) for _ in range(rng.randrange(1, 1024)))
        else:  # a 32- or 64-bit field set to an extreme value
            if len(b) >= 8:
                s = rng.randrange(len(b) - 8)
                b[s:s + 8] = struct.pack("<Q", rng.choice([0, 1, 2**31 - 1, 2**32 - 1, 2**63 - 1,
                                                           2**64 - 1, 3_000_000_000, 10**10]))
    return bytes(b)


def pgm(width, height, rng, maxval=255):
    header = b"P5\n%d %d\n%d\n" % (width, height, maxval)
    return header + bytes(rng.choice([0, 200, 255]) for _ in range(width * height))


def png(width, height, rng):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))
    raw = b"".join(b"\x00" + bytes(rng.choice([0, 200, 255]) for _ in range(width))
                   for _ in range(height))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def hostile_image(rng):
    """A PGM or PNG with a damaged body or a header that lies about its size."""
    r = rng.randrange(6)
    if r == 0:
        return pgm(rng.randrange(1, 40), rng.randrange(1, 40), rng)
    if r == 1:
        return mutate_bytes(pgm(30, 20, rng), rng)
    if r == 2:
        w, h = rng.choice([(65536, 65536), (0, 10), (10, 0), (100000, 1), (-1, 5), (20000, 20000)])
        return b"P5\n%d %d\n255\n" % (w, h) + b"\x00" * 64
    if r == 3:
        return mutate_bytes(png(30, 20, rng), rng)
    if r == 4:  # a PNG header claiming huge sizes (the pixel limit must refuse it before allocating)
        w, h = rng.choice([(20000, 20000), (10**6, 10**6), (2**31 - 1, 1), (1, 2**31 - 1)])
        ihdr = struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)
        body = b"IHDR" + ihdr
        return (b"\x89PNG\r\n\x1a\n" + struct.pack(">I", 13) + body
                + struct.pack(">I", zlib.crc32(body)) + b"\x00" * 32)
    return png(rng.randrange(1, 40), rng.randrange(1, 40), rng)


# ---------------------------------------------------------------------------- the programs ----

class Program:
    """How to run one program cheaply and which inputs it takes."""

    def __init__(self, name, scene, prefix=(), caps=(), map_key=None, image_key=None):
        self.name = name
        self.scene = scene  # base scene text
        self.prefix = list(prefix)  # arguments before the common ones (cermet-study's command)
        self.caps = list(caps)  # --set caps that keep a valid run cheap
        self.map_key = map_key
        self.image_key = image_key
        self.keys = []


def scene_keys(binary):
    """The keys --help-scene lists (section.key), for mutations that hit real keys."""
    try:
        text = subprocess.run([str(binary), "--help-scene"], capture_output=True, text=True,
                              timeout=30).stdout
    except Exception:
        return ["mca.automaton_size_um"]
    keys, section = [], None
    for line in text.splitlines():
        s = line.strip()
        if s.startswith("[") and s.endswith("]"):
            section = s[1:-1]
        elif section and "=" in s and line.startswith("  ") and not line.startswith("      "):
            keys.append(section + "." + s.split("=", 1)[0].strip())
    return keys or ["mca.automaton_size_um"]


def tiny_scene():
    return (DATA / "scenes" / "study_tiny.ini").read_text()


def programs():
    tiny = tiny_scene()
    structure = (
        "[specimen]\nwidth_um = 16\nheight_um = 8\n\n[structure]\npixel_um = 0.2\nseed = 3\n"
        "tic_fraction = 0.4\nparticle_diameter_um = 2.0\n\n[interface]\nkind = narrow\n")
    # A run of a handful of steps: the scene is valid, the costs stay small.
    mca_caps = ["mca.max_steps=40", "output.snapshots=0"]
    return [
        Program("cermet-structure", structure, image_key=None),
        Program("cermet-mca", tiny, caps=mca_caps, map_key="mca.phase_map",
                image_key="import.image"),
        Program("cermet-fe", (DATA / "scenes" / "fe_rve.ini").read_text(), map_key="fe.phase_map",
                # The RVE problem on its 16 x 16 default map: a valid run takes 2 s; a mutated
                # scene may otherwise select the full bending problem (minutes).
                caps=["fe.problem=rve", "fe.load_steps=2", "rve.elastic_stiffness=false",
                      "fe.output_fields=false"]),
        Program("cermet-pipeline", tiny,
                caps=mca_caps + ["pipeline.stages=mixture,structure", "pipeline.rve=false",
                                 "pipeline.multiscale=false"]),
        Program("cermet-study", tiny, prefix=["sweep", "--vary", "interface.strength_ratio=0.5"],
                caps=mca_caps),
    ]


def make_cases(prog, n, rng, base_map, base_material):
    """n cases for one program: scene, material, map, image and command-line mutations."""
    cases = []
    kinds = ["scene", "scene", "set", "material", "cli"]
    if prog.map_key:
        kinds += ["map"]
    if prog.image_key:
        kinds += ["image"]
    for i in range(n):
        kind = kinds[i % len(kinds)]
        if kind == "scene":
            cases.append(Case(prog.name, kind, ["--scene", "{dir}/scene.ini"],
                              {"scene.ini": mutate_ini(prog.scene, rng, prog.keys)}))
        elif kind == "set":
            sets = []
            for _ in range(rng.randrange(1, 4)):
                key = rng.choice(prog.keys)
                if rng.random() < 0.2:  # a typo of a real key
                    j = rng.randrange(len(key))
                    key = key[:j] + key[j + 1:]
                sets += ["--set", key + "=" + hostile_value(rng)]
            cases.append(Case(prog.name, kind, ["--scene", "{dir}/scene.ini"] + sets,
                              {"scene.ini": prog.scene.encode()}))
        elif kind == "material":
            cases.append(Case(prog.name, kind,
                              ["--scene", "{dir}/scene.ini", "--set",
                               rng.choice(["materials.binder", "materials.ceramic"]) + "={dir}/m.ini"],
                              {"scene.ini": prog.scene.encode(),
                               "m.ini": mutate_ini(base_material, rng,
                                                   ["material.E_GPa", "material.nu",
                                                    "material.yield_MPa", "material.density_kg_m3"])}))
        elif kind == "map":
            cases.append(Case(prog.name, kind,
                              ["--scene", "{dir}/scene.ini", "--set", prog.map_key + "={dir}/map.h5"],
                              {"scene.ini": prog.scene.encode(),
                               "map.h5": mutate_bytes(base_map, rng)}))
        elif kind == "image":
            ext = rng.choice(["pgm", "png"])
            cases.append(Case(prog.name, kind,
                              ["--scene", "{dir}/scene.ini", "--set",
                               prog.image_key + "={dir}/image." + ext],
                              {"scene.ini": prog.scene.encode(), "image." + ext: hostile_image(rng)}))
        else:
            cases.append(Case(prog.name, kind, cli_mutation(prog, rng),
                              {"scene.ini": prog.scene.encode()}))
    return cases


def cli_mutation(prog, rng):
    base = ["--scene", "{dir}/scene.ini"]
    options = [
        ["--threads", rng.choice(["0", "-1", "257", "abc", "", "1e3", "2"])],
        ["--set"], ["--set", ""], ["--set", "="], ["--set", "mca"], ["--set", ".x=1"],
        ["--set", "mca.=1"], ["--set", "x" * 3000 + ".y=1"], ["--scene"], ["--out"],
        ["--scene", "/dev/zero"], ["--scene", "/tmp"], ["--scene", "/nonexistent.ini"],
        ["--scene", "{dir}/scene.ini", "--scene", "{dir}/scene.ini"], ["--frobnicate"],
        ["-x"], ["positional"], ["--help-scene", "--bogus"], ["--out", "/proc/version"],
        ["--out", "/dev/null/x"], ["--threads"], ["--quiet", "--quiet"], ["\x01\x02"],
        ["--set", "mca.automaton_size_um=1\nsecond line"],
    ]
    args = list(base)
    for _ in range(rng.randrange(1, 3)):
        args += rng.choice(options)
    return args


# ---------------------------------------------------------------------------------- running ----

def run_case(case, prog, bin_dir, work, timeout, index):
    d = work / ("%s_%04d" % (prog.name, index))
    if d.exists():
        shutil.rmtree(d)
    d.mkdir(parents=True)
    for name, data in case.files.items():
        (d / name).write_bytes(data)
    out = d / "out"
    # A command line cannot carry NUL bytes (the kernel's argv is C strings).
    args = [a.replace("{dir}", str(d)).replace("\x00", "") for a in case.args]
    if "--out" not in args:
        args += ["--out", str(out)]
    caps = []
    for c in prog.caps:
        caps += ["--set", c]
    cmd = [str(bin_dir / prog.name)] + prog.prefix + ["--quiet"] + args + caps
    env = dict(os.environ, OMP_NUM_THREADS="1", TMPDIR=str(d / "tmp"))
    (d / "tmp").mkdir()
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, capture_output=True, timeout=timeout, env=env, cwd=d)
        rc, err = p.returncode, p.stderr
    except subprocess.TimeoutExpired as e:
        rc, err = "timeout", e.stderr or b""
    took = time.monotonic() - t0
    # A case that names its own --out (even a strange one: "--out --frobnicate" is a folder
    # named so) has its summary elsewhere: only the exit code and the messages are checked.
    problems = check(prog.name, rc, err, None if "--out" in case.args else out, d / "tmp")
    if not problems:
        shutil.rmtree(d, ignore_errors=True)
    return rc, problems, took, cmd


def check(program, rc, err, out, tmp):
    problems = []
    if rc == "timeout":
        return ["no exit within the timeout (hang)"]
    if rc not in ALLOWED_EXIT:
        problems.append("exit code %s" % (rc if rc >= 0 else "signal %d" % -rc))
    lines = [ln for ln in err.split(b"\n") if ln]
    if rc != 0:
        errors = [ln for ln in lines if b": error: " in ln or b": numerical failure: " in ln
                  or b": internal error: " in ln or b": output error: " in ln]
        if len(errors) != 1:
            problems.append("%d error lines on stderr" % len(errors))
    for ln in lines:
        if len(ln) > MAX_MESSAGE_BYTES:
            problems.append("a stderr line of %d bytes" % len(ln))
            break
        if any(b < 0x20 and b != 0x09 for b in ln) or b"\x7f" in ln:
            problems.append("control bytes on stderr")
            break
    if rc == 2 and out is not None and out.exists() and any(out.iterdir()):
        problems.append("exit 2 left files in --out: %s" % sorted(p.name for p in out.iterdir())[:5])
    if rc == 0 and out is not None:
        try:
            json.loads((out / "summary.json").read_text())
        except Exception as e:  # noqa: BLE001 - any failure to read it is the finding
            problems.append("exit 0 without a readable summary.json (%s)" % type(e).__name__)
    if tmp.exists() and any(tmp.iterdir()):
        problems.append("files left in the temp folder: %s" % sorted(p.name for p in tmp.iterdir())[:5])
    return problems


def base_inputs(bin_dir, work):
    """A small valid phase map (from cermet-structure) and a material file to mutate."""
    d = work / "base"
    d.mkdir(parents=True, exist_ok=True)
    scene = d / "structure.ini"
    scene.write_text("[specimen]\nwidth_um = 16\nheight_um = 8\n[structure]\npixel_um = 0.25\n"
                     "particle_diameter_um = 2\n")
    subprocess.run([str(bin_dir / "cermet-structure"), "--quiet", "--scene", str(scene), "--out",
                    str(d / "map")], check=True, capture_output=True, timeout=120)
    return (d / "map" / "phase_map.h5").read_bytes(), (DATA / "materials" / "NiCr.ini").read_text()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True, type=Path, help="folder of the built programs")
    ap.add_argument("--cases", type=int, default=500, help="cases per program")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds per case")
    ap.add_argument("--programs", default="", help="comma-separated subset")
    ap.add_argument("--work", type=Path, default=None, help="scratch folder (default: a temp one)")
    ap.add_argument("--report", type=Path, default=None, help="write the counts as JSON here")
    a = ap.parse_args()
    bin_dir = a.bin.resolve()
    work = a.work or Path(tempfile.mkdtemp(prefix="cermet_fuzz_"))
    work.mkdir(parents=True, exist_ok=True)
    rng = random.Random(a.seed)
    base_map, base_material = base_inputs(bin_dir, work)
    chosen = [p for p in programs() if not a.programs or p.name in a.programs.split(",")]
    counts, failures = {}, []
    for prog in chosen:
        prog.keys = scene_keys(bin_dir / prog.name)
        c = counts.setdefault(prog.name, {"cases": 0, "exit": {}, "failures": 0, "seconds": 0.0})
        for i, case in enumerate(make_cases(prog, a.cases, rng, base_map, base_material)):
            rc, problems, took, cmd = run_case(case, prog, bin_dir, work, a.timeout, i)
            c["cases"] += 1
            c["seconds"] += took
            c["exit"][str(rc)] = c["exit"].get(str(rc), 0) + 1
            if problems:
                c["failures"] += 1
                failures.append({"program": prog.name, "kind": case.kind, "problems": problems,
                                 "command": " ".join(shlex.quote(x) for x in cmd)})
        print("%-16s %4d cases, exit codes %s, %d failures, %.0f s" %
              (prog.name, c["cases"], dict(sorted(c["exit"].items())), c["failures"], c["seconds"]),
              flush=True)
    for f in failures[:50]:
        print("FAIL %s (%s): %s\n  %s" % (f["program"], f["kind"], "; ".join(f["problems"]),
                                          f["command"][:400]))
    if a.report:
        a.report.write_text(json.dumps({"seed": a.seed, "counts": counts, "failures": failures},
                                       indent=1))
    if not a.work and not failures:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
