#!/usr/bin/env bash
# The README's main command: the whole pipeline on this machine, no containers. Starts the
# store, two analyzer workers and a generator (shaking cycles streamed as they are sampled),
# waits for the store to confirm the run, prints a summary, and kills every child on failure.
#
#   scripts/run-pipeline.sh                      short default run (~10 s on 2 cores)
#   scripts/run-pipeline.sh --cycles 200 --n 2200 --box 6 --sample-every 10 --amplitude 0.05
#   scripts/run-pipeline.sh --sequential         one sequential deposit instead of shaking
# Options: --db PATH (default data/arches.db), --workers K (2), --seed S (1), --mc-sweeps M (100),
#          --run-id ID, --port-base P (5555: work P, results P+1, control P+2), --build DIR.
set -euo pipefail
cd "$(dirname "$0")/.."

build_dir=${ARCHES_BUILD_DIR:-build}
db=data/arches.db
workers=2
n=1000
box=6
cycles=20
sample_every=2
amplitude=0.1
mc_sweeps=100
seed=1
port_base=5555
mode=shake
run_id=""
while (($#)); do
  case "$1" in
    --db) db=$2; shift 2 ;;
    --workers) workers=$2; shift 2 ;;
    --n) n=$2; shift 2 ;;
    --box) box=$2; shift 2 ;;
    --cycles) cycles=$2; shift 2 ;;
    --sample-every) sample_every=$2; shift 2 ;;
    --amplitude) amplitude=$2; shift 2 ;;
    --mc-sweeps) mc_sweeps=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --run-id) run_id=$2; shift 2 ;;
    --port-base) port_base=$2; shift 2 ;;
    --build) build_dir=$2; shift 2 ;;
    --sequential) mode=sequential; shift ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "[pipeline] unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done

bin_generator=$build_dir/generator/arches-generator
bin_analyzer=$build_dir/analyzer/arches-analyzer
bin_store=$build_dir/store/arches-store
if [[ ! -x $bin_generator || ! -x $bin_analyzer || ! -x $bin_store ]]; then
  echo "[pipeline] building the three executables into $build_dir"
  cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build_dir" --target arches-generator arches-analyzer arches-store arches_python_bindings -j "$(nproc)"
fi

work=tcp://127.0.0.1:$port_base
results=tcp://127.0.0.1:$((port_base + 1))
control=tcp://127.0.0.1:$((port_base + 2))
mkdir -p "$(dirname "$db")"
logs=$(dirname "$db")/logs
mkdir -p "$logs"
[[ -n $run_id ]] || run_id="$mode-n$n-s$seed-$(date -u +%Y%m%dT%H%M%S)"
output=$(dirname "$db")/$run_id.pb

pids=()
cleanup() {
  local rc=$?
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  if ((rc != 0)); then echo "[pipeline] FAILED (exit $rc); logs in $logs" >&2; fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM

echo "[pipeline] store -> $db"
"$bin_store" serve --db "$db" --results "$results" --control "$control" --exit-after-streams 1 \
  >"$logs/store.log" 2>&1 &
store_pid=$!
pids+=("$store_pid")
for ((k = 1; k <= workers; ++k)); do
  "$bin_analyzer" worker --input "$work" --results "$results" --name "worker$k" >"$logs/worker$k.log" 2>&1 &
  pids+=("$!")
done
echo "[pipeline] $workers analyzer workers; generator ($mode, run $run_id) -> $work"

started=$(date +%s.%N)
if [[ $mode == shake ]]; then
  "$bin_generator" shake --n "$n" --lx "$box" --ly "$box" --cycles "$cycles" --sample-every "$sample_every" \
    -A "$amplitude" --mc-sweeps "$mc_sweeps" --seed "$seed" --run-id "$run_id" --overwrite -o "$output" \
    --stream "$work" --store-control "$control" --progress 10 >"$logs/generator.log" 2>&1 &
else
  "$bin_generator" sequential --n "$n" --lx "$box" --ly "$box" --seed "$seed" --run-id "$run_id" --overwrite -o "$output" \
    --stream "$work" --store-control "$control" >"$logs/generator.log" 2>&1 &
fi
generator_pid=$!
pids+=("$generator_pid")
if ! wait "$generator_pid"; then
  echo "[pipeline] generator failed:" >&2
  tail -n 20 "$logs/generator.log" >&2
  exit 1
fi
if ! wait "$store_pid"; then
  echo "[pipeline] store failed:" >&2
  tail -n 20 "$logs/store.log" >&2
  exit 1
fi
elapsed=$(awk -v a="$started" -v b="$(date +%s.%N)" 'BEGIN {printf "%.1f", b - a}')
for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
wait 2>/dev/null || true
pids=()

echo
echo "[pipeline] run $run_id done in ${elapsed} s"
"$bin_store" summary --db "$db" --run "$run_id"
echo
echo "data:    $db  (SQLite; schema in docs/pipeline.md, examples in scripts/query-examples.sql)"
echo "raw:     $output  (the generator's own file of the same configurations)"
echo "logs:    $logs/"
query="SELECT size, COUNT(*) AS bridges, AVG(theta) AS mean_theta FROM bridges b JOIN configurations c USING (config_id) WHERE c.run_id = '$run_id' GROUP BY size ORDER BY size LIMIT 8;"
echo "example: sqlite3 -header -column $db \"$query\""
if command -v sqlite3 >/dev/null; then sqlite3 -header -column "$db" "$query"; fi
echo "export:  $bin_store export --db $db --run $run_id --sequence 0 --format xyz -o first.xyz   (opens in OVITO)"
echo "replay:  $bin_store replay --db $db --run $run_id   (with workers on --input tcp://127.0.0.1:5558)"
echo "python:  /usr/bin/python3 python/read_store.py --db $db --run $run_id"
