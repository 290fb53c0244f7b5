#!/bin/bash
# What a yielded automaton and a broken pair cost, against the elastic path (docs/theory/kernel-layout.md §6).
#
# Five whole runs of one block, 130 x 24 um at d = 0.3 um (39 790 automata) unless --size says otherwise:
#   binder, elastic       NiCr pulled to 1 % with plasticity off: the elastic path;
#   binder, unyielded     plasticity on, pulled to 0.15 %, below the yield strain 0.167 %: the
#                         full-physics path of an automaton that does not yield;
#   binder, yielded       plasticity on, to 1 %: every automaton yields from 0.17 % on (83 % of
#                         the steps), each step a plane-stress return;
#   ceramic, intact       TiC_weak.ini (TiC at 1/200 of its strength) compressed with fracture off;
#   ceramic, broken       the same with fracture on: every bond breaks in the first steps, so every
#                         pair is an unlinked contact (the flagged-pair pass) and the cell-list
#                         contacts run every step.
# Each run's summary.json gives its automaton-steps per second and its per-stage seconds; the
# table prints ns per automaton-step per stage and each state's cost over its reference.
#
# Usage: benchmarks/state_costs/run_costs.sh [--size D_UM] [--threads N] [--out DIR]
#        (CERMET_MCA: the binary, default build/bin/cermet-mca)
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
SIZE=0.3 THREADS=1 OUT="$ROOT/build/state_costs"
while [ $# -gt 0 ]; do
  case "$1" in
    --size) SIZE="$2"; shift 2 ;;
    --threads) THREADS="$2"; shift 2 ;;
    --out) OUT="$2"; shift 2 ;;
    *) echo "run_costs.sh: unknown option '$1' (accepted: --size, --threads, --out)" >&2; exit 2 ;;
  esac
done
MCA="${CERMET_MCA:-$ROOT/build/bin/cermet-mca}"
[ -x "$MCA" ] || { echo "run_costs.sh: $MCA not found (build cermet-mca or set CERMET_MCA)" >&2; exit 2; }
mkdir -p "$OUT"
BLOCK=(--set specimen.width_um=130 --set specimen.height_um=24 --set "mca.automaton_size_um=$SIZE"
       --set output.snapshots=0 --threads "$THREADS" -q)
run() {  # name scene extra-args...
  local name="$1" scene="$2"; shift 2
  echo "run_costs.sh: $name" >&2
  "$MCA" --scene "$ROOT/data/scenes/$scene" "${BLOCK[@]}" "$@" -o "$OUT/$name" >"$OUT/$name.log" 2>&1
}
TENSION=(--set uniaxial.velocity_m_per_s=8 --set uniaxial.max_strain=0.01 --set effects.fracture=false)
run binder_elastic uniaxial_tension.ini "${TENSION[@]}" --set effects.plasticity=false
run binder_unyielded uniaxial_tension.ini "${TENSION[@]}" --set effects.plasticity=true \
  --set uniaxial.max_strain=0.0015
run binder_yielded uniaxial_tension.ini "${TENSION[@]}" --set effects.plasticity=true
COMPRESSION=(--set "materials.ceramic=$HERE/TiC_weak.ini" --set uniaxial.velocity_m_per_s=2
             --set uniaxial.max_strain=0.003 --set uniaxial.ramp_time_ns=0)
run ceramic_intact uniaxial_compression.ini "${COMPRESSION[@]}" --set effects.fracture=false
run ceramic_broken uniaxial_compression.ini "${COMPRESSION[@]}" --set effects.fracture=true
python3 - "$OUT" <<'PY'
import json, os, sys
out = sys.argv[1]
cases = [("binder_elastic", None), ("binder_unyielded", "binder_elastic"),
         ("binder_yielded", "binder_unyielded"), ("ceramic_intact", None),
         ("ceramic_broken", "ceramic_intact")]
stages = ["drift", "kinematics", "mean stress", "pair update", "automata", "bond forces",
          "contacts", "gather+kick", "fracture"]
runs = {}
for name, _ in cases:
    s = json.load(open(os.path.join(out, name, "summary.json")))
    n = s["model"]["automata"] * s["steps"]
    runs[name] = {"rate": s["performance"]["automaton_steps_per_s"],
                  "ns": {k: 1e9 * v / n for k, v in s["performance"]["phase_seconds"].items()},
                  "automata": s["model"]["automata"], "steps": s["steps"],
                  "broken": s["results"].get("broken_bonds", 0), "pairs": s["model"]["pairs"]}
print("ns per automaton-step (%d automata, %d thread(s))" % (runs["binder_elastic"]["automata"],
      json.load(open(os.path.join(out, "binder_elastic", "summary.json")))["threads"]))
print("%-16s %10s %7s " % ("case", "steps/s", "cost") + " ".join("%11s" % k for k in stages))
print("(cost: the case's time per automaton-step over the case above it in its block)")
for name, ref in cases:
    r = runs[name]
    cost = runs[ref]["rate"] / r["rate"] if ref else 1.0
    print("%-16s %10.3g %6.2fx " % (name, r["rate"], cost) +
          " ".join("%11.1f" % r["ns"].get(k, 0.0) for k in stages))
for name, ref in (("binder_yielded", "binder_unyielded"), ("binder_yielded", "binder_elastic"),
                  ("ceramic_broken", "ceramic_intact")):
    print("%s over %s: whole step %.2fx" % (name, ref, runs[ref]["rate"] / runs[name]["rate"]))
    for k in ("automata", "bond forces", "contacts"):
        if runs[name]["ns"].get(k, 0.0) == 0.0:
            continue
        a, b = runs[name]["ns"].get(k, 0.0), runs[ref]["ns"].get(k, 0.0)
        print("  stage %-11s %+.1f ns per automaton-step (%s)" % (
            k, a - b, "%.2fx" % (a / b) if b > 0 else "absent in the reference"))
print("ceramic_broken: %d of %d bonds broken" % (runs["ceramic_broken"]["broken"],
                                                 runs["ceramic_broken"]["pairs"]))
PY
