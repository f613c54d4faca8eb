#!/bin/bash
# Seed-to-seed comparison of libptv's DEM with LAMMPS on the paper's silo:
# 1900 grains, W = 25 mm (4 floor spheres removed), softened contacts kn = 2e5
# (gn 29.32, dt 4e-4 sqrt(d/g)), no obstacle (SCENE=none, default) or the
# horizontal bar of 8 spheres at L = 45 mm (SCENE=bar45). Results:
# docs/lammps_seeds.md.
#
# Usage (from the repository root):
#   PTV=/tmp/b/apps/ptv OUT=/tmp/seeds SEEDS="1 2 3 4 5" bench/dem_vs_lammps/seeds.sh [run|post|analyze|all]
#   SCENE=bar45 PTV=/tmp/b/apps/ptv OUT=/tmp/seeds_bar45 SEEDS="1 2 3 4 5 6" bench/dem_vs_lammps/seeds.sh all
# Needs: a built `ptv`, LAMMPS `lmp` (Debian 12 package), python3 (stdlib only).
# `run` simulates, two jobs at a time (one libptv lane, one LAMMPS lane), and
# converts the dumps; `post` runs `ptv stats`; `analyze` prints the tables;
# `halves` (optional, after post) runs `ptv stats` on the two halves of the window.
# Late window (docs/lammps_seeds.md, "Late window"): longer runs with
# T_RUN_S=5.089 LMP_RUN_TIME=200, then `late` runs `ptv stats` over
# LATE_MIN_S ... LATE_MAX_S (default 3.0 ... 5.0 s) on both codes and prints the table.
# `run_ours` / `run_lammps` run one lane only.
# PTV_STATS (default PTV) is the `ptv` used for `ptv stats`: it needs
# --t-min-s/--t-max-s. PTV runs the DEM and import-lammps.
#
# Common window: both codes are compared over t = 0.5 ... 2.032 s after the
# exit opens. LAMMPS dumps 80 time units = 2.035 s of discharge (silo.in
# run_time 80); libptv is run with --max-time-s 2.032 and its summary's flow
# window is [discharge.skip_initial_s = 0.5 s, 2.032 s]. Both codes'
# trajectories.h5 go through the same `ptv stats --t-min-s 0.5 --t-max-s 2.032`.
# (The first table also trimmed the LAMMPS dump to t >= 0.5 s with awk; that
# is still done, as a cross-check of the window.)
set -euo pipefail
PTV=${PTV:-/tmp/b/apps/ptv}
PTV_STATS=${PTV_STATS:-$PTV}
LMP=${LMP:-lmp}
SCENE=${SCENE:-none}
SEEDS=${SEEDS:-"1 2 3"}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
case "$SCENE" in
  none)  # no obstacle
    OUT=${OUT:-/tmp/seeds}
    SCENE_TOML=$ROOT/sample_data/scenes/silo_W25_none.toml
    LMP_OBSTACLE=(-var bar 0)
    IMPORT_META=(--shape none) ;;
  bar45)  # 8 touching fixed spheres, lowest point L = 45 mm = 7.0866 d above the floor surface
    OUT=${OUT:-/tmp/seeds_bar45}
    SCENE_TOML=$ROOT/sample_data/scenes/silo_W25_bar45.toml
    LMP_OBSTACLE=(-var bar 1 -var L "$(python3 -c 'print(45.0 / 6.35)')")
    IMPORT_META=(--shape bar --obstacle-height-mm 45) ;;
  *) echo "seeds.sh: SCENE=$SCENE: expected none or bar45" >&2; exit 2 ;;
