#!/usr/bin/env bash
# The main job on the bundled sample data, from a fresh Debian 12 machine (as root):
# installs dependencies, builds, then
#   1. footage -> tracks -> region A statistics and figures   (ptv analyze)
#   2. the same statistics of the clip's ground-truth tracks  (ptv stats)
#   3. both side by side                                      (ptv compare)
#   4. the sample load-cell series -> flow rate and clogs     (ptv flowrate)
# Results go to ${1:-out/sample}; an existing folder is replaced.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=${1:-out/sample}
ptv=build/apps/ptv
mkdir -p "$out"
$ptv analyze sample_data/clip/frames --config sample_data/clip/config.toml -o "$out/footage" --overwrite
$ptv stats sample_data/clip/truth.csv --config sample_data/clip/config.toml -o "$out/truth" --overwrite --quiet
$ptv compare "$out/truth" "$out/footage/stats" --label "ground truth" --label "PTV of the clip" \
  -o "$out/compare" --overwrite
$ptv flowrate sample_data/loadcell/series.csv --config sample_data/loadcell/synthetic.toml -o "$out/flowrate" --overwrite
echo
echo "Results in $out/: footage/ (tracks, stats/, figures), truth/, compare/, flowrate/"
