// Schema migrations. Only ever append a migration; never edit one that has shipped.
#include "arches/store/Schema.h"

namespace arches::store {

const std::vector<Migration>& migrations() {
  static const std::vector<Migration> list = {
      {1, "runs, configurations, analyses, results, spheres and bridges", R"SQL(
CREATE TABLE runs (
  run_id            TEXT PRIMARY KEY,
  generation_kind   TEXT NOT NULL,         -- 'sequential', 'shaken' or 'unspecified'
  seed              INTEGER,
  amplitude         REAL,
  generator_version TEXT,
  parameters        TEXT NOT NULL,         -- JSON object: GenerationInfo.parameters
  box_lx            REAL NOT NULL,
  box_ly            REAL NOT NULL,
  periodic_x        INTEGER NOT NULL,
  periodic_y        INTEGER NOT NULL,
  diameter          REAL NOT NULL,
  n_mobile          INTEGER NOT NULL,
  n_base            INTEGER NOT NULL,
  first_stored_at   TEXT NOT NULL
);
CREATE TABLE configurations (
  config_id  INTEGER PRIMARY KEY,
  run_id     TEXT NOT NULL REFERENCES runs(run_id),
  sequence   INTEGER NOT NULL,
  cycle      INTEGER NOT NULL,
  n_mobile   INTEGER NOT NULL,
  n_base     INTEGER NOT NULL,
  n_contacts INTEGER NOT NULL,
  raw        BLOB NOT NULL,                -- serialized arches.v1.Configuration, as produced
  stored_at  TEXT NOT NULL,
  UNIQUE (run_id, sequence)
);
CREATE TABLE analyses (
  analysis_id      INTEGER PRIMARY KEY,
  stream_id        TEXT NOT NULL UNIQUE,   -- the producer session that asked for it
  kind             TEXT NOT NULL,          -- 'run' or 'replay'
  analyzer_version TEXT,
  request          TEXT NOT NULL,          -- JSON arches.v1.AnalysisRequest
  producer         TEXT,
  description      TEXT,
  created_at       TEXT NOT NULL,
  expected_items   INTEGER,                -- announced by the producer's StreamEnd
  completed_at     TEXT                    -- set once every expected item is stored
);
CREATE TABLE configuration_results (
  analysis_id     INTEGER NOT NULL REFERENCES analyses(analysis_id),
  config_id       INTEGER NOT NULL REFERENCES configurations(config_id),
  stream_item     INTEGER NOT NULL,
  n_mobile        INTEGER NOT NULL,
  n_stabilised    INTEGER,                 -- spheres on three supports; p(alpha), <Z> use these
  n_unstabilised  INTEGER,
  n_bridges       INTEGER,
  phi_bulk        REAL,
  slab_z_min      REAL,
  slab_z_max      REAL,
  base_top_z      REAL,
  free_surface_z  REAL,
  z_mean_eq1      REAL,                    -- <Z> = 2 sum (3 - alpha/2) p(alpha)
  z_mean_contacts REAL,                    -- 2 x distinct support contacts / stabilised spheres
  p_alpha0 REAL, p_alpha1 REAL, p_alpha2 REAL, p_alpha3 REAL,
  size_counts     TEXT,                    -- JSON array N(n); index 0 unused
  worker          TEXT,
  compute_seconds REAL,
  stored_at       TEXT NOT NULL,
  PRIMARY KEY (analysis_id, config_id),
  UNIQUE (analysis_id, stream_item)
) WITHOUT ROWID;
CREATE TABLE spheres (
  analysis_id  INTEGER NOT NULL,
  config_id    INTEGER NOT NULL,
  sphere_id    INTEGER NOT NULL,           -- mobile 0..N-1, base N..N+B-1
  x REAL NOT NULL, y REAL NOT NULL, z REAL NOT NULL,
  fixed        INTEGER NOT NULL,           -- 1 for base spheres
  support0     INTEGER,                    -- sphere id, -1 floor, -2 unstable; NULL for base
  support1     INTEGER,
  support2     INTEGER,
  alpha        INTEGER,                    -- 0..3; NULL if unstabilised, base, or not computed
  bridge       INTEGER,                    -- bridge label in this configuration
  tetra_volume REAL,                       -- NULL without three sphere supports
  PRIMARY KEY (analysis_id, config_id, sphere_id),
  FOREIGN KEY (analysis_id, config_id) REFERENCES configuration_results(analysis_id, config_id)
) WITHOUT ROWID;
CREATE TABLE bridges (
  analysis_id  INTEGER NOT NULL,
  config_id    INTEGER NOT NULL,
  label        INTEGER NOT NULL,           -- 0-based, largest bridge first
  size         INTEGER NOT NULL,
  base_count   INTEGER NOT NULL,           -- base particles, the floor counting as one
  mutual_pairs INTEGER,                    -- mutually stable bonds inside the bridge
  unstabilised INTEGER NOT NULL,           -- a lone sphere without supports
  members      TEXT NOT NULL,              -- JSON array of mobile sphere ids
  base         TEXT NOT NULL,              -- JSON array of base particle ids (-1 = floor)
  com_x REAL, com_y REAL, com_z REAL,
  axis_x REAL, axis_y REAL, axis_z REAL,
  theta        REAL,                       -- radians from the vertical
  inertia      REAL,                       -- M, units sigma^2
  sharpness    REAL,
  string_like  INTEGER NOT NULL,
  wraps        INTEGER NOT NULL,
  axis_defined INTEGER NOT NULL,
  PRIMARY KEY (analysis_id, config_id, label),
  FOREIGN KEY (analysis_id, config_id) REFERENCES configuration_results(analysis_id, config_id)
) WITHOUT ROWID;
)SQL"},
      {2, "views for plain-SQL questions and secondary indexes", R"SQL(
CREATE INDEX configurations_by_cycle ON configurations(run_id, cycle);
CREATE INDEX results_by_config ON configuration_results(config_id);
CREATE VIEW configuration_stats AS
  SELECT c.run_id, c.sequence, c.cycle, c.config_id, r.analysis_id, a.kind AS analysis_kind,
         r.phi_bulk, r.z_mean_eq1, r.z_mean_contacts,
         r.p_alpha0, r.p_alpha1, r.p_alpha2, r.p_alpha3,
         r.n_stabilised, r.n_unstabilised, r.n_bridges, r.n_mobile, r.size_counts
  FROM configurations c
  JOIN configuration_results r ON r.config_id = c.config_id
  JOIN analyses a ON a.analysis_id = r.analysis_id;
CREATE VIEW run_summary AS
  SELECT c.run_id, r.analysis_id, COUNT(*) AS configurations,
         AVG(r.phi_bulk) AS mean_phi_bulk, AVG(r.z_mean_eq1) AS mean_z_eq1,
         AVG(r.z_mean_contacts) AS mean_z_contacts, SUM(r.n_bridges) AS bridges,
         SUM(r.n_unstabilised) AS unstabilised
  FROM configurations c JOIN configuration_results r ON r.config_id = c.config_id
  GROUP BY c.run_id, r.analysis_id;
)SQL"},
      // Rows written before this migration get the sum forms from their own columns: with the
      // same axis and members, sum = n M and sharpness_sum = sharpness / sqrt(n) exactly (to
      // rounding), so every row answers both forms. NULL stays NULL (no axis, or n = 1 for the
      // sharpness). sqrt() is one of SQLite's math functions, built into Debian's library.
      {3, "sum forms of the moment of inertia and of the sharpness", R"SQL(
ALTER TABLE bridges ADD COLUMN inertia_sum REAL;    -- sum |r_i x u|^2, units sigma^2 (inertia = M = sum / n)
ALTER TABLE bridges ADD COLUMN sharpness_sum REAL;  -- max |(r_i - r_j).u| / sqrt(inertia_sum)
UPDATE bridges SET inertia_sum = size * inertia, sharpness_sum = sharpness / sqrt(size)
WHERE inertia IS NOT NULL OR sharpness IS NOT NULL;
)SQL"},
      // Bridges followed through a run (arches-store track; serve --track at completion). One
      // tracking per (analysis, run, rule); its rows are written in one transaction, so a
      // tracking is there whole or not at all, and the keys make a second write impossible.
      {4, "bridge tracks and events through time", R"SQL(
CREATE TABLE trackings (
  tracking_id    INTEGER PRIMARY KEY,
  analysis_id    INTEGER NOT NULL REFERENCES analyses(analysis_id),
  run_id         TEXT NOT NULL REFERENCES runs(run_id),
  min_size       INTEGER NOT NULL,         -- bridges of fewer spheres are not tracked
  threshold      REAL NOT NULL,            -- Jaccard overlap needed to continue a track
  frames         INTEGER NOT NULL,
  first_cycle    INTEGER,
  last_cycle     INTEGER,
  tracks         INTEGER NOT NULL,
  events         INTEGER NOT NULL,
  created_at     TEXT NOT NULL,
  UNIQUE (analysis_id, run_id, min_size, threshold)
);
CREATE TABLE bridge_tracks (
  tracking_id  INTEGER NOT NULL REFERENCES trackings(tracking_id),
  track_id     INTEGER NOT NULL,
  born_by      TEXT NOT NULL,              -- start (in the first frame), birth, split, merge
  ended_by     TEXT NOT NULL,              -- end (in the last frame), death, merge
  born_cycle   INTEGER NOT NULL,           -- first frame with it
  last_cycle   INTEGER NOT NULL,           -- last frame with it
  ended_cycle  INTEGER,                    -- first frame without it (NULL: still there at the end)
  frames       INTEGER NOT NULL,
  first_size   INTEGER NOT NULL,
  last_size    INTEGER NOT NULL,
  max_size     INTEGER NOT NULL,
  PRIMARY KEY (tracking_id, track_id)
) WITHOUT ROWID;
CREATE TABLE bridge_track_frames (
  tracking_id  INTEGER NOT NULL REFERENCES trackings(tracking_id),
  config_id    INTEGER NOT NULL REFERENCES configurations(config_id),
  label        INTEGER NOT NULL,           -- bridges.label in the tracked analysis
  track_id     INTEGER NOT NULL,
  PRIMARY KEY (tracking_id, config_id, label)
) WITHOUT ROWID;
CREATE INDEX bridge_track_frames_by_track ON bridge_track_frames(tracking_id, track_id, config_id);
CREATE TABLE bridge_events (
  tracking_id    INTEGER NOT NULL REFERENCES trackings(tracking_id),
  config_id      INTEGER NOT NULL REFERENCES configurations(config_id),  -- frame where it is first seen
  cycle          INTEGER NOT NULL,
  kind           TEXT NOT NULL,            -- birth death survive grow shrink exchange merge split
  track_id       INTEGER NOT NULL,
  other_track_id INTEGER,                  -- merge: the track joined; split: the parent
  size_before    INTEGER NOT NULL,
  size_after     INTEGER NOT NULL,
  jaccard        REAL,
  PRIMARY KEY (tracking_id, config_id, track_id)
) WITHOUT ROWID;
CREATE VIEW tracked_bridges AS
  SELECT f.tracking_id, k.analysis_id, k.run_id, c.sequence, c.cycle, f.track_id, f.label,
         c.cycle - t.born_cycle AS age, t.born_by, t.ended_by, t.born_cycle, t.ended_cycle,
         b.size, b.theta, b.inertia, b.com_x, b.com_y, b.com_z, b.base_count,
         b.wraps, b.axis_defined
  FROM bridge_track_frames f
  JOIN trackings k ON k.tracking_id = f.tracking_id
  JOIN bridge_tracks t ON t.tracking_id = f.tracking_id AND t.track_id = f.track_id
  JOIN configurations c ON c.config_id = f.config_id
  JOIN bridges b ON b.analysis_id = k.analysis_id AND b.config_id = f.config_id AND b.label = f.label;
)SQL"},
      // The local bond order of each configuration (docs/crystallinity.md), so that crystallised
      // configurations can be set aside in SQL. Rows stored before stay NULL: the descriptor needs
      // a neighbour search over the positions, which only an analysis (a replay) does. The view
      // gains the columns a filter needs, and the crystal's orientation as the two shares the
      // documentation calls flat and axis (NULL without crystal bonds or horizontal ones).
      {5, "crystallinity of each configuration", R"SQL(
ALTER TABLE configuration_results ADD COLUMN n_crystalline INTEGER;         -- mobile spheres with >= min bonds solid-like bonds
ALTER TABLE configuration_results ADD COLUMN crystalline_fraction REAL;     -- n_crystalline / n_mobile
ALTER TABLE configuration_results ADD COLUMN largest_crystal INTEGER;       -- spheres in the largest crystalline cluster
ALTER TABLE configuration_results ADD COLUMN largest_crystal_z_min REAL;    -- its lowest and highest centre (NULL: no crystal)
ALTER TABLE configuration_results ADD COLUMN largest_crystal_z_max REAL;
ALTER TABLE configuration_results ADD COLUMN q6_global REAL;                -- Q6 over every mobile-centred bond (FCC 0.575)
ALTER TABLE configuration_results ADD COLUMN q6_mean REAL;                  -- mean q6 of mobile spheres with a neighbour
ALTER TABLE configuration_results ADD COLUMN q6_neighbours_mean REAL;       -- neighbours within the cut-off per mobile sphere
ALTER TABLE configuration_results ADD COLUMN crystal_bonds INTEGER;         -- neighbour pairs of two crystalline spheres
ALTER TABLE configuration_results ADD COLUMN crystal_bonds_horizontal INTEGER;  -- of those, |cos theta| < 0.15
ALTER TABLE configuration_results ADD COLUMN crystal_bonds_aligned INTEGER;     -- of those, within 10 degrees of x or y
DROP VIEW configuration_stats;
CREATE VIEW configuration_stats AS
  SELECT c.run_id, c.sequence, c.cycle, c.config_id, r.analysis_id, a.kind AS analysis_kind,
         r.phi_bulk, r.z_mean_eq1, r.z_mean_contacts,
         r.p_alpha0, r.p_alpha1, r.p_alpha2, r.p_alpha3,
         r.n_stabilised, r.n_unstabilised, r.n_bridges, r.n_mobile, r.size_counts,
         r.crystalline_fraction, r.n_crystalline, r.largest_crystal, r.q6_global,
         1.0 * r.crystal_bonds_horizontal / NULLIF(r.crystal_bonds, 0) AS crystal_flat,
         1.0 * r.crystal_bonds_aligned / NULLIF(r.crystal_bonds_horizontal, 0) AS crystal_axis
  FROM configurations c
  JOIN configuration_results r ON r.config_id = c.config_id
  JOIN analyses a ON a.analysis_id = r.analysis_id;
)SQL"},
      // Polydisperse packings (issue 19): each sphere's own diameter beside its position, and the
      // range of sizes of each configuration, so that SQL can tell a packing of one size from a
      // mixture and select spheres by size without decoding `raw`. runs.diameter stays the length
      // unit σ (the message's `diameter`). Every configuration stored before had one size: the
      // analyzer refused others, and the store keeps only analysed configurations. So the old rows
      // are filled with their run's diameter (a rewrite of the spheres table, once).
      {6, "per-sphere diameters and each configuration's range of sizes", R"SQL(
ALTER TABLE configurations ADD COLUMN diameter_min REAL;  -- smallest sphere diameter, mobile and base
ALTER TABLE configurations ADD COLUMN diameter_max REAL;  -- largest; equal to diameter_min for one size
ALTER TABLE spheres ADD COLUMN diameter REAL;             -- the sphere's own diameter
UPDATE configurations SET
  diameter_min = (SELECT diameter FROM runs WHERE runs.run_id = configurations.run_id),
  diameter_max = (SELECT diameter FROM runs WHERE runs.run_id = configurations.run_id);
UPDATE spheres SET diameter = (SELECT c.diameter_min FROM configurations c WHERE c.config_id = spheres.config_id);
DROP VIEW configuration_stats;
CREATE VIEW configuration_stats AS
  SELECT c.run_id, c.sequence, c.cycle, c.config_id, r.analysis_id, a.kind AS analysis_kind,
         r.phi_bulk, r.z_mean_eq1, r.z_mean_contacts,
         r.p_alpha0, r.p_alpha1, r.p_alpha2, r.p_alpha3,
         r.n_stabilised, r.n_unstabilised, r.n_bridges, r.n_mobile, r.size_counts,
         r.crystalline_fraction, r.n_crystalline, r.largest_crystal, r.q6_global,
         1.0 * r.crystal_bonds_horizontal / NULLIF(r.crystal_bonds, 0) AS crystal_flat,
         1.0 * r.crystal_bonds_aligned / NULLIF(r.crystal_bonds_horizontal, 0) AS crystal_axis,
         c.diameter_min, c.diameter_max
  FROM configurations c
  JOIN configuration_results r ON r.config_id = c.config_id
  JOIN analyses a ON a.analysis_id = r.analysis_id;
)SQL"},
  };
  return list;
}

int latestSchemaVersion() { return migrations().back().version; }

int currentSchemaVersion(Database& db) {
  db.exec(
      "CREATE TABLE IF NOT EXISTS schema_migrations (version INTEGER PRIMARY KEY, "
      "description TEXT NOT NULL, applied_at TEXT NOT NULL)");
  Statement max = db.prepare("SELECT COALESCE(MAX(version), 0) FROM schema_migrations");
  max.step();
  return static_cast<int>(max.columnInt(0));
}

int migrate(Database& db) {
  int version = currentSchemaVersion(db);
  if (version > latestSchemaVersion())
    throw StoreError("database '" + db.path() + "' has schema version " + std::to_string(version) +
                     ", newer than this store's " + std::to_string(latestSchemaVersion()));
  for (const Migration& m : migrations()) {
    if (m.version <= version) continue;
    Transaction tx(db);
    db.exec(m.sql);
    Statement record = db.prepare(
        "INSERT INTO schema_migrations(version, description, applied_at) "
        "VALUES (?1, ?2, strftime('%Y-%m-%dT%H:%M:%fZ','now'))");
    record.bind(1, static_cast<std::int64_t>(m.version)).bind(2, m.description).run();
    tx.commit();
    version = m.version;
  }
  return version;
}

}  // namespace arches::store