esac
T_SKIP_S=0.5          # = discharge.skip_initial_s of the scene
T_RUN_S=${T_RUN_S:-2.032}          # LAMMPS run_time 80 * sqrt(d/g) (0.0254464 s) = 2.0357 s; dump ends at 2.0353 s
LMP_RUN_TIME=${LMP_RUN_TIME:-80}   # LAMMPS run_time, sqrt(d/g); keep T_RUN_S <= LMP_RUN_TIME * 0.0254464 s
# Late window (`late`, after run): both codes' trajectories.h5 through ptv stats over
# LATE_MIN_S ... LATE_MAX_S (override with a longer run: T_RUN_S=5.089 LMP_RUN_TIME=200).
LATE_MIN_S=${LATE_MIN_S:-3.0}
LATE_MAX_S=${LATE_MAX_S:-5.0}
EARLY_WINDOW=(--t-min-s 0.5 --t-max-s 2.032)   # `late` also writes the main table's window (stats_window) for comparison
DT=4e-4               # LAMMPS dt, sqrt(d/g)
mkdir -p "$OUT"
# One scene per OUT: refuse to mix the two scenes' runs in one table.
if [ -f "$OUT/scene" ] && [ "$(cat "$OUT/scene")" != "$SCENE" ]; then
  echo "seeds.sh: $OUT holds SCENE=$(cat "$OUT/scene") runs, not $SCENE" >&2; exit 2
fi
echo "$SCENE" > "$OUT/scene"
WINDOW=(--t-min-s $T_SKIP_S --t-max-s $T_RUN_S)
T_MID_S=1.266         # splits the window in halves (`halves`: does a difference fade with time?)

ours() {  # libptv, window matched to LAMMPS
  local s=$1 o=$OUT/oursw_s$1
  "$PTV" simulate "$SCENE_TOML" -o "$o" --seed "$s" --max-time-s $T_RUN_S -q --overwrite
}
ours_post() {
  local o=$OUT/oursw_s$1
  # whole file (NB: it also holds the fill, t < 0, and the first 0.5 s)
  "$PTV_STATS" stats "$o/trajectories.h5" -o "$o/stats" -q --overwrite
  # identical statistics path and window as LAMMPS
  "$PTV_STATS" stats "$o/trajectories.h5" "${WINDOW[@]}" -o "$o/stats_window" -q --overwrite
}
ours_full() {  # libptv, default discharge (until < 30 % of the grains remain or 40 s)
  local s=$1 o=$OUT/ours_s$1
  "$PTV" simulate "$SCENE_TOML" -o "$o" --seed "$s" -q --overwrite
  "$PTV_STATS" stats "$o/trajectories.h5" -o "$o/stats" -q --overwrite
}
lammps() {
  local s=$1 d=$OUT/lmp_s$1
  rm -rf "$d"; mkdir -p "$d"; cp "$ROOT/bench/lammps/silo.in" "$d/"
  (cd "$d" && "$LMP" -in silo.in -var nexit 4 "${LMP_OBSTACLE[@]}" -var seed "$s" -var settle_time 24 \
       -var run_time "$LMP_RUN_TIME" -var dumpfile "$d/dump.lammpstrj" -log "$d/log.lammps" > "$d/lmp.out")
  # whole dump (t = 0 ... 2.035 s after opening)
  "$PTV" import-lammps "$d/dump.lammpstrj" --dt-lj $DT --exit-width-mm 25 "${IMPORT_META[@]}" -o "$d/imp" -q --overwrite
}
lammps_post() {
  local d=$OUT/lmp_s$1
  "$PTV_STATS" stats "$d/imp/trajectories.h5" -o "$d/imp/stats" -q --overwrite
  "$PTV_STATS" stats "$d/imp/trajectories.h5" "${WINDOW[@]}" -o "$d/imp/stats_window" -q --overwrite
  # trimmed dump: frames with t >= 0.5 s (step >= 0.5 / (dt * 0.02544641 s))
  awk -v smin="$(python3 -c "print($T_SKIP_S/($DT*0.02544641))")" '
    /^ITEM: TIMESTEP/ {getline st; keep = (st+0 >= smin); if (keep) {print; print st}; next}
    keep {print}' "$d/dump.lammpstrj" > "$d/dump_trim.lammpstrj"
  "$PTV" import-lammps "$d/dump_trim.lammpstrj" --dt-lj $DT --exit-width-mm 25 "${IMPORT_META[@]}" -o "$d/imp_trim" -q --overwrite
  "$PTV_STATS" stats "$d/imp_trim/trajectories.h5" -o "$d/imp_trim/stats" -q --overwrite
}

