#!/usr/bin/env bash
# Issue 23, items 23 and 24: campaign files and paths built to hurt (docs/campaigns.md).
#   1. footage folders named "joe's clip" and "x' --help >/dev/null; touch INJECTED; echo '"
#      (and an output folder with a quote and a space) run through the workflow: each path
#      is one argument of ptv, nothing is injected;
#   2. `ptv:` relative to the campaign file, with --directory elsewhere;
#   3. refused before any run, naming file, key, value or count: a duplicate key (file and
#      line), output "", a 1M-run grid (in seconds);
#   4. the duplicate-name check is linear: a 65,536-run grid expands in seconds (was 20.7 s).
# Usage: test_hostile_campaign.sh PTV REPO TMPDIR      (exit 77: skipped, no snakemake)
set -uo pipefail
PTV=$1 REPO=$2 T=$3
if ! command -v snakemake >/dev/null 2>&1; then
  echo "SKIP: snakemake not installed (apt-get install snakemake; scripts/install-deps.sh does)"
  exit 77
fi
rm -rf "$T" && mkdir -p "$T/camp/bin" "$T/work"
fail=0
check() { if eval "$1"; then echo "ok: $2"; else echo "FAIL: $2"; fail=1; fi; }
SNAKE=(snakemake -s "$REPO/workflow/Snakefile" --directory "$T/work" --cores 2)

# 1 + 2. Two footage folders of 10 frames each, with hostile names, beside the campaign file.
joe="joe's clip"
evil="x' --help >/dev/null; touch INJECTED; echo '"
for d in "$joe" "$evil"; do
  mkdir -p "$T/camp/$d"
  for i in 0 1 2 3 4 5 6 7 8 9; do cp "$REPO/sample_data/clip/frames/frame_00000$i.png" "$T/camp/$d/"; done
done
ln -s "$PTV" "$T/camp/bin/ptv"
out="$T/out w'q"
cat > "$T/camp/c.yaml" <<YAML
name: hostile
ptv: bin/ptv
footage:
  - name: joe
    path: "joe's clip"
    config: $REPO/sample_data/clip/config.toml
    W_mm: 25
  - name: evil
    path: "x' --help >/dev/null; touch INJECTED; echo '"
    config: $REPO/sample_data/clip/config.toml
    W_mm: 25
    flags: "--frames 0:9 ; touch INJECTED"
YAML
# The last flag words are not shell code: ptv analyze refuses ';' as an argument, so the
# evil run fails alone (--keep-going) and the joe run is whole.
"${SNAKE[@]}" --keep-going --configfile "$T/camp/c.yaml" --config output="$out" > "$T/run1.log" 2>&1
rc=$?
check "[ -s \"\$out/footage/joe/stats/stats.json\" ]" "the footage folder \"joe's clip\" ran through ptv analyze (snakemake exit $rc)"
check "grep -q \"$T/camp/joe's clip\" \"\$out/footage/joe/run.json\"" "... its run.json names the folder as written"
check "[ -z \"\$(find \"$T\" \"$REPO\" -maxdepth 4 -name INJECTED 2>/dev/null)\" ]" "no INJECTED file anywhere (the quote did not end the argument; ';' in flags stayed an argument)"
check "grep -q 'FAILED footage evil' \"$T/run1.log\"" "the run with ';' among its flags failed as ptv's argument error, and is listed"
check "grep -q 'ptv: error: .*INJECTED' \"\$out/logs/footage_evil.log\"" "... its log shows ptv refusing the words as arguments"
check "[ -s \"\$out/footage/joe/stats/stats.json\" ] && [ ! -e \"$T/work/bin\" ] && [ -d \"$T/work/.snakemake\" ]" "ptv: bin/ptv was found beside the campaign file, not in the --directory"
# Without the evil run, the same campaign with the folder named to inject succeeds whole.
sed -i 's/    flags: .*/    flags: "--frames 0:9"/' "$T/camp/c.yaml"
"${SNAKE[@]}" --configfile "$T/camp/c.yaml" --config output="$out" > "$T/run2.log" 2>&1
rc=$?
check "[ $rc -eq 0 ] && [ -s \"\$out/footage/evil/stats/stats.json\" ]" "the folder \"$evil\" ran through ptv analyze (exit $rc)"
check "[ -z \"\$(find \"$T\" \"$REPO\" -maxdepth 4 -name INJECTED 2>/dev/null)\" ]" "... and nothing was injected"

# 3. Refused before any run (dry runs), naming the file and line, the key, the count.
refused() {  # NAME EXPECTED-TEXT YAML
  printf '%s\n' "$3" > "$T/$1.yaml"
  local start=$(date +%s)
  "${SNAKE[@]}" -n --configfile "$T/$1.yaml" > "$T/$1.log" 2>&1
  local rc=$? took=$(( $(date +%s) - start ))
  check "[ $rc -ne 0 ] && grep -qF \"$2\" '$T/$1.log' && [ $took -lt 60 ]" "$1: refused with '$2' (exit $rc, $took s)"
}
refused dup "dup.yaml:6: key 'seed' given twice (first on line 5)" "name: dup
dem:
  scene: $REPO/sample_data/scenes/campaign_tiny.toml
  grid:
    seed: [1]
    seed: [2]"
refused empty_output "output = '': must name a folder" "name: e
output: ''
dem: {scene: $REPO/sample_data/scenes/campaign_tiny.toml}"
refused million "the grid asks for 1000000 runs (at most 100000): obstacle.height_mm 1000 x seed 1000" "name: m
dem:
  scene: $REPO/sample_data/scenes/campaign_tiny.toml
  grid:
    obstacle.height_mm: [$(seq -s, 1 1000)]
    seed: [$(seq -s, 1 1000)]"

# 4. 65,536 runs: the campaign expands in seconds (the name check was quadratic).
check "timeout 60 python3 -c \"
import sys, time; sys.path.insert(0, '$REPO/workflow/scripts'); import campaign as C
t = time.time()
c = C.Campaign({'dem': {'scene': '$REPO/sample_data/scenes/campaign_tiny.toml',
                        'grid': {'obstacle.height_mm': list(range(256)), 'seed': list(range(256))}}}, 'x.yaml', '/')
took = time.time() - t
print(len(c.runs), 'runs in', round(took, 2), 's')
assert len(c.runs) == 65536 and took < 10, took
\"" "a 65,536-run grid expands in under 10 s"

[ $fail -eq 0 ] && echo "workflow_hostile_campaign: all checks passed" || echo "workflow_hostile_campaign: FAILED"
exit $fail
