// Schema migrations and the writer: rows land where the docs say, and storing twice is a no-op.
#include <cmath>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "StoreFixtures.h"
#include "arches/store/Schema.h"
#include "arches/store/SqliteWriter.h"

namespace arches::store {
namespace {

using testing::smallConfiguration;
using testing::smallResult;

std::int64_t count(Database& db, const std::string& sql) {
  Statement s = db.prepare(sql);
  EXPECT_TRUE(s.step());
  return s.columnInt(0);
}

TEST(Schema, MigratesOnceAndRecordsEveryVersion) {
  testing::TempDatabase tmp;
  Database db(tmp.path);
  EXPECT_EQ(migrate(db), latestSchemaVersion());
  EXPECT_EQ(migrate(db), latestSchemaVersion());
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM schema_migrations"), static_cast<std::int64_t>(migrations().size()));
  Statement mode = db.prepare("PRAGMA journal_mode");
  ASSERT_TRUE(mode.step());
  EXPECT_EQ(mode.columnText(0), "wal");
  EXPECT_EQ(count(db, "PRAGMA foreign_keys"), 1);
}

TEST(Schema, RefusesADatabaseFromANewerStore) {
  testing::TempDatabase tmp;
  Database db(tmp.path);
  migrate(db);
  db.exec("INSERT INTO schema_migrations VALUES (999, 'future', 'now')");
  EXPECT_THROW(migrate(db), StoreError);
}

// A database as the store of schema `version` left it, with one run, configuration, analysis,
// result and two bridge rows (one with geometry, one single sphere without).
void makeOldDatabase(const std::string& path, int version) {
  Database db(path);
  currentSchemaVersion(db);  // creates schema_migrations
  for (const Migration& m : migrations()) {
    if (m.version > version) break;
    db.exec(m.sql);
    Statement record = db.prepare("INSERT INTO schema_migrations VALUES (?1, ?2, 'then')");
    record.bind(1, static_cast<std::int64_t>(m.version)).bind(2, m.description).run();
  }
  db.exec(R"SQL(
INSERT INTO runs VALUES ('old-run', 'shaken', 1, 0.1, 'v', '{}', 4, 4, 1, 1, 1, 3, 1, 'then');
INSERT INTO configurations VALUES (1, 'old-run', 0, 0, 3, 1, 0, x'00', 'then');
INSERT INTO analyses(analysis_id, stream_id, kind, request, created_at) VALUES (1, 'old', 'run', '{}', 'then');
INSERT INTO configuration_results(analysis_id, config_id, stream_item, n_mobile, stored_at) VALUES (1, 1, 0, 3, 'then');
INSERT INTO bridges(analysis_id, config_id, label, size, base_count, mutual_pairs, unstabilised, members, base,
                    com_x, com_y, com_z, axis_x, axis_y, axis_z, theta, inertia, sharpness, string_like, wraps,
                    axis_defined)
  VALUES (1, 1, 0, 4, 6, 3, 0, '[0,1,2,3]', '[4,5,6,7,8,9]', 1, 1, 1, 0, 0, 1, 0, 1.25, 0.3, 1, 0, 1),
         (1, 1, 1, 1, 3, 0, 0, '[4]', '[5,6,7]', 2, 2, 2, NULL, NULL, NULL, NULL, NULL, NULL, 0, 0, 0);
)SQL");
}

TEST(Schema, AVersion2DatabaseGainsTheSumFormsAndKeepsItsRows) {
  testing::TempDatabase tmp;
  makeOldDatabase(tmp.path, 2);
  Database db(tmp.path);
  ASSERT_EQ(currentSchemaVersion(db), 2);
  EXPECT_EQ(migrate(db), latestSchemaVersion());
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM schema_migrations WHERE version = 3"), 1);
  // The old rows are still there, with the sum forms filled from their own columns.
  Statement old =
      db.prepare("SELECT size, inertia, sharpness, inertia_sum, sharpness_sum, members FROM bridges WHERE label = 0");
  ASSERT_TRUE(old.step());
  EXPECT_EQ(old.columnInt(0), 4);
  EXPECT_DOUBLE_EQ(old.columnDouble(1), 1.25);
  EXPECT_DOUBLE_EQ(old.columnDouble(2), 0.3);
  EXPECT_DOUBLE_EQ(old.columnDouble(3), 5.0);   // 4 × 1.25
  EXPECT_DOUBLE_EQ(old.columnDouble(4), 0.15);  // 0.3 / √4
  EXPECT_EQ(old.columnText(5), "[0,1,2,3]");
  Statement single = db.prepare("SELECT inertia_sum IS NULL, sharpness_sum IS NULL FROM bridges WHERE label = 1");
  ASSERT_TRUE(single.step());
  EXPECT_EQ(single.columnInt(0), 1) << "no axis: no M in either form";
  EXPECT_EQ(single.columnInt(1), 1);

  // The current writer stores both forms in the migrated file, beside the old rows.
  SqliteWriter writer(db);
  const auto config = smallConfiguration("run-a", 0);
  const auto result = smallResult("stream-a", 0, config);
  const StreamRecord stream = writer.ensureStream("stream-a", v1::STREAM_KIND_RUN, result.analysis().request());
  EXPECT_EQ(writer.store(stream.analysis_id, result, config), SqliteWriter::Outcome::Stored);
  Statement fresh = db.prepare(
      "SELECT inertia, inertia_sum, sharpness, sharpness_sum FROM bridges "
      "WHERE analysis_id = ?1 AND label = 0");
  fresh.bind(1, stream.analysis_id);
  ASSERT_TRUE(fresh.step());
  EXPECT_DOUBLE_EQ(fresh.columnDouble(0), 0.1);
  EXPECT_DOUBLE_EQ(fresh.columnDouble(1), 0.2);
  EXPECT_DOUBLE_EQ(fresh.columnDouble(2), 1.5);
  EXPECT_DOUBLE_EQ(fresh.columnDouble(3), 1.5 / std::sqrt(2.0));
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM bridges"), 4);
}

TEST(Schema, AVersion4DatabaseGainsTheCrystallinityColumnsAndKeepsItsRows) {
  testing::TempDatabase tmp;
  makeOldDatabase(tmp.path, 4);
  Database db(tmp.path);
  ASSERT_EQ(currentSchemaVersion(db), 4);
  EXPECT_EQ(migrate(db), latestSchemaVersion());
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM schema_migrations WHERE version = 5"), 1);
  // The old result is kept; its crystallinity is unknown (it needs a replay), in the table and the view.
  Statement old = db.prepare(
      "SELECT n_mobile, n_crystalline IS NULL, crystalline_fraction IS NULL, q6_global IS NULL, "
      "crystal_bonds IS NULL FROM configuration_results WHERE analysis_id = 1");
  ASSERT_TRUE(old.step());
  EXPECT_EQ(old.columnInt(0), 3);
  for (int c = 1; c <= 4; ++c) EXPECT_EQ(old.columnInt(c), 1) << "column " << c;
  Statement view = db.prepare(
      "SELECT run_id, crystalline_fraction IS NULL, crystal_flat IS NULL, crystal_axis IS NULL "
      "FROM configuration_stats WHERE analysis_id = 1");
  ASSERT_TRUE(view.step());
  EXPECT_EQ(view.columnText(0), "old-run");
  EXPECT_EQ(view.columnInt(1), 1);
  EXPECT_EQ(view.columnInt(2), 1);
  EXPECT_EQ(view.columnInt(3), 1);

  // The current writer fills them in the migrated file, beside the old row.
  SqliteWriter writer(db);
  const auto config = smallConfiguration("run-a", 0);
  const auto result = smallResult("stream-a", 0, config);
  const StreamRecord stream = writer.ensureStream("stream-a", v1::STREAM_KIND_RUN, result.analysis().request());
  EXPECT_EQ(writer.store(stream.analysis_id, result, config), SqliteWriter::Outcome::Stored);
  Statement fresh = db.prepare(
      "SELECT n_crystalline, crystalline_fraction, largest_crystal, largest_crystal_z_min, largest_crystal_z_max, "
      "q6_global, q6_mean, q6_neighbours_mean, crystal_bonds, crystal_bonds_horizontal, crystal_bonds_aligned "
      "FROM configuration_results WHERE analysis_id = ?1");
  fresh.bind(1, stream.analysis_id);
  ASSERT_TRUE(fresh.step());
  EXPECT_EQ(fresh.columnInt(0), 2);
  EXPECT_DOUBLE_EQ(fresh.columnDouble(1), 2.0 / 3.0);
  EXPECT_EQ(fresh.columnInt(2), 2);
  EXPECT_DOUBLE_EQ(fresh.columnDouble(3), 0.5);
  EXPECT_DOUBLE_EQ(fresh.columnDouble(4), 0.5);
  EXPECT_DOUBLE_EQ(fresh.columnDouble(5), 0.25);
  EXPECT_DOUBLE_EQ(fresh.columnDouble(6), 0.5);
  EXPECT_DOUBLE_EQ(fresh.columnDouble(7), 4.0 / 3.0);
  EXPECT_EQ(fresh.columnInt(8), 1);
  EXPECT_EQ(fresh.columnInt(9), 1);
  EXPECT_EQ(fresh.columnInt(10), 1);
  Statement shares =
      db.prepare("SELECT crystal_flat, crystal_axis, n_crystalline FROM configuration_stats WHERE analysis_id = ?1");
  shares.bind(1, stream.analysis_id);
  ASSERT_TRUE(shares.step());
  EXPECT_DOUBLE_EQ(shares.columnDouble(0), 1.0);
  EXPECT_DOUBLE_EQ(shares.columnDouble(1), 1.0);
  EXPECT_EQ(shares.columnInt(2), 2);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM configuration_results"), 2);
}

TEST(Schema, AVersion5DatabaseGainsTheDiametersOfItsOneSizeRows) {
  testing::TempDatabase tmp;
  makeOldDatabase(tmp.path, 5);
  {
    Database old(tmp.path);
    old.exec(
        "UPDATE runs SET diameter = 1.5; "
        "INSERT INTO spheres(analysis_id, config_id, sphere_id, x, y, z, fixed) VALUES (1, 1, 0, 1, 1, 0.75, 0)");
  }
  Database db(tmp.path);
  ASSERT_EQ(currentSchemaVersion(db), 5);
  EXPECT_EQ(migrate(db), latestSchemaVersion());
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM schema_migrations WHERE version = 6"), 1);
  // Stored before, so of one size: the run's diameter everywhere, in the tables and the view.
  Statement config = db.prepare("SELECT diameter_min, diameter_max FROM configurations WHERE config_id = 1");
  ASSERT_TRUE(config.step());
  EXPECT_EQ(config.columnDouble(0), 1.5);
  EXPECT_EQ(config.columnDouble(1), 1.5);
  Statement sphere = db.prepare("SELECT diameter, z FROM spheres WHERE config_id = 1 AND sphere_id = 0");
  ASSERT_TRUE(sphere.step());
  EXPECT_EQ(sphere.columnDouble(0), 1.5);
  EXPECT_EQ(sphere.columnDouble(1), 0.75);
  Statement view =
      db.prepare("SELECT diameter_min, diameter_max, run_id FROM configuration_stats WHERE analysis_id = 1");
  ASSERT_TRUE(view.step());
  EXPECT_EQ(view.columnDouble(0), 1.5);
  EXPECT_EQ(view.columnText(2), "old-run");
}

TEST(SqliteWriter, EverySphereRowHasItsOwnDiameterAndTheConfigurationItsRange) {
  testing::TempDatabase tmp;
  Database db(tmp.path);
  SqliteWriter writer(db);
  auto poly = smallConfiguration("poly", 0);
  for (double d : {1.0, 0.75, 1.25}) poly.add_diameters(d);
  poly.add_base_diameters(1.5);
  const auto plain = smallConfiguration("plain", 0);
  const std::int64_t analysis = writer.ensureStream("s", v1::STREAM_KIND_RUN, {}).analysis_id;
  EXPECT_EQ(writer.store(analysis, smallResult("s", 0, poly), poly), SqliteWriter::Outcome::Stored);
  EXPECT_EQ(writer.store(analysis, smallResult("s", 1, plain), plain), SqliteWriter::Outcome::Stored);
  Statement rows = db.prepare(
      "SELECT s.diameter FROM spheres s JOIN configurations c USING (config_id) WHERE c.run_id = ?1 "
      "ORDER BY s.sphere_id");
  for (const auto& [run, expected] :
       {std::pair<std::string, std::vector<double>>{"poly", {1.0, 0.75, 1.25, 1.5}}, {"plain", {1.0, 1.0, 1.0, 1.0}}}) {
    rows.bind(1, run);
    std::vector<double> got;
    while (rows.step()) got.push_back(rows.columnDouble(0));
    rows.reset();
    EXPECT_EQ(got, expected) << run;
  }
  Statement range =
      db.prepare("SELECT diameter_min, diameter_max FROM configuration_stats WHERE run_id = ?1 AND analysis_id = ?2");
  range.bind(1, std::string("poly")).bind(2, analysis);
  ASSERT_TRUE(range.step());
  EXPECT_EQ(range.columnDouble(0), 0.75);
  EXPECT_EQ(range.columnDouble(1), 1.5);
  range.reset();
  range.bind(1, std::string("plain")).bind(2, analysis);
  ASSERT_TRUE(range.step());
  EXPECT_EQ(range.columnDouble(0), 1.0);
  EXPECT_EQ(range.columnDouble(1), 1.0);
  // The stored bytes are the configuration's, lists included.
  Statement raw = db.prepare("SELECT raw FROM configurations WHERE run_id = 'poly'");
  ASSERT_TRUE(raw.step());
  v1::Configuration back;
  ASSERT_TRUE(back.ParseFromString(raw.columnBlob(0)));
  EXPECT_EQ(std::vector<double>(back.diameters().begin(), back.diameters().end()),
            (std::vector<double>{1.0, 0.75, 1.25}));
  EXPECT_EQ(back.base_diameters(0), 1.5);
}

TEST(SqliteWriter, RefusesAnIncompleteDiameterList) {
  testing::TempDatabase tmp;
  Database db(tmp.path);
  SqliteWriter writer(db);
  auto c = smallConfiguration("short", 0);
  c.add_diameters(1.0);
  const std::int64_t analysis = writer.ensureStream("s", v1::STREAM_KIND_RUN, {}).analysis_id;
  try {
    writer.store(analysis, smallResult("s", 0, c), c);
    ADD_FAILURE() << "a list of one diameter for three spheres was stored";
  } catch (const UnstorableItem& e) {
    EXPECT_NE(std::string(e.what()).find("diameters has 1 values for 3 spheres"), std::string::npos) << e.what();
  }
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM spheres"), 0);
}

TEST(SqliteWriter, CrystallinityIsNullWhereNotAskedForOrUndefined) {
  testing::TempDatabase tmp;
  Database db(tmp.path);
  SqliteWriter writer(db);
  const auto stream = writer.ensureStream("s", v1::STREAM_KIND_RUN, {});
  const auto nulls = [&](std::uint64_t sequence) {
    Statement s = db.prepare(
        "SELECT (n_crystalline IS NULL) + (crystalline_fraction IS NULL) + (largest_crystal IS NULL) + "
        "(largest_crystal_z_min IS NULL) + (largest_crystal_z_max IS NULL) + (q6_global IS NULL) + "
        "(q6_mean IS NULL) + (q6_neighbours_mean IS NULL) + (crystal_bonds IS NULL) + "
        "(crystal_bonds_horizontal IS NULL) + (crystal_bonds_aligned IS NULL) "
        "FROM configuration_results r JOIN configurations c ON c.config_id = r.config_id WHERE c.sequence = ?1");
    s.bind(1, static_cast<std::int64_t>(sequence));
    EXPECT_TRUE(s.step());
    return s.columnInt(0);
  };
  const auto config = [](std::uint64_t k) { return smallConfiguration("run", k); };
  auto not_asked = smallResult("s", 0, config(0));
  not_asked.mutable_analysis()->mutable_request()->set_crystallinity(false);
  writer.store(stream.analysis_id, not_asked, config(0));
  EXPECT_EQ(nulls(0), 11);
  auto undefined = smallResult("s", 1, config(1));
  undefined.mutable_analysis()->set_crystallinity_defined(false);
  writer.store(stream.analysis_id, undefined, config(1));
  EXPECT_EQ(nulls(1), 11);
  auto amorphous = smallResult("s", 2, config(2));
  amorphous.mutable_analysis()->set_largest_crystal(0);
  writer.store(stream.analysis_id, amorphous, config(2));
  EXPECT_EQ(nulls(2), 2) << "no crystal: no height range";
}

TEST(SqliteWriter, StoresEveryTableAndIgnoresDuplicates) {
  testing::TempDatabase tmp;
  Database db(tmp.path);
  SqliteWriter writer(db);
  const auto config = smallConfiguration("run-a", 0);
  const auto result = smallResult("stream-a", 0, config);
  const StreamRecord stream = writer.ensureStream("stream-a", v1::STREAM_KIND_RUN, result.analysis().request());
  EXPECT_EQ(writer.store(stream.analysis_id, result, config), SqliteWriter::Outcome::Stored);
  EXPECT_EQ(writer.store(stream.analysis_id, result, config), SqliteWriter::Outcome::Duplicate);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM configurations"), 1);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM configuration_results"), 1);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM spheres"), 4);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM spheres WHERE fixed = 1 AND support0 IS NULL"), 1);
  EXPECT_EQ(count(db, "SELECT support1 FROM spheres WHERE sphere_id = 2"), 1);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM bridges"), 2);
  Statement b = db.prepare("SELECT members, base, theta, sharpness FROM bridges WHERE label = 0");
  ASSERT_TRUE(b.step());
  EXPECT_EQ(b.columnText(0), "[0,2]");
  EXPECT_EQ(b.columnText(1), "[-1]");
  EXPECT_DOUBLE_EQ(b.columnDouble(2), 0.25);
  Statement single = db.prepare("SELECT sharpness IS NULL, sharpness_sum IS NULL FROM bridges WHERE label = 1");
  ASSERT_TRUE(single.step());
  EXPECT_EQ(single.columnInt(0), 1) << "a one-sphere bridge has no sharpness";
  EXPECT_EQ(single.columnInt(1), 1);
  Statement forms = db.prepare("SELECT inertia, inertia_sum, sharpness, sharpness_sum FROM bridges WHERE label = 0");
  ASSERT_TRUE(forms.step());
  EXPECT_DOUBLE_EQ(forms.columnDouble(1), 2 * forms.columnDouble(0)) << "the sum form is stored beside M";
  EXPECT_DOUBLE_EQ(forms.columnDouble(3), forms.columnDouble(2) / std::sqrt(2.0));
  Statement run = db.prepare("SELECT json_extract(parameters, '$.delta'), generation_kind, amplitude FROM runs");
  ASSERT_TRUE(run.step());
  EXPECT_EQ(run.columnText(0), "0.5");
  EXPECT_EQ(run.columnText(1), "shaken");
  Statement raw = db.prepare("SELECT raw FROM configurations");
  ASSERT_TRUE(raw.step());
  EXPECT_EQ(raw.columnBlob(0), config.SerializeAsString()) << "raw bytes kept for replay";
}

