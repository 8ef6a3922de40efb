// Counts and logs every message a service refuses, by reason, so bad input is visible in the
// logs and in the exit summary but never stops the service.
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

namespace arches::transport {

// Why a received frame was refused; the category is the counter's key, the message the detail.
struct RejectedMessage : std::runtime_error {
  RejectedMessage(std::string category_, const std::string& detail)
      : std::runtime_error(detail), category(std::move(category_)) {}
  std::string category;  // e.g. "oversized", "undecodable", "inconsistent"
};

class Rejections {
 public:
  explicit Rejections(std::string service) : service_(std::move(service)) {}
  // Logs "[<service>] rejected <category> on <socket>: <detail>" and counts it.
  void record(const std::string& socket, const RejectedMessage& why);
  std::uint64_t total() const;
  std::uint64_t count(const std::string& category) const;
  std::map<std::string, std::uint64_t> byCategory() const;
  std::string summary() const;  // "oversized=1 undecodable=3" or "none"

 private:
  std::string service_;
  mutable std::mutex mutex_;
  std::map<std::string, std::uint64_t> counts_;
};

}  // namespace arches::transport
