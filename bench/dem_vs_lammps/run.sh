#!/bin/sh
# Our DEM vs LAMMPS, same settled 1900-grain packing, same steps, one core.
#
#   bench/dem_vs_lammps/run.sh [BUILD_DIR] [STEPS]      (defaults: build, 20000)
#
# Scene sample_data/scenes/silo_W25_none.toml (Hertz, kn 2e5, gn 29.32, dt 4e-4,
# friction, 1900 grains). The packing is settled ONCE by our DEM with the exit
# closed (cached in $BUILD_DIR/dem_vs_lammps/), written as a LAMMPS data file,
# then both codes step it STEPS times with the exit still closed (every grain
# stays in the box, so both do the same work). Each code runs twice; the best
# run counts (the machine is shared and noisy). LAMMPS's own "Loop time"
# (excluding its setup) against our integrator's run() time (excluding loading).
# The last line is the ratio ours/LAMMPS of grain-steps per wall second.
# Exits 0 with a message when `lmp` is not installed.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:-$root/build}
steps=${2:-20000}
scene=$root/sample_data/scenes/silo_W25_none.toml
helper=$build/bench/dem_vs_lammps/dem_vs_lammps
work=$build/dem_vs_lammps

if ! command -v lmp >/dev/null 2>&1; then
  echo "dem_vs_lammps: skipped: LAMMPS (lmp) not on PATH (apt-get install -y lammps)"
  exit 0
fi
if [ ! -x "$helper" ]; then
  echo "dem_vs_lammps: build the helper first: cmake --build $build --target dem_vs_lammps" >&2
  exit 1
fi
export OMP_NUM_THREADS=1
mkdir -p "$work"
if [ ! -f "$work/settled.data" ] || [ ! -f "$work/settled.state" ] || [ "$scene" -nt "$work/settled.data" ]; then
  "$helper" prepare "$scene" "$work"
fi
echo "machine: $(nproc) cores shared with other jobs, $(uname -m); $(lmp -h 2>/dev/null | grep -m1 -i 'simulator' || echo lmp)"
echo "steps: $steps per run, exit closed, dt 4e-4, Hertz kn 2e5 with friction"

best_ours=0; best_ours_cpu=0; best_lmp=0; best_lmp_cpu=0
for rep in 1 2; do
  line=$("$helper" time "$scene" "$work" "$steps")
  echo "$line"
  w=$(echo "$line" | sed -n 's/.*grain-steps\/s wall \([^ ]*\) cpu \([^ ,]*\).*/\1/p')
  c=$(echo "$line" | sed -n 's/.*grain-steps\/s wall \([^ ]*\) cpu \([^ ,]*\).*/\2/p')
  best_ours=$(awk -v a="$best_ours" -v b="$w" 'BEGIN{print (b>a)?b:a}')
  best_ours_cpu=$(awk -v a="$best_ours_cpu" -v b="$c" 'BEGIN{print (b>a)?b:a}')

  (cd "$work" && lmp -in "$here/silo_read_data.in" -var datafile settled.data -var steps "$steps" \
     -log lmp.log -screen none)
  # "Loop time of T on 1 procs for N steps with M atoms" and "P% CPU use with ..."
  loop=$(sed -n 's/^Loop time of \([^ ]*\) on \([0-9]*\) procs for \([0-9]*\) steps.*/\1 \2 \3/p' "$work/lmp.log" | tail -1)
  cpu=$(sed -n 's/^\([0-9.]*\)% CPU use.*/\1/p' "$work/lmp.log" | tail -1)
  grains=$(echo "$line" | sed -n 's/^ours: \([0-9]*\) grains.*/\1/p')   # exit closed: LAMMPS keeps them all
  set -- $loop
  t=$1; procs=$2; n=$3
  lw=$(awk -v g="$grains" -v n="$n" -v t="$t" 'BEGIN{printf "%.4g", g*n/t}')
  lc=$(awk -v g="$grains" -v n="$n" -v t="$t" -v c="$cpu" 'BEGIN{printf "%.4g", g*n/(t*c/100)}')
  echo "lammps: $grains grains, $n steps, $procs proc, loop time $t s, CPU use $cpu%, grain-steps/s wall $lw cpu $lc"
  best_lmp=$(awk -v a="$best_lmp" -v b="$lw" 'BEGIN{print (b>a)?b:a}')
  best_lmp_cpu=$(awk -v a="$best_lmp_cpu" -v b="$lc" 'BEGIN{print (b>a)?b:a}')
done
echo "threads: our DEM has no threads option (one thread); LAMMPS serial, OMP_NUM_THREADS=1"
echo "best of 2: ours $best_ours grain-steps/s (cpu $best_ours_cpu), lammps $best_lmp (cpu $best_lmp_cpu)"
awk -v a="$best_ours_cpu" -v b="$best_lmp_cpu" 'BEGIN{printf "ratio ours/lammps grain-steps per CPU second: %.2f\n", a/b}'
awk -v a="$best_ours" -v b="$best_lmp" 'BEGIN{printf "ratio ours/lammps grain-steps/s: %.2f\n", a/b}'
