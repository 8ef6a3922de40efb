#!/usr/bin/env bash
# Runs shaking_variants settings two at a time at low priority and prints their Markdown rows
# (docs/shaking-variants.md). Usage:
#   bench/generator/shaking_variants.sh BUILD_DIR OUT_DIR "name:options" ...
# Each run's row goes to OUT_DIR/name.row, its per-cycle CSV to OUT_DIR/name.csv.
set -euo pipefail
build=$1 out=$2
shift 2
exe="$build/bench/generator/shaking_variants"
mkdir -p "$out"
for spec in "$@"; do printf '%s\0' "$spec"; done |
  xargs -0 -P 2 -I{} bash -c '
    spec="$1" exe="$2" out="$3"
    name=${spec%%:*} opts=${spec#*:}
    # shellcheck disable=SC2086  # options are split on purpose
    nice -n 19 "$exe" --name "$name" --csv "$out/$name.csv" $opts > "$out/$name.row" 2> "$out/$name.log" || echo "$name failed: $out/$name.log" >&2
  ' _ {} "$exe" "$out"
for spec in "$@"; do cat "$out/${spec%%:*}.row"; done