TEST(SqliteWriter, ASecondAnalysisAddsRowsAndSharesTheConfiguration) {
  testing::TempDatabase tmp;
  Database db(tmp.path);
  SqliteWriter writer(db);
  const auto config = smallConfiguration("run-a", 3);
  const auto first = writer.ensureStream("s1", v1::STREAM_KIND_RUN, {});
  const auto second = writer.ensureStream("s2", v1::STREAM_KIND_REPLAY, {});
  EXPECT_NE(first.analysis_id, second.analysis_id);
  writer.store(first.analysis_id, smallResult("s1", 3, config), config);
  writer.store(second.analysis_id, smallResult("s2", 0, config), config);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM configurations"), 1);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM configuration_results"), 2);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM bridges"), 4);
  EXPECT_EQ(writer.storedItems(first.analysis_id), (std::vector<std::uint64_t>{3}));
  EXPECT_EQ(writer.ensureStream("s1", v1::STREAM_KIND_RUN, {}).analysis_id, first.analysis_id);
}

TEST(SqliteWriter, RefusesDifferentContentsUnderTheSameRunAndSequence) {
  testing::TempDatabase tmp;
  Database db(tmp.path);
  SqliteWriter writer(db);
  auto config = smallConfiguration("run-a", 0);
  const auto s = writer.ensureStream("s1", v1::STREAM_KIND_RUN, {});
  writer.store(s.analysis_id, smallResult("s1", 0, config), config);
  config.set_positions(0, 0.75);
  EXPECT_THROW(writer.store(s.analysis_id, smallResult("s1", 1, config), config), StoreError);
}

