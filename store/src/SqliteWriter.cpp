// Row writers for runs, configurations, analyses, results, spheres and bridges.
#include "arches/store/SqliteWriter.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <utility>

#include "arches/schema/ConfigurationIO.h"
#include "arches/store/Schema.h"

namespace arches::store {

namespace {

const char* kindName(v1::StreamKind kind) { return kind == v1::STREAM_KIND_REPLAY ? "replay" : "run"; }

const char* generationName(v1::GenerationKind kind) {
  switch (kind) {
    case v1::GENERATION_KIND_SEQUENTIAL:
      return "sequential";
    case v1::GENERATION_KIND_SHAKEN:
      return "shaken";
    case v1::GENERATION_KIND_IMPORTED:
      return "imported";
    default:
      return "unspecified";
  }
}

template <class Range>
std::string jsonArray(const Range& values) {
  std::string out = "[";
  bool first = true;
  for (const auto v : values) {
    if (!first) out += ',';
    out += std::to_string(v);
    first = false;
  }
  return out + "]";
}

// Formats values as a JSON array of integers into `out`, reusing its capacity; returns a view of it.
template <class Range>
std::string_view writeJsonArray(const Range& values, std::string& out) {
  out.clear();
  out.push_back('[');
  char digits[24];
  for (const auto v : values) {
    if (out.size() > 1) out.push_back(',');
    // 24 characters hold any 64-bit integer, so to_chars cannot fail here.
    out.append(digits, std::to_chars(digits, digits + sizeof digits, v).ptr);
  }
  out.push_back(']');
  return out;
}

std::int64_t i64(std::uint64_t v) { return static_cast<std::int64_t>(v); }

// The smallest and largest diameter of the configuration's spheres, mobile and base; a kind
// without a list has `diameter` (checkStorable() has checked the lists' lengths).
std::pair<double, double> diameterRange(const v1::Configuration& c) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const auto include = [&](const google::protobuf::RepeatedField<double>& d, int spheres) {
    if (spheres == 0) return;
    if (d.empty()) {
      lo = std::min(lo, c.diameter());
      hi = std::max(hi, c.diameter());
    }
    for (double x : d) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  };
  include(c.diameters(), c.positions_size() / 3);
  include(c.base_diameters(), c.base_positions_size() / 3);
  if (!(lo <= hi)) lo = hi = c.diameter();
  return {lo, hi};
}

constexpr int kSphereBlock = 32;  // rows per multi-row INSERT (2 + 12 x 32 parameters, far below the limit)
constexpr int kSphereColumns = 14;
constexpr int kBridgeBlock = 32;
constexpr int kBridgeColumns = 23;

// VALUES rows of a multi-row INSERT whose first two columns (analysis_id, config_id) are the
// same in every row: all rows share ?1 and ?2, so those are bound once per configuration, and
// row r's own columns are ?(3 + r * (columns - 2)) onwards, as in the one-row statements.
std::string blockValues(int rows, int columns) {
  std::string sql;
  int next = 3;
  for (int r = 0; r < rows; ++r) {
    sql += r ? ",(?1,?2" : "(?1,?2";
    for (int c = 2; c < columns; ++c) sql += ",?" + std::to_string(next++);
    sql += ')';
  }
  return sql;
}

}  // namespace

std::string utcNow() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[40];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", buffer, static_cast<int>(ms));
  return out;
}

