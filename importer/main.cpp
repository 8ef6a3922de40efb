// arches-import: LAMMPS / LIGGGHTS dumps and extended XYZ into arches Configuration files.
// Argument parsing and logging only; the work is in arches_importer and cli/ImportCommand.cpp.
#include <exception>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "ImportCommand.h"

int main(int argc, char** argv) {
  namespace cli = arches::importer::cli;
  auto log = spdlog::stderr_color_mt("arches-import");
  log->set_pattern("%n: %l: %v");
  log->set_level(spdlog::level::warn);
  spdlog::set_default_logger(log);

  CLI::App app{"arches-import: other codes' sphere packings into arches Configuration files, supports inferred"};
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "Log progress to standard error");
  cli::ImportCommandOptions options;
  cli::addImportOptions(app, options);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? cli::kExitOk : cli::kExitUsage;
  }
  if (verbose) log->set_level(spdlog::level::info);
  try {
    return cli::runImport(options);
  } catch (const std::exception& e) {
    log->error("internal error: {}", e.what());
    return cli::kExitInternal;
  }
}
