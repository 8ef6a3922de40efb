// The `analyze` subcommand of arches-analyzer: configurations from a file in, Analysis JSON out.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "arches/v1/analysis.pb.h"

namespace arches::analyzer::cli {

// Process exit codes of arches-analyzer (docs/analyzer.md lists them).
enum ExitCode : int {
  kExitOk = 0,
  kExitInternal = 1,              // an unexpected error (a bug)
  kExitUsage = 2,                 // bad command line
  kExitUnreadableInput = 3,       // missing, unreadable, truncated or non-protobuf/JSON input
  kExitInvalidConfiguration = 4,  // decodes, but fails arches::schema::validate
  kExitOutput = 5,                // the output file cannot be written
};

// A request built from --only/--axis names that are not known.
struct UsageError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct AnalyzeOptions {
  std::string input;
  std::string output;             // empty: standard output
  std::vector<std::string> only;  // empty: everything
  std::string axis = "exact";
  std::uint32_t axis_exact_max_base = 0;
  std::uint32_t axis_samples = 0;
  double slab_margin = 0;
  double crystal_cutoff = 0;  // 0: the defaults of Crystallinity.h
  double crystal_bond = 0;
  std::uint32_t crystal_min_bonds = 0;
  bool pretty = false;
};

// Names accepted by --only, in AnalysisRequest field order, then "all" (allRequest()).
const std::vector<std::string>& descriptorNames();

// Throws UsageError naming an unknown descriptor or axis method.
v1::AnalysisRequest requestFromOptions(const AnalyzeOptions& options);

// Registers the subcommand on `app`; options are filled when it is parsed.
CLI::App* addAnalyzeCommand(CLI::App& app, AnalyzeOptions& options);

// Runs it; returns an ExitCode. Errors go to the "arches-analyzer" spdlog logger.
int runAnalyze(const AnalyzeOptions& options);

}  // namespace arches::analyzer::cli
