#!/usr/bin/env bash
# Regenerates the golden outputs of the real footage and the figures README.md
# and docs/ quote (tests/data/golden/README.md), from a built tree:
#   bash scripts/regenerate-golden.sh [BUILD_DIR]     # default: build; ~5 min on 2 busy cores
# It runs, with PTV_REGENERATE_GOLDEN=1, test_golden_footage (which then writes
# pegs_disks.csv and discs_tracks.csv instead of comparing) and every test that
# prints "[fig] KEY VALUE" lines, and writes those lines to figures.json. Last it
# lists the pages whose <!-- fig:KEY --> figures now differ: update their text
# (the number and what is said about it) by hand, then commit all together.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
golden=tests/data/golden
tests=(
  "imaging/test_imaging_regression"
  "pipeline/test_discs_footage"
  "pipeline/test_modes --gtest_filter=*GuidedFrames*"
  "pipeline/test_chain"
  "pipeline/test_independent_footage"
  "pipeline/test_golden_footage --gtest_filter=GoldenFootage.*"
)
cmake --build "$build" -j2 --target test_imaging_regression test_discs_footage test_modes test_chain \
  test_independent_footage test_golden_footage >/dev/null
log=$(mktemp)
trap 'rm -f "$log" "$golden/.figures.json.tmp"' EXIT
for t in "${tests[@]}"; do
  read -r bin args <<<"$t"
  echo "== $bin $args"
  # shellcheck disable=SC2086  # the filter is one word
  if ! PTV_REGENERATE_GOLDEN=1 "$build/tests/$bin" $args >>"$log" 2>&1; then
    echo "regenerate-golden: $bin failed; figures.json not written (its output: $log)" >&2
    trap - EXIT
    exit 1
  fi
done
# "[fig] KEY VALUE" -> {"KEY": "VALUE", ...}, keys sorted; a key printed twice is an error.
grep '^\[fig\] ' "$log" | sort -k2,2 | awk '
  { if ($2 in seen) { print "regenerate-golden: figure " $2 " printed twice" > "/dev/stderr"; exit 1 }
    seen[$2] = 1; v = $0; sub(/^\[fig\] [^ ]+ /, "", v); gsub(/"/, "\\\"", v)
    lines[n++] = sprintf("  \"%s\": \"%s\"", $2, v) }
  END { if (n == 0) exit 1; print "{"; for (i = 0; i < n; ++i) print lines[i] (i + 1 < n ? "," : ""); print "}" }
' >"$golden/.figures.json.tmp"
mv "$golden/.figures.json.tmp" "$golden/figures.json"
echo "wrote $golden/figures.json ($(grep -c '": "' "$golden/figures.json") figures)"
"$build/tests/pipeline/test_golden_footage" --gtest_filter='DocFigures.*' --gtest_brief=1 2>&1 | grep -E 'quotes|checked' || true