SqliteWriter::SqliteWriter(Database& db) : db_(db), json_buffers_(2 * kBridgeBlock) {
  migrate(db_);
  // Every reference this writer inserts holds by construction: a sphere or bridge row carries
  // the (analysis_id, config_id) of the configuration_results row store() inserted just before
  // it in the same transaction, that row the config_id findConfiguration() found or
  // insertConfiguration() inserted and an analysis_id checked to exist once per analysis
  // (known_analysis_, forgotten when a batch is rolled back), and no row is ever deleted.
  // Checking each child row again is a large share of the writer's instructions (callgrind on
  // bench_store), so the writer's connection skips the checks; the declared keys stay in the
  // schema, and `PRAGMA foreign_key_check` verifies them (bench_store does after its run).
  // SQLite ignores this pragma inside a transaction, hence here, before any batch.
  db_.exec("PRAGMA foreign_keys=OFF");
  find_stream_ = db_.prepare(
      "SELECT analysis_id, expected_items, completed_at IS NOT NULL, analyzer_version IS NOT NULL "
      "FROM analyses WHERE stream_id = ?1");
  insert_stream_ = db_.prepare(
      "INSERT INTO analyses(stream_id, kind, request, producer, description, created_at) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  describe_stream_ = db_.prepare(
      "UPDATE analyses SET producer = COALESCE(NULLIF(?2, ''), producer), "
      "description = COALESCE(NULLIF(?3, ''), description) WHERE analysis_id = ?1");
  set_version_ =
      db_.prepare("UPDATE analyses SET analyzer_version = ?2 WHERE analysis_id = ?1 AND analyzer_version IS NULL");
  // A larger count is a finished run extended with more cycles: complete again only when the
  // new items are stored too.
  set_expected_ = db_.prepare(
      "UPDATE analyses SET expected_items = ?2, "
      "completed_at = CASE WHEN expected_items IS NULL OR expected_items = ?2 THEN completed_at ELSE NULL END "
      "WHERE analysis_id = ?1");
  mark_complete_ = db_.prepare("UPDATE analyses SET completed_at = ?2 WHERE analysis_id = ?1 AND completed_at IS NULL");
  analysis_exists_ = db_.prepare("SELECT 1 FROM analyses WHERE analysis_id = ?1");
  stored_items_ =
      db_.prepare("SELECT stream_item FROM configuration_results WHERE analysis_id = ?1 ORDER BY stream_item");
  insert_run_ = db_.prepare(
      "INSERT OR IGNORE INTO runs(run_id, generation_kind, seed, amplitude, generator_version, parameters, "
      "box_lx, box_ly, periodic_x, periodic_y, diameter, n_mobile, n_base, first_stored_at) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14)");
  find_config_ = db_.prepare("SELECT config_id, raw FROM configurations WHERE run_id = ?1 AND sequence = ?2");
  insert_config_ = db_.prepare(
      "INSERT INTO configurations(run_id, sequence, cycle, n_mobile, n_base, n_contacts, raw, stored_at, "
      "diameter_min, diameter_max) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)");
  result_exists_ = db_.prepare(
      "SELECT 1 FROM configuration_results WHERE analysis_id = ?1 AND (config_id = ?2 OR stream_item = ?3)");
  insert_result_ = db_.prepare(
      "INSERT INTO configuration_results(analysis_id, config_id, stream_item, n_mobile, n_unstabilised, n_bridges, "
      "phi_bulk, slab_z_min, slab_z_max, z_mean_eq1, z_mean_contacts, p_alpha0, p_alpha1, p_alpha2, p_alpha3, "
      "size_counts, worker, compute_seconds, stored_at, n_stabilised, base_top_z, free_surface_z, "
      "n_crystalline, crystalline_fraction, largest_crystal, largest_crystal_z_min, largest_crystal_z_max, q6_global, "
      "q6_mean, q6_neighbours_mean, crystal_bonds, crystal_bonds_horizontal, crystal_bonds_aligned) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22, "
      "?23, ?24, ?25, ?26, ?27, ?28, ?29, ?30, ?31, ?32, ?33)");
  insert_sphere_ = db_.prepare(
      "INSERT INTO spheres(analysis_id, config_id, sphere_id, x, y, z, fixed, support0, support1, support2, "
      "alpha, bridge, tetra_volume, diameter) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14)");
  {
    // OR FAIL, not the default ABORT: a multi-row INSERT that may abort makes SQLite keep a
    // statement journal, in memory here, of every page the statement changes, so that an abort
    // can undo just that statement (a malloc per changed page, measurable in bench_store). The writer never needs that
    // undo: a failed write rolls back the whole batch or the item's savepoint (storeBatch()), either of which also
    // undoes the rows the failing statement had written.
    std::string sql =
        "INSERT OR FAIL INTO spheres(analysis_id, config_id, sphere_id, x, y, z, fixed, support0, support1, support2, "
        "alpha, bridge, tetra_volume, diameter) VALUES ";
    sql += blockValues(kSphereBlock, kSphereColumns);
    insert_sphere_block_ = db_.prepare(sql);
    sql =
        "INSERT OR FAIL INTO bridges(analysis_id, config_id, label, size, base_count, members, base, com_x, com_y, "
        "com_z, "
        "axis_x, axis_y, axis_z, theta, inertia, sharpness, string_like, wraps, axis_defined, mutual_pairs, "
        "unstabilised, inertia_sum, sharpness_sum) VALUES ";
    sql += blockValues(kBridgeBlock, kBridgeColumns);
    insert_bridge_block_ = db_.prepare(sql);
  }
  insert_bridge_ = db_.prepare(
      "INSERT INTO bridges(analysis_id, config_id, label, size, base_count, members, base, com_x, com_y, com_z, "
      "axis_x, axis_y, axis_z, theta, inertia, sharpness, string_like, wraps, axis_defined, mutual_pairs, "
      "unstabilised, inertia_sum, sharpness_sum) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, "
      "?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22, ?23)");
}

