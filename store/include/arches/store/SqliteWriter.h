// Writes analysed configurations into the store's tables with statements prepared once.
// The caller owns the transaction (one per batch); each store() is idempotent: a result for
// an (analysis, configuration) pair already present is reported as a duplicate, not written.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "arches/store/Sqlite.h"
#include "arches/v1/configuration.pb.h"
#include "arches/v1/pipeline.pb.h"

namespace arches::store {

struct StreamRecord {
  std::int64_t analysis_id = 0;
  std::optional<std::uint64_t> expected_items;
  bool complete = false;
  bool has_analyzer_version = false;
};

struct StoreCounts {
  std::uint64_t configurations = 0;  // new configuration_results rows
  std::uint64_t spheres = 0;
  std::uint64_t bridges = 0;
  std::uint64_t duplicates = 0;
};

class SqliteWriter {
 public:
  // Migrates the database to the latest schema first, then turns foreign-key enforcement off
  // on `db`'s connection: the writer's references hold by construction (see SqliteWriter.cpp).
  explicit SqliteWriter(Database& db);

  std::optional<StreamRecord> findStream(const std::string& stream_id);
  // Finds the stream's analysis or creates it (a result may arrive before its StreamStart).
  StreamRecord ensureStream(const std::string& stream_id, v1::StreamKind kind, const v1::AnalysisRequest& request,
                            const std::string& producer = {}, const std::string& description = {});
  void describeStream(std::int64_t analysis_id, const std::string& producer, const std::string& description);
  void setAnalyzerVersion(std::int64_t analysis_id, const std::string& version);
  void setExpected(std::int64_t analysis_id, std::uint64_t expected_items);
  void markComplete(std::int64_t analysis_id);
  std::vector<std::uint64_t> storedItems(std::int64_t analysis_id);

  enum class Outcome { Stored, Duplicate };
  // `config` is result.configuration() decoded (ResultCheck does that and validates both).
  Outcome store(std::int64_t analysis_id, const v1::AnalysedResult& result, const v1::Configuration& config);

  const StoreCounts& counts() const { return counts_; }
  Database& database() { return db_; }

 private:
  std::int64_t configurationId(const v1::AnalysedResult& result, const v1::Configuration& config);

  Database& db_;
  Statement find_stream_, insert_stream_, describe_stream_, set_version_, set_expected_, mark_complete_,
      analysis_exists_, stored_items_, insert_run_, find_config_, insert_config_, result_exists_, insert_result_, insert_sphere_,
      insert_sphere_block_, insert_bridge_block_,
      insert_bridge_;
  std::vector<std::string> json_buffers_;  // members/base text of a block's rows, bound without a copy
  std::int64_t known_analysis_ = 0;  // last analysis_id found in `analyses` (ids start at 1)
  StoreCounts counts_;
};

// ISO-8601 UTC with milliseconds, as stored in every *_at column.
std::string utcNow();

}  // namespace arches::store