halves() {  # the window's two halves, both codes, the same ptv stats path
  local f
  for f in "$OUT/oursw_s$1/trajectories.h5" "$OUT/lmp_s$1/imp/trajectories.h5"; do
    "$PTV_STATS" stats "$f" --t-min-s $T_SKIP_S --t-max-s $T_MID_S -o "$(dirname "$f")/stats_h1" -q --overwrite
    "$PTV_STATS" stats "$f" --t-min-s $T_MID_S --t-max-s $T_RUN_S -o "$(dirname "$f")/stats_h2" -q --overwrite
  done
}

late() {  # the late window, both codes, the same ptv stats path
  local f
  for f in "$OUT/oursw_s$1/trajectories.h5" "$OUT/lmp_s$1/imp/trajectories.h5"; do
    [ -f "$f" ] || continue                                   # that run is not (yet) there
    [ -f "$(dirname "$f")/stats_late/stats.json" ] || \
      "$PTV_STATS" stats "$f" --t-min-s $LATE_MIN_S --t-max-s $LATE_MAX_S -o "$(dirname "$f")/stats_late" -q --overwrite
    [ -f "$(dirname "$f")/stats_window/stats.json" ] || \
      "$PTV_STATS" stats "$f" "${EARLY_WINDOW[@]}" -o "$(dirname "$f")/stats_window" -q --overwrite
  done
}

