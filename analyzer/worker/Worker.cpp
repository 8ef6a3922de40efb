// Worker loop: receive, check, analyse, deliver.
#include "Worker.h"

#include <unistd.h>

#include <spdlog/spdlog.h>

#include "arches/analyzer/Analyzer.h"
#include "arches/schema/ConfigurationIO.h"
#include "arches/schema/ConfigurationValidator.h"
#include "arches/transport/Envelope.h"
#include "arches/transport/ShutdownSignal.h"

namespace arches::analyzer {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using transport::RejectedMessage;

namespace {
std::string defaultName() {
  char host[256] = {0};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  return std::string(host[0] ? host : "worker") + ":" + std::to_string(::getpid());
}

bool emptyRequest(const v1::AnalysisRequest& r) {
  return !r.sphere_states() && !r.bridges() && !r.bridge_geometry() && !r.tetrahedra() && !r.packing_fraction() &&
         !r.crystallinity() && !r.pair_distribution();
}
}  // namespace

Worker::Worker(zmq::context_t& context, WorkerOptions options)
    : options_(std::move(options)),
      input_(transport::makeSocket(context, zmq::socket_type::pull, options_.sockets)),
      output_(transport::makeSocket(context, zmq::socket_type::push, options_.sockets)) {
  if (options_.inputs.empty()) throw std::invalid_argument("a worker needs at least one input endpoint");
  if (options_.name.empty()) options_.name = defaultName();
  // Results already analysed are worth waiting for at shutdown.
  output_.set(zmq::sockopt::linger, 5000);
  const auto& producer_keys = options_.security.producer_keys;
  if (producer_keys.size() > 1 && producer_keys.size() != options_.inputs.size())
    throw std::invalid_argument(
        "give one --producer-key for all inputs or one per --input: " + std::to_string(producer_keys.size()) +
        " keys for " + std::to_string(options_.inputs.size()) + " inputs");
  for (std::size_t i = 0; i < options_.inputs.size(); ++i) {
    std::optional<std::string> key;
    if (!producer_keys.empty()) key = producer_keys[producer_keys.size() == 1 ? 0 : i];
    transport::connectSocket(input_, options_.inputs[i], options_.security, key, "--producer-key");
  }
  transport::connectSocket(output_, options_.results, options_.security, options_.security.store_key, "--store-key");
  spdlog::info("[worker {}] pulling from {} input(s), results to {}", options_.name, options_.inputs.size(),
               options_.results);
}

bool Worker::deliver(zmq::message_t frame) {
  // Blocks while the store is away (its queue full); a signal ends the wait.
  for (;;) {
    try {
      if (output_.send(frame, zmq::send_flags::dontwait)) return true;
    } catch (const zmq::error_t& e) {
      if (!transport::isInterrupted(e)) throw;
    }
    if (transport::ShutdownSignal::requested()) return false;
    zmq::pollitem_t items[] = {{output_.handle(), 0, ZMQ_POLLOUT, 0}};
    try {
      zmq::poll(items, 1, milliseconds(100));
    } catch (const zmq::error_t& e) {
      if (!transport::isInterrupted(e)) throw;
    }
  }
}

WorkerStats Worker::run() {
  WorkerStats stats;
  Analyzer analyzer;
  v1::Configuration config;
  const auto started = Clock::now();
  auto last_work = started, last_stats = started;
  while (!transport::ShutdownSignal::requested()) {
    if (options_.max_items > 0 && stats.analysed >= options_.max_items) break;
    const auto now = Clock::now();
    if (options_.idle_exit.count() > 0 && now - last_work > options_.idle_exit) {
      spdlog::info("[worker {}] idle for {} ms: exiting", options_.name, options_.idle_exit.count());
      break;
    }
    if (options_.stats_interval.count() > 0 && now - last_stats >= options_.stats_interval) {
      const double wall = std::chrono::duration<double>(now - started).count();
      spdlog::info("[worker {}] {} analysed ({:.2f}/s, busy {:.0f}%), rejected: {}", options_.name, stats.analysed,
                   static_cast<double>(stats.analysed) / wall, 100 * stats.busy_seconds / wall, rejections_.summary());
      last_stats = now;
    }
    zmq::message_t frame;
    try {
      if (!input_.recv(frame, zmq::recv_flags::dontwait)) {
        zmq::pollitem_t items[] = {{input_.handle(), 0, ZMQ_POLLIN, 0}};
        zmq::poll(items, 1, milliseconds(100));
        continue;
      }
    } catch (const zmq::error_t& e) {
      if (transport::isInterrupted(e)) continue;
      throw;
    }
    ++stats.received;
    last_work = Clock::now();
    v1::Envelope out;
    try {
      if (frame.more()) throw RejectedMessage("malformed", "multipart message on the work socket");
      v1::Envelope in = transport::decode(frame, options_.sockets.max_message_bytes, v1::Envelope::kWork);
      v1::WorkItem& work = *in.mutable_work();
      if (work.stream_id().empty()) throw RejectedMessage("inconsistent", "work item with an empty stream_id");
      try {
        schema::parseBinary(work.configuration().data(), work.configuration().size(), config,
                            "work item configuration");
      } catch (const schema::DecodeError& e) {
        throw RejectedMessage("invalid-configuration", e.what());
      }
      const v1::AnalysisRequest request = emptyRequest(work.request()) ? defaultRequest() : work.request();
      auto* result = out.mutable_result();
      const auto t0 = Clock::now();
      try {
        analyzer.analyze(config, request, *result->mutable_analysis());
      } catch (const schema::InvalidConfiguration& e) {
        throw RejectedMessage("invalid-configuration",
                              "stream " + work.stream_id() + " item " + std::to_string(work.item()) + ": " + e.what());
      } catch (const std::exception& e) {
        // Bad input never takes a worker down: whatever the analyzer throws is this item's problem.
        throw RejectedMessage("analysis-failed",
                              "stream " + work.stream_id() + " item " + std::to_string(work.item()) + ": " + e.what());
      }
      stats.busy_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
      result->set_stream_id(work.stream_id());
      result->set_item(work.item());
      result->set_kind(work.kind());
      result->set_worker(options_.name);
      result->set_allocated_configuration(work.release_configuration());
    } catch (const RejectedMessage& why) {
      rejections_.record("work", why);
      while (frame.more() && input_.recv(frame, zmq::recv_flags::dontwait)) {
      }
      continue;
    }
    if (!deliver(transport::encode(out))) break;
    ++stats.analysed;
  }
  stats.rejected = rejections_.total();
  stats.wall_seconds = std::chrono::duration<double>(Clock::now() - started).count();
  spdlog::info("[worker {}] stopped: {} received, {} analysed in {:.2f} s busy / {:.2f} s wall, rejected: {}",
               options_.name, stats.received, stats.analysed, stats.busy_seconds, stats.wall_seconds,
               rejections_.summary());
  return stats;
}

}  // namespace arches::analyzer
