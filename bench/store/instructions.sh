#!/bin/bash
# User-space instructions SqliteWriter::store spends per configuration (callgrind), for judging
# store changes on a loaded machine where wall and CPU times of bench_store are not repeatable.
# Usage: bench/store/instructions.sh [BUILD_DIR] [CASE]   (defaults: build, 2200/64/0)
# One benchmark iteration (CASE's batch of configurations) runs under valgrind: about 30 s.
set -euo pipefail
build=${1:-build}
case_args=${2:-2200/64/0}
bench="$build/bench/store/bench_store"
[[ -x "$bench" ]] || { echo "no $bench: build the bench_store target first" >&2; exit 2; }
command -v valgrind >/dev/null || { echo "valgrind is not installed" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
valgrind --tool=callgrind --callgrind-out-file="$out/cg" "$bench" --benchmark_filter="$case_args" \
  --benchmark_min_time=0.001 --benchmark_format=csv >"$out/run.csv" 2>"$out/valgrind.log"
iterations=$(awk -F, '/BM_StoreBatch/ {print $2}' "$out/run.csv")
batch=$(echo "$case_args" | cut -d/ -f2)
ir=$(callgrind_annotate --inclusive=yes "$out/cg" 2>/dev/null |
     awk '/SqliteWriter::store\(long, arches::v1::AnalysedResult const&, arches::v1::Configuration const&\) \[/ && !found {gsub(",", "", $1); print $1; found = 1}')
[[ -n "$ir" && -n "$iterations" ]] || { echo "could not read the callgrind profile" >&2; exit 1; }
awk -v ir="$ir" -v it="$iterations" -v b="$batch" 'BEGIN {
  printf "SqliteWriter::store: %.1f M instructions per configuration (%d x %d configurations)\n", ir / (it * b) / 1e6, it, b }'