late_analyze() {  # per-seed table and comparison of the late window (stats_late)
  OUT=$OUT SEEDS="$SEEDS" T0=$LATE_MIN_S T1=$LATE_MAX_S DT=$DT python3 - <<'PY'
import csv, json, os, statistics as st
out = os.environ["OUT"]; seeds = os.environ["SEEDS"].split()
t0, t1 = float(os.environ["T0"]), float(os.environ["T1"]); dt_s = float(os.environ["DT"]) * 0.02544641

def max_gap(ts):
    """longest stretch of [t0, t1] without an exit (s); LAMMPS has no clog detection or kicks."""
    ts = [t0] + sorted(t for t in ts if t0 <= t <= t1) + [t1]
    return max(b - a for a, b in zip(ts, ts[1:]))

def q_ours(s):
    """(exits in [t0, t1] / (t1 - t0), grains left at t1, max gap) from libptv's exit_counts.csv."""
    ts = [float(r["time_s"]) for r in csv.DictReader(open(f"{out}/oursw_s{s}/exit_counts.csv"))]
    n = json.load(open(f"{out}/oursw_s{s}/summary.json"))["n_grains"]
    return sum(t0 <= t <= t1 for t in ts) / (t1 - t0), n - sum(t <= t1 for t in ts), max_gap(ts)

def q_lammps(s):
    """the same from the dump's grain count per frame (cached in counts.json)."""
    cache = f"{out}/lmp_s{s}/counts.json"
    if os.path.exists(cache) and os.path.getmtime(cache) > os.path.getmtime(f"{out}/lmp_s{s}/dump.lammpstrj"):
        fr = json.load(open(cache))
    else:
        fr = []
        with open(f"{out}/lmp_s{s}/dump.lammpstrj") as f:
            for line in f:
                if line.startswith("ITEM: TIMESTEP"):
                    step = int(next(f)); next(f); fr.append((step * dt_s, int(next(f))))
        json.dump(fr, open(cache, "w"))
    inside = [(t, n) for t, n in fr if t0 <= t <= t1]
    (ta, na), (tb, nb) = inside[0], inside[-1]
    exits = [t for (t, n), (_, m) in zip(inside[1:], inside) if n < m]
    return (na - nb) / (tb - ta), nb, max_gap(exits)

paths = {"ours": "{o}/oursw_s{s}/stats_late/stats.json", "lammps": "{o}/lmp_s{s}/imp/stats_late/stats.json"}
qf = {"ours": q_ours, "lammps": q_lammps}
rows = {c: [] for c in paths}
for c, p in paths.items():
    for s in seeds:
        if not os.path.exists(p.format(o=out, s=s)): continue
        j = json.load(open(p.format(o=out, s=s))); w = j.get("time_window_s") or {}
        q, left, gap = qf[c](s)
        rows[c].append(dict(seed=s, q=q, left=left, gap=gap, phi=j["phi"], phi_se=j["phi_stderr"], tgx=j["tgx_mm2_s2"],
                            tgx_se=j["tgx_stderr_mm2_s2"], frames=w.get("frames_kept"),
                            in_a=j["n_samples"] / max(j["n_frames_with_samples"], 1)))
json.dump(rows, open(f"{out}/late_table.json", "w"), indent=1)
print(f"late window {t0} ... {t1} s")
print("| code | seed | frames | q (grains/s) | grains left at t1 | longest gap without an exit (s) | grains in region A | phi +- se | Tgx +- se (mm^2/s^2) |")
print("|---|---|---|---|---|---|---|---|---|")
for c, rs in rows.items():
    for r in rs:
        print(f'| {c} | {r["seed"]} | {r["frames"]} | {r["q"]:.1f} | {r["left"]} | {r["gap"]:.3f} | {r["in_a"]:.1f} | '
              f'{r["phi"]:.4f} +- {r["phi_se"]:.4f} | {r["tgx"]:.0f} +- {r["tgx_se"]:.0f} |')
for k in ("q", "phi", "tgx"):
    a = [r[k] for r in rows["ours"]]; b = [r[k] for r in rows["lammps"]]
    if len(a) < 2 or len(b) < 2: continue
    sa, sb = st.stdev(a), st.stdev(b); diff = st.mean(a) - st.mean(b)
    se = (sa ** 2 / len(a) + sb ** 2 / len(b)) ** 0.5
    print(f"late {k}: ours {st.mean(a):.4g} ({sa:.3g}, n={len(a)}), lammps {st.mean(b):.4g} ({sb:.3g}, n={len(b)}); "
          f"ours - lammps = {diff:.4g} = {100 * diff / st.mean(b):.1f} %; |diff|/sd = {abs(diff)/max(sa, sb):.2f}; "
          f"se(diff) = {se:.3g}; |diff|/se(diff) = {abs(diff)/se:.2f}")
# the same seeds' early window (0.5 ... 2.032 s, stats_window) and the change of the gap,
# late - early per seed (difference in differences; the runs are the same up to 2.032 s)
both = [s for s in seeds if all(os.path.exists(p.format(o=out, s=s).replace("stats_late", w))
        for p in paths.values() for w in ("stats_late", "stats_window"))]
if len(both) > 1:
    print(f"same {len(both)} seeds per code, early window 0.5 ... 2.032 s and late - early:")
    for k, name in (("phi", "phi"), ("tgx_mm2_s2", "tgx")):
        val = {c: {w: [json.load(open(p.format(o=out, s=s).replace("stats_late", w)))[k] for s in both]
                   for w in ("stats_window", "stats_late")} for c, p in paths.items()}
        e = {c: val[c]["stats_window"] for c in paths}
        diff = st.mean(e["ours"]) - st.mean(e["lammps"])
        se = (st.variance(e["ours"]) / len(both) + st.variance(e["lammps"]) / len(both)) ** 0.5
        print(f"early {name}: ours {st.mean(e['ours']):.4g} ({st.stdev(e['ours']):.3g}), lammps {st.mean(e['lammps']):.4g} "
              f"({st.stdev(e['lammps']):.3g}); ours - lammps = {diff:.4g} = {100 * diff / st.mean(e['lammps']):.1f} %; "
              f"se(diff) = {se:.3g}; |diff|/se(diff) = {abs(diff)/se:.2f}")
        ch = {c: [b - a for a, b in zip(val[c]["stats_window"], val[c]["stats_late"])] for c in paths}
        did = st.mean(ch["ours"]) - st.mean(ch["lammps"])
        se = (st.variance(ch["ours"]) / len(both) + st.variance(ch["lammps"]) / len(both)) ** 0.5
        print(f"change of the gap, late - early, {name}: {did:.4g}; se = {se:.3g}; |change|/se = {abs(did)/se:.2f}")
PY
}

