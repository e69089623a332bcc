#!/usr/bin/env bash
# Installs, with apt, exactly the Debian 12 packages kerf needs to build and test.
# Idempotent and quiet: when everything is already installed it prints nothing.
set -euo pipefail

packages=(
  g++                 # the compiler (C++20)
  cmake               # the build
  ninja-build         # the generator the presets use
  libgtest-dev        # unit tests
  libbenchmark-dev    # kerf-bench
  libprotobuf-dev     # the scene message (proto/)
  protobuf-compiler   # protoc, run by the build
  python3-matplotlib  # plots (kerf-sim accuracy), with Debian's /usr/bin/python3
  python3-pytest      # the command-line tests
  libhdf5-dev         # run records (engine/io, HDF5 C++ API)
  python3-h5py        # the test that h5py reads a run record
  libgrpc++-dev       # kerf-server and the kerf CLI (gRPC 1.51, C++)
  protobuf-compiler-grpc  # grpc_cpp_plugin and grpc_python_plugin, run by the build
  libsqlite3-dev      # the job queue and result store (server/store)
  libssl-dev          # SHA-256 of cache keys and tokens (libcrypto), the HTTP gateway's TLS (libssl)
  openssl             # the security tests make their CA and server certificate with it
  libcli11-dev        # the command lines of kerf-server, kerf-worker and kerf-sim (CLI11)
  nlohmann-json3-dev  # every JSON kerf writes (results, the gateway, the CLI), but the canonical scene text
  python3-grpcio      # the Python client
  python3-protobuf    # the Python client's messages
  nodejs              # the web dashboard's unit tests (node --test)
  chromium            # the web dashboard's browser test, headless
  chromium-driver     # ... driven over WebDriver (tests/browser/webdriver.py)
  systemd             # systemd-analyze, which checks deploy/kerf-server.service (tests/deploy)
  lammps              # the peer benchmark tests/bench/peer_lammps.sh (its smoke run is a test)
  clang-14            # the fuzz build's compiler (preset fuzz, tests/fuzz)
  libclang-rt-14-dev  # ... libFuzzer and the sanitizer runtimes for clang 14 (libclang_rt.fuzzer)
  llvm-14             # ... llvm-symbolizer, for readable stacks in the fuzzers' reports
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ $status == "install ok installed" ]] || missing+=("$p")
done
((${#missing[@]} == 0)) && exit 0

echo "install-deps: installing ${missing[*]}"
sudo=""
((EUID == 0)) || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
