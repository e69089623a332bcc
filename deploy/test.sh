#!/usr/bin/env bash
# Installs what is missing, builds kerf (Release, Ninja, warnings as errors) and runs every
# test with ctest; then builds and runs the tests again under the address and UB sanitizers.
# Exits non-zero on any failure. KERF_SKIP_SANITIZE=1 skips the sanitizer pass.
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
echo "deploy/test.sh: all tests passed"
