// The analyzer facade: validates a Configuration and computes exactly the descriptors an
// AnalysisRequest asks for, into an arches.v1.Analysis message.
#pragma once

#include "arches/analyzer/BridgeFinder.h"
#include "arches/analyzer/ConfigurationStatistics.h"
#include "arches/analyzer/Crystallinity.h"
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

// The bridge analysis: every descriptor but the local bond order (crystallinity, which costs more
// than the rest together) and its g(r) diagnostic, with the exact axis.
v1::AnalysisRequest defaultRequest();
// Every descriptor the store keeps, as the pipeline's request `all`: defaultRequest() and the
// crystallinity at its default thresholds.
v1::AnalysisRequest allRequest();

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
  Crystallinity crystallinity_;
  std::vector<double> pair_distribution_;
  std::vector<std::uint32_t> counts_;
  std::vector<double> volumes_;
};

// One-shot convenience around Analyzer.
v1::Analysis analyze(const v1::Configuration& config, const v1::AnalysisRequest& request);

}  // namespace arches::analyzer
