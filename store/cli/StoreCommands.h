// The subcommands of arches-store, one file each; main.cpp only registers and dispatches them.
// Each command adds its options to the app, then run() does the work and returns an exit code.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "StoreService.h"
#include "arches/analyzer/BridgeTracker.h"
#include "arches/store/BridgeTracking.h"
#include "arches/store/ReplaySelection.h"
#include "arches/transport/Producer.h"
#include "arches/transport/Security.h"

namespace arches::store::cli {

// Exit codes of every subcommand (also in --help and docs/pipeline.md).
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;     // a database, file or socket error
inline constexpr int kExitUsage = 2;       // bad arguments (also bad keys, rule or request list)
inline constexpr int kExitIncomplete = 3;  // replay/feed: the stream was not confirmed complete

class ServeCommand {
 public:
  CLI::App* add(CLI::App& app);
  int run();

 private:
  StoreOptions options_;
  std::size_t max_bytes_ = transport::kDefaultMaxMessageBytes;
  std::int64_t batch_ms_ = 250, resend_ms_ = 2000, quarantine_ms_ = 30000;
  transport::SecurityFiles security_;
  bool track_ = false;
  analyzer::TrackerOptions rule_;
};

// What replay and feed share: the producer's endpoints, stream id, request, timeout and keys.
struct ProducerArgs {
  transport::ProducerOptions producer;
  transport::SecurityFiles security;
  std::string request = "all";
  double timeout_s = 600;
  void addOptions(CLI::App& command);
  // Fills in what the options imply; `generated_prefix` names the stream when no id was given.
  transport::ProducerOptions resolve(v1::StreamKind kind, const std::string& generated_prefix,
                                     const std::string& producer_name, const std::string& description) const;
};
// Prints the stream's one-line outcome on stdout; returns kExitOk or kExitIncomplete.
int reportStream(const std::string& verb, const std::string& stream_id, const transport::ProducerSummary& summary);

class ReplayCommand {
 public:
  CLI::App* add(CLI::App& app);
  int run();

 private:
  std::string db_ = "data/arches.db", cycles_, run_;
  ProducerArgs args_;
  ReplaySelection selection_;
  std::size_t max_bytes_ = transport::kDefaultMaxMessageBytes;
};

class FeedCommand {
 public:
  CLI::App* add(CLI::App& app);
  int run();

 private:
  std::vector<std::string> inputs_;
  ProducerArgs args_;
};

// The complete configurations of a file that may still be being written, counted (and from a
// given one on, copied byte for byte), so that a run in progress can be fed in parts.
class FramesCommand {
 public:
  CLI::App* add(CLI::App& app);
  int run();

 private:
  std::string input_, output_;
  std::size_t from_ = 0;
};

class ExportCommand {
 public:
  CLI::App* add(CLI::App& app);
  int run();

 private:
  std::string db_ = "data/arches.db", run_, format_ = "lammps", out_;
  std::uint64_t sequence_ = 0;
  std::int64_t analysis_ = 0;
  std::vector<std::uint32_t> labels_;
};

class SummaryCommand {
 public:
  CLI::App* add(CLI::App& app);
  int run();

 private:
  std::string db_ = "data/arches.db", run_;
};

class TrackCommand {
 public:
  CLI::App* add(CLI::App& app);
  int run();

 private:
  std::string db_ = "data/arches.db", run_;
  TrackingRequest request_;
};

class KeygenCommand {
 public:
  CLI::App* add(CLI::App& app);
  int run();

 private:
  std::string dir_ = "keys";
  std::vector<std::string> names_;
  bool overwrite_ = false;
};

}  // namespace arches::store::cli
