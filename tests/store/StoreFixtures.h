// Small hand-made configurations and results for the store tests, and a temp database path.
#pragma once

#include <filesystem>
#include <string>

#include "arches/v1/configuration.pb.h"
#include "arches/v1/pipeline.pb.h"

namespace arches::store::testing {

// Three mobile spheres on the floor plus one base sphere, box 4 x 4; sphere 1 rests on 0 and
// 2 (to exercise support ids). `sequence` and `run` name it.
v1::Configuration smallConfiguration(const std::string& run, std::uint64_t sequence);

// A consistent AnalysedResult for it: two bridges ({0,1} and {2}).
v1::AnalysedResult smallResult(const std::string& stream, std::uint64_t item, const v1::Configuration& config);

struct TempDatabase {
  TempDatabase();
  ~TempDatabase();
  std::string path;
};

}  // namespace arches::store::testing
