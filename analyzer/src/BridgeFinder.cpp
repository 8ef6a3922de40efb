// Union-find over mutual pairs, deterministic relabelling, and the paper's base sets.
#include "arches/analyzer/BridgeFinder.h"

#include <algorithm>
#include <numeric>

namespace arches::analyzer {

std::int32_t BridgeFinder::find(std::int32_t i) {
  while (parent_[i] != i) {
    parent_[i] = parent_[parent_[i]];  // path halving
    i = parent_[i];
  }
  return i;
}

void BridgeFinder::compute(const ConfigurationView& view, const SupportGraph& graph) {
  const std::int32_t n = view.nMobile();
  parent_.resize(n);
  comp_size_.assign(n, 1);
  std::iota(parent_.begin(), parent_.end(), 0);
  for (std::int32_t i = 0; i < n; ++i) {
    const std::uint8_t mask = graph.mutualMask(i);
    if (mask == 0) continue;
    const std::int32_t* s = view.supports(i);
    for (int k = 0; k < 3; ++k) {
      if (!((mask >> k) & 1u) || s[k] < i) continue;  // each pair once
      std::int32_t a = find(i), b = find(s[k]);
      if (a == b) continue;
      if (comp_size_[a] < comp_size_[b]) std::swap(a, b);
      parent_[b] = a;
      comp_size_[a] += comp_size_[b];
    }
  }

  // Each root with its smallest member (the ascending scan meets that member first), then sorted
  // "largest first, ties by smallest member".
  roots_.clear();
  root_label_.resize(n);
  for (std::int32_t i = 0; i < n; ++i) parent_[i] = find(i);
  std::vector<std::uint8_t>& seen = unstabilised_;  // reused as scratch before it is filled
  seen.assign(n, 0);
  for (std::int32_t i = 0; i < n; ++i) {
    const std::int32_t r = parent_[i];
    if (!seen[r]) {
      seen[r] = 1;
      root_label_[r] = static_cast<std::uint32_t>(i);  // smallest member, until labels are known
      roots_.push_back(r);
    }
  }
  // std::sort on a total order (no ties left) instead of stable_sort, which would allocate.
  std::sort(roots_.begin(), roots_.end(), [this](std::int32_t a, std::int32_t b) {
    if (comp_size_[a] != comp_size_[b]) return comp_size_[a] > comp_size_[b];
    return root_label_[a] < root_label_[b];
  });
  const auto nb = static_cast<std::uint32_t>(roots_.size());
  member_offsets_.resize(nb + 1);
  member_offsets_[0] = 0;
  for (std::uint32_t l = 0; l < nb; ++l) {
    root_label_[roots_[l]] = l;
    member_offsets_[l + 1] = member_offsets_[l] + static_cast<std::uint32_t>(comp_size_[roots_[l]]);
  }

  // Members, ascending within each bridge (counting sort by label over an ascending scan).
  label_.resize(n);
  members_.resize(n);
  std::vector<std::int32_t>& fill = comp_size_;  // reused: next free slot per label
  fill.resize(std::max<std::size_t>(fill.size(), nb));
  for (std::uint32_t l = 0; l < nb; ++l) fill[l] = static_cast<std::int32_t>(member_offsets_[l]);
  for (std::int32_t i = 0; i < n; ++i) {
    const std::uint32_t l = root_label_[parent_[i]];
    label_[i] = l;
    members_[fill[l]++] = i;
  }

  // Base sets, and the per-bridge flags.
  base_.clear();
  base_offsets_.resize(nb + 1);
  base_offsets_[0] = 0;
  pairs_.resize(nb);
  unstabilised_.resize(nb);
  string_like_.resize(nb);
  const auto alpha = graph.alpha();
  for (std::uint32_t l = 0; l < nb; ++l) {
    const auto begin = base_.size();
    std::int32_t alpha_sum = 0, alpha_max = 0;
    bool lone_unstable = false;
    for (std::uint32_t m = member_offsets_[l]; m < member_offsets_[l + 1]; ++m) {
      const std::int32_t i = members_[m];
      if (!view.isStabilised(i)) {
        lone_unstable = true;  // cannot be mutual with anyone, so it is alone in its bridge
        continue;
      }
      alpha_sum += alpha[i];
      alpha_max = std::max(alpha_max, alpha[i]);
      const std::int32_t* s = view.supports(i);
      for (int k = 0; k < 3; ++k) {
        const std::int32_t id = s[k];
        if (view.isMobile(id)) {
          if (label_[id] == l) continue;  // a member
          if (view.isStabilised(id)) {
            const std::int32_t* t = view.supports(id);
            bool rests_on_bridge = false;
            for (int q = 0; q < 3; ++q) rests_on_bridge |= view.isMobile(t[q]) && label_[t[q]] == l;
            if (rests_on_bridge) continue;  // supported by the bridge: not part of its base
          }
        }
        base_.push_back(id);
      }
    }
    std::sort(base_.begin() + static_cast<std::ptrdiff_t>(begin), base_.end());
    base_.erase(std::unique(base_.begin() + static_cast<std::ptrdiff_t>(begin), base_.end()), base_.end());
    base_offsets_[l + 1] = static_cast<std::uint32_t>(base_.size());
    const std::uint32_t size = member_offsets_[l + 1] - member_offsets_[l];
    const std::uint32_t nbase = base_offsets_[l + 1] - base_offsets_[l];
    pairs_[l] = static_cast<std::uint32_t>(alpha_sum / 2);
    unstabilised_[l] = lone_unstable ? 1 : 0;
    string_like_[l] = (size >= 2 && pairs_[l] == size - 1 && alpha_max <= 2 && nbase == size + 2) ? 1 : 0;
  }
}

}  // namespace arches::analyzer
