#!/usr/bin/env bash
# compare_binaries.sh: CPU time and output identity of two (or more) arches-generator builds on the
# same steady-state cycles. Each preset is first run to cycle WARMUP (default 300) once, with a
# checkpoint; every binary then resumes that checkpoint for CYCLES more cycles, pinned to one core,
# ROUNDS times in alternation (the machine's speed drifts between minutes, so only interleaved
# runs compare). Prints user CPU seconds and an md5 of the CSV, the .pb and the final checkpoint:
# equal md5s mean bit-identical trajectories.
#
#   bench/generator/compare_binaries.sh [--presets phi0.560,phi0.595] [--cycles 10] [--rounds 2]
#       [--warmup 300] [--cpu 1] [--work DIR] OLD_BINARY NEW_BINARY [MORE...]
#
# Old binaries: `git worktree add /tmp/old <commit> && ARCHES_BUILD_DIR=/tmp/old/build /tmp/old/scripts/build.sh`.
set -euo pipefail
presets=phi0.560,phi0.595 cycles=10 rounds=2 warmup=300 cpu=1 work=${TMPDIR:-/tmp}/arches-compare
while [[ $# -gt 0 && $1 == --* ]]; do
  case $1 in
    --presets) presets=$2 ;; --cycles) cycles=$2 ;; --rounds) rounds=$2 ;;
    --warmup) warmup=$2 ;; --cpu) cpu=$2 ;; --work) work=$2 ;;
    *) echo "compare_binaries.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift 2
done
[[ $# -ge 2 ]] || { echo "compare_binaries.sh: give at least two generator binaries" >&2; exit 2; }
for b in "$@"; do [[ -x $b ]] || { echo "compare_binaries.sh: $b is not an executable" >&2; exit 2; }; done
command -v taskset >/dev/null || { echo "compare_binaries.sh: taskset (util-linux) is needed" >&2; exit 2; }
mkdir -p "$work"
IFS=, read -r -a preset_list <<<"$presets"
for p in "${preset_list[@]}"; do
  # The warm-up is made by the first binary; the checkpoint format is shared by all of them.
  if [[ ! -f $work/$p.ckpt ]]; then
    echo "warming up $p to cycle $warmup ..." >&2
    "$1" shake --preset "$p" --cycles "$warmup" -o "$work/$p.pb" --checkpoint "$work/$p.ckpt" \
      --checkpoint-every "$warmup" --progress 1000 >/dev/null 2>&1
  fi
done
for p in "${preset_list[@]}"; do
  for ((r = 1; r <= rounds; ++r)); do
    for b in "$@"; do
      run=$(mktemp -d "$work/run.XXXXXX")
      cp "$work/$p.ckpt" "$run/c.ckpt"; cp "$work/$p.pb" "$run/o.pb"; cp "$work/$p.pb.cycles.csv" "$run/o.pb.cycles.csv"
      # bash's own `time` (user CPU of the child), so nothing beyond bash and util-linux is needed.
      { TIMEFORMAT=%U; time taskset -c "$cpu" "$b" shake --preset "$p" --cycles $((warmup + cycles)) \
        -o "$run/o.pb" --checkpoint "$run/c.ckpt" --checkpoint-every 100000 --resume --progress 100000 >/dev/null 2>&1; } 2>"$run/user"
      printf '%-9s round %d  %-40s user %6.2f s  md5 %s\n' "$p" "$r" "$b" "$(cat "$run/user")" \
        "$(cat "$run/o.pb" "$run/o.pb.cycles.csv" "$run/c.ckpt" | md5sum | cut -c1-12)"
      rm -rf "$run"
    done
  done
done
