#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build, and run the main job — the whole
# pipeline (generator, two analyzer workers, SQLite store) as local processes on its short
# default run, ending with a summary of what was stored in data/arches.db.
# Arguments are passed to scripts/run-pipeline.sh (see its --help).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
exec scripts/run-pipeline.sh "$@"
