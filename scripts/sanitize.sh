#!/usr/bin/env bash
# The whole default suite (ctest -LE validation) under AddressSanitizer and UBSan
# (RelWithDebInfo), in build-asan/, apart from the normal build. Run before closing
# a robustness issue; takes ~30-90 min on two cores (everything is rebuilt
# instrumented). The Python module is not built: an instrumented extension needs
# libasan preloaded into python3, which then reports CPython's own allocations.
#   bash scripts/sanitize.sh            # build + ctest -LE validation
#   bash scripts/sanitize.sh -R Photron # extra arguments go to ctest
# Any sanitizer report fails its test (-fno-sanitize-recover; halt_on_error).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DPTV_BUILD_BENCH=OFF -DPTV_BUILD_PYTHON=OFF >/dev/null
nice cmake --build build-asan -j"${JOBS:-2}"
[ "${BUILD_ONLY:-0}" = 1 ] && exit 0
# Leaks: OpenCV and HDF5 keep process-lifetime allocations; a leak report there
# is not ours, so leak checking is off (use-after-free, overflows, UB are on).
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:halt_on_error=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
ctest --test-dir build-asan --output-on-failure -LE validation -j"${JOBS:-2}" "$@"
