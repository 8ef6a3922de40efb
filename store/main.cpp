// arches-store: the pipeline's SQLite store. `serve` receives analysed results; `replay` sends
// stored configurations back to analyzer workers under a new analysis id; `export` writes a
// configuration for OVITO; `summary` prints what the database holds; `keygen` makes CURVE keys.
#include <fstream>
#include <iostream>
#include <random>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "arches/schema/ConfigurationIO.h"
#include "arches/schema/ConfigurationValidator.h"
#include "arches/store/Exporter.h"
#include "arches/store/BridgeTracking.h"
#include "arches/store/ReplaySelection.h"
#include "arches/store/Schema.h"
#include "arches/store/StoreService.h"
#include "arches/store/StoreSummary.h"
#include "arches/transport/Producer.h"
#include "arches/transport/RequestSpec.h"
#include "arches/transport/Security.h"
#include "arches/transport/ShutdownSignal.h"

namespace {

using namespace arches;

// Exit codes (also in --help and docs/pipeline.md).
constexpr int kExitFailure = 1;     // database, file or socket error
constexpr int kExitUsage = 2;       // bad arguments
constexpr int kExitIncomplete = 3;  // replay/feed: the stream was not confirmed complete

int serve(store::StoreOptions options) {
  transport::ShutdownSignal::install();
  zmq::context_t context(1);
  store::StoreService service(context, std::move(options));
  service.run();
  // A signal is the ordinary way to stop a store, so it is not a failure.
  return 0;
}

// How a producer's stream ended, for its one-line report.
std::string outcome(const transport::ProducerSummary& summary) {
  if (summary.no_worker) return ", INTERRUPTED: no analyzer worker took the configurations within --timeout; nothing more was sent";
  if (summary.interrupted)
    return std::string(", INTERRUPTED: end not announced, the analysis stays incomplete") +
           (summary.confirmed ? " (every item sent is stored)" : " (some items sent are not confirmed stored)");
  return summary.complete ? ", complete" : ", NOT confirmed by the store";
}

struct ReplayArgs {
  std::string db = "data/arches.db";
  std::string cycles;
  std::string request = "all";
  transport::ProducerOptions producer;
  transport::SecurityFiles security;
  store::ReplaySelection selection;
  std::string run;
  double timeout_s = 600;
};

int replay(ReplayArgs& args) {
  transport::ShutdownSignal::install();
  if (!args.run.empty()) args.selection.run_id = args.run;
  if (!args.cycles.empty()) store::parseCycleRange(args.cycles, args.selection);
  store::Database db(args.db, store::Database::Mode::ReadOnly);
  auto& p = args.producer;
  if (p.stream_id.empty()) {
    std::random_device rd;
    p.stream_id = "replay-" + std::to_string(std::time(nullptr)) + "-" + std::to_string(::getpid()) + "-" +
                  std::to_string(rd() % 100000);
  }
  p.kind = v1::STREAM_KIND_REPLAY;
  p.request = transport::parseRequestSpec(args.request);
  p.producer_name = std::string("arches-store replay ") + ARCHES_VERSION;
  p.description = "replay of " + args.selection.describe() + " from " + args.db;
  p.completion_timeout = std::chrono::milliseconds(static_cast<std::int64_t>(args.timeout_s * 1000));
  p.worker_timeout = p.completion_timeout;
  p.security = transport::loadSecurity(args.security);
  zmq::context_t context(1);
  transport::Producer producer(context, p);
  spdlog::info("[replay] stream {}: {} on {}", p.stream_id, p.description, p.work_endpoint);
  std::uint64_t matched = 0;
  try {
    store::forEachSelected(db, args.selection, [&](const store::StoredConfiguration& c) {
      ++matched;
      producer.send(c.raw);
    });
  } catch (const transport::Interrupted& e) {
    spdlog::error("[replay] {}", e.what());
  }
  const transport::ProducerSummary summary = producer.finish();
  if (matched == 0) spdlog::warn("[replay] the selection matched no configuration");
  std::cout << "replay " << p.stream_id << ": " << summary.items << " configurations sent, analysis_id "
            << summary.analysis_id << outcome(summary) << ", " << summary.resent << " re-sent\n";
  return summary.complete ? 0 : kExitIncomplete;
}

struct FeedArgs {
  std::vector<std::string> inputs;
  std::string request = "all";
  transport::ProducerOptions producer;
  transport::SecurityFiles security;
  double timeout_s = 600;
};

int track(const std::string& db_path, const std::string& run, store::TrackingRequest& request) {
  if (!run.empty()) request.run_id = run;
  (void)analyzer::BridgeTracker(request.rule);  // a bad rule is a usage error, before any write
  store::Database db(db_path);
  store::migrate(db);
  const auto start = std::chrono::steady_clock::now();
  const auto summaries = store::trackAnalysis(db, request);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const auto& s : summaries) {
    std::cout << "tracking " << s.tracking_id << ": analysis " << request.analysis_id << " run " << s.run_id << ", "
              << s.frames << " frames, " << s.tracks << " tracks, " << s.events << " events";
    if (s.existed) {
      std::cout << " (tracked before; nothing written)\n";
      continue;
    }
    std::cout << " (";
    bool first = true;
    for (const auto& [kind, n] : s.events_by_kind) {
      std::cout << (first ? "" : " ") << kind << "=" << n;
      first = false;
    }
    std::cout << ")\n";
  }
  spdlog::info("[track] {} run(s) in {:.2f} s (min size {}, threshold {})", summaries.size(), seconds,
               request.rule.min_size, request.rule.threshold);
  return 0;
}