std::optional<StreamRecord> SqliteWriter::findStream(const std::string& stream_id) {
  find_stream_.bind(1, stream_id);
  std::optional<StreamRecord> record;
  if (find_stream_.step()) {
    record.emplace();
    record->analysis_id = find_stream_.columnInt(0);
    if (!find_stream_.columnIsNull(1)) record->expected_items = static_cast<std::uint64_t>(find_stream_.columnInt(1));
    record->complete = find_stream_.columnInt(2) != 0;
    record->has_analyzer_version = find_stream_.columnInt(3) != 0;
  }
  find_stream_.reset();
  return record;
}

StreamRecord SqliteWriter::ensureStream(const std::string& stream_id, v1::StreamKind kind,
                                        const v1::AnalysisRequest& request, const std::string& producer,
                                        const std::string& description) {
  if (auto found = findStream(stream_id)) {
    if (!producer.empty() || !description.empty()) describeStream(found->analysis_id, producer, description);
    return *found;
  }
  insert_stream_.bind(1, stream_id).bind(2, kindName(kind)).bind(3, schema::toJson(request, false));
  insert_stream_.bind(4, producer).bind(5, description).bind(6, utcNow());
  insert_stream_.run();
  StreamRecord record;
  record.analysis_id = db_.lastInsertRowid();
  return record;
}

void SqliteWriter::describeStream(std::int64_t analysis_id, const std::string& producer,
                                  const std::string& description) {
  describe_stream_.bind(1, analysis_id).bind(2, producer).bind(3, description).run();
}
void SqliteWriter::setAnalyzerVersion(std::int64_t analysis_id, const std::string& version) {
  set_version_.bind(1, analysis_id).bind(2, version).run();
}
void SqliteWriter::setExpected(std::int64_t analysis_id, std::uint64_t expected_items) {
  set_expected_.bind(1, analysis_id).bind(2, i64(expected_items)).run();
}
void SqliteWriter::markComplete(std::int64_t analysis_id) {
  mark_complete_.bind(1, analysis_id).bind(2, utcNow()).run();
}

std::vector<std::uint64_t> SqliteWriter::storedItems(std::int64_t analysis_id) {
  std::vector<std::uint64_t> items;
  stored_items_.bind(1, analysis_id);
  while (stored_items_.step()) items.push_back(static_cast<std::uint64_t>(stored_items_.columnInt(0)));
  stored_items_.reset();
  return items;
}

std::optional<std::int64_t> SqliteWriter::findConfiguration(const v1::AnalysedResult& result,
                                                            const v1::Configuration& config) {
  find_config_.bind(1, config.run_id()).bind(2, i64(config.sequence()));
  if (!find_config_.step()) {
    find_config_.reset();
    return std::nullopt;
  }
  const std::int64_t id = find_config_.columnInt(0);
  const bool same = find_config_.columnBlob(1) == result.configuration();
  find_config_.reset();
  // Two different packings under one (run, sequence) would silently mix data: refuse.
  if (!same)
    throw UnstorableItem("configuration " + config.run_id() + "#" + std::to_string(config.sequence()) +
                         " is already stored with different contents");
  return id;
}

