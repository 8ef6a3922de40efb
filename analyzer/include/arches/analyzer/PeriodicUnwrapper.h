// Brings one bridge out of the periodic box into a single connected image: members unwrapped
// along their bonds, each base sphere placed next to the member it supports.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "arches/analyzer/BridgeFinder.h"
#include "arches/analyzer/ConfigurationView.h"

namespace arches::analyzer {

// Members are visited breadth first along mutual bonds from the smallest member; each is placed
// at its parent's unwrapped position plus the minimum-image bond (bonds are about σ long, much
// shorter than half the box), so a bridge may be any width, even wider than the box. A bridge
// whose bonds close a loop around the periodic direction has no consistent unwrapping: it is
// flagged wraps() and its geometry is that of the BFS tree, not silently re-centred. The same
// flag is raised when one base particle supports members whose images are a box vector apart
// (bridge plus base wind around the box); that base particle is then put at its image nearest
// the members' centre of mass.
class PeriodicUnwrapper {
 public:
  void compute(const ConfigurationView& view, const SupportGraph& graph, const BridgeFinder& bridges,
               std::uint32_t label);

  // Unwrapped member centres, in the order of bridges.members(label).
  std::span<const Vec3> members() const { return members_; }
  // Unwrapped centres of the base particles that have one (FLOOR has none), in the order of
  // bridges.base(label) with the FLOOR skipped; each is next to a member it supports.
  std::span<const Vec3> base() const { return base_; }
  bool wraps() const { return wraps_; }

 private:
  std::vector<Vec3> members_;
  std::vector<Vec3> base_;
  std::vector<std::int32_t> queue_;
  // Per-sphere scratch: local index + 1 of a member of the current bridge, tagged with a
  // stamp so it never needs clearing between bridges.
  std::vector<std::int32_t> local_;
  std::vector<std::uint32_t> stamp_;
  std::vector<std::uint8_t> placed_;
  std::vector<double> distance_;
  std::uint32_t current_stamp_ = 0;
  bool wraps_ = false;
};

}  // namespace arches::analyzer
