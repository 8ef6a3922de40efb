// Rejection log and counters.
#include "arches/transport/Rejections.h"

#include <spdlog/spdlog.h>

namespace arches::transport {

void Rejections::record(const std::string& socket, const RejectedMessage& why) {
  std::uint64_t n;
  {
    std::lock_guard lock(mutex_);
    n = ++counts_[why.category];
  }
  // The first few of each kind in full, then every 1000th, so a flood cannot fill the disk.
  if (n <= 20 || n % 1000 == 0)
    spdlog::warn("[{}] rejected {} on {} (#{}): {}", service_, why.category, socket, n, why.what());
}

std::uint64_t Rejections::total() const {
  std::lock_guard lock(mutex_);
  std::uint64_t sum = 0;
  for (const auto& [k, v] : counts_) sum += v;
  return sum;
}

std::uint64_t Rejections::count(const std::string& category) const {
  std::lock_guard lock(mutex_);
  const auto it = counts_.find(category);
  return it == counts_.end() ? 0 : it->second;
}

std::map<std::string, std::uint64_t> Rejections::byCategory() const {
  std::lock_guard lock(mutex_);
  return counts_;
}

std::string Rejections::summary() const {
  std::lock_guard lock(mutex_);
  if (counts_.empty()) return "none";
  std::string out;
  for (const auto& [k, v] : counts_) {
    if (!out.empty()) out += ' ';
    out += k + "=" + std::to_string(v);
  }
  return out;
}

}  // namespace arches::transport
