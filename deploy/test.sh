#!/usr/bin/env bash
# Installs what is missing, builds kerf (Release, Ninja, warnings as errors) and runs every
# test with ctest; then builds and runs the tests again under the address and UB sanitizers;
# then builds the fuzzers (preset fuzz, clang) and runs each for 15 s on the repository's
# corpus (tests/fuzz/run.sh). Exits non-zero on any failure. KERF_SKIP_SANITIZE=1 skips the
# sanitizer pass, KERF_SKIP_FUZZ=1 the fuzzers.
set -euo pipefail
cd "$(dirname "$0")/.."

./deploy/install-deps.sh

jobs=$(nproc)
echo "== release build (preset ci)"
cmake --preset ci >/dev/null
cmake --build --preset ci -j "$jobs"
# Which code paths start-up chose on this CPU (the tests check each one that can run here).
build/ci/bin/kerf-sim version | sed 's/^/kerf-sim version: /'
ctest --preset ci -j "$jobs"

if [[ ${KERF_SKIP_SANITIZE:-0} != 1 ]]; then
  echo "== address/UB sanitizer build (preset asan)"
  cmake --preset asan >/dev/null
  cmake --build --preset asan -j "$jobs"
  ctest --preset asan -j "$jobs"
fi

if [[ ${KERF_SKIP_FUZZ:-0} != 1 ]]; then
  echo "== fuzzers (preset fuzz), 15 s each"
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz -j "$jobs"
  tests/fuzz/run.sh 15
fi
echo "deploy/test.sh: all tests passed"
