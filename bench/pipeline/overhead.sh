#!/usr/bin/env bash
# Pipeline overhead and analyzer throughput per worker (a benchmark, not a test):
#   1. the generator alone writing a file, and
#   2. the same run (same seed, same bytes) with --stream into two workers and the store,
# each repeated; prints the wall times (for (2) until the store has confirmed every
# configuration, which is when the generator exits), the overhead of (2) against (1), and each
# worker's analysis time from its exit log.
#   bench/pipeline/overhead.sh [--build DIR] [--repeat R] [generator shake options...]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${ARCHES_BUILD_DIR:-build}
repeat=3
if [[ ${1:-} == --build ]]; then build=$2; shift 2; fi
if [[ ${1:-} == --repeat ]]; then repeat=$2; shift 2; fi
run_args=("$@")
((${#run_args[@]})) || run_args=(--n 1000 --lx 6 --ly 6 --cycles 40 --sample-every 2 --mc-sweeps 100 -A 0.1 --seed 3)
gen=$build/generator/arches-generator
ana=$build/analyzer/arches-analyzer
sto=$build/store/arches-store
dir=$(mktemp -d /tmp/arches-overhead.XXXXXX)
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; rm -rf "$dir"' EXIT
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN {printf "%.3f", b - a}'; }

alone=()
piped_gen=()
for ((r = 1; r <= repeat; ++r)); do
  t0=$(now)
  "$gen" shake "${run_args[@]}" -o "$dir/alone.pb" >"$dir/alone.log" 2>&1
  alone+=("$(since "$t0")")

  rm -f "$dir"/p.db*
  "$sto" serve --db "$dir/p.db" --results "ipc://$dir/res" --control "ipc://$dir/ctl" --exit-after-streams 1 \
    >"$dir/store.log" 2>&1 &
  store=$!
  pids=("$store")
  for w in 1 2; do
    "$ana" worker --input "ipc://$dir/work" --results "ipc://$dir/res" --name "w$w" >"$dir/w$w.log" 2>&1 &
    pids+=("$!")
  done
  t0=$(now)
  "$gen" shake "${run_args[@]}" -o "$dir/piped.pb" --stream "ipc://$dir/work" --store-control "ipc://$dir/ctl" \
    >"$dir/piped.log" 2>&1
  # The generator exits only once the store has confirmed every configuration stored.
  piped_gen+=("$(since "$t0")")
  wait "$store"
  for p in "${pids[@]:1}"; do kill -TERM "$p"; done
  wait 2>/dev/null || true
  cmp -s "$dir/alone.pb" "$dir/piped.pb" || { echo "outputs differ: the runs are not the same" >&2; exit 1; }
  grep -h "stopped:" "$dir"/w*.log | sed 's/^.*\[worker/  [worker/'
done

mean() { printf '%s\n' "$@" | awk '{s += $1} END {printf "%.3f", s / NR}'; }
a=$(mean "${alone[@]}"); g=$(mean "${piped_gen[@]}")
configs=$(sqlite3 "$dir/p.db" "SELECT COUNT(*) FROM configuration_results" 2>/dev/null || echo "?")
echo "generator alone:        ${alone[*]}  (mean $a s)"
echo "generator with --stream, until the store confirmed all $configs configurations: ${piped_gen[*]}  (mean $g s)"
echo "pipeline overhead: $(awk -v a="$a" -v g="$g" 'BEGIN {printf "%.2f", 100 * (g - a) / a}') %"
