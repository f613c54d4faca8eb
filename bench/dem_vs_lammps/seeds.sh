#!/bin/bash
# Seed-to-seed comparison of libptv's DEM with LAMMPS on the paper's silo:
# 1900 grains, W = 25 mm (4 floor spheres removed), no obstacle, softened
# contacts kn = 2e5 (gn 29.32, dt 4e-4 sqrt(d/g)). Results: docs/lammps_seeds.md.
#
# Usage (from the repository root):
#   PTV=/tmp/b/apps/ptv OUT=/tmp/seeds SEEDS="1 2 3 4 5" bench/dem_vs_lammps/seeds.sh [run|analyze|all]
# Needs: a built `ptv`, LAMMPS `lmp` (Debian 12 package), python3 (stdlib only).
# Runs two jobs at a time (one libptv lane, one LAMMPS lane).
#
# Common window: both codes are compared over t = 0.5 ... 2.032 s after the
# exit opens. LAMMPS dumps 80 time units = 2.032 s of discharge (silo.in
# run_time 80); libptv is run with --max-time-s 2.032 and its summary's flow
# window is [discharge.skip_initial_s = 0.5 s, 2.032 s]. The LAMMPS dump is
# trimmed to the frames with t >= 0.5 s before `ptv stats`.
set -euo pipefail
PTV=${PTV:-/tmp/b/apps/ptv}
LMP=${LMP:-lmp}
OUT=${OUT:-/tmp/seeds}
SEEDS=${SEEDS:-"1 2 3"}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
SCENE=$ROOT/sample_data/scenes/silo_W25_none.toml
T_SKIP_S=0.5          # = discharge.skip_initial_s of the scene
T_RUN_S=2.032         # LAMMPS run_time 80 * sqrt(d/g) (0.0254464 s) = 2.0357 s; dump ends at 2.0353 s
DT=4e-4               # LAMMPS dt, sqrt(d/g)
mkdir -p "$OUT"

ours() {  # libptv, window matched to LAMMPS
  local s=$1 o=$OUT/oursw_s$1
  "$PTV" simulate "$SCENE" -o "$o" --seed "$s" --max-time-s $T_RUN_S -q --overwrite
  ours_post "$s"
}
ours_post() {
  local o=$OUT/oursw_s$1
  # identical statistics path as LAMMPS (NB: this file also holds the fill and the first 0.5 s)
  "$PTV" stats "$o/trajectories.h5" -o "$o/stats" -q --overwrite
}
ours_full() {  # libptv, default discharge (until < 30 % of the grains remain or 40 s)
  local s=$1 o=$OUT/ours_s$1
  "$PTV" simulate "$SCENE" -o "$o" --seed "$s" -q --overwrite
  "$PTV" stats "$o/trajectories.h5" -o "$o/stats" -q --overwrite
}
lammps() {
  local s=$1 d=$OUT/lmp_s$1
  rm -rf "$d"; mkdir -p "$d"; cp "$ROOT/bench/lammps/silo.in" "$d/"
  (cd "$d" && "$LMP" -in silo.in -var nexit 4 -var seed "$s" -var settle_time 24 -var run_time 80 \
       -var dumpfile "$d/dump.lammpstrj" -log "$d/log.lammps" > "$d/lmp.out")
  lammps_post "$s"
}
lammps_post() {
  local d=$OUT/lmp_s$1
  # whole dump (t = 0 ... 2.035 s after opening)
  "$PTV" import-lammps "$d/dump.lammpstrj" --dt $DT --exit-width-mm 25 -o "$d/imp" -q --overwrite
  "$PTV" stats "$d/imp/trajectories.h5" -o "$d/imp/stats" -q --overwrite
  # trimmed dump: frames with t >= 0.5 s (step >= 0.5 / (dt * 0.02544641 s))
  awk -v smin="$(python3 -c "print($T_SKIP_S/($DT*0.02544641))")" '
    /^ITEM: TIMESTEP/ {getline st; keep = (st+0 >= smin); if (keep) {print; print st}; next}
    keep {print}' "$d/dump.lammpstrj" > "$d/dump_trim.lammpstrj"
  "$PTV" import-lammps "$d/dump_trim.lammpstrj" --dt $DT --exit-width-mm 25 -o "$d/imp_trim" -q --overwrite
  "$PTV" stats "$d/imp_trim/trajectories.h5" -o "$d/imp_trim/stats" -q --overwrite
}

