// Who may talk to whom: the CURVE keys of a process and the policy applied to every socket it
// binds or connects.
//
// - With a key pair (--curve-key), every socket is encrypted and authenticated: a bound socket
//   is a CURVE server admitting only the client keys of --curve-allow; a connecting socket
//   checks the server's key (--store-key, --producer-key). Loopback included.
// - Without keys, loopback and ipc endpoints are plain text (one user's machine), and any
//   endpoint other hosts can reach is refused unless --plaintext says so explicitly (logged).
#pragma once

#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <zmq.hpp>

#include "arches/transport/Authenticator.h"
#include "arches/transport/CurveKeys.h"
#include "arches/transport/Rejections.h"

namespace arches::transport {

struct Security {
  std::optional<CurveKeyPair> own;         // this process's key pair
  std::set<std::string> allowed;           // client keys admitted by the sockets it binds
  std::optional<std::string> store_key;    // public key of the store (results, control)
  std::vector<std::string> producer_keys;  // public keys of the producers a worker pulls from
  bool plaintext = false;                  // accept unauthenticated peers beyond loopback
};

// Binds `endpoint` under the policy above. A CURVE server stays guarded while the returned
// Admission lives (nullptr for plain text); keep it at least as long as the socket.
std::unique_ptr<Admission> bindSocket(zmq::context_t& context, zmq::socket_t& socket, const std::string& endpoint,
                                      const Security& security, const std::string& label, Rejections& rejections);
// Connects to `endpoint` whose server key is `server_key`; `key_option` names the option that
// gives it, for the error when it is missing.
void connectSocket(zmq::socket_t& socket, const std::string& endpoint, const Security& security,
                   const std::optional<std::string>& server_key, const std::string& key_option);

// The key files named on a command line, read by loadSecurity().
struct SecurityFiles {
  std::string key;                         // --curve-key
  std::string allow;                       // --curve-allow
  std::string store_key;                   // --store-key
  std::vector<std::string> producer_keys;  // --producer-key
  bool plaintext = false;                  // --plaintext
};

enum SecurityRole : unsigned {
  kBinds = 1,          // binds sockets: --curve-allow
  kStoreClient = 2,    // connects to the store: --store-key
  kProducerClient = 4  // connects to producers: --producer-key
};
void addSecurityOptions(CLI::App& command, SecurityFiles& files, unsigned roles);
// Reads and checks every named file (KeyError naming the file), and the combination of options
// (std::invalid_argument).
Security loadSecurity(const SecurityFiles& files);

}  // namespace arches::transport
