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
# Then ours on 2 threads (--threads 2 of ptv simulate), against LAMMPS on one
# core and, when `mpirun` exists, LAMMPS on 2 MPI ranks (mpirun -np 2).
# The last line is the one-core ratio ours/LAMMPS of grain-steps per wall second.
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
cores=$(nproc)   # before OMP_NUM_THREADS=1, which nproc obeys
export OMP_NUM_THREADS=1
mkdir -p "$work"
if [ ! -f "$work/settled.data" ] || [ ! -f "$work/settled.state" ] || [ "$scene" -nt "$work/settled.data" ]; then
  "$helper" prepare "$scene" "$work"
fi
echo "machine: $cores cores shared with other jobs, $(uname -m); $(lmp -h 2>/dev/null | grep -m1 -i 'simulator' || echo lmp)"
echo "steps: $steps per run, exit closed, dt 4e-4, Hertz kn 2e5 with friction"

max() { awk -v a="$1" -v b="$2" 'BEGIN{print (b>a)?b:a}'; }

# ours THREADS: one timed run; sets w (grain-steps per wall s), c (per CPU s), grains.
ours() {
  line=$("$helper" time "$scene" "$work" "$steps" "$1")
  echo "$line"
  w=$(echo "$line" | sed -n 's/.*grain-steps\/s wall \([^ ]*\) cpu \([^ ,]*\).*/\1/p')
  c=$(echo "$line" | sed -n 's/.*grain-steps\/s wall \([^ ]*\) cpu \([^ ,]*\).*/\2/p')
  grains=$(echo "$line" | sed -n 's/^ours: \([0-9]*\) grains.*/\1/p')   # exit closed: LAMMPS keeps them all
}

# lammps [LAUNCHER...]: one timed run; sets lw, lc (grain-steps per wall / CPU s).
lammps() {
  (cd "$work" && "$@" lmp -in "$here/silo_read_data.in" -var datafile settled.data -var steps "$steps" \
     -log lmp.log -screen none)
  # "Loop time of T on P procs for N steps with M atoms" and "C% CPU use with ..."
  loop=$(sed -n 's/^Loop time of \([^ ]*\) on \([0-9]*\) procs for \([0-9]*\) steps.*/\1 \2 \3/p' "$work/lmp.log" | tail -1)
  cpu=$(sed -n 's/^\([0-9.]*\)% CPU use.*/\1/p' "$work/lmp.log" | tail -1)
  set -- $loop
  t=$1; procs=$2; n=$3
  lw=$(awk -v g="$grains" -v n="$n" -v t="$t" 'BEGIN{printf "%.4g", g*n/t}')
  lc=$(awk -v g="$grains" -v n="$n" -v t="$t" -v c="$cpu" -v p="$procs" 'BEGIN{printf "%.4g", g*n/(t*p*c/100)}')
  echo "lammps: $grains grains, $n steps, $procs proc, loop time $t s, CPU use $cpu%, grain-steps/s wall $lw cpu $lc"
}

best_ours=0; best_ours_cpu=0; best_lmp=0; best_lmp_cpu=0
for rep in 1 2; do
  ours 1
  best_ours=$(max "$best_ours" "$w"); best_ours_cpu=$(max "$best_ours_cpu" "$c")
  lammps
  best_lmp=$(max "$best_lmp" "$lw"); best_lmp_cpu=$(max "$best_lmp_cpu" "$lc")
done

# Both cores: ours on 2 threads; LAMMPS on 2 MPI ranks when mpirun is there.
best_ours2=0; best_lmp2=0
for rep in 1 2; do
  ours 2
  best_ours2=$(max "$best_ours2" "$w")
  if command -v mpirun >/dev/null 2>&1; then
    lammps mpirun --allow-run-as-root --oversubscribe -np 2
    best_lmp2=$(max "$best_lmp2" "$lw")
  fi
done
line2="2 threads: ours $best_ours2 grain-steps/s (best of 2, wall), $(awk -v a="$best_ours2" -v b="$best_ours" \
  'BEGIN{printf "%.2fx our one thread", a/b}'), ratio ours/lammps one core: $(awk -v a="$best_ours2" -v b="$best_lmp" \
  'BEGIN{printf "%.2f", a/b}')"
if [ "$best_lmp2" != 0 ]; then
  line2="$line2, lammps mpirun -np 2: $best_lmp2, ratio ours 2 threads / lammps 2 ranks: $(awk -v a="$best_ours2" \
    -v b="$best_lmp2" 'BEGIN{printf "%.2f", a/b}')"
fi
echo "$line2"
echo "one core: ours 1 thread, LAMMPS serial, OMP_NUM_THREADS=1"
echo "best of 2: ours $best_ours grain-steps/s (cpu $best_ours_cpu), lammps $best_lmp (cpu $best_lmp_cpu)"
awk -v a="$best_ours_cpu" -v b="$best_lmp_cpu" 'BEGIN{printf "ratio ours/lammps grain-steps per CPU second: %.2f\n", a/b}'
awk -v a="$best_ours" -v b="$best_lmp" 'BEGIN{printf "ratio ours/lammps grain-steps/s: %.2f\n", a/b}'
