#!/usr/bin/env bash
# Calibration scan of the shaking cycle at the paper's size (N = 2200, 6σ × 6σ): one run per
# setting, two at a time, then the steady-state table (scripts/shaking-summary.py).
# Usage: scripts/calibrate-shaking.sh OUTDIR CYCLES SKIP "name:options" ["name:options" ...]
#   e.g. scripts/calibrate-shaking.sh /tmp/cal 80 30 "A0.05:--amplitude 0.05" "A0.05-d0.5:--amplitude 0.05 --delta 0.5"
# Environment: GENERATOR (default build/generator/arches-generator), JOBS (default 2), SEED (default 1).
set -euo pipefail
out=${1:?output directory}; cycles=${2:?cycles}; skip=${3:?cycles skipped}; shift 3
generator=${GENERATOR:-build/generator/arches-generator}
jobs=${JOBS:-2}; seed=${SEED:-1}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
for setting in "$@"; do
  name=${setting%%:*}; options=${setting#*:}
  # One line per run for xargs; each run logs to its own file.
  echo "$generator shake $options --cycles $cycles --sample-every 10 --seed $seed --overwrite --output $out/$name.pb --progress 60 > $out/$name.log 2>&1"
done | xargs -P "$jobs" -I{} sh -c '{}'
files=()
for setting in "$@"; do files+=("$out/${setting%%:*}.pb.cycles.csv"); done
python3 "$here/shaking-summary.py" --skip "$skip" "${files[@]}" | tee "$out/summary.md"
