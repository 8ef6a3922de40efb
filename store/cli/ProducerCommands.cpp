// arches-store replay and feed: both produce one stream of configurations for the workers (from
// the database, from files) and wait for the store to confirm it; and frames, which prepares a
// file still being written for feed.
#include <unistd.h>

#include <ctime>
#include <fstream>
#include <iostream>
#include <random>

#include <spdlog/spdlog.h>
#include <zmq.hpp>

#include "StoreCommands.h"
#include "arches/schema/ConfigurationIO.h"
#include "arches/schema/ConfigurationValidator.h"
#include "arches/transport/RequestSpec.h"
#include "arches/transport/ShutdownSignal.h"

namespace arches::store::cli {

namespace {
// How a producer's stream ended, for its one-line report.
std::string outcome(const transport::ProducerSummary& summary) {
  if (summary.no_worker)
    return ", INTERRUPTED: no analyzer worker took the configurations within --timeout; nothing more was sent";
  if (summary.interrupted)
    return std::string(", INTERRUPTED: end not announced, the analysis stays incomplete") +
           (summary.confirmed ? " (every item sent is stored)" : " (some items sent are not confirmed stored)");
  return summary.complete ? ", complete" : ", NOT confirmed by the store";
}
}  // namespace

void ProducerArgs::addOptions(CLI::App& command) {
  command
      .add_option("--request", request, "descriptor groups: all,states,bridges,geometry,tetrahedra,phi,crystallinity")
      ->capture_default_str();
  command.add_option("--bind", producer.work_endpoint, "PUSH endpoint to bind; workers connect")->capture_default_str();
  command.add_option("--control", producer.control_endpoint, "the store's control endpoint")->capture_default_str();
  command.add_option("--stream-id", producer.stream_id, "stream id (default: generated)");
  command
      .add_option("--timeout", timeout_s,
                  "seconds to wait for a worker to take each configuration, and for the store to confirm the stream")
      ->capture_default_str();
}

transport::ProducerOptions ProducerArgs::resolve(v1::StreamKind kind, const std::string& generated_prefix,
                                                 const std::string& producer_name,
                                                 const std::string& description) const {
  transport::ProducerOptions p = producer;
  if (p.stream_id.empty()) {
    std::random_device rd;
    p.stream_id = generated_prefix + "-" + std::to_string(std::time(nullptr)) + "-" + std::to_string(::getpid()) + "-" +
                  std::to_string(rd() % 100000);
  }
  p.kind = kind;
  p.request = transport::parseRequestSpec(request);
  p.producer_name = producer_name;
  p.description = description;
  p.completion_timeout = std::chrono::milliseconds(static_cast<std::int64_t>(timeout_s * 1000));
  p.worker_timeout = p.completion_timeout;
  p.security = transport::loadSecurity(security);
  return p;
}

int reportStream(const std::string& verb, const std::string& stream_id, const transport::ProducerSummary& summary) {
  std::cout << verb << " " << stream_id << ": " << summary.items << " configurations sent, analysis_id "
            << summary.analysis_id << outcome(summary) << ", " << summary.resent << " re-sent\n";
  return summary.complete ? kExitOk : kExitIncomplete;
}

CLI::App* ReplayCommand::add(CLI::App& app) {
  // Replays bind their own port so they can run beside a live generator on the default one.
  args_.producer.work_endpoint = transport::kDefaultReplayEndpoint;
  auto* cmd = app.add_subcommand("replay", "send stored configurations to analyzer workers under a new analysis id");
  cmd->add_option("--db", db_, "SQLite database file")->capture_default_str();
  cmd->add_option("--run", run_, "only this run");
  cmd->add_option("--cycles", cycles_, "inclusive cycle range a:b (a: or :b open)");
  cmd->add_option("--where", selection_.where, "boolean SQL over the configuration_stats view, values as :p1, :p2 ...");
  cmd->add_option("--param", selection_.params, "value of :p1, :p2 ... (repeat)");
  args_.addOptions(*cmd);
  cmd->add_option("--max-message-bytes", max_bytes_, "largest frame accepted")->capture_default_str();
  transport::addSecurityOptions(*cmd, args_.security, transport::kBinds | transport::kStoreClient);
  return cmd;
}

int ReplayCommand::run() {
  transport::ShutdownSignal::install();
  if (!run_.empty()) selection_.run_id = run_;
  if (!cycles_.empty()) parseCycleRange(cycles_, selection_);
  Database db(db_, Database::Mode::ReadOnly);
  args_.producer.sockets.max_message_bytes = max_bytes_;
  const transport::ProducerOptions p =
      args_.resolve(v1::STREAM_KIND_REPLAY, "replay", std::string("arches-store replay ") + ARCHES_VERSION,
                    "replay of " + selection_.describe() + " from " + db_);
  zmq::context_t context(1);
  transport::Producer producer(context, p);
  spdlog::info("[replay] stream {}: {} on {}", p.stream_id, p.description, p.work_endpoint);
  std::uint64_t matched = 0;
  try {
    forEachSelected(db, selection_, [&](const StoredConfiguration& c) {
      ++matched;
      producer.send(c.raw);
    });
  } catch (const transport::Interrupted& e) {
    spdlog::error("[replay] {}", e.what());
  }
  const transport::ProducerSummary summary = producer.finish();
  if (matched == 0) spdlog::warn("[replay] the selection matched no configuration");
  return reportStream("replay", p.stream_id, summary);
}

CLI::App* FeedCommand::add(CLI::App& app) {
  auto* cmd = app.add_subcommand("feed", "stream configuration files into the pipeline as one stream");
  cmd->add_option("-i,--input", inputs_, "length-delimited Configuration file (repeat)")->required();
  args_.addOptions(*cmd);
  transport::addSecurityOptions(*cmd, args_.security, transport::kBinds | transport::kStoreClient);
  return cmd;
}

// Streams configuration files (length-delimited, as arches-generator writes them) into the
// pipeline as one stream, e.g. to analyse and store runs made without --stream.
int FeedCommand::run() {
  transport::ShutdownSignal::install();
  const transport::ProducerOptions p =
      args_.resolve(v1::STREAM_KIND_RUN, "feed", std::string("arches-store feed ") + ARCHES_VERSION,
                    "feed of " + std::to_string(inputs_.size()) + " file(s)");
  zmq::context_t context(1);
  transport::Producer producer(context, p);
  try {
    for (const auto& path : inputs_) {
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
  return reportStream("feed", p.stream_id, producer.finish());
}

CLI::App* FramesCommand::add(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "frames", "print how many complete configurations a file holds (a last one still being written is left out)");
  cmd->add_option("-i,--input", input_, "length-delimited Configuration file")->required();
  cmd->add_option("--from", from_, "with --output: the first configuration copied (0-based)")->capture_default_str();
  cmd->add_option("-o,--output", output_, "copy the complete configurations from --from on, byte for byte, here");
  return cmd;
}

int FramesCommand::run() {
  std::size_t count = 0;
  if (output_.empty()) {
    count = schema::copyCompleteFrames(input_, from_, nullptr);
  } else {
    std::ofstream out(output_, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write '" + output_ + "'");
    count = schema::copyCompleteFrames(input_, from_, &out);
    out.close();
    if (!out) throw std::runtime_error("cannot write '" + output_ + "'");
  }
  std::cout << count << std::endl;
  return kExitOk;
}

}  // namespace arches::store::cli
