// Endpoint syntax checks and the loopback test used to warn about exposed binds.
#include "arches/transport/Endpoints.h"

#include <stdexcept>

namespace arches::transport {

namespace {
bool startsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}
}  // namespace

void checkEndpointSyntax(const std::string& endpoint) {
  const auto sep = endpoint.find("://");
  if (sep == std::string::npos || sep + 3 >= endpoint.size())
    throw std::invalid_argument("endpoint '" + endpoint + "' is not of the form transport://address");
  const std::string scheme = endpoint.substr(0, sep);
  if (scheme != "tcp" && scheme != "ipc" && scheme != "inproc")
    throw std::invalid_argument("endpoint '" + endpoint + "' uses transport '" + scheme +
                                "'; expected tcp, ipc or inproc");
  if (scheme == "tcp" && endpoint.find(':', sep + 3) == std::string::npos)
    throw std::invalid_argument("tcp endpoint '" + endpoint + "' has no port");
}

bool isLoopback(const std::string& endpoint) {
  if (startsWith(endpoint, "ipc://") || startsWith(endpoint, "inproc://")) return true;
  if (!startsWith(endpoint, "tcp://")) return false;
  const std::string host = endpoint.substr(6, endpoint.rfind(':') - 6);
  return startsWith(host, "127.") || host == "localhost" || host == "[::1]" || host == "::1";
}

}  // namespace arches::transport
