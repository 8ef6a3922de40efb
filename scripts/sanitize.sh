#!/usr/bin/env bash
# The C++ test suites built and run under AddressSanitizer and UBSan, in their own build
# directory (${ARCHES_SANITIZE_BUILD_DIR:-build-asan}); the Python-driven pipeline and figures
# tests stay with the optimised build, where their process timing is the one they were written for.
# Any report fails the run (halt_on_error). Part of scripts/run-tests.sh unless ARCHES_SKIP_SANITIZERS=1.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${ARCHES_SANITIZE_BUILD_DIR:-build-asan}
flags="-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DARCHES_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" -j "$(nproc)"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "$build" --output-on-failure -j "$(nproc)" --timeout 1800 -E '^(pipeline|figures|python)\.'
