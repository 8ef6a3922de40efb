#!/usr/bin/env bash
# paper-runs.sh: the protocol of Pugnaloni & Barker run through the pipeline — a sequential deposit and
# the three calibrated shaking amplitudes to steady state, analysed by workers into one SQLite store.
# Resumable: finished runs are skipped, an interrupted shaking run continues from its checkpoint, and
# only configurations the store does not hold yet are fed. See docs/results.md.
set -euo pipefail

usage() {
  cat <<'EOF'
usage: scripts/paper-runs.sh [options]

  --preset NAME        paper (default: N = 2200, 6σ × 6σ, 500 equilibration cycles, then 100
                       configurations one every 100 cycles) or small (N = 500, a few cycles: minutes;
                       what the tests use)
  --data-dir DIR       generator output, checkpoints and logs (default data/<tag>)
  --db PATH            SQLite store (default <data-dir>/arches.db)
  --bin-dir DIR        directory holding arches-generator, arches-analyzer, arches-store
                       (default $ARCHES_BIN_DIR, else build/{generator,analyzer,store};
                       $ARCHES_GENERATOR, $ARCHES_ANALYZER, $ARCHES_STORE override each one)
  --equilibrate N      cycles before sampling            (overrides the preset)
  --configs N          configurations stored per amplitude (overrides the preset)
  --sample-every N     cycles between stored configurations (overrides the preset)
  --n N  --lx L  --ly L  --seed S                         (override the preset)
  --amplitudes LIST    comma-separated generator presets (default phi0.560,phi0.580,phi0.595)
  --tag TAG            run-id prefix (default: the preset name)
  --parallel N         shaking runs generated at once (default 1; the machine is shared)
  --cores N            of those, how many compute at any moment (default: the CPUs, nproc); the
                       others wait stopped, and the ones computing are those with the most CPU
                       work left, so that all of them end together instead of the dearest one
                       ending alone on one core
  --balance-every S    seconds between those decisions (default 10)
  --workers N          analyzer workers (default 2)
  --nice N             niceness of the generator runs (default 10)
  --figures DIR        afterwards draw the figures into DIR with figures/plot_paper.py
  --partial            generate nothing: store what every run has written so far, finished or not,
                       to look at runs still going or interrupted; the same command without it
                       resumes them, and only configurations not yet stored are ever fed
  -h, --help
EOF
}

die() { echo "paper-runs: $*" >&2; exit 2; }

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
PRESET=paper
PARTIAL=0
declare -A SET=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --preset|--data-dir|--db|--bin-dir|--equilibrate|--configs|--sample-every|--n|--lx|--ly|--seed|--amplitudes|--tag|--parallel|--cores|--balance-every|--workers|--nice|--figures)
      [[ $# -ge 2 ]] || die "$1 needs a value"
      if [[ "$1" == --preset ]]; then PRESET=$2; else SET[${1#--}]=$2; fi
      shift 2 ;;
    --partial) PARTIAL=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) usage >&2; die "unknown option '$1'" ;;
  esac
done

case "$PRESET" in
  paper) N=2200 LX=6 LY=6 SEED=1 EQUILIBRATE=500 CONFIGS=100 SAMPLE_EVERY=100 ;;
  small) N=500 LX=6 LY=6 SEED=1 EQUILIBRATE=4 CONFIGS=3 SAMPLE_EVERY=3 ;;
  *) die "unknown preset '$PRESET' (paper or small)" ;;