analyze() {
  OUT=$OUT SEEDS="$SEEDS" SCENE=$SCENE T_SKIP_S=$T_SKIP_S DT=$DT python3 - <<'PY'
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

def load(path): return json.load(open(path)) if os.path.exists(path) else {}
def win(j):
    """phi, Tgx of a windowed ptv stats (stats_window) and its kept frames."""
    w = j.get("time_window_s") or {}
    return dict(phi_w=j.get("phi"), phi_w_se=j.get("phi_stderr"), tgx_w=j.get("tgx_mm2_s2"),
                tgx_w_se=j.get("tgx_stderr_mm2_s2"), frames_w=w.get("frames_kept"))

def sd(v): return st.stdev(v) if len(v) > 1 else float("nan")
rows = {"ours": [], "lammps": []}
for s in seeds:
    o = f"{out}/oursw_s{s}"
    if os.path.exists(f"{o}/summary.json"):
        sm = json.load(open(f"{o}/summary.json"))
        ss = load(f"{o}/stats/stats.json")
        w = sm["flow_windows"]
        rows["ours"].append(dict(seed=s, q=sm["q_grains_s"], q_fit=None,
            window=f'{w[0]["t0_s"]:.3f}-{w[-1]["t1_s"]:.3f} s' if w else "-",
            phi=sm["phi"], phi_se=sm["phi_stderr"], tgx=sm["tgx_mm2_s2"], tgx_se=sm["tgx_stderr_mm2_s2"],
            phi_all=ss.get("phi"), phi_all_se=ss.get("phi_stderr"),
            tgx_all=ss.get("tgx_mm2_s2"), tgx_all_se=ss.get("tgx_stderr_mm2_s2"), clogs=sm["n_clogs"],
            **win(load(f"{o}/stats_window/stats.json"))))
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
            tgx_all_se=al["tgx_stderr_mm2_s2"], clogs=f"max gap {gap:.3f} s",
            **win(load(f"{d}/imp/stats_window/stats.json"))))