std::int64_t SqliteWriter::insertConfiguration(const v1::AnalysedResult& result, const v1::Configuration& config) {
  const auto& g = config.generation();
  insert_run_.bind(1, config.run_id()).bind(2, generationName(g.kind())).bind(3, i64(g.seed()));
  insert_run_.bind(4, g.amplitude()).bind(5, g.generator_version());
  std::string params;
  {
    // Emitted through the protobuf JSON printer for correct escaping of arbitrary strings.
    v1::GenerationInfo only_params;
    *only_params.mutable_parameters() = g.parameters();
    const std::string json = schema::toJson(only_params, false);
    const auto open = json.find('{', 1);
    params = open == std::string::npos ? "{}" : json.substr(open, json.rfind('}') - open);
  }
  insert_run_.bind(6, params).bind(7, config.box().lx()).bind(8, config.box().ly());
  insert_run_.bind(9, static_cast<std::int64_t>(config.box().periodic_x()));
  insert_run_.bind(10, static_cast<std::int64_t>(config.box().periodic_y())).bind(11, config.diameter());
  insert_run_.bind(12, static_cast<std::int64_t>(config.positions_size() / 3));
  insert_run_.bind(13, static_cast<std::int64_t>(config.base_positions_size() / 3)).bind(14, utcNow());
  insert_run_.run();
  insert_config_.bind(1, config.run_id()).bind(2, i64(config.sequence())).bind(3, i64(config.cycle()));
  insert_config_.bind(4, static_cast<std::int64_t>(config.positions_size() / 3));
  insert_config_.bind(5, static_cast<std::int64_t>(config.base_positions_size() / 3));
  insert_config_.bind(6, static_cast<std::int64_t>(config.contacts_size() / 2));
  insert_config_.bindBlob(7, result.configuration().data(), result.configuration().size()).bind(8, utcNow());
  const auto [smallest, largest] = diameterRange(config);
  insert_config_.bind(9, smallest).bind(10, largest);
  insert_config_.run();
  return db_.lastInsertRowid();
}

void SqliteWriter::checkStorable(const v1::AnalysedResult& result, const v1::Configuration& config) {
  const std::string name = "configuration " + config.run_id() + "#" + std::to_string(config.sequence());
  auto refuse = [&](const std::string& why) { throw UnstorableItem(name + ": " + why); };
  // The row writers index positions and supports by sphere: short arrays would be read past.
  if (config.positions_size() % 3 != 0)
    refuse(std::to_string(config.positions_size()) + " mobile coordinates, not a multiple of 3");
  if (config.base_positions_size() % 3 != 0)
    refuse(std::to_string(config.base_positions_size()) + " base coordinates, not a multiple of 3");
  if (config.supports_size() != config.positions_size())
    refuse(std::to_string(config.supports_size()) + " support ids for " + std::to_string(config.positions_size() / 3) +
           " mobile spheres (three each)");
  // NOT NULL columns: a NaN binds as NULL, and infinities are no coordinates either.
  for (const auto* field : {&config.positions(), &config.base_positions()})
    for (int k = 0; k < field->size(); ++k)
      if (!std::isfinite((*field)[k]))
        refuse(std::string(field == &config.positions() ? "positions" : "base_positions") + "[" + std::to_string(k) +
               "] = " + std::to_string((*field)[k]) + " is not finite");
  // Each sphere row carries its diameter: a list is empty (every sphere has `diameter`) or complete.
  const std::pair<const char*, const google::protobuf::RepeatedField<double>*> lists[] = {
      {"diameters", &config.diameters()}, {"base_diameters", &config.base_diameters()}};
  for (const auto& [field, list] : lists) {
    const int spheres = (list == &config.diameters() ? config.positions_size() : config.base_positions_size()) / 3;
    if (!list->empty() && list->size() != spheres)
      refuse(std::string(field) + " has " + std::to_string(list->size()) + " values for " + std::to_string(spheres) +
             " spheres");
    for (int k = 0; k < list->size(); ++k)
      if (!std::isfinite((*list)[k]))
        refuse(std::string(field) + "[" + std::to_string(k) + "] = " + std::to_string((*list)[k]) + " is not finite");
  }
  const std::pair<const char*, double> sizes[] = {
      {"box.lx", config.box().lx()}, {"box.ly", config.box().ly()}, {"diameter", config.diameter()}};
  for (const auto& [field, v] : sizes)
    if (!std::isfinite(v)) refuse(std::string(field) + " = " + std::to_string(v) + " is not finite");
  // (analysis_id, config_id, label) is the bridges table's key.
  const auto& bridges = result.analysis().bridges();
  labels_.clear();
  for (const auto& b : bridges) labels_.push_back(b.label());
  std::sort(labels_.begin(), labels_.end());
  if (const auto twin = std::adjacent_find(labels_.begin(), labels_.end()); twin != labels_.end())
    refuse("bridge label " + std::to_string(*twin) + " is repeated");
}

