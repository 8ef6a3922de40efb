// Mutual-support detection: slot k of sphere i is mutual when its supporter lists i back.
#include "arches/analyzer/SupportGraph.h"

namespace arches::analyzer {

void SupportGraph::compute(const ConfigurationView& view) {
  const std::int32_t n = view.nMobile();
  alpha_.resize(n);
  mutual_mask_.resize(n);
  n_unstabilised_ = 0;
  std::int64_t alpha_sum = 0;
  for (std::int32_t i = 0; i < n; ++i) {
    if (!view.isStabilised(i)) {
      alpha_[i] = kUnstabilisedAlpha;
      mutual_mask_[i] = 0;
      ++n_unstabilised_;
      continue;
    }
    const std::int32_t* s = view.supports(i);
    std::uint8_t mask = 0;
    for (int k = 0; k < 3; ++k) {
      if (!view.isMobile(s[k])) continue;
      const std::int32_t* t = view.supports(s[k]);
      if (t[0] == i || t[1] == i || t[2] == i) mask |= static_cast<std::uint8_t>(1u << k);
    }
    mutual_mask_[i] = mask;
    alpha_[i] = (mask & 1) + ((mask >> 1) & 1) + ((mask >> 2) & 1);
    alpha_sum += alpha_[i];
  }
  n_mutual_pairs_ = alpha_sum / 2;
}

}  // namespace arches::analyzer
