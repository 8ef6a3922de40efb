#!/bin/bash
# User-space instructions the store spends per configuration (callgrind), for judging store
# changes on a loaded machine where wall and CPU times of bench_store are not repeatable.
# Usage: bench/store/instructions.sh [BUILD_DIR] [CASE]   (defaults: build, 2200/64/2)
# Prints SqliteWriter::store alone (the rows of one item) and the whole batch: storeBatch()
# where the case uses it (/2), else store() plus Database::exec (BEGIN, the per-item
# savepoints of /1, COMMIT), so cases and commits compare like with like. The protobuf
# serialisation the benchmark does to make each item is in neither.
# One benchmark iteration (CASE's batch of configurations) runs under valgrind: about 30 s.
set -euo pipefail
build=${1:-build}
case_args=${2:-2200/64/2}
bench="$build/bench/store/bench_store"
[[ -x "$bench" ]] || { echo "no $bench: build the bench_store target first" >&2; exit 2; }
command -v valgrind >/dev/null || { echo "valgrind is not installed" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
valgrind --tool=callgrind --callgrind-out-file="$out/cg" "$bench" --benchmark_filter="$case_args" \
  --benchmark_min_time=0.001 --benchmark_format=csv >"$out/run.csv" 2>"$out/valgrind.log"
iterations=$(awk -F, '/BM_StoreBatch/ {print $2}' "$out/run.csv")
batch=$(echo "$case_args" | cut -d/ -f2)
callgrind_annotate --inclusive=yes --threshold=100 "$out/cg" 2>/dev/null >"$out/annotated"
# Inclusive instructions of the first function whose name starts with $1.
inclusive() {
  awk -v name="$1" 'index($0, name) && !found {gsub(",", "", $1); print $1; found = 1}' "$out/annotated"
}
store_ir=$(inclusive "arches::store::SqliteWriter::store(long, arches::v1::AnalysedResult const&")
batch_ir=$(inclusive "arches::store::SqliteWriter::storeBatch(")
exec_ir=$(inclusive "arches::store::Database::exec(")
[[ -n "$store_ir" && -n "$iterations" ]] || { echo "could not read the callgrind profile" >&2; exit 1; }
if [[ -z "$batch_ir" ]]; then batch_ir=$((store_ir + ${exec_ir:-0})); fi
awk -v s="$store_ir" -v t="$batch_ir" -v it="$iterations" -v b="$batch" 'BEGIN {
  n = it * b
  printf "SqliteWriter::store: %.2f M instructions per configuration (%d x %d configurations)\n", s / n / 1e6, it, b
  printf "whole batch (rows, transaction, savepoints): %.2f M instructions per configuration\n", t / n / 1e6 }'