SqliteWriter::Outcome SqliteWriter::store(std::int64_t analysis_id, const v1::AnalysedResult& result,
                                          const v1::Configuration& config) {
  // Everything that refuses the item comes before its first row (see storeBatch()).
  if (analysis_id != known_analysis_) {
    analysis_exists_.bind(1, analysis_id);
    const bool known = analysis_exists_.step();
    analysis_exists_.reset();
    if (!known) throw UnstorableItem("analysis " + std::to_string(analysis_id) + " does not exist");
    known_analysis_ = analysis_id;
  }
  checkStorable(result, config);
  const std::optional<std::int64_t> stored_config = findConfiguration(result, config);
  // A configuration not stored yet has no result either; the item may still be a duplicate by
  // its stream item (NULL matches no config_id).
  result_exists_.bind(1, analysis_id).bind(3, i64(result.item()));
  if (stored_config) result_exists_.bind(2, *stored_config);
  const bool exists = result_exists_.step();
  result_exists_.reset();
  if (exists) {
    ++counts_.duplicates;
    return Outcome::Duplicate;
  }
  const std::int64_t config_id = stored_config ? *stored_config : insertConfiguration(result, config);
  const v1::Analysis& a = result.analysis();
  const std::int64_t n = config.positions_size() / 3;
  const std::int64_t nb = config.base_positions_size() / 3;
  const bool states = a.request().sphere_states() || a.p_alpha_size() == 4;
  const bool with_bridges = a.request().bridges() || a.bridges_size() > 0;
  Statement& r = insert_result_;
  r.bind(1, analysis_id).bind(2, config_id).bind(3, i64(result.item())).bind(4, n);
  if (states) r.bind(5, static_cast<std::int64_t>(a.n_unstabilised()));
  if (with_bridges) r.bind(6, static_cast<std::int64_t>(a.n_bridges()));
  if (a.request().packing_fraction()) {
    if (a.phi_defined()) r.bind(7, a.phi_bulk()).bind(8, a.slab_z_min()).bind(9, a.slab_z_max());
    r.bind(21, a.base_top_z()).bind(22, a.free_surface_z());
  }
  if (states) {
    r.bind(10, a.z_mean_eq1()).bind(11, a.z_mean_contacts()).bind(20, static_cast<std::int64_t>(a.n_stabilised()));
    for (int k = 0; k < a.p_alpha_size(); ++k) r.bind(12 + k, a.p_alpha(k));
  }
  if (a.size_counts_size() > 0) r.bind(16, jsonArray(a.size_counts()));
  // NULL where not requested or undefined (a box too narrow for the cut-off); the crystal's
  // height range also where there is no crystal.
  if (a.request().crystallinity() && a.crystallinity_defined()) {
    r.bind(23, static_cast<std::int64_t>(a.n_crystalline())).bind(24, a.crystalline_fraction());
    r.bind(25, static_cast<std::int64_t>(a.largest_crystal()));
    if (a.largest_crystal() > 0) r.bind(26, a.largest_crystal_z_min()).bind(27, a.largest_crystal_z_max());
    r.bind(28, a.q6_global()).bind(29, a.q6_mean()).bind(30, a.q6_neighbours_mean());
    r.bind(31, static_cast<std::int64_t>(a.crystal_bonds()));
    r.bind(32, static_cast<std::int64_t>(a.crystal_bonds_horizontal()));
    r.bind(33, static_cast<std::int64_t>(a.crystal_bonds_aligned()));
  }
  r.bind(17, result.worker()).bind(18, a.compute_seconds()).bind(19, utcNow());
  r.run();

  // Spheres go kSphereBlock rows per statement: one step per block instead of per row is most
  // of what it costs to write them; the remainder uses the one-row statement. Every parameter
  // is bound on every row (NULLs explicitly), so the statements are rewound without clearing
  // their bindings.
  const bool with_alpha = a.sphere_alpha_size() == n;
  const bool with_bridge = a.sphere_bridge_size() == n;
  const bool with_volume = a.tetrahedron_volume_size() == n;
  auto bindSphere = [&](Statement& s, int first, std::int64_t i) {
    const bool fixed = i >= n;
    const auto& pos = fixed ? config.base_positions() : config.positions();
    const int k = static_cast<int>(fixed ? i - n : i);
    const auto& own = fixed ? config.base_diameters() : config.diameters();
    s.bind(first, i).bind(first + 1, pos[3 * k]);
    s.bind(first + 2, pos[3 * k + 1]).bind(first + 3, pos[3 * k + 2]).bind(first + 4, static_cast<std::int64_t>(fixed));
    s.bind(first + 11, own.empty() ? config.diameter() : own[k]);
    if (fixed) {
      for (int c = 5; c <= 10; ++c) s.bindNull(first + c);
      return;
    }
    for (int j = 0; j < 3; ++j) s.bind(first + 5 + j, static_cast<std::int64_t>(config.supports(3 * k + j)));
    if (with_alpha && a.sphere_alpha(k) >= 0)
      s.bind(first + 8, static_cast<std::int64_t>(a.sphere_alpha(k)));
    else
      s.bindNull(first + 8);
    if (with_bridge)
      s.bind(first + 9, static_cast<std::int64_t>(a.sphere_bridge(k)));
    else
      s.bindNull(first + 9);
    if (with_volume)
      s.bind(first + 10, a.tetrahedron_volume(k));  // NaN binds NULL
    else
      s.bindNull(first + 10);
  };
  for (Statement* s : {&insert_sphere_block_, &insert_sphere_}) s->bind(1, analysis_id).bind(2, config_id);
  std::int64_t i = 0;
  for (; i + kSphereBlock <= n + nb; i += kSphereBlock) {
    for (int row = 0; row < kSphereBlock; ++row)
      bindSphere(insert_sphere_block_, 3 + (kSphereColumns - 2) * row, i + row);
    insert_sphere_block_.runKeepingBindings();
  }
  for (; i < n + nb; ++i) {
    bindSphere(insert_sphere_, 3, i);
    insert_sphere_.runKeepingBindings();
  }

  const bool geometry = a.request().bridge_geometry();
  // members and base are formatted into buffers reused across rows and configurations and bound
  // without a copy: row r of a block owns buffers 2r and 2r + 1 until the block is stepped.
  auto bindBridge = [&](Statement& s, int f, int row, const v1::Bridge& b) {
    s.bind(f, static_cast<std::int64_t>(b.label()));
    s.bind(f + 1, static_cast<std::int64_t>(b.size())).bind(f + 2, static_cast<std::int64_t>(b.n_base()));
    s.bindStatic(f + 3, writeJsonArray(b.members(), json_buffers_[2 * row]));
    s.bindStatic(f + 4, writeJsonArray(b.base(), json_buffers_[2 * row + 1]));
    if (geometry)
      s.bind(f + 5, b.com_x()).bind(f + 6, b.com_y()).bind(f + 7, b.com_z());
    else
      s.bindNull(f + 5).bindNull(f + 6).bindNull(f + 7);
    if (geometry && b.axis_defined()) {
      s.bind(f + 8, b.axis_x()).bind(f + 9, b.axis_y()).bind(f + 10, b.axis_z()).bind(f + 11, b.theta());
      s.bind(f + 12, b.inertia());
      if (b.size() > 1)
        s.bind(f + 13, b.sharpness());
      else
        s.bindNull(f + 13);
    } else {
      for (int c = 8; c <= 13; ++c) s.bindNull(f + c);
    }
    s.bind(f + 14, static_cast<std::int64_t>(b.string_like())).bind(f + 15, static_cast<std::int64_t>(b.wraps()));
    s.bind(f + 16, static_cast<std::int64_t>(b.axis_defined()));
    s.bind(f + 17, static_cast<std::int64_t>(b.mutual_pairs()));
    s.bind(f + 18, static_cast<std::int64_t>(b.unstabilised()));
    // The sum forms are NULL exactly where inertia and sharpness are.
    if (geometry && b.axis_defined()) {
      s.bind(f + 19, b.inertia_sum());
      if (b.size() > 1)
        s.bind(f + 20, b.sharpness_sum());
      else
        s.bindNull(f + 20);
    } else {
      s.bindNull(f + 19).bindNull(f + 20);
    }
  };
  for (Statement* s : {&insert_bridge_block_, &insert_bridge_}) s->bind(1, analysis_id).bind(2, config_id);
  const int n_bridges = a.bridges_size();
  int j = 0;
  for (; j + kBridgeBlock <= n_bridges; j += kBridgeBlock) {
    for (int row = 0; row < kBridgeBlock; ++row)
      bindBridge(insert_bridge_block_, 3 + (kBridgeColumns - 2) * row, row, a.bridges(j + row));
    insert_bridge_block_.runKeepingBindings();
  }
  for (; j < n_bridges; ++j) {
    bindBridge(insert_bridge_, 3, 0, a.bridges(j));
    insert_bridge_.runKeepingBindings();
  }
  // Counted only once every row is written: a store() that throws has counted nothing.
  counts_.spheres += static_cast<std::uint64_t>(n + nb);
  counts_.bridges += static_cast<std::uint64_t>(a.bridges_size());
  ++counts_.configurations;
  return Outcome::Stored;
}

