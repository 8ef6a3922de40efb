// The analyzer facade: validates a Configuration and computes exactly the descriptors an
// AnalysisRequest asks for, into an arches.v1.Analysis message.
#pragma once

#include "arches/analyzer/BridgeFinder.h"
#include "arches/analyzer/ConfigurationStatistics.h"
#include "arches/analyzer/MainAxis.h"
#include "arches/analyzer/PeriodicUnwrapper.h"
#include "arches/analyzer/SupportGraph.h"
#include "arches/v1/analysis.pb.h"
#include "arches/v1/configuration.pb.h"

namespace arches::analyzer {

// Defaults applied when a request leaves the field at 0.
inline constexpr std::uint32_t kDefaultAxisExactMaxBase = 64;
inline constexpr std::uint32_t kDefaultAxisSamples = 4096;
inline constexpr double kDefaultSlabMargin = 2.0;  // σ

// Everything, with the exact axis.
v1::AnalysisRequest defaultRequest();

// Reusable: keeps its scratch buffers between calls, so analysing a stream of configurations
// allocates almost nothing after the first. Not thread-safe; use one per thread.
class Analyzer {
 public:
  // Throws arches::schema::InvalidConfiguration (naming the bad field) before computing anything.
  v1::Analysis analyze(const v1::Configuration& config, const v1::AnalysisRequest& request);
  // Same, into `out` (cleared first); reusing `out` also reuses its sub-messages.
  void analyze(const v1::Configuration& config, const v1::AnalysisRequest& request, v1::Analysis& out);

 private:
  SupportGraph graph_;
  BridgeFinder bridges_;
  PeriodicUnwrapper unwrapper_;
  MainAxis axis_;
  ConfigurationStatistics statistics_;
  std::vector<std::uint32_t> counts_;
  std::vector<double> volumes_;
};

// One-shot convenience around Analyzer.
v1::Analysis analyze(const v1::Configuration& config, const v1::AnalysisRequest& request);

}  // namespace arches::analyzer