TEST(SqliteWriter, StreamBookkeepingSurvivesReopening) {
  testing::TempDatabase tmp;
  std::int64_t id;
  {
    Database db(tmp.path);
    SqliteWriter writer(db);
    id = writer.ensureStream("s1", v1::STREAM_KIND_RUN, {}, "prod", "desc").analysis_id;
    writer.setExpected(id, 7);
    writer.markComplete(id);
  }
  Database db(tmp.path);
  SqliteWriter writer(db);
  const auto record = writer.findStream("s1");
  ASSERT_TRUE(record);
  EXPECT_EQ(record->analysis_id, id);
  EXPECT_EQ(record->expected_items, 7u);
  EXPECT_TRUE(record->complete);
  EXPECT_FALSE(writer.findStream("nope"));
}

TEST(Statement, RejectsTrailingStatements) {
  testing::TempDatabase tmp;
  Database db(tmp.path);
  EXPECT_THROW(db.prepare("SELECT 1; DROP TABLE x"), StoreError);
  EXPECT_NO_THROW(db.prepare("SELECT 1;  "));
}

}  // namespace
}  // namespace arches::store

namespace arches::store {
namespace {

// Enough spheres for full multi-row blocks and a remainder: every row must match its sphere.
TEST(SqliteWriter, SphereRowsMatchTheConfigurationAcrossBlocks) {
  testing::TempDatabase tmp;
  Database db(tmp.path);
  SqliteWriter writer(db);
  v1::Configuration c = testing::smallConfiguration("many", 0);
  c.clear_positions();
  c.clear_supports();
  c.clear_contacts();
  const int n = 75;  // two blocks of 32 and 11 more, plus the base sphere
  for (int i = 0; i < n; ++i) {
    c.add_positions(0.5 + (i % 4));
    c.add_positions(0.5 + (i / 4) % 4);
    c.add_positions(0.5 + i / 16);
    for (int k = 0; k < 3; ++k) c.add_supports(-1);
  }
  v1::AnalysedResult r = testing::smallResult("s", 0, c);
  v1::Analysis& a = *r.mutable_analysis();
  a.set_n_mobile(n);
  a.clear_sphere_alpha();
  a.clear_sphere_bridge();
  a.clear_bridges();
  a.set_n_bridges(0);
  for (int i = 0; i < n; ++i) {
    a.add_sphere_alpha(i % 4);
    a.add_tetrahedron_volume(0.001 * i);
  }
  writer.store(writer.ensureStream("s", v1::STREAM_KIND_RUN, {}).analysis_id, r, c);
  Statement rows =
      db.prepare("SELECT sphere_id, x, y, z, fixed, support0, alpha, tetra_volume FROM spheres ORDER BY sphere_id");
  int seen = 0;
  while (rows.step()) {
    const int i = static_cast<int>(rows.columnInt(0));
    ASSERT_EQ(i, seen);
    if (i < n) {
      EXPECT_DOUBLE_EQ(rows.columnDouble(1), c.positions(3 * i));
      EXPECT_DOUBLE_EQ(rows.columnDouble(2), c.positions(3 * i + 1));
      EXPECT_DOUBLE_EQ(rows.columnDouble(3), c.positions(3 * i + 2));
      EXPECT_EQ(rows.columnInt(4), 0);
      EXPECT_EQ(rows.columnInt(5), -1);
      EXPECT_EQ(rows.columnInt(6), i % 4);
      EXPECT_DOUBLE_EQ(rows.columnDouble(7), 0.001 * i);
    } else {
      EXPECT_EQ(rows.columnInt(4), 1);
      EXPECT_TRUE(rows.columnIsNull(5));
    }
    ++seen;
  }
  EXPECT_EQ(seen, n + 1);
}

}  // namespace
}  // namespace arches::store
