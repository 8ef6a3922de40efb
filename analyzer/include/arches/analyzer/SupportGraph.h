// Which support slots are mutual (i rests on j and j rests on i): the relation that defines
// arches, computed once per configuration and shared by the statistics and the bridge finder.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "arches/analyzer/ConfigurationView.h"

namespace arches::analyzer {

// State α of a sphere is the number of its three supports that it supports in turn (0..3);
// an unstabilised sphere has α = kUnstabilisedAlpha and is left out of every statistic.
inline constexpr std::int32_t kUnstabilisedAlpha = -1;

class SupportGraph {
 public:
  // O(N): for every slot, three comparisons against the supporter's own slots.
  void compute(const ConfigurationView& view);

  std::int32_t nMobile() const { return static_cast<std::int32_t>(alpha_.size()); }
  // α per mobile sphere, or kUnstabilisedAlpha.
  std::span<const std::int32_t> alpha() const { return alpha_; }
  // Whether slot k (0..2) of sphere i is a mutual support.
  bool isMutual(std::int32_t i, int k) const { return (mutual_mask_[i] >> k) & 1u; }
  std::uint8_t mutualMask(std::int32_t i) const { return mutual_mask_[i]; }
  std::int32_t nUnstabilised() const { return n_unstabilised_; }
  // Number of mutual pairs (each counted once): Σα / 2.
  std::int64_t nMutualPairs() const { return n_mutual_pairs_; }

 private:
  std::vector<std::int32_t> alpha_;
  std::vector<std::uint8_t> mutual_mask_;
  std::int32_t n_unstabilised_ = 0;
  std::int64_t n_mutual_pairs_ = 0;
};

}  // namespace arches::analyzer
