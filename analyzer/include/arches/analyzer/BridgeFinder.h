// Bridges (arches) of a packing: clusters of mutually stable spheres and their base particles,
// following Pugnaloni & Barker. Shaped like freud's Cluster: compute(), then getters.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "arches/analyzer/ConfigurationView.h"
#include "arches/analyzer/SupportGraph.h"

namespace arches::analyzer {

// A bridge is a connected component of the mutual-stability graph; every mobile sphere is in
// exactly one, one-particle bridges included. Labels are 0-based and sorted by size (largest
// first), ties broken by the smallest member index, so they depend only on the graph, never on
// the order of the support slots or on how union-find happened to merge.
//
// The base of a bridge is every particle (mobile sphere, base sphere or the FLOOR) that supports
// at least one member, is not a member, and is supported by no member (the paper's definition:
// a particle resting on the bridge does not hold it up, even if it touches it from above).
//
// An unstabilised sphere (supports UNSTABLE) cannot be mutual with anything: it is its own
// one-sphere bridge with an empty base, flagged unstabilised().
class BridgeFinder {
 public:
  void compute(const ConfigurationView& view, const SupportGraph& graph);

  std::uint32_t numBridges() const { return static_cast<std::uint32_t>(member_offsets_.size() - 1); }
  // Bridge label of every mobile sphere.
  std::span<const std::uint32_t> labels() const { return label_; }
  // Members of a bridge, ascending.
  std::span<const std::int32_t> members(std::uint32_t label) const {
    return {members_.data() + member_offsets_[label], members_.data() + member_offsets_[label + 1]};
  }
  // Base particle ids, ascending (FLOOR = -1 first when present).
  std::span<const std::int32_t> base(std::uint32_t label) const {
    return {base_.data() + base_offsets_[label], base_.data() + base_offsets_[label + 1]};
  }
  std::uint32_t size(std::uint32_t label) const { return member_offsets_[label + 1] - member_offsets_[label]; }
  std::uint32_t mutualPairs(std::uint32_t label) const { return pairs_[label]; }
  bool unstabilised(std::uint32_t label) const { return unstabilised_[label] != 0; }
  // A chain: n ≥ 2 members joined as a path (n - 1 bonds, none with more than two) resting on
  // n + 2 base particles — two under each end and one under each middle member.
  bool stringLike(std::uint32_t label) const { return string_like_[label] != 0; }

 private:
  std::int32_t find(std::int32_t i);

  std::vector<std::int32_t> parent_;
  std::vector<std::int32_t> comp_size_;
  std::vector<std::uint32_t> root_label_;
  std::vector<std::int32_t> roots_;
  std::vector<std::uint32_t> label_;
  std::vector<std::uint32_t> member_offsets_{0};
  std::vector<std::int32_t> members_;
  std::vector<std::uint32_t> base_offsets_{0};
  std::vector<std::int32_t> base_;
  std::vector<std::uint32_t> pairs_;
  std::vector<std::uint8_t> unstabilised_;
  std::vector<std::uint8_t> string_like_;
};

}  // namespace arches::analyzer
