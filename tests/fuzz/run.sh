#!/usr/bin/env bash
# Runs every fuzzer of build/fuzz (the fuzz preset; this script builds nothing) for SECONDS
# each (default 20), on a copy of tests/fuzz/corpus/<target> so that the checkout is not
# written, with the seed writer's fresh seeds added. Exits non-zero if any target crashes,
# leaks, times out or runs out of memory, naming the target and the reproducer.
#   tests/fuzz/run.sh [SECONDS]
# Reproduce one: build/fuzz/bin/fuzz_<target> <reproducer>
set -euo pipefail
cd "$(dirname "$0")/../.."

seconds=${1:-20}
bin=build/fuzz/bin
[[ -d $bin ]] || { echo "run.sh: no $bin: cmake --preset fuzz && cmake --build build/fuzz --target kerf_fuzzers" >&2; exit 2; }
shopt -s nullglob
fuzzers=("$bin"/fuzz_*)
((${#fuzzers[@]} > 0)) || { echo "run.sh: no fuzzers in $bin" >&2; exit 2; }

work=$(mktemp -d "${TMPDIR:-/tmp}/kerf-fuzz.XXXXXX")
cp -r tests/fuzz/corpus "$work/corpus"
# Checkpoints and records are this build's bytes: seeds of this build fit it, whatever the
# committed ones were written by.
if [[ -x $bin/kerf-fuzz-seeds ]]; then
  "$bin/kerf-fuzz-seeds" "$work/fresh" >/dev/null
  for dir in "$work"/fresh/*/; do
    target=$(basename "$dir")
    mkdir -p "$work/corpus/$target"
    for f in "$dir"*; do cp "$f" "$work/corpus/$target/fresh_$(basename "$f")"; done
  done
fi

# Reports of leaks and UB end the run like a crash; UB's stack is printed.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

failed=()
for fuzzer in "${fuzzers[@]}"; do
  name=$(basename "$fuzzer")
  target=${name#fuzz_}
  corpus="$work/corpus/$target"
  artifacts="$work/artifacts/$target/"
  mkdir -p "$corpus" "$artifacts"
  echo "== $name: ${seconds}s on $(ls "$corpus" | wc -l) inputs"
  if "$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
       -artifact_prefix="$artifacts" "$corpus" >"$work/$target.log" 2>&1; then
    grep -E '^stat::number_of_executed_units|^stat::new_units_added' "$work/$target.log" | sed "s/^/   /" || true
  else
    echo "!! $name failed; the end of its log ($work/$target.log):"
    tail -n 40 "$work/$target.log"
    for reproducer in "$artifacts"*; do echo "!! $name reproducer: $reproducer"; done
    failed+=("$name")
  fi
done

if ((${#failed[@]} > 0)); then
  echo "run.sh: ${#failed[@]} fuzzer(s) failed: ${failed[*]} (logs, corpus and reproducers in $work)"
  exit 1
fi
rm -rf "$work"
echo "run.sh: ${#fuzzers[@]} fuzzers, ${seconds}s each, no crash"
