#!/bin/sh
# cermet-fe speed benchmark (not a test): three-point bending of the 130 x 24 um specimen on a
# narrow-interface composite map with 0.1 um pixels, at 0.2 um cells (fe.refinement = -1) and
# 0.1 um cells (fe.refinement = 0), serially and on 2 MPI ranks. Prints one line per run: DoFs,
# setup, assembly and solve (incl. AMG setup) wall times, Newton and CG iterations.
#
#   fe_verify/bench/fe_bench.sh BUILD_DIR [OUT_DIR]
#   MPIRUN="mpirun --allow-run-as-root" fe_verify/bench/fe_bench.sh build    # as root
#   STEPS=5 CELLS="-1" fe_verify/bench/fe_bench.sh build                      # a subset
#   EXTRA="--set effects.plasticity=false" fe_verify/bench/fe_bench.sh build   # elastic (3 Newton
#     iterations per step instead of 15-30 once plastic zones spread: the linear-algebra speed)
set -eu
build=${1:?usage: fe_bench.sh BUILD_DIR [OUT_DIR]}
out=${2:-/tmp/cermet_fe_bench}
here=$(cd "$(dirname "$0")/../.." && pwd)
mpirun=${MPIRUN:-mpirun}
steps=${STEPS:-5}
cells=${CELLS:-"-1 0"}
extra=${EXTRA:-}
mkdir -p "$out"
if [ ! -f "$out/narrow/phase_map.h5" ]; then
  "$build/bin/cermet-structure" --quiet --scene "$here/data/scenes/structure_narrow.ini" --out "$out/narrow"
fi
for r in $cells; do
  for np in 1 2; do
    if [ "$np" = 1 ]; then launcher=""; else launcher="$mpirun -np $np"; fi
    echo "# refinement $r ($( [ "$r" = -1 ] && echo 0.2 || echo 0.1 ) um cells), $np rank(s), $steps load steps to 3.5 deg"
    /usr/bin/time -f "# wall %e s, max RSS %M kB (rank 0)" $launcher "$build/bin/cermet-fe" --quiet --bench \
      --scene "$here/data/scenes/fe_bench.ini" --set fe.phase_map="$out/narrow/phase_map.h5" \
      --set fe.refinement="$r" --set fe.load_steps="$steps" --set fe.linear_solver=cg_amg $extra \
      --out "$out/r${r}_np${np}"
  done
done
