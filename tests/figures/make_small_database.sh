#!/usr/bin/env bash
# ctest fixture: a fresh store database from scripts/paper-runs.sh --preset small in $2.
set -euo pipefail
root=$1 data=$2
rm -rf "$data"
exec "$root/scripts/paper-runs.sh" --preset small --data-dir "$data" --parallel 2
