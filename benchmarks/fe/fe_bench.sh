#!/bin/sh
# cermet-fe speed benchmark (not a test): elastic-plastic three-point bending of the 130 x 24 um
# specimen to 3.5 deg on the main job's narrow-interface map (data/scenes/default.ini: 0.1 um
# pixels, load patches), Q2 cells of 0.4 um (fe.refinement = -2, the main job's) and 0.2 um (-1),
# on 1 and 2 MPI ranks. Prints one line per run (cermet-fe --bench): DoFs, set-up, assembly,
# preconditioner and solve times, AMG builds, Newton and CG iterations, the largest CG count of
# one solve, load increments and the linear-algebra throughput (DoFs x Newton corrections per
# second of preconditioner + solve), then the wall time and the peak memory of rank 0.
#
#   benchmarks/fe/fe_bench.sh BUILD_DIR [OUT_DIR]
#   MPIRUN="mpirun --allow-run-as-root" benchmarks/fe/fe_bench.sh build     # as root
#   CELLS="-2" RANKS="2" benchmarks/fe/fe_bench.sh build                    # the main job's case
#   EXTRA="--set effects.plasticity=false" benchmarks/fe/fe_bench.sh build  # elastic
#   EXTRA="--set fe.amg_rotation_mode=false" ...                            # ablations of
#   EXTRA="--set fe.amg_rebuild_factor=1" ...                               # docs/theory/
#   EXTRA="--set fe.forcing=fixed --set fe.forcing_max=1e-8" ...            # fe-newton.md
set -eu
build=${1:?usage: fe_bench.sh BUILD_DIR [OUT_DIR]}
out=${2:-/tmp/cermet_fe_bench}
here=$(cd "$(dirname "$0")/../.." && pwd)
mpirun=${MPIRUN:-mpirun}
steps=${STEPS:-10}
cells=${CELLS:-"-2 -1"}
ranks=${RANKS:-"1 2"}
extra=${EXTRA:-}
mkdir -p "$out"
if [ ! -f "$out/narrow/phase_map.h5" ]; then
  "$build/bin/cermet-pipeline" --quiet --scene "$here/data/scenes/default.ini" \
    --set pipeline.stages=mixture,structure --set pipeline.interfaces=narrow --out "$out/pipeline"
  mkdir -p "$out/narrow"
  cp "$out/pipeline/structure/narrow/phase_map.h5" "$out/narrow/phase_map.h5"
fi
for r in $cells; do
  for np in $ranks; do
    if [ "$np" = 1 ]; then launcher=""; else launcher="$mpirun -np $np"; fi
    echo "# refinement $r ($( [ "$r" = -2 ] && echo 0.4 || echo 0.2 ) um cells), $np rank(s), $steps load steps to 3.5 deg $extra"
    /usr/bin/time -f "# wall %e s, max RSS %M kB (rank 0)" $launcher "$build/bin/cermet-fe" --quiet --bench \
      --scene "$here/data/scenes/fe_bench.ini" --set fe.phase_map="$out/narrow/phase_map.h5" \
      --set fe.refinement="$r" --set fe.load_steps="$steps" --set fe.linear_solver=cg_amg $extra \
      --out "$out/r${r}_np${np}"
  done
done