struct KeygenArgs {
  std::string dir = "keys";
  std::vector<std::string> names;
  bool overwrite = false;
};

// One CURVE key pair per name: NAME.key (secret, 0600) and NAME.pub in the directory.
int keygen(const KeygenArgs& args) {
  for (const auto& name : args.names) {
    const auto files = transport::writeKeyPair(transport::generateKeyPair(), args.dir, name, args.overwrite);
    std::cout << name << ": " << files.pair.string() << " (secret) " << files.public_key.string() << " (public)\n";
  }
  return 0;
}

// Streams configuration files (length-delimited, as arches-generator writes them) into the
// pipeline as one stream, e.g. to analyse and store runs made without --stream.
int feed(FeedArgs& args) {
  transport::ShutdownSignal::install();
  auto& p = args.producer;
  if (p.stream_id.empty())
    p.stream_id = "feed-" + std::to_string(std::time(nullptr)) + "-" + std::to_string(::getpid());
  p.kind = v1::STREAM_KIND_RUN;
  p.request = transport::parseRequestSpec(args.request);
  p.producer_name = std::string("arches-store feed ") + ARCHES_VERSION;
  p.description = "feed of " + std::to_string(args.inputs.size()) + " file(s)";
  p.completion_timeout = std::chrono::milliseconds(static_cast<std::int64_t>(args.timeout_s * 1000));
  p.worker_timeout = p.completion_timeout;
  p.security = transport::loadSecurity(args.security);
  zmq::context_t context(1);
  transport::Producer producer(context, p);
  try {
    for (const auto& path : args.inputs) {
      schema::DelimitedReader reader(path);
      v1::Configuration config;
      while (reader.next(config)) {
        schema::validate(config);  // refuse to feed what every worker would reject
        producer.send(schema::serializeDeterministic(config));
      }
    }
  } catch (const transport::Interrupted& e) {
    spdlog::error("[feed] {}", e.what());
  }
  const transport::ProducerSummary summary = producer.finish();
  std::cout << "feed " << p.stream_id << ": " << summary.items << " configurations sent, analysis_id "
            << summary.analysis_id << outcome(summary) << ", " << summary.resent << " re-sent\n";
  return summary.complete ? 0 : kExitIncomplete;
}

