// The ZAP handler (ZeroMQ's authentication protocol, RFC 27) of one context: a thread that
// answers the CURVE handshakes of the sockets a process binds, admitting only client public keys
// on that socket's allow list (the zguide's "Ironhouse" pattern). It also watches each socket's
// failed handshakes (a client with the wrong server key, a plain-text peer), so every refused
// peer is counted and logged under the owner's Rejections, never stored.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <zmq.hpp>

#include "arches/transport/Rejections.h"

namespace arches::transport {

class Authenticator;

// Keeps one socket's allow list registered. Destroy it after the socket it guards closes.
class Admission {
 public:
  Admission(std::shared_ptr<Authenticator> authenticator, std::string domain);
  ~Admission();
  Admission(const Admission&) = delete;
  Admission& operator=(const Admission&) = delete;

 private:
  std::shared_ptr<Authenticator> authenticator_;
  std::string domain_;
};

class Authenticator : public std::enable_shared_from_this<Authenticator> {
 public:
  // The handler of `context`, started on first use; it stops when the last Admission ends.
  static std::shared_ptr<Authenticator> of(zmq::context_t& context);
  ~Authenticator();
  Authenticator(const Authenticator&) = delete;
  Authenticator& operator=(const Authenticator&) = delete;

  // Makes `socket` (not yet bound, CURVE server options set) admit only `keys` (Z85): sets its
  // ZAP domain and starts watching its handshakes. Refusals are recorded in `rejections` (which
  // must outlive the Admission) as "unauthenticated" or "handshake", on socket `label`.
  std::unique_ptr<Admission> admit(zmq::socket_t& socket, std::set<std::string> keys, std::string label,
                                   Rejections& rejections);

  std::uint64_t admitted() const { return admitted_; }
  std::uint64_t refused() const { return refused_; }

 private:
  friend class Admission;
  struct Domain {
    std::set<std::string> keys;
    std::string label;
    Rejections* rejections;
    std::string monitor_endpoint;
  };
  explicit Authenticator(zmq::context_t& context);
  void start();
  void forget(const std::string& domain);
  void loop();
  void answer(zmq::socket_t& zap);

  zmq::context_t& context_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> admitted_{0};
  std::atomic<std::uint64_t> refused_{0};
  std::mutex mutex_;
  std::map<std::string, Domain> domains_;
  std::uint64_t next_domain_ = 0;
  std::string start_error_;
};

}  // namespace arches::transport