SqliteWriter::BatchReport SqliteWriter::storeBatch(std::span<const BatchItem> items) {
  BatchReport report;
  report.items.resize(items.size());
  const StoreCounts before = counts_;
  {
    Transaction tx(db_);
    bool failed = false;
    try {
      for (std::size_t k = 0; k < items.size(); ++k) {
        ItemOutcome& out = report.items[k];
        try {
          out.kind = store(items[k].analysis_id, *items[k].result, *items[k].config) == Outcome::Stored
                         ? ItemOutcome::Kind::Stored
                         : ItemOutcome::Kind::Duplicate;
        } catch (const UnstorableItem& e) {
          // Refused before its first row: nothing to undo, the batch goes on.
          out.kind = ItemOutcome::Kind::Rejected;
          out.reason = e.what();
        }
      }
    } catch (const StoreError& e) {
      // A write failed with part of its item possibly written, and without a savepoint there
      // is no undoing just that item: undo the batch and redo it item by item.
      report.first_failure = e.what();
      failed = true;
      tx.rollback();
    }
    if (!failed) {
      tx.commit();
      return report;
    }
  }
  report.redone_item_by_item = true;
  counts_ = before;
  // The rolled-back transaction may have been the one that made an analysis known.
  known_analysis_ = 0;
  storeItemByItem(items, report);
  return report;
}

void SqliteWriter::storeItemByItem(std::span<const BatchItem> items, BatchReport& report) {
  Transaction tx(db_);
  for (std::size_t k = 0; k < items.size(); ++k) {
    ItemOutcome& out = report.items[k];
    out = {};
    db_.exec("SAVEPOINT item");
    try {
      out.kind = store(items[k].analysis_id, *items[k].result, *items[k].config) == Outcome::Stored
                     ? ItemOutcome::Kind::Stored
                     : ItemOutcome::Kind::Duplicate;
      db_.exec("RELEASE item");
    } catch (const StoreError& e) {
      db_.exec("ROLLBACK TO item");
      db_.exec("RELEASE item");
      out.kind = ItemOutcome::Kind::Rejected;
      out.reason = e.what();
    }
  }
  tx.commit();
}

}  // namespace arches::store
