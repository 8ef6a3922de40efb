// arches-store: the pipeline's SQLite store. `serve` receives analysed results; `replay` sends
// stored configurations back to analyzer workers under a new analysis id; `feed` streams files;
// `frames` counts (and slices) a file still being written; `export` writes a configuration for OVITO; `summary` prints
// what the database holds; `track` follows bridges through time; `keygen` makes CURVE keys. Each lives in cli/; this
// file only registers, parses and maps errors to exit codes.
#include <functional>
#include <stdexcept>
#include <utility>
#include <vector>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "StoreCommands.h"

int main(int argc, char** argv) {
  namespace cli = arches::store::cli;
  spdlog::set_default_logger(spdlog::stderr_color_mt("arches-store"));
  spdlog::set_pattern("[%Y-%m-%d %H:%M:%S.%e] [%^%l%$] %v");
  CLI::App app{"arches-store: SQLite store, replay and export for the arches pipeline"};
  app.footer(
      "Exit codes: 0 done (serve: stopped by a signal or --exit-after-streams); 1 a database, file or socket error; "
      "2 bad arguments; 3 replay/feed: the stream was not confirmed complete (no worker or store within --timeout, "
      "or interrupted). Logs and errors go to stderr, one line each; replay, feed, frames, export, summary, track "
      "and keygen print their results on stdout.");
  app.set_config("--config", "", "read options from a TOML/INI file ([subcommand] sections), e.g. endpoints");
  app.set_version_flag("--version", std::string(ARCHES_VERSION));
  app.require_subcommand(1);

  cli::ServeCommand serve;
  cli::ReplayCommand replay;
  cli::ExportCommand exporter;
  cli::FeedCommand feed;
  cli::FramesCommand frames;
  cli::TrackCommand track;
  cli::KeygenCommand keygen;
  cli::SummaryCommand summary;
  const std::vector<std::pair<CLI::App*, std::function<int()>>> commands = {
      {serve.add(app), [&] { return serve.run(); }},       {replay.add(app), [&] { return replay.run(); }},
      {exporter.add(app), [&] { return exporter.run(); }}, {feed.add(app), [&] { return feed.run(); }},
      {track.add(app), [&] { return track.run(); }},       {keygen.add(app), [&] { return keygen.run(); }},
      {summary.add(app), [&] { return summary.run(); }},   {frames.add(app), [&] { return frames.run(); }}};

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? cli::kExitOk : cli::kExitUsage;
  }
  try {
    for (const auto& [command, run] : commands)
      if (command->parsed()) return run();
  } catch (const std::invalid_argument& e) {  // bad keys, security settings, tracking rule, request list
    spdlog::error("[arches-store] {}", e.what());
    return cli::kExitUsage;
  } catch (const std::exception& e) {
    spdlog::error("[arches-store] {}", e.what());
    return cli::kExitFailure;
  }
  return cli::kExitUsage;
}