esac
N=${SET[n]:-$N}; LX=${SET[lx]:-$LX}; LY=${SET[ly]:-$LY}; SEED=${SET[seed]:-$SEED}
EQUILIBRATE=${SET[equilibrate]:-$EQUILIBRATE}; CONFIGS=${SET[configs]:-$CONFIGS}
SAMPLE_EVERY=${SET[sample-every]:-$SAMPLE_EVERY}
AMPLITUDES=${SET[amplitudes]:-phi0.560,phi0.580,phi0.595}
TAG=${SET[tag]:-$PRESET}
PARALLEL=${SET[parallel]:-1}; CORES=${SET[cores]:-$(nproc)}; BALANCE_EVERY=${SET[balance-every]:-10}; WORKERS=${SET[workers]:-2}; NICE=${SET[nice]:-10}
DATA=${SET[data-dir]:-$ROOT/data/$TAG}
mkdir -p "$DATA"
DATA=$(cd "$DATA" && pwd)
# One script per data directory: two would run the same generators into the same files. The
# generators inherit the lock, so one left behind (stopped, or orphaned by a SIGKILL) still holds it.
lock_holders() {  # $1 = lock file: "pid (command)" of every other process that has it open
  local fd pid cmd holders=()
  declare -A seen=([$$]=1 [$BASHPID]=1)   # this script, and the subshell this runs in
  for fd in /proc/[0-9]*/fd/*; do
    [[ "$fd" -ef "$1" ]] 2>/dev/null || continue
    pid=${fd#/proc/}; pid=${pid%%/*}
    [[ -z "${seen[$pid]:-}" ]] || continue
    seen[$pid]=1
    cmd=$(tr '\0' ' ' < "/proc/$pid/cmdline" 2>/dev/null) || cmd=
    holders+=("$pid (${cmd% })")
  done
  local IFS=';'
  echo "${holders[*]:-none found}" | sed 's/;/; /g'
}
exec {LOCK_FD}> "$DATA/.paper-runs.lock"
if ! flock -n "$LOCK_FD"; then
  die "another paper-runs, or a generator one started, is working in $DATA: it holds $DATA/.paper-runs.lock; processes holding it: $(lock_holders "$DATA/.paper-runs.lock")"
fi
DB=${SET[db]:-$DATA/arches.db}
FIGURES=${SET[figures]:-}
for v in N EQUILIBRATE CONFIGS SAMPLE_EVERY SEED PARALLEL CORES BALANCE_EVERY WORKERS; do
  option=${v,,}
  [[ "${!v}" =~ ^[0-9]+$ ]] || die "--${option//_/-} '${!v}' is not a non-negative integer"
done
(( N > 0 && CONFIGS > 0 && SAMPLE_EVERY > 0 && PARALLEL > 0 && CORES > 0 && WORKERS > 0 )) || die "n, configs, sample-every, parallel, cores and workers must be positive"

BIN=${SET[bin-dir]:-${ARCHES_BIN_DIR:-}}
find_bin() {  # $1 = executable, $2 = its build subdirectory
  if [[ -n "$BIN" ]]; then echo "$BIN/$1"; else echo "$ROOT/build/$2/$1"; fi
}
# ARCHES_GENERATOR / ARCHES_ANALYZER / ARCHES_STORE name one executable each (ctest passes its targets).
GEN=${ARCHES_GENERATOR:-$(find_bin arches-generator generator)}
ANA=${ARCHES_ANALYZER:-$(find_bin arches-analyzer analyzer)}
STORE=${ARCHES_STORE:-$(find_bin arches-store store)}
for exe in "$GEN" "$ANA" "$STORE"; do
  [[ -x "$exe" ]] || die "no executable $exe (build with scripts/build.sh or give --bin-dir)"
done

log() { echo "[paper-runs $(date +%H:%M:%S)] $*"; }
log "preset $PRESET: N=$N box=${LX}x${LY} seed=$SEED; shaken: $AMPLITUDES, $EQUILIBRATE equilibration cycles, $CONFIGS configurations every $SAMPLE_EVERY cycles"
log "data in $DATA, store $DB"

# --- generation ------------------------------------------------------------------------------------
# Each run records its parameters in <name>.params when it starts and writes <name>.done when it
# finishes. A finished run with the same parameters is skipped; different parameters in the same
# data directory are refused rather than mixed.
# The generator's own hash is part of the parameters: presets are calibrated inside it, so the same
# flags from another build may mean other physics, and a resumed run must continue the same one.
GEN_HASH=$(sha256sum "$GEN" | cut -c1-16)
claim() {  # $1 = name, $2 = parameter string; returns 0 if the run still has to be made
  local name=$1 params="$2 generator-sha256=$GEN_HASH"
  if [[ -f "$DATA/$name.params" && "$(cat "$DATA/$name.params")" != "$params" ]]; then
    die "$DATA/$name was made with other parameters or another generator build ($(cat "$DATA/$name.params")); use another --data-dir"
  fi
  echo "$params" > "$DATA/$name.params"
  [[ ! -f "$DATA/$name.done" ]]
}

declare -A JOBS=()
CHILDREN=()
LAST_PROGRESS=$SECONDS
LAST_BALANCE=$SECONDS
cleanup() {
  local pid
  for pid in "${CHILDREN[@]}"; do kill -TERM "$pid" 2>/dev/null || true; kill -CONT "$pid" 2>/dev/null || true; done
  for pid in "${CHILDREN[@]}"; do wait "$pid" 2>/dev/null || true; done
  if [[ -n "${RUNTIME:-}" ]]; then rm -rf "$RUNTIME"; fi
}
trap cleanup EXIT
trap 'echo; log "interrupted: rerun the same command to resume"; exit 130' INT TERM

progress() {  # one line per running shaking job: its latest progress line
  local name
  for name in "${!JOBS[@]}"; do
    local line
    line=$(grep -E '\] cycle [0-9]+/' "$DATA/$name.log" 2>/dev/null | tail -n 1 | sed -E 's/^\[[^]]*\] \[[^]]*\] //') || true
    log "  $name: ${line:-starting}${WAITING[$name]:+ (waiting: the other runs have more CPU work left)}"
  done
}

# --- keeping every core busy to the end ------------------------------------------------------------
# Runs sharing the cores evenly end one after another, and the dearest then computes alone while a
# core idles: the data set's wall clock becomes its cost plus a share of the others' instead of half
# of the total. So when more runs are going than CORES, only CORES of them compute and the others
# wait stopped (SIGSTOP, which leaves every byte of their output as it would have been), and the
# ones computing are those with the most CPU work left. That is longest-remaining-time-first, which
# on identical cores ends all runs together whenever none costs more than the total's share.
# A run's work left is its cycles to go times its CPU time per cycle over its last minute of CPU;
# a running run keeps its core unless a waiting one has HYSTERESIS_TICKS more work left, so that
# two runs sharing a core swap every few tens of seconds. Decisions are made every --balance-every
# seconds and fork one `wc` per run: forking a dozen processes every second costs a visible share
# of the data set's CPU.
CLOCK_TICKS=$(getconf CLK_TCK)
PLANNED_CYCLES=$((EQUILIBRATE + CONFIGS * SAMPLE_EVERY))
HYSTERESIS_TICKS=$((5 * CLOCK_TICKS))
declare -A WINDOW_TICKS=() WINDOW_CYCLES=() TICKS_PER_KCYCLE=() WAITING=()

# Sets TICKS to the user + system CPU time of process $1 in clock ticks, or to -1 once it is gone.
cpu_ticks() {
  local stat fields
  TICKS=-1
  { read -r stat < "/proc/$1/stat"; } 2>/dev/null || return 0
  read -r -a fields <<< "${stat##*) }"   # the fields after the command name, from field 3 on
  TICKS=$(( fields[11] + fields[12] ))     # fields 14 (utime) and 15 (stime)
}

# Sets WORK_LEFT to run $1's CPU ticks still to go, or to -1 while that is not known yet: until it
# has used a second of CPU (a resumed run first cuts its CSV back to the checkpoint) and run 3 cycles.
work_left() {
  local name=$1 cycles rows
  WORK_LEFT=-1
  cpu_ticks "${JOBS[$name]}"
  (( TICKS >= CLOCK_TICKS )) || return 0
  rows=$(wc -l < "$DATA/$name.pb.cycles.csv" 2>/dev/null) || return 0
  cycles=$(( rows > 0 ? rows - 1 : 0 ))     # one row per cycle after the header
  if [[ -z "${WINDOW_TICKS[$name]:-}" ]]; then WINDOW_TICKS[$name]=$TICKS WINDOW_CYCLES[$name]=$cycles; fi
  local used=$((TICKS - WINDOW_TICKS[$name])) run=$((cycles - WINDOW_CYCLES[$name]))
  if (( used >= 60 * CLOCK_TICKS && run > 0 )); then
    TICKS_PER_KCYCLE[$name]=$((1000 * used / run)) WINDOW_TICKS[$name]=$TICKS WINDOW_CYCLES[$name]=$cycles
  fi
  local rate=${TICKS_PER_KCYCLE[$name]:-}
  if [[ -z "$rate" ]]; then
    (( run >= 3 )) || return 0
    rate=$((1000 * used / run))
  fi
  WORK_LEFT=$(( (PLANNED_CYCLES > cycles ? PLANNED_CYCLES - cycles : 0) * rate / 1000 ))
}

balance() {
  local name
  if (( ${#JOBS[@]} <= CORES )); then
    for name in "${!WAITING[@]}"; do kill -CONT "${JOBS[$name]}" 2>/dev/null || true; unset "WAITING[$name]"; done
    return
  fi
  # Each run's claim on a core: its work left, plus the hysteresis if it holds one already.
  local -A LEFT=() CLAIM=()
  local known=1
  for name in "${!JOBS[@]}"; do
    work_left "$name"   # for every run, so that each starts its measurement at the first poll
    (( WORK_LEFT >= 0 )) || known=0
    LEFT[$name]=$WORK_LEFT
    CLAIM[$name]=$(( WORK_LEFT + (${WAITING[$name]:-0} ? 0 : HYSTERESIS_TICKS) ))
  done
  (( known )) || return 0   # not every run's cost is known yet: they go on as they are
  # The CORES largest claims compute (ties by name, so the choice is reproducible).
  local -A CHOSEN=()
  local k best
  for (( k = 0; k < CORES; ++k )); do
    best=
    for name in "${!CLAIM[@]}"; do
      [[ -z "${CHOSEN[$name]:-}" ]] || continue
      if [[ -z "$best" ]]; then best=$name
      elif (( CLAIM[$name] > CLAIM[$best] )); then best=$name
      elif (( CLAIM[$name] == CLAIM[$best] )) && [[ "$name" < "$best" ]]; then best=$name
      fi
    done
    CHOSEN[$best]=1
  done
  local changes=()
  for name in "${!JOBS[@]}"; do
    if [[ -n "${CHOSEN[$name]:-}" && -n "${WAITING[$name]:-}" ]]; then
      kill -CONT "${JOBS[$name]}" 2>/dev/null || true; unset "WAITING[$name]"
      changes+=("$name computes ($((LEFT[$name] / CLOCK_TICKS)) CPU-s left)")
    elif [[ -z "${CHOSEN[$name]:-}" && -z "${WAITING[$name]:-}" ]]; then
      kill -STOP "${JOBS[$name]}" 2>/dev/null || true; WAITING[$name]=1
      changes+=("$name waits ($((LEFT[$name] / CLOCK_TICKS)) CPU-s left)")
    fi
  done
  if (( ${#changes[@]} > 0 )); then
    local line
    printf -v line '%s, ' "${changes[@]}"
    log "cores: ${line%, }"
  fi
}

wait_for_slot() {  # $1 = how many jobs may stay running
  while (( ${#JOBS[@]} > $1 )); do
    local name
    for name in "${!JOBS[@]}"; do
      local pid=${JOBS[$name]}
      if ! kill -0 "$pid" 2>/dev/null; then
        if wait "$pid"; then
          touch "$DATA/$name.done"
          log "$name generated: $(tail -n 1 "$DATA/$name.log" | sed -E 's/^\[[^]]*\] \[[^]]*\] //')"
        else
          die "$name failed (exit $?); see $DATA/$name.log"
        fi
        unset "JOBS[$name]" "WAITING[$name]" "WINDOW_TICKS[$name]" "WINDOW_CYCLES[$name]" "TICKS_PER_KCYCLE[$name]"
      fi
    done
    if (( SECONDS - LAST_BALANCE >= BALANCE_EVERY || ${#JOBS[@]} <= CORES )); then balance; LAST_BALANCE=$SECONDS; fi
    (( ${#JOBS[@]} > $1 )) || break
    sleep 1
    if (( SECONDS - LAST_PROGRESS >= 30 )); then progress; LAST_PROGRESS=$SECONDS; fi
  done
}

IFS=, read -r -a SHAKEN <<< "$AMPLITUDES"
generate() {
  local preset args
  SEQ_ARGS=(--n "$N" --lx "$LX" --ly "$LY" --seed "$SEED" --run-id "$TAG-sequential")
  if claim sequential "${SEQ_ARGS[*]}"; then
    log "sequential deposit ..."
    rm -f "$DATA/sequential.pb"
    nice -n "$NICE" "$GEN" sequential "${SEQ_ARGS[@]}" --overwrite -o "$DATA/sequential.pb" > "$DATA/sequential.log" 2>&1 ||
      die "sequential deposit failed; see $DATA/sequential.log"
    touch "$DATA/sequential.done"
    log "sequential deposit done: $(tail -n 1 "$DATA/sequential.log" | sed -E 's/^\[[^]]*\] \[[^]]*\] //')"
  else
    log "sequential deposit: already done"
  fi

  for preset in "${SHAKEN[@]}"; do
    args=(--preset "$preset" --n "$N" --lx "$LX" --ly "$LY" --seed "$SEED" --equilibrate "$EQUILIBRATE"
          --cycles $((CONFIGS * SAMPLE_EVERY)) --sample-every "$SAMPLE_EVERY" --run-id "$TAG-$preset")
    if ! claim "$preset" "${args[*]}"; then
      log "$preset: already done"
      continue
    fi
    wait_for_slot $((PARALLEL - 1))
    log "$preset: shaking$( [[ -f "$DATA/$preset.ckpt" ]] && echo ', resuming from its checkpoint') ($DATA/$preset.log)"
    # Continue from the checkpoint if there is one; otherwise replace what a run killed before its
    # first checkpoint left (the run is not .done, so nothing of it is kept).
    continuation=--overwrite
    [[ -f "$DATA/$preset.ckpt" ]] && continuation=--resume
    nice -n "$NICE" "$GEN" shake "${args[@]}" -o "$DATA/$preset.pb" --checkpoint "$DATA/$preset.ckpt" --checkpoint-every 50 "$continuation" \
      --progress 30 >> "$DATA/$preset.log" 2>&1 &
    JOBS[$preset]=$!
    CHILDREN+=("$!")
  done
  wait_for_slot 0
}
(( PARTIAL )) || generate

# --- pipeline: store, workers, one feed per run ---------------------------------------------------
# What is fed is decided by what the store holds: a run's configurations are stored in sequence
# order, so the store holding S of them means frames 0..S-1 are in and frames S.. are fed, as the
# stream <tag>-<name>-<S>-<K>. Nothing is stored twice, and an interrupted feed resumes where the
# store stopped.
stored() {  # $1 = run id: how many of its configurations the store holds, with their results
  [[ -f "$DB" ]] || { echo 0; return; }
  /usr/bin/python3 - "$DB" "$1" <<'PY'
import sqlite3, sys
db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
try:
    count, top = db.execute(
        "SELECT COUNT(DISTINCT c.sequence), MAX(c.sequence) FROM configurations c "
        "JOIN configuration_results r ON r.config_id = c.config_id WHERE c.run_id = ?", (sys.argv[2],)).fetchone()
except sqlite3.OperationalError:   # no schema yet
    count, top = 0, None
if count and top + 1 != count:
    sys.exit(f"paper-runs: run {sys.argv[2]} has {count} stored configurations but sequence numbers up to {top}")
print(count)
PY
}

# Copies the complete length-delimited frames of $1 from frame $3 on into $2 and prints how many
# complete frames $1 holds (arches-store frames). A file still being written may end in a partial
# frame, which is left out; generation is deterministic per cycle, so the frames there are those
# the finished run holds.
frames() {
  if [[ ! -f "$1" ]]; then : > "$2"; echo 0; return; fi
  "$STORE" frames -i "$1" --from "$3" -o "$2"
}

PENDING=() STREAM=() INPUT=()
for name in sequential "${SHAKEN[@]}"; do
  if (( PARTIAL == 0 )) && [[ ! -f "$DATA/$name.done" ]]; then die "$name is not generated"; fi
  have=$(stored "$TAG-$name") || die "cannot read $DB"
  total=$(frames "$DATA/$name.pb" "$DATA/$name.feed.pb" "$have") || die "cannot read the frames of $DATA/$name.pb"
  if (( total == 0 )); then log "$name: no configuration written yet"; continue; fi
  if (( have > total )); then die "the store holds $have configurations of $TAG-$name but $DATA/$name.pb only $total"; fi
  if (( have == total )); then log "$name: already in the store ($have configurations)"; continue; fi
  PENDING+=("$name") STREAM+=("$TAG-$name-$have-$total") INPUT+=("$DATA/$name.feed.pb")
done

if (( ${#PENDING[@]} > 0 )); then
  RUNTIME=$(mktemp -d /tmp/arches-paper-runs.XXXXXX)
  ENDPOINT=ipc://$RUNTIME
  mkdir -p "$(dirname "$DB")"
  "$STORE" serve --db "$DB" --results "$ENDPOINT/results" --control "$ENDPOINT/control" > "$DATA/store.log" 2>&1 &
  STORE_PID=$!
  CHILDREN+=("$STORE_PID")
  for w in $(seq 1 "$WORKERS"); do
    "$ANA" worker --input "$ENDPOINT/work" --results "$ENDPOINT/results" --name "paper-runs-$w" > "$DATA/worker-$w.log" 2>&1 &
    CHILDREN+=("$!")
  done
  for i in "${!PENDING[@]}"; do
    name=${PENDING[$i]}
    log "$name: feeding $(basename "${INPUT[$i]}") to $WORKERS workers and the store as ${STREAM[$i]}"
    if ! "$STORE" feed -i "${INPUT[$i]}" --bind "$ENDPOINT/work" --control "$ENDPOINT/control" \
        --stream-id "${STREAM[$i]}" --timeout 300 2>> "$DATA/feed.log" | sed "s/^/[paper-runs]   /"; then
      die "feeding $name failed; see $DATA/feed.log and $DATA/store.log"
    fi
    [[ "$(stored "$TAG-$name")" == "${STREAM[$i]##*-}" ]] || die "the store does not hold all of ${STREAM[$i]}; see $DATA/store.log"
  done
  kill -TERM "$STORE_PID"
  wait "$STORE_PID" || die "the store did not shut down cleanly; see $DATA/store.log"
fi

"$STORE" summary --db "$DB"

if [[ -n "$FIGURES" ]]; then
  series=()
  for name in "${SHAKEN[@]}"; do series+=(--cycle-series "$TAG-$name=$DATA/$name.pb.cycles.csv"); done
  /usr/bin/python3 "$ROOT/figures/plot_paper.py" --db "$DB" --out "$FIGURES" "${series[@]}"
fi
log "done: $DB"