analyze() {
  OUT=$OUT SEEDS="$SEEDS" T_SKIP_S=$T_SKIP_S DT=$DT python3 - <<'PY'
import json, os, statistics as st
out = os.environ["OUT"]; seeds = os.environ["SEEDS"].split()
tskip = float(os.environ["T_SKIP_S"]); dt_s = float(os.environ["DT"]) * 0.02544641

def lammps_counts(path):
    """(t_s, grains in the box) per dump frame; LAMMPS drops grains below y = -4 d."""
    ts, ns = [], []
    with open(path) as f:
        for line in f:
            if line.startswith("ITEM: TIMESTEP"):
                step = int(next(f)); next(f); n = int(next(f))
                ts.append(step * dt_s); ns.append(n)
    return ts, ns

def slope(x, y):
    mx, my = sum(x) / len(x), sum(y) / len(y)
    return sum((a - mx) * (b - my) for a, b in zip(x, y)) / sum((a - mx) ** 2 for a in x)

def sd(v): return st.stdev(v) if len(v) > 1 else float("nan")
rows = {"ours": [], "lammps": []}
for s in seeds:
    o = f"{out}/oursw_s{s}"
    if os.path.exists(f"{o}/summary.json"):
        sm = json.load(open(f"{o}/summary.json"))
        ss = json.load(open(f"{o}/stats/stats.json")) if os.path.exists(f"{o}/stats/stats.json") else {}
        w = sm["flow_windows"]
        rows["ours"].append(dict(seed=s, q=sm["q_grains_s"], q_fit=None,
            window=f'{w[0]["t0_s"]:.3f}-{w[-1]["t1_s"]:.3f} s' if w else "-",
            phi=sm["phi"], phi_se=sm["phi_stderr"], tgx=sm["tgx_mm2_s2"], tgx_se=sm["tgx_stderr_mm2_s2"],
            phi_all=ss.get("phi"), phi_all_se=ss.get("phi_stderr"),
            tgx_all=ss.get("tgx_mm2_s2"), tgx_all_se=ss.get("tgx_stderr_mm2_s2"), clogs=sm["n_clogs"]))
    d = f"{out}/lmp_s{s}"
    if os.path.exists(f"{d}/imp_trim/stats/stats.json"):
        ts, ns = lammps_counts(f"{d}/dump.lammpstrj")
        i0 = next(i for i, t in enumerate(ts) if t >= tskip)
        q = (ns[i0] - ns[-1]) / (ts[-1] - ts[i0])           # exits in the window / window time
        q_fit = -slope(ts[i0:], ns[i0:])                      # least-squares slope of N(t)
        # longest stretch without an exit (LAMMPS has no clog detection or unclogging kicks)
        gap, last = 0.0, ts[0]
        for t, a, b in zip(ts[1:], ns, ns[1:]):
            if b < a: gap, last = max(gap, t - last), t
        gap = max(gap, ts[-1] - last)
        tr = json.load(open(f"{d}/imp_trim/stats/stats.json"))
        al = json.load(open(f"{d}/imp/stats/stats.json"))
        rows["lammps"].append(dict(seed=s, q=q, q_fit=q_fit, window=f"{ts[i0]:.3f}-{ts[-1]:.3f} s",
            phi=tr["phi"], phi_se=tr["phi_stderr"], tgx=tr["tgx_mm2_s2"], tgx_se=tr["tgx_stderr_mm2_s2"],
            phi_all=al["phi"], phi_all_se=al["phi_stderr"], tgx_all=al["tgx_mm2_s2"],
            tgx_all_se=al["tgx_stderr_mm2_s2"], clogs=f"max gap {gap:.3f} s"))
json.dump(rows, open(f"{out}/seeds_table.json", "w"), indent=1)
f = lambda v, p=1: "-" if v is None else f"{v:.{p}f}"
print("| code | seed | window | q (grains/s) | q fit | phi +- se | Tgx +- se (mm^2/s^2) | whole-file phi | whole-file Tgx | clogs |")
print("|---|---|---|---|---|---|---|---|---|---|")
for code, rs in rows.items():
    for r in rs:
        print(f'| {code} | {r["seed"]} | {r["window"]} | {f(r["q"])} | {f(r["q_fit"])} | {f(r["phi"],4)} +- {f(r["phi_se"],4)} | '
              f'{f(r["tgx"],0)} +- {f(r["tgx_se"],0)} | {f(r["phi_all"],4)} +- {f(r["phi_all_se"],4)} | {f(r["tgx_all"],0)} +- {f(r["tgx_all_se"],0)} | {r["clogs"]} |')
print()
print("| code | n | q mean (sd) | phi mean (sd) | Tgx mean (sd) |")
print("|---|---|---|---|---|")
for code, rs in rows.items():
    if not rs: continue
    m = lambda k: (st.mean([r[k] for r in rs]), sd([r[k] for r in rs]))
    (q, qs), (p, ps), (t, tsd) = m("q"), m("phi"), m("tgx")
    print(f"| {code} | {len(rs)} | {q:.1f} ({qs:.1f}) | {p:.4f} ({ps:.4f}) | {t:.0f} ({tsd:.0f}) |")
if rows["ours"] and rows["lammps"]:
    print()
    for k in ("q", "phi", "tgx"):
        a = [r[k] for r in rows["ours"]]; b = [r[k] for r in rows["lammps"]]
        diff = st.mean(a) - st.mean(b); spread = max(sd(a), sd(b))
        pooled = ((sd(a) ** 2) / len(a) + (sd(b) ** 2) / len(b)) ** 0.5
        print(f"{k}: ours - lammps = {diff:.4g}; largest seed-to-seed sd = {spread:.4g}; "
              f"|diff|/sd = {abs(diff)/spread:.2f}; |diff|/se(diff) = {abs(diff)/pooled:.2f}")
PY
}

case "${1:-all}" in
  run|all)
    ( for s in $SEEDS; do ours "$s"; done ) &
    ( for s in $SEEDS; do lammps "$s"; done ) &
    wait
    [ "${1:-all}" = all ] && analyze ;;
  analyze) analyze ;;
  full) for s in $SEEDS; do ours_full "$s"; done ;;
  post) for s in $SEEDS; do ours_post "$s"; lammps_post "$s"; done ;;   # re-derive stats from existing runs
  *) echo "usage: $0 [run|analyze|all|full|post]" >&2; exit 2 ;;
esac
