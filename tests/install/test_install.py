#!/usr/bin/python3
"""Install into a temporary prefix and run from there (ctest install_prefix).

1. `cmake --install BUILD --prefix WORK/first`, then the prefix is moved to WORK/moved: whatever
   the installed programs find must be found relative to themselves, not at the prefix they were
   installed to, nor in the source tree.
2. Every installed program answers --version with the version, git commit, deal.II, HDF5, Boost
   and compiler, and names the moved prefix's share/cermet as its data, "(installed)"; the
   commit is the source tree's HEAD (read at build time, not at configure time), and
   $CERMET_DATA_DIR still takes precedence.
3. The installed cermet-mca runs the installed patch-test scene from a folder outside the source
   and build trees with no CERMET_* variables set: exit 0, a complete summary.json whose material
   files lie in the moved prefix and whose results are the build tree's program's, bit for bit
   (same code, same inputs, one thread: any difference means the installed program read other
   data). The installed cermet-structure packs the default map: the TiC fraction within the
   packing's acceptance of 0.01 of the target 0.5.
4. A small project outside cermet builds against the installed package (find_package(cermet),
   cermet::mixture) and reads the installed NiCr file: E = 210 GPa and σ_t = 700 MPa as the file
   says (printed to 6 digits, compared to 1e-9 relative: only formatting can differ).
"""
import argparse
import json
import os
import shutil
import subprocess
import sys

PROGRAMS = ["cermet-structure", "cermet-mca", "cermet-fe", "cermet-pipeline", "cermet-study"]


def run(cmd, cwd, env, what):
    p = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"FAIL {what}: exit code {p.returncode}\n$ {' '.join(cmd)}\n{p.stdout}\n{p.stderr}")
    return p.stdout


def check(ok, what):
    if not ok:
        sys.exit(f"FAIL {what}")
    print(f"ok   {what}")


def main():
    ap = argparse.ArgumentParser()
    for a in ("cmake", "build", "source", "work", "consumer"):
        ap.add_argument("--" + a, required=True)
    args = ap.parse_args()
    work = os.path.abspath(args.work)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    env = {k: v for k, v in os.environ.items() if not k.startswith("CERMET_")}

    first, moved = os.path.join(work, "first"), os.path.join(work, "moved")
    run([args.cmake, "--install", args.build, "--prefix", first], work, env, "cmake --install")
    os.rename(first, moved)
    share = os.path.join(moved, "share", "cermet")
    for rel in ("materials/NiCr.ini", "materials/TiC.ini", "scenes/default.ini",
                "scenes/patch_test.ini", "report/make_report.py", "report/plot_sweep.py"):
        check(os.path.isfile(os.path.join(share, rel)), f"installed share/cermet/{rel}")
    check(os.path.isfile(os.path.join(moved, "lib", "cmake", "cermet", "cermetConfig.cmake")),
          "installed lib/cmake/cermet/cermetConfig.cmake")
    for f in ("LICENSE", "CITATION.cff", "CHANGELOG.md"):
        check(os.path.isfile(os.path.join(moved, "share", "doc", "cermet", f)), f"installed {f}")

    bindir = os.path.join(moved, "bin")
    for prog in PROGRAMS:
        exe = os.path.join(bindir, prog)
        check(os.access(exe, os.X_OK), f"installed bin/{prog}")
        out = run([exe, "--version"], work, env, f"{prog} --version")
        first_line = out.splitlines()[0]
        check(first_line.startswith(prog + " "), f"{prog} --version names the program: {first_line}")
        for key in ("git commit:", "deal.II:", "HDF5: 1.", "Boost: 1.", "compiler:"):
            check(key in out, f"{prog} --version has '{key}'")
        check(f"data: {share} (installed)" in out, f"{prog} finds its data in the moved prefix")
        check(f"report scripts: {os.path.join(share, 'report')}" in out,
              f"{prog} finds its report scripts in the moved prefix")

    # The commit is the source tree's now, not the one at configure time (read at every build).
    git = subprocess.run(["git", "-C", args.source, "rev-parse", "--short", "HEAD"],
                         capture_output=True, text=True)
    if git.returncode == 0:
        head = git.stdout.strip()
        first = run([os.path.join(bindir, "cermet-mca"), "--version"], work, env, "version").splitlines()[0]
        check(first.endswith("+" + head), f"--version names the source tree's commit {head}: {first}")
    # $CERMET_DATA_DIR still overrides the installed data.
    override = dict(env, CERMET_DATA_DIR=os.path.join(work, "elsewhere"))
    out = run([os.path.join(bindir, "cermet-mca"), "--version"], work, override, "version")
    check(f"data: {os.path.join(work, 'elsewhere')} (environment)" in out,
          "CERMET_DATA_DIR overrides the installed data")

    # The installed MCA on the installed patch test, against the build tree's program.
    scene = os.path.join(share, "scenes", "patch_test.ini")
    out_inst = os.path.join(work, "patch_installed")
    run([os.path.join(bindir, "cermet-mca"), "--scene", scene, "--out", out_inst, "--quiet"],
        work, env, "installed cermet-mca")
    with open(os.path.join(out_inst, "summary.json")) as f:
        s = json.load(f)
    check(s.get("status") == "complete", "installed cermet-mca: summary complete")
    binder = s["inputs"]["materials"]["binder"]["value"]
    check(binder.startswith(share), f"installed cermet-mca read the installed binder: {binder}")
    check(s["build"]["HDF5"].startswith("1.") and s["build"]["deal.II"],
          "installed cermet-mca's summary has the build block")
    out_build = os.path.join(work, "patch_build")
    run([os.path.join(args.build, "bin", "cermet-mca"), "--scene",
         os.path.join(args.source, "data", "scenes", "patch_test.ini"), "--out", out_build,
         "--quiet"], work, env, "build-tree cermet-mca")
    with open(os.path.join(out_build, "summary.json")) as f:
        b = json.load(f)
    check(b["results"] == s["results"], "installed and build-tree patch results are identical")

    out_structure = os.path.join(work, "structure_installed")
    run([os.path.join(bindir, "cermet-structure"), "--out", out_structure, "--quiet"], work, env,
        "installed cermet-structure")
    with open(os.path.join(out_structure, "summary.json")) as f:
        st = json.load(f)
    achieved = st["results"]["tic_fraction"]["achieved"]
    check(abs(achieved - 0.5) <= 0.01, f"installed cermet-structure: TiC {achieved:.4f} of 0.5")
    check(os.path.isfile(os.path.join(out_structure, "phase_map.h5")), "phase_map.h5 written")

    # A project outside cermet against the installed package.
    cbuild = os.path.join(work, "consumer_build")
    run([args.cmake, "-S", args.consumer, "-B", cbuild, f"-DCMAKE_PREFIX_PATH={moved}",
         "-DCMAKE_BUILD_TYPE=Release"], work, env, "configure the consumer")
    run([args.cmake, "--build", cbuild], work, env, "build the consumer")
    out = run([os.path.join(cbuild, "read_material")], work, env, "run the consumer")
    values = dict(line.split(" ", 1) for line in out.strip().splitlines())
    check(values["version"] == b["build"]["version"], f"consumer links version {values['version']}")
    for key, want in (("E_GPa", 210.0), ("tensile_strength_MPa", 700.0)):
        got = float(values[key])
        check(abs(got - want) <= 1e-9 * want, f"consumer reads {key} = {got:g} (file: {want:g})")
    print("install_prefix: all checks passed")


if __name__ == "__main__":
    main()
