#!/bin/bash
# Our DEM and LAMMPS discharging the SAME settled packing (docs/lammps_seeds.md,
# "Same packing"): for each seed, our fill settles the scene with the exit closed
# (`dem_vs_lammps prepare`: settled.state + settled.data), then both codes open
# the exit and discharge 80 time units (2.035 s) from those positions and
# velocities, each with a fresh contact history, both dumped every 197 steps
# (1/500 s), both through `ptv import-lammps` and the same `ptv stats` window
# (0.5 ... 2.032 s after the opening, as seeds.sh).
#
#   PTV=build/apps/ptv HELPER=build/bench/dem_vs_lammps/dem_vs_lammps OUT=/tmp/same SEEDS="1 2 3 4 5 6" \
#     SCENE=bar45 nice -n 19 bench/dem_vs_lammps/same_packing.sh [run|analyze|all]
# Needs `lmp` (Debian 12 `lammps`), python3. One process at a time (one core).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
PTV=${PTV:-$ROOT/build/apps/ptv}
HELPER=${HELPER:-$ROOT/build/bench/dem_vs_lammps/dem_vs_lammps}
LMP=${LMP:-lmp}
SEEDS=${SEEDS:-"1 2 3"}
SCENE=${SCENE:-bar45}
case "$SCENE" in
  none)  SCENE_TOML=$ROOT/sample_data/scenes/silo_W25_none.toml;  META=(--shape none) ;;
  bar45) SCENE_TOML=$ROOT/sample_data/scenes/silo_W25_bar45.toml; META=(--shape bar --obstacle-height-mm 45) ;;
  *) echo "same_packing.sh: SCENE=$SCENE: expected none or bar45" >&2; exit 2 ;;
esac
OUT=${OUT:-/tmp/same_packing_$SCENE}
STEPS=200000   # 80 sqrt(d/g) at dt 4e-4
EVERY=197      # 1/500 s
WINDOW=(--t-min-s 0.5 --t-max-s 2.032)
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)   # absolute: LAMMPS runs inside the seed's folder
PTV=$(command -v "$PTV" || echo "$PTV"); PTV=$(cd "$(dirname "$PTV")" && pwd)/$(basename "$PTV")
HELPER=$(cd "$(dirname "$HELPER")" && pwd)/$(basename "$HELPER")

run_seed() {
  local s=$1 d=$OUT/s$1
  mkdir -p "$d"
  if [ ! -f "$d/settled.data" ]; then
    # The scene with this seed: a scene file per seed (the helper reads seed from the file).
    sed "s/^seed = .*/seed = $s/" "$SCENE_TOML" > "$d/scene.toml"
    "$HELPER" prepare "$d/scene.toml" "$d" > "$d/prepare.log"
  fi
  if [ ! -f "$d/ours/stats/stats.json" ]; then
    "$HELPER" discharge "$d/scene.toml" "$d" $STEPS $EVERY "$d/ours.lammpstrj" > "$d/ours.log"
    "$PTV" import-lammps "$d/ours.lammpstrj" --dt 4e-4 --exit-width-mm 25 "${META[@]}" -o "$d/ours" -q --overwrite
    "$PTV" stats "$d/ours/trajectories.h5" "${WINDOW[@]}" -o "$d/ours/stats" -q --overwrite
    rm -f "$d/ours.lammpstrj"
  fi
  if [ ! -f "$d/lmp/stats/stats.json" ]; then
    (cd "$d" && OMP_NUM_THREADS=1 "$LMP" -in "$ROOT/bench/dem_vs_lammps/silo_discharge_data.in" -var datafile settled.data \
        -var steps $STEPS -var dump_every $EVERY -var dumpfile "$d/lmp.lammpstrj" -log "$d/lmp.log" -screen none)
    "$PTV" import-lammps "$d/lmp.lammpstrj" --dt 4e-4 --exit-width-mm 25 "${META[@]}" -o "$d/lmp" -q --overwrite
    "$PTV" stats "$d/lmp/trajectories.h5" "${WINDOW[@]}" -o "$d/lmp/stats" -q --overwrite
    rm -f "$d/lmp.lammpstrj"
  fi
  echo "seed $s done: $(grep -o 'settled (exit closed).*above the floor' "$d/prepare.log")"
}

analyze() {
  python3 - "$OUT" $SEEDS <<'PY'
import json, math, os, sys
out, seeds = sys.argv[1], sys.argv[2:]
rows = []
for s in seeds:
    d = os.path.join(out, f"s{s}")
    try:
        o = json.load(open(os.path.join(d, "ours", "stats", "stats.json")))
        l = json.load(open(os.path.join(d, "lmp", "stats", "stats.json")))
    except FileNotFoundError:
        continue
    rows.append((s, o["phi"], l["phi"], o["tgx_mm2_s2"], l["tgx_mm2_s2"]))
print(f"same settled packing per seed, window 0.5-2.032 s ({len(rows)} seeds)")
print("seed  phi ours  phi LAMMPS  Tgx ours  Tgx LAMMPS  Tgx ours/LAMMPS - 1")
for s, po, pl, to, tl in rows:
    print(f"{s:>4}  {po:8.4f}  {pl:10.4f}  {to:8.0f}  {tl:10.0f}  {100 * (to / tl - 1):+8.1f} %")
def stat(xs):
    n = len(xs); m = sum(xs) / n
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (n - 1)) if n > 1 else float("nan")
    return m, sd, sd / math.sqrt(n)
if len(rows) >= 2:
    to = [r[3] for r in rows]; tl = [r[4] for r in rows]
    mo, so, eo = stat(to); ml, sl, el = stat(tl)
    d = [100 * (a / b - 1) for a, b in zip(to, tl)]
    md, sd, ed = stat(d)
    dphi = [r[1] - r[2] for r in rows]
    mp, sp, ep = stat(dphi)
    print(f"mean Tgx ours {mo:.0f} +- {eo:.0f} (se), LAMMPS {ml:.0f} +- {el:.0f}; "
          f"ratio of means - 1 = {100 * (mo / ml - 1):+.1f} %")
    print(f"paired per-seed difference: {md:+.1f} +- {ed:.1f} % (se; sd {sd:.1f} %), {abs(md) / ed if ed > 0 else float('nan'):.2f} se")
    print(f"phi ours - LAMMPS: {mp:+.4f} +- {ep:.4f} (se)")
PY
}

case "${1:-all}" in
  run) for s in $SEEDS; do run_seed "$s"; done ;;
  analyze) analyze ;;
  all) for s in $SEEDS; do run_seed "$s"; done; analyze ;;
  *) echo "usage: same_packing.sh [run|analyze|all]" >&2; exit 2 ;;
esac
