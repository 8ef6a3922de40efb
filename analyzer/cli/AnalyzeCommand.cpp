// File mode of the analyzer: read, validate and analyse every configuration, then write JSON.
#include "AnalyzeCommand.h"

#include <fstream>
#include <iostream>
#include <sstream>

#include <spdlog/spdlog.h>

#include "arches/analyzer/Analyzer.h"
#include "arches/schema/ConfigurationIO.h"
#include "arches/schema/ConfigurationValidator.h"

namespace arches::analyzer::cli {

const std::vector<std::string>& descriptorNames() {
  static const std::vector<std::string> names{"sphere_states",    "bridges",       "bridge_geometry",   "tetrahedra",
                                              "packing_fraction", "crystallinity", "pair_distribution", "all"};
  return names;
}

v1::AnalysisRequest requestFromOptions(const AnalyzeOptions& options) {
  v1::AnalysisRequest request = defaultRequest();
  if (!options.only.empty()) {
    request.set_sphere_states(false);
    request.set_bridges(false);
    request.set_bridge_geometry(false);
    request.set_tetrahedra(false);
    request.set_packing_fraction(false);
    request.set_crystallinity(false);
    for (const std::string& name : options.only) {
      if (name == "sphere_states")
        request.set_sphere_states(true);
      else if (name == "bridges")
        request.set_bridges(true);
      else if (name == "bridge_geometry")
        request.set_bridge_geometry(true);
      else if (name == "tetrahedra")
        request.set_tetrahedra(true);
      else if (name == "packing_fraction")
        request.set_packing_fraction(true);
      else if (name == "crystallinity")
        request.set_crystallinity(true);
      else if (name == "pair_distribution")
        request.set_pair_distribution(true);
      else if (name == "all")
        request.MergeFrom(allRequest());
      else
        throw UsageError("--only: unknown descriptor '" + name + "'");
    }
  }
  if (options.axis == "exact")
    request.set_axis_method(v1::AXIS_METHOD_EXACT);
  else if (options.axis == "sampled")
    request.set_axis_method(v1::AXIS_METHOD_SAMPLED);
  else
    throw UsageError("--axis: unknown method '" + options.axis + "' (exact or sampled)");
  request.set_axis_exact_max_base(options.axis_exact_max_base);
  request.set_axis_samples(options.axis_samples);
  request.set_slab_margin(options.slab_margin);
  if (!(options.crystal_cutoff >= 0))
    throw UsageError("--crystal-cutoff: " + std::to_string(options.crystal_cutoff) + " must be positive");
  if (!(options.crystal_bond >= -1 && options.crystal_bond <= 1))
    throw UsageError("--crystal-bond: " + std::to_string(options.crystal_bond) + " must lie in [-1, 1]");
  request.set_crystal_cutoff(options.crystal_cutoff);
  request.set_crystal_bond(options.crystal_bond);
  request.set_crystal_min_bonds(options.crystal_min_bonds);
  return request;
}

CLI::App* addAnalyzeCommand(CLI::App& app, AnalyzeOptions& options) {
  CLI::App* cmd = app.add_subcommand("analyze", "Analyse configurations from a file and write the analysis as JSON");
  cmd->add_option("-i,--input", options.input, "Configuration file: length-delimited binary (.pb) or JSON")->required();
  cmd->add_option("-o,--output", options.output, "Output JSON file (default: standard output)");
  cmd->add_option("--only", options.only,
                  "Comma-separated descriptors to compute; all: every one the store keeps (default: all but "
                  "crystallinity; pair_distribution only when named)")
      ->delimiter(',')
      ->check(CLI::IsMember(descriptorNames()));
  cmd->add_option("--axis", options.axis, "Main-axis method")->check(CLI::IsMember({"exact", "sampled"}));
  cmd->add_option("--axis-exact-max-base", options.axis_exact_max_base,
                  "With --axis sampled: bases above this many particles are sampled (0: default 64)");
  cmd->add_option("--axis-samples", options.axis_samples, "Triangles drawn per sampled axis (0: default 4096)");
  cmd->add_option("--slab-margin", options.slab_margin,
                  "Packing-fraction slab margin from base top and free surface, in σ (0: default 2)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--crystal-cutoff", options.crystal_cutoff, "Crystallinity: neighbour cut-off in σ (0: default 1.30)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--crystal-bond", options.crystal_bond,
                  "Crystallinity: solid-like bond threshold on normalised q6·q6* (0: default 0.7)")
      ->check(CLI::Range(-1.0, 1.0));
  cmd->add_option("--crystal-min-bonds", options.crystal_min_bonds,
                  "Crystallinity: solid-like bonds that make a sphere crystalline (0: default 7)");
  cmd->add_flag("--pretty", options.pretty, "Indented JSON");
  return cmd;
}

int runAnalyze(const AnalyzeOptions& options) {
  const auto log = spdlog::get("arches-analyzer") ? spdlog::get("arches-analyzer") : spdlog::default_logger();
  v1::AnalysisRequest request;
  try {
    request = requestFromOptions(options);
  } catch (const UsageError& e) {
    log->error("{}", e.what());
    return kExitUsage;
  }

  std::vector<v1::Configuration> configs;
  try {
    configs = schema::readConfigurations(options.input);
  } catch (const std::exception& e) {  // DecodeError, or an I/O error naming the file
    log->error("cannot read input: {}", e.what());
    return kExitUnreadableInput;
  }

  Analyzer analyzer;
  v1::Analysis analysis;
  std::string json = configs.size() > 1 ? "[\n" : "";
  for (std::size_t k = 0; k < configs.size(); ++k) {
    try {
      analyzer.analyze(configs[k], request, analysis);
    } catch (const schema::InvalidConfiguration& e) {
      log->error("'{}' configuration {}: {}", options.input, k, e.what());
      return kExitInvalidConfiguration;
    }
    if (k > 0) json += ",\n";
    std::string object = schema::toJson(analysis, options.pretty);
    while (!object.empty() && object.back() == '\n') object.pop_back();
    json += object;
  }
  json += configs.size() > 1 ? "\n]\n" : "\n";

  if (options.output.empty()) {
    std::cout << json << std::flush;
    if (!std::cout) {
      log->error("cannot write to standard output");
      return kExitOutput;
    }
  } else {
    std::ofstream out(options.output, std::ios::binary | std::ios::trunc);
    out << json;
    out.close();
    if (!out) {
      log->error("cannot write output file '{}'", options.output);
      return kExitOutput;
    }
  }
  log->info("analysed {} configuration(s) from '{}'", configs.size(), options.input);
  return kExitOk;
}

}  // namespace arches::analyzer::cli
