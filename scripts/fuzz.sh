#!/usr/bin/env bash
# Fuzz campaign: builds the libFuzzer targets of tests/fuzz with clang, AddressSanitizer and
# UBSan into build-fuzz/, and runs each for RUNS executions (default 200000) from its corpus in
# tests/fuzz/corpus/<target>/ (new inputs that add coverage are written back there) and the
# inputs that once crashed a target (tests/fuzz/regressions/, run by every target). Prints each
# target's executions, coverage and crashes; exits non-zero if any target crashed.
#   scripts/fuzz.sh [RUNS]
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-200000}
scripts/install-deps.sh --fuzz
build=${ARCHES_FUZZ_BUILD_DIR:-build-fuzz}
flags="-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined -fsanitize=fuzzer-no-link"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DARCHES_FUZZ=ON -DARCHES_BUILD_TESTS=OFF -DARCHES_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" --target fuzz_configuration_file fuzz_envelope -j "$(nproc)"
status=0
for target in fuzz_configuration_file fuzz_envelope; do
  corpus=tests/fuzz/corpus/$target
  mkdir -p "$corpus" "$build/crashes/$target"
  log=$build/$target.log
  set +e
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$build/tests/fuzz/$target" -runs="$runs" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$build/crashes/$target/" "$corpus" tests/fuzz/regressions >"$log" 2>&1
  rc=$?
  set -e
  done_line=$(grep -E "^#[0-9]+.*DONE|^Done [0-9]+ runs" "$log" | tail -n 1 || true)
  cov=$(grep -oE "cov: [0-9]+ ft: [0-9]+" "$log" | tail -n 1 || true)
  crashes=$(find "$build/crashes/$target" -type f | wc -l)
  echo "$target: ${done_line:-no summary line} | $cov | corpus $(ls "$corpus" | wc -l) files | crashes $crashes | exit $rc"
  if (( rc != 0 || crashes > 0 )); then status=1; fi
done
exit $status
