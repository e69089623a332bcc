#!/usr/bin/env bash
# The kerf demo. For now: build the engine and run kerf-sim on a small scene (a few grains in
# the slurry under the wire) and on the built-in contact pairs. Later issues make this the
# full service demo (server, client, cache hit).
set -euo pipefail
cd "$(dirname "$0")/.."

./deploy/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target kerf-sim
./build/release/bin/kerf-sim contact
./build/release/bin/kerf-sim run engine/scenes/fluid_only.json
