#!/usr/bin/env bash
# import-roundtrip.sh: arches packings exported as LAMMPS dumps and imported without their supports,
# compared with the originals in SQL (docs/importing.md, "Measured: the round trip").
#
#   scripts/import-roundtrip.sh [BUILD_DIR] [WORK_DIR]      (defaults: build, a new temporary directory)
#
# Makes three sequential deposits (seeds 3, 5, 6) and 20 cycles of each preset (a configuration every
# 5), stores them through the pipeline, exports every configuration with `arches-store export
# --format lammps`, imports each run's dumps with `arches-import --base-type 2`, stores the imports,
# and prints per configuration: the share of equal support triples, the mutual pairs, the bridges
# and ⟨Z⟩, original / imported.
set -euo pipefail
build=${1:-build}
work=${2:-$(mktemp -d)}
mkdir -p "$work"
gen=$build/generator/arches-generator ana=$build/analyzer/arches-analyzer
store=$build/store/arches-store imp=$build/importer/arches-import
for exe in "$gen" "$ana" "$store" "$imp"; do [[ -x $exe ]] || { echo "import-roundtrip.sh: $exe is missing (build first)" >&2; exit 2; }; done
command -v sqlite3 >/dev/null || { echo "import-roundtrip.sh: sqlite3 is needed" >&2; exit 2; }
db=$work/roundtrip.db
rm -f "$db"

for s in 3 5 6; do "$gen" sequential --seed "$s" --overwrite -o "$work/sequential-$s.pb" >/dev/null 2>&1; done
for p in phi0.560 phi0.580 phi0.595; do
  "$gen" shake --preset "$p" --cycles 20 --sample-every 5 --overwrite -o "$work/shake-$p.pb" >/dev/null 2>&1
done

# One stream of files through a worker into the store.
port=$((20000 + RANDOM % 20000))
feed() {
  "$store" serve --db "$db" --results "tcp://127.0.0.1:$((port + 1))" --control "tcp://127.0.0.1:$((port + 2))" \
    --exit-after-streams 1 >>"$work/store.log" 2>&1 &
  local serve=$!
  "$ana" worker --input "tcp://127.0.0.1:$port" --results "tcp://127.0.0.1:$((port + 1))" >>"$work/worker.log" 2>&1 &
  local worker=$!
  "$store" feed "$@" --bind "tcp://127.0.0.1:$port" --control "tcp://127.0.0.1:$((port + 2))" >/dev/null 2>>"$work/feed.log"
  wait "$serve"
  kill "$worker" 2>/dev/null || true
  wait "$worker" 2>/dev/null || true
}
inputs=()
for f in "$work"/sequential-*.pb "$work"/shake-*.pb; do inputs+=(-i "$f"); done
feed "${inputs[@]}"

# Every configuration exported, each run's frames imported as the run "import-<run>".
inputs=()
while IFS='|' read -r run; do
  dump=$work/$run.dump
  : >"$dump"
  while IFS='|' read -r sequence; do
    "$store" export --db "$db" --run "$run" --sequence "$sequence" --format lammps >>"$dump"
  done < <(sqlite3 "$db" "SELECT sequence FROM configurations WHERE run_id = '$run' ORDER BY sequence")
  "$imp" "$dump" --base-type 2 --run-id "import-$run" --overwrite -o "$work/$run.imported.pb" >"$work/$run.import.jsonl"
  inputs+=(-i "$work/$run.imported.pb")
done < <(sqlite3 "$db" "SELECT run_id FROM runs WHERE run_id NOT LIKE 'import-%' ORDER BY run_id")
feed "${inputs[@]}"

# Support triples compared as sets: min, max and sum determine a triple of distinct ids.
sqlite3 -header -column "$db" <<'SQL'
WITH pairs AS (
  SELECT o.config_id AS original, i.config_id AS imported, o.run_id, o.sequence, o.cycle
  FROM configurations o JOIN configurations i ON i.run_id = 'import-' || o.run_id AND i.sequence = o.sequence
),
triples AS (
  SELECT p.original, 100.0 * AVG(min(a.support0, a.support1, a.support2) = min(b.support0, b.support1, b.support2)
                              AND max(a.support0, a.support1, a.support2) = max(b.support0, b.support1, b.support2)
                              AND a.support0 + a.support1 + a.support2 = b.support0 + b.support1 + b.support2) AS equal
  FROM pairs p
  JOIN spheres a ON a.config_id = p.original AND a.fixed = 0
  JOIN spheres b ON b.config_id = p.imported AND b.sphere_id = a.sphere_id
  GROUP BY p.original
),
mutual AS (
  SELECT s.config_id, COUNT(*) AS pairs
  FROM spheres s JOIN spheres t ON t.config_id = s.config_id AND t.analysis_id = s.analysis_id
   AND t.sphere_id IN (s.support0, s.support1, s.support2) AND s.sphere_id IN (t.support0, t.support1, t.support2)
  WHERE s.fixed = 0 AND t.fixed = 0 AND s.sphere_id < t.sphere_id
  GROUP BY s.config_id
)
SELECT p.run_id AS run, p.cycle, printf('%.1f', t.equal) AS triples_equal_pct,
       COALESCE(mo.pairs, 0) || ' / ' || COALESCE(mi.pairs, 0) AS mutual_pairs,
       ro.n_bridges || ' / ' || ri.n_bridges AS bridges,
       printf('%.3f / %.3f', ro.z_mean_eq1, ri.z_mean_eq1) AS z_eq1
FROM pairs p
JOIN triples t ON t.original = p.original
JOIN configuration_results ro ON ro.config_id = p.original
JOIN configuration_results ri ON ri.config_id = p.imported
LEFT JOIN mutual mo ON mo.config_id = p.original
LEFT JOIN mutual mi ON mi.config_id = p.imported
ORDER BY p.run_id, p.sequence;
SQL
echo "work directory: $work"