json.dump(rows, open(f"{out}/seeds_table.json", "w"), indent=1)
f = lambda v, p=1: "-" if v is None else f"{v:.{p}f}"
print(f"SCENE={os.environ['SCENE']}")
print("| code | seed | window | q (grains/s) | q fit | phi +- se | Tgx +- se (mm^2/s^2) | window phi +- se | window Tgx +- se | whole-file phi | whole-file Tgx | clogs |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for code, rs in rows.items():
    for r in rs:
        print(f'| {code} | {r["seed"]} | {r["window"]} | {f(r["q"])} | {f(r["q_fit"])} | {f(r["phi"],4)} +- {f(r["phi_se"],4)} | '
              f'{f(r["tgx"],0)} +- {f(r["tgx_se"],0)} | {f(r["phi_w"],4)} +- {f(r["phi_w_se"],4)} | {f(r["tgx_w"],0)} +- {f(r["tgx_w_se"],0)} | '
              f'{f(r["phi_all"],4)} +- {f(r["phi_all_se"],4)} | {f(r["tgx_all"],0)} +- {f(r["tgx_all_se"],0)} | {r["clogs"]} |')
print()
keys = [("q", "q"), ("phi", "phi"), ("tgx", "tgx"), ("phi_w", "window phi"), ("tgx_w", "window tgx")]
print("| code | n | " + " | ".join(f"{name} mean (sd)" for _, name in keys) + " |")
print("|---|---|" + "---|" * len(keys))
for code, rs in rows.items():
    if not rs: continue
    cells = []
    for k, _ in keys:
        v = [r[k] for r in rs if r.get(k) is not None]
        p = 1 if k == "q" else 4 if k.startswith("phi") else 0
        cells.append(f"{st.mean(v):.{p}f} ({sd(v):.{p}f})" if v else "-")
    print(f"| {code} | {len(rs)} | " + " | ".join(cells) + " |")
if rows["ours"] and rows["lammps"]:
    print()
    for k, name in keys:
        a = [r[k] for r in rows["ours"] if r.get(k) is not None]; b = [r[k] for r in rows["lammps"] if r.get(k) is not None]
        if len(a) < 2 or len(b) < 2: continue
        diff = st.mean(a) - st.mean(b); spread = max(sd(a), sd(b))
        pooled = ((sd(a) ** 2) / len(a) + (sd(b) ** 2) / len(b)) ** 0.5
        print(f"{name}: ours - lammps = {diff:.4g}; largest seed-to-seed sd = {spread:.4g}; "
              f"|diff|/sd = {abs(diff)/spread:.2f}; |diff|/se(diff) = {abs(diff)/pooled:.2f}")
# halves of the window (written by `halves`), seeds that have both codes' halves
hs = [s for s in seeds if all(os.path.exists(p) for p in
      (f"{out}/oursw_s{s}/stats_h1/stats.json", f"{out}/oursw_s{s}/stats_h2/stats.json",
       f"{out}/lmp_s{s}/imp/stats_h1/stats.json", f"{out}/lmp_s{s}/imp/stats_h2/stats.json"))]
if len(hs) > 1:
    print(f"\nwindow halves ({len(hs)} seeds per code):")
    for h in ("h1", "h2"):
        for k, name in (("phi", "phi"), ("tgx_mm2_s2", "tgx")):
            a = [json.load(open(f"{out}/oursw_s{s}/stats_{h}/stats.json"))[k] for s in hs]
            b = [json.load(open(f"{out}/lmp_s{s}/imp/stats_{h}/stats.json"))[k] for s in hs]
            diff = st.mean(a) - st.mean(b); spread = max(sd(a), sd(b))
            pooled = ((sd(a) ** 2) / len(a) + (sd(b) ** 2) / len(b)) ** 0.5
            print(f"{h} {name}: ours {st.mean(a):.4g} ({sd(a):.3g}), lammps {st.mean(b):.4g} ({sd(b):.3g}); "
                  f"ours - lammps = {diff:.4g}; |diff|/sd = {abs(diff)/spread:.2f}; |diff|/se(diff) = {abs(diff)/pooled:.2f}")
PY
}

case "${1:-all}" in
  run|all)
    ( for s in $SEEDS; do ours "$s"; done ) &
    ( for s in $SEEDS; do lammps "$s"; done ) &
    wait
    if [ "${1:-all}" = all ]; then
      for s in $SEEDS; do ours_post "$s"; lammps_post "$s"; done
      analyze
    fi ;;
  post) for s in $SEEDS; do ours_post "$s"; lammps_post "$s"; done ;;   # statistics of existing runs
  analyze) analyze ;;
  halves) for s in $SEEDS; do halves "$s"; done ;;
  run_ours) for s in $SEEDS; do ours "$s"; done ;;        # one lane only (e.g. to fill a free core)
  run_lammps) for s in $SEEDS; do lammps "$s"; done ;;
  late) for s in $SEEDS; do late "$s"; done; late_analyze ;;
  late_analyze) late_analyze ;;
  full) for s in $SEEDS; do ours_full "$s"; done ;;
  *) echo "usage: $0 [run|run_ours|run_lammps|post|analyze|all|halves|late|late_analyze|full]" >&2; exit 2 ;;
esac