struct ExportArgs {
  std::string db = "data/arches.db";
  std::string run;
  std::uint64_t sequence = 0;
  std::int64_t analysis = 0;
  std::string format = "lammps";
  std::string out;
};

int exportConfiguration(const ExportArgs& args) {
  store::Database db(args.db, store::Database::Mode::ReadOnly);
  const auto data = store::loadForExport(db, args.run, args.sequence,
                                         args.analysis > 0 ? std::optional<std::int64_t>(args.analysis) : std::nullopt);
  std::ofstream file;
  if (!args.out.empty()) {
    file.open(args.out);
    if (!file) throw std::runtime_error("cannot write '" + args.out + "'");
  }
  std::ostream& out = args.out.empty() ? std::cout : file;
  if (args.format == "lammps") store::writeLammpsDump(out, data);
  else store::writeExtendedXyz(out, data);
  if (!args.out.empty()) spdlog::info("[export] {}#{} (analysis {}) written to {}", args.run, args.sequence, data.analysis_id, args.out);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("arches-store"));
  spdlog::set_pattern("[%Y-%m-%d %H:%M:%S.%e] [%^%l%$] %v");
  CLI::App app{"arches-store: SQLite store, replay and export for the arches pipeline"};
  app.footer("Exit codes: 0 done (serve: stopped by a signal or --exit-after-streams); 1 a database, file or socket error; "
             "2 bad arguments; 3 replay/feed: the stream was not confirmed complete (no worker or store within --timeout, "
             "or interrupted). Logs and errors go to stderr, one line each; replay, feed, export and summary print their "
             "results on stdout.");
  app.set_config("--config", "", "read options from a TOML/INI file ([subcommand] sections), e.g. endpoints");
  app.set_version_flag("--version", std::string(ARCHES_VERSION));
  app.require_subcommand(1);

  store::StoreOptions serve_options;
  std::size_t max_bytes = transport::kDefaultMaxMessageBytes;
  std::int64_t batch_ms = 250, resend_ms = 2000, quarantine_ms = 30000;
  auto* serve_cmd = app.add_subcommand("serve", "receive analysed results and store them");
  serve_cmd->add_option("--db", serve_options.database_path, "SQLite database file")->capture_default_str();
  serve_cmd->add_option("--results", serve_options.result_endpoint, "PULL endpoint to bind for worker results")->capture_default_str();
  serve_cmd->add_option("--control", serve_options.control_endpoint, "ROUTER endpoint to bind for producers")->capture_default_str();
  serve_cmd->add_option("--batch", serve_options.batch_max_items, "configurations per transaction at most")->capture_default_str();
  serve_cmd->add_option("--batch-ms", batch_ms, "longest a received result waits for its transaction (ms)")->capture_default_str();
  serve_cmd->add_option("--resend-after-ms", resend_ms, "quiet time before missing items are requested again (ms)")->capture_default_str();
  serve_cmd->add_option("--exit-after-streams", serve_options.exit_after_streams, "exit once this many streams are complete (0: never)")->capture_default_str();
  serve_cmd->add_option("--max-message-bytes", max_bytes, "largest frame accepted")->capture_default_str();
  serve_cmd->add_option("--hwm", serve_options.sockets.receive_hwm, "receive high-water mark (messages)")->capture_default_str();
  serve_cmd->add_option("--max-stream-items", serve_options.max_stream_items, "items one stream may declare or send")->capture_default_str();
  serve_cmd->add_option("--max-open-streams", serve_options.max_open_streams, "streams open (not complete) at once")->capture_default_str();
  serve_cmd->add_option("--max-description-bytes", serve_options.max_description_bytes, "longest StreamStart description")->capture_default_str();
  serve_cmd->add_option("--quarantine-ms", quarantine_ms, "how long a result may wait for its stream's StreamStart (ms)")->capture_default_str();
  serve_cmd->add_flag("--allow-extension", serve_options.allow_extension,
                      "let a producer session extend a complete analysis with more items (a finished run resumed with more cycles)");
  transport::SecurityFiles serve_security;
  transport::addSecurityOptions(*serve_cmd, serve_security, transport::kBinds);
  bool serve_track = false;
  analyzer::TrackerOptions serve_rule;
  serve_cmd->add_flag("--track", serve_track, "follow the bridges of each analysis that completes (as `track` does)");
  serve_cmd->add_option("--track-min-size", serve_rule.min_size, "with --track: smallest bridge tracked")->capture_default_str();
  serve_cmd->add_option("--track-threshold", serve_rule.threshold, "with --track: Jaccard overlap that continues a track")->capture_default_str();

  ReplayArgs replay_args;
  // Replays bind their own port so they can run beside a live generator on the default one.
  replay_args.producer.work_endpoint = transport::kDefaultReplayEndpoint;
  std::size_t replay_max_bytes = transport::kDefaultMaxMessageBytes;
  auto* replay_cmd = app.add_subcommand("replay", "send stored configurations to analyzer workers under a new analysis id");
  replay_cmd->add_option("--db", replay_args.db, "SQLite database file")->capture_default_str();
  replay_cmd->add_option("--run", replay_args.run, "only this run");
  replay_cmd->add_option("--cycles", replay_args.cycles, "inclusive cycle range a:b (a: or :b open)");
  replay_cmd->add_option("--where", replay_args.selection.where,
                         "boolean SQL over the configuration_stats view, values as :p1, :p2 ...");
  replay_cmd->add_option("--param", replay_args.selection.params, "value of :p1, :p2 ... (repeat)");
  replay_cmd->add_option("--request", replay_args.request, "descriptor groups: all,states,bridges,geometry,tetrahedra,phi")->capture_default_str();
  replay_cmd->add_option("--bind", replay_args.producer.work_endpoint, "PUSH endpoint to bind; workers connect")->capture_default_str();
  replay_cmd->add_option("--control", replay_args.producer.control_endpoint, "the store's control endpoint")->capture_default_str();
  replay_cmd->add_option("--stream-id", replay_args.producer.stream_id, "stream id (default: generated)");
  replay_cmd->add_option("--timeout", replay_args.timeout_s, "seconds to wait for a worker to take each configuration, and for the store to confirm the stream")->capture_default_str();
  replay_cmd->add_option("--max-message-bytes", replay_max_bytes, "largest frame accepted")->capture_default_str();
  transport::addSecurityOptions(*replay_cmd, replay_args.security, transport::kBinds | transport::kStoreClient);

  ExportArgs export_args;
  auto* export_cmd = app.add_subcommand("export", "write one configuration with its bridge labels for OVITO");
  export_cmd->add_option("--db", export_args.db, "SQLite database file")->capture_default_str();
  export_cmd->add_option("--run", export_args.run, "run id")->required();
  export_cmd->add_option("--sequence", export_args.sequence, "sequence number in the run")->required();
  export_cmd->add_option("--analysis", export_args.analysis, "analysis id (default: the first one)");
  export_cmd->add_option("--format", export_args.format, "lammps or xyz")->check(CLI::IsMember({"lammps", "xyz"}))->capture_default_str();
  export_cmd->add_option("-o,--out", export_args.out, "output file (default: stdout)");

  FeedArgs feed_args;
  auto* feed_cmd = app.add_subcommand("feed", "stream configuration files into the pipeline as one stream");
  feed_cmd->add_option("-i,--input", feed_args.inputs, "length-delimited Configuration file (repeat)")->required();
  feed_cmd->add_option("--request", feed_args.request, "descriptor groups: all,states,bridges,geometry,tetrahedra,phi")->capture_default_str();
  feed_cmd->add_option("--bind", feed_args.producer.work_endpoint, "PUSH endpoint to bind; workers connect")->capture_default_str();
  feed_cmd->add_option("--control", feed_args.producer.control_endpoint, "the store's control endpoint")->capture_default_str();
  feed_cmd->add_option("--stream-id", feed_args.producer.stream_id, "stream id (default: generated)");
  feed_cmd->add_option("--timeout", feed_args.timeout_s, "seconds to wait for a worker to take each configuration, and for the store to confirm the stream")->capture_default_str();
  transport::addSecurityOptions(*feed_cmd, feed_args.security, transport::kBinds | transport::kStoreClient);

  store::TrackingRequest track_args;
  std::string track_db = "data/arches.db", track_run;
  auto* track_cmd = app.add_subcommand("track", "follow bridges through a run's stored configurations: bridge_tracks, bridge_events");
  track_cmd->add_option("--db", track_db, "SQLite database file")->capture_default_str();
  track_cmd->add_option("--analysis", track_args.analysis_id, "analysis id")->required();
  track_cmd->add_option("--run", track_run, "only this run (default: every run of the analysis)");
  track_cmd->add_option("--min-size", track_args.rule.min_size, "smallest bridge tracked (spheres)")->capture_default_str();
  track_cmd->add_option("--threshold", track_args.rule.threshold, "Jaccard overlap |A∩B|/|A∪B| that continues a track, in (0, 1]")->capture_default_str();
  track_cmd->add_flag("--partial", track_args.allow_incomplete, "track an analysis that is not complete yet (what is stored)");

  KeygenArgs keygen_args;
  auto* keygen_cmd = app.add_subcommand("keygen", "make CURVE key pairs: NAME.key (secret, mode 600) and NAME.pub per name");
  keygen_cmd->add_option("names", keygen_args.names, "one key pair per name, e.g. store generator analyzer")->required();
  keygen_cmd->add_option("--dir", keygen_args.dir, "directory to write them to")->capture_default_str();
  keygen_cmd->add_flag("--overwrite", keygen_args.overwrite, "replace existing key files (peers trusting the old keys are locked out)");

  std::string summary_db = "data/arches.db", summary_run;
  auto* summary_cmd = app.add_subcommand("summary", "print runs, analyses and mean descriptors");
  summary_cmd->add_option("--db", summary_db, "SQLite database file")->capture_default_str();
  summary_cmd->add_option("--run", summary_run, "only this run");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitUsage;
  }
  try {
    if (*serve_cmd) {
      serve_options.sockets.max_message_bytes = max_bytes;
      serve_options.batch_max_age = std::chrono::milliseconds(batch_ms);
      serve_options.resend_after = std::chrono::milliseconds(resend_ms);
      serve_options.quarantine_age = std::chrono::milliseconds(quarantine_ms);
      serve_options.security = transport::loadSecurity(serve_security);
      if (serve_track) {
        (void)analyzer::BridgeTracker(serve_rule);  // refuse a bad rule before serving
        serve_options.track = serve_rule;
      }
      return serve(std::move(serve_options));
    }
    if (*replay_cmd) {
      replay_args.producer.sockets.max_message_bytes = replay_max_bytes;
      return replay(replay_args);
    }
    if (*feed_cmd) return feed(feed_args);
    if (*keygen_cmd) return keygen(keygen_args);
    if (*track_cmd) return track(track_db, track_run, track_args);
    if (*export_cmd) return exportConfiguration(export_args);
    if (*summary_cmd) {
      store::Database db(summary_db, store::Database::Mode::ReadOnly);
      store::printSummary(std::cout, db, summary_run.empty() ? std::nullopt : std::optional<std::string>(summary_run));
      return 0;
    }
  } catch (const std::invalid_argument& e) {  // bad keys, security settings, tracking rule, request list
    spdlog::error("[arches-store] {}", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    spdlog::error("[arches-store] {}", e.what());
    return kExitFailure;
  }
  return 0;
}
