#!/usr/bin/env bash
# Runs the containerised pipeline for real and checks it: builds the image, `compose up` with
# two analyzer replicas, every container's exit code, and what the database holds.
# Needs root (it starts a private Docker engine unless DOCKER_HOST already answers).
set -euo pipefail
cd "$(dirname "$0")/.."

project=arches-ci
files=(-f docker/compose.yaml -f docker/compose.ci.yaml)
export ARCHES_N=${ARCHES_N:-600} ARCHES_CYCLES=${ARCHES_CYCLES:-4} ARCHES_SAMPLE_EVERY=${ARCHES_SAMPLE_EVERY:-1}
expected=$((ARCHES_CYCLES / ARCHES_SAMPLE_EVERY))

started_engine=0
if ! docker info >/dev/null 2>&1; then
  eval "$(docker/engine.sh start)"
  started_engine=1
fi
compose() { docker-compose --compatibility -p "$project" "${files[@]}" "$@"; }
cleanup() {
  compose down -v --remove-orphans >/dev/null 2>&1 || true
  if ((started_engine)); then docker/engine.sh stop; fi
}
trap cleanup EXIT

docker/base-image.sh
echo "[docker] building the image"
compose build --quiet keys
compose down -v --remove-orphans >/dev/null 2>&1 || true
echo "[docker] compose up: keys, store, generator (N=$ARCHES_N, $ARCHES_CYCLES cycles), 2 analyzer replicas"
compose up -d
mapfile -t ids < <(compose ps -q)
((${#ids[@]} == 5)) || { echo "[docker] expected 5 containers, found ${#ids[@]}" >&2; compose ps >&2; exit 1; }

failed=0
for id in "${ids[@]}"; do
  name=$(docker inspect -f '{{.Name}}' "$id")
  code=$(timeout 900 docker wait "$id") || { echo "[docker] $name did not finish in time" >&2; failed=1; continue; }
  echo "[docker] $name exited with $code"
  [[ $code == 0 ]] || failed=1
done
if ((failed)); then compose logs --no-color --tail 40 >&2; exit 1; fi

# Every socket was CURVE-authenticated: the store admitted the generator and both analyzers.
store_log=$(compose logs --no-color store)
grep -q "CURVE (3 client keys)" <<<"$store_log" || { echo "[docker] the store did not run with CURVE" >&2; exit 1; }
admitted=$(grep -c "admitted client" <<<"$store_log" || true)
((admitted >= 3)) || { echo "[docker] expected >= 3 admitted CURVE clients at the store, found $admitted" >&2; exit 1; }
echo "[docker] CURVE: the store admitted $admitted client connections"

# What the store wrote, read from the volume by one throw-away container of the same image.
stats=$(compose run --rm --no-deps -T store sqlite3 -batch -noheader -separator ' ' /data/arches.db \
  "SELECT (SELECT integrity_check FROM pragma_integrity_check),
          (SELECT COUNT(*) FROM configurations), (SELECT COUNT(*) FROM configuration_results),
          (SELECT COUNT(*) FROM analyses WHERE completed_at IS NOT NULL), (SELECT COUNT(*) FROM bridges),
          (SELECT COUNT(DISTINCT worker) FROM configuration_results);")
read -r integrity configs results complete bridges workers <<<"$stats"
echo "[docker] database: integrity=$integrity configurations=$configs results=$results complete_analyses=$complete bridges=$bridges workers=$workers"
[[ $integrity == ok ]] || { echo "[docker] integrity check failed" >&2; exit 1; }
((configs >= expected)) || { echo "[docker] expected at least $expected configurations, found $configs" >&2; exit 1; }
((results == configs)) || { echo "[docker] $configs configurations but $results analysis results" >&2; exit 1; }
((complete == 1)) || { echo "[docker] the run's analysis is not marked complete" >&2; exit 1; }
((bridges > 0)) || { echo "[docker] no bridge rows" >&2; exit 1; }
echo "[docker] containerised pipeline OK"
