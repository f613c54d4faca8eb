#!/usr/bin/env bash
# One command for the test suite: install dependencies, build, run ctest.
# Long validation runs are opt-in: `ctest --test-dir build -L validation`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -LE validation -j2 "$@"
