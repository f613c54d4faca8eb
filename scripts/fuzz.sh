#!/usr/bin/env bash
# Fuzzes every reader with libFuzzer (clang, AddressSanitizer + UBSan) in
# build-fuzz/, apart from the normal build (docs/robustness.md).
#   bash scripts/fuzz.sh          # each target 60 s
#   bash scripts/fuzz.sh 600      # each target 10 min
#   bash scripts/fuzz.sh 30 -R h5md
# A crash leaves build-fuzz/fuzz/crash-NAME-*: minimise it, fix the bug, and
# commit it as fuzz/regressions/NAME/<what-it-shows> (it then runs in the
# default suite as fuzz_regression.NAME.<what-it-shows>). The campaign file's
# reader is Python: fuzz.campaign runs fuzz/targets/campaign.py, its own
# coverage-guided fuzzer, crashes as build-fuzz/fuzz/crash-campaign-*.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
bash scripts/install-deps.sh --fuzz
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DPTV_FUZZ=ON -DPTV_FUZZ_SECONDS="$seconds" -DPTV_BUILD_TESTS=OFF -DPTV_BUILD_BENCH=OFF -DPTV_BUILD_APPS=OFF -DPTV_BUILD_PYTHON=OFF >/dev/null
nice cmake --build build-fuzz -j"${JOBS:-2}"
ctest --test-dir build-fuzz --output-on-failure -L fuzz -j"${JOBS:-1}" "$@"
