#!/usr/bin/env bash
# The tiny campaign (sample_data/campaigns/tiny.yaml) through Snakemake on this machine:
#   1. it runs (5 DEM runs, 1 footage run) and makes runs.csv, series.csv, the Tgx(L) / phi(L)
#      figures, the clogging diagram and the seed-averaged figures;
#   2. a second invocation redoes nothing;
#   3. a campaign with one bad run finishes the good one and lists the bad one with its log;
#   4. a DEM run killed after a checkpoint resumes from it on the next invocation.
# Usage: test_tiny_campaign.sh PTV REPO TMPDIR      (exit 77: skipped, no snakemake)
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

# 1. The campaign.
start=$(date +%s)
"${SNAKE[@]}" --configfile "$REPO/sample_data/campaigns/tiny.yaml" --config output="$T/tiny" ptv="$PTV" \
  > "$T/run1.log" 2>&1
rc=$?
echo "tiny campaign: exit $rc after $(( $(date +%s) - start )) s (log $T/run1.log)"
[ $rc -eq 0 ] || tail -40 "$T/run1.log"
check "[ $rc -eq 0 ]" "snakemake --cores 2 ran the tiny campaign"
for f in runs.csv series/series.csv series/tgx_vs_L.png series/phi_vs_L.png series/phi_vs_tgx.png \
         clogmap/clogmap.png clogmap/clogmap.csv clogmap/clog_probability.png series/psi6_vs_L.png \
         figures/tgx_vs_L.png figures/phi_vs_L.png figures/psi6_vs_L.png figures/points.csv; do
  check "[ -s '$T/tiny/$f' ]" "$f"
done
check "[ -e '$T/tiny/flowrates.done' ] && [ -s '$T/tiny/runs/none_seed1/flowrate/flowrate.json' ]" "ptv flowrate of each run that flowed"
runs=$(ls -d "$T"/tiny/runs/*/sim 2>/dev/null | wc -l)
check "[ $runs -eq 5 ]" "5 DEM run folders named by their parameters (found $runs: $(ls "$T/tiny/runs" | tr '\n' ' '))"
check "[ -d '$T/tiny/runs/circle_L10_seed1/sim' ] && [ -d '$T/tiny/runs/none_seed1/sim' ]" "folder names circle_L10_seed1, none_seed1"
check "[ \$(tail -n +2 '$T/tiny/runs.csv' | wc -l) -eq 5 ]" "runs.csv has one row per DEM run"
check "python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); assert s[\"set\"]==[\"obstacle.shape=circle\",\"obstacle.height_mm=10\",\"seed=1\"], s[\"set\"]; assert s[\"scene\"][\"obstacle\"][\"shape\"]==\"circle\"; assert s[\"run\"][\"obstacle_height_mm\"]==10' '$T/tiny/runs/circle_L10_seed1/sim/summary.json'" \
  "summary.json echoes --set and the effective scene"
check "grep -q ',circle,' '$T/tiny/series/series.csv' && grep -q ',bar,' '$T/tiny/series/series.csv'" "series.csv has the circle and bar runs"
check "[ -s '$T/tiny/footage/clip/stats/stats.json' ] && [ -s '$T/tiny/footage/clip/flowrate/flowrate.json' ] && grep -q '^clip,none,25,' '$T/tiny/series/series.csv'" \
  "the footage run: ptv analyze, ptv flowrate of its load cell, in series.csv"
check "grep -q '<h2>Campaign figures</h2>' '$T/tiny/report/report.html' && [ \$(grep -c '<tr data-run=' '$T/tiny/report/report.html') -ge 2 ] && ! grep -qi '<script' '$T/tiny/report/report.html'" \
  "the workflow ends with ptv report: campaign figures, the runs table, no script"

# 2. Nothing is redone.
"${SNAKE[@]}" --configfile "$REPO/sample_data/campaigns/tiny.yaml" --config output="$T/tiny" ptv="$PTV" \
  > "$T/run2.log" 2>&1
check "grep -q 'Nothing to be done' '$T/run2.log'" "a second invocation redoes nothing"

# 3. One bad run (a negative L is refused by ptv simulate) does not stop the good one.
cat > "$T/bad.yaml" <<YAML
name: bad
dem:
  scene: $REPO/sample_data/scenes/campaign_tiny.toml
  grid:
    obstacle.shape: [bar]
    obstacle.height_mm: [20, -5]
YAML
"${SNAKE[@]}" --keep-going --configfile "$T/bad.yaml" --config output="$T/bad" ptv="$PTV" > "$T/bad.log" 2>&1
rc=$?
check "[ $rc -ne 0 ]" "a campaign with a failed run exits non-zero"
check "[ -s '$T/bad/runs/bar_L20/sim/summary.json' ]" "the good run finished"
check "grep -q 'FAILED bar_L-5' '$T/bad.log' && grep -q 'obstacle.height_mm' '$T/bad.log' && grep -q 'log: .*bar_L-5/simulate.log' '$T/bad.log'" \
  "the failed run is listed at the end with its error and log"

# 4. A DEM run killed after a checkpoint resumes from it.
cat > "$T/resume.yaml" <<YAML
name: resume
dem:
  scene: $REPO/sample_data/scenes/campaign_tiny.toml
  set: {discharge.max_time_s: 3.0, output.checkpoint_every_steps: 5000, clog.no_outflow_s: 3.0}
  grid:
    seed: [7]
YAML
"${SNAKE[@]}" --configfile "$T/resume.yaml" --config output="$T/resume" ptv="$PTV" > "$T/resume1.log" 2>&1 &
snake_pid=$!
ckpt="$T/resume/runs/seed7/sim.partial/checkpoint.bin"
for _ in $(seq 1 600); do [ -f "$ckpt" ] && break; sleep 0.05; done
# ptv itself, not the shell Snakemake runs it in (whose command line holds the same words):
# its command line starts with the command.
sim_pid=$(pgrep -f -- "^$PTV simulate .*-o $T/resume/runs/seed7/sim " | head -1)
if [ -n "$sim_pid" ]; then kill -KILL "$sim_pid"; fi
wait $snake_pid
check "[ -f '$ckpt' ] && [ -n '$sim_pid' ]" "the run was killed after its first checkpoint"
"${SNAKE[@]}" --configfile "$T/resume.yaml" --config output="$T/resume" ptv="$PTV" > "$T/resume2.log" 2>&1
check "[ -s '$T/resume/runs/seed7/sim/summary.json' ]" "the killed run finished on the next invocation"
check "grep -q 'resuming at step' '$T/resume/runs/seed7/simulate.log'" "... resuming from its checkpoint ($(grep -o 'resuming at step [0-9]*' "$T/resume/runs/seed7/simulate.log"))"

[ $fail -eq 0 ] && echo "workflow_tiny_campaign: all checks passed" || echo "workflow_tiny_campaign: FAILED"
exit $fail
