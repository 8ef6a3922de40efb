// The analysis request as producers take it on the command line: a comma-separated list of
// descriptor groups ("all", "states", "bridges", "geometry", "tetrahedra", "phi", "crystallinity").
// "all" is every stored descriptor; the g(r) diagnostic is asked for only through arches-analyzer.
#pragma once

#include <string>

#include "arches/v1/analysis.pb.h"

namespace arches::transport {

// Throws std::invalid_argument naming an unknown group.
v1::AnalysisRequest parseRequestSpec(const std::string& spec);
std::string describeRequest(const v1::AnalysisRequest& request);

}  // namespace arches::transport
