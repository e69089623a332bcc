#!/usr/bin/env bash
# The kerf demo. For now: build the engine and run kerf-sim on a small built-in scene
# (pairs of polygons in contact: their overlap and the contact force). Later issues make
# this the full service demo (server, client, cache hit).
set -euo pipefail
cd "$(dirname "$0")/.."

./deploy/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target kerf-sim
./build/release/bin/kerf-sim contact
