#!/usr/bin/env bash
# Adaptive seeds (dem.min_runs / max_runs / ci_width, docs/campaigns.md) on the tiny silo:
#   1. the Wilson interval of workflow/scripts/campaign.py against published values;
#   2. ci_width 0.5, min_runs 2, max_runs 4, seed_step 2: two runs give an interval wider
#      than 0.5 whatever they do (0/2: [0, 0.66]; 1/2: [0.09, 0.91]), so the workflow adds
#      two seeds; with four the interval is <= 0.5 or max_runs is reached: 4 runs;
#   3. ci_width 0.9: every 95 % interval of 2 runs is narrower (<= 0.82): 2 runs, no more.
# Usage: test_adaptive_seeds.sh PTV REPO TMPDIR      (exit 77: skipped, no snakemake)
set -uo pipefail
PTV=$1 REPO=$2 T=$3
if ! command -v snakemake >/dev/null 2>&1; then
  echo "SKIP: snakemake not installed (apt-get install snakemake; scripts/install-deps.sh does)"
  exit 77
fi
rm -rf "$T" && mkdir -p "$T"
fail=0
check() { if eval "$1"; then echo "ok: $2"; else echo "FAIL: $2"; fail=1; fi; }
SNAKE=(snakemake -s "$REPO/workflow/Snakefile" --directory "$T" --cores 2)

# 1. Newcombe (1998), Stat. Med. 17:857, Table I, Wilson score without continuity correction.
check "python3 -c \"
import sys; sys.path.insert(0, '$REPO/workflow/scripts'); import campaign as C
for k, n, lo, hi in [(81, 263, 0.2553, 0.3662), (15, 148, 0.0624, 0.1605), (0, 20, 0.0, 0.1611), (1, 29, 0.0061, 0.1718)]:
    a, b = C.wilson(k, n); assert abs(a - lo) < 5e-5 and abs(b - hi) < 5e-5, (k, n, a, b)
\"" "campaign.py's Wilson interval matches the published values"

campaign() {  # NAME CI_WIDTH
  cat > "$T/$1.yaml" <<YAML
name: $1
dem:
  scene: $REPO/sample_data/scenes/campaign_tiny.toml
  grid:
    obstacle.shape: [bar]
    obstacle.height_mm: [10]
  set: {discharge.max_time_s: 1.0, fill.max_time: 20.0}
  min_runs: 2
  max_runs: 4
  seed_step: 2
  ci_width: $2
YAML
  "${SNAKE[@]}" --configfile "$T/$1.yaml" --config output="$T/$1" ptv="$PTV" > "$T/$1.log" 2>&1
}

# 2. Seeds added.
campaign wide 0.5
rc=$?
[ $rc -eq 0 ] || tail -30 "$T/wide.log"
check "[ $rc -eq 0 ]" "the adaptive campaign ran"
runs=$(ls -d "$T"/wide/runs/*/sim 2>/dev/null | wc -l)
check "[ $runs -eq 4 ]" "ci_width 0.5: 4 runs (found $runs: $(ls "$T/wide/runs" 2>/dev/null | tr '\n' ' '))"
check "[ -s '$T/wide/points/bar_L10/n2.json' ] && [ -s '$T/wide/points/bar_L10/n4.json' ]" "rounds n2 and n4 recorded"
check "python3 -c \"import json; d=json.load(open('$T/wide/points/bar_L10/n2.json')); assert not d['done'] and d['next']==4 and d['width']>0.5, d\"" \
  "after 2 runs the interval is wider than 0.5 and 2 seeds are asked for"
check "python3 -c \"import json; d=json.load(open('$T/wide/points/bar_L10/n4.json')); assert d['done'], d\"" "after 4 runs the point is done"
check "[ \$(tail -n +2 '$T/wide/runs.csv' | wc -l) -eq 4 ] && grep -q '^shape,W_mm,L_mm,repeat,outcome,q_g_s,grains_out,clog_last_exit_s,' '$T/wide/runs.csv'" \
  "runs.csv has the 4 runs with grains_out and clog_last_exit_s"
check "grep -q ',p_clog,p_clog_lo,p_clog_hi,' '$T/wide/clogmap/clogmap.csv' && grep -Eq '^bar,19.0[0-9]*,10,4,' '$T/wide/clogmap/clogmap.csv' && [ -s '$T/wide/clogmap/clog_probability.png' ]" \
  "clogmap: the point with n = 4, its clog fraction and interval, clog_probability.png"

# 3. No seeds added.
campaign narrow 0.9
rc=$?
[ $rc -eq 0 ] || tail -30 "$T/narrow.log"
runs=$(ls -d "$T"/narrow/runs/*/sim 2>/dev/null | wc -l)
check "[ $rc -eq 0 ] && [ $runs -eq 2 ]" "ci_width 0.9: 2 runs (found $runs)"
check "python3 -c \"import json; d=json.load(open('$T/narrow/points/bar_L10/n2.json')); assert d['done'] and d['width']<=0.9, d\"" \
  "after 2 runs the point is done"

# 4. A campaign that sets a seed itself is refused before any run.
sed 's/obstacle.height_mm: \[10\]/obstacle.height_mm: [10]\n    seed: [1]/' "$T/narrow.yaml" > "$T/seeded.yaml"
"${SNAKE[@]}" -n --configfile "$T/seeded.yaml" --config output="$T/seeded" ptv="$PTV" > "$T/seeded.log" 2>&1
check "[ \$? -ne 0 ] && grep -q 'the workflow chooses the seeds' '$T/seeded.log'" "a seed in the grid is refused with min_runs"

exit $fail
