// Supports from contacts: the lowest-first rule, then the fewest mutual supports (SupportInference.h).
#include "arches/importer/SupportInference.h"

#include <algorithm>
#include <optional>

#include "arches/core/Ids.h"
#include "arches/core/SupportForces.h"

namespace arches::importer {

namespace {

using Triple = std::array<std::int32_t, 3>;

class LowestFirst {
 public:
  LowestFirst(std::span<const Vec3> centres, const PeriodicBox& box) : centres_(centres), box_(box) {}

  // Sphere i's contacts (sphere ids) ordered lowest contact point first, ties by id.
  void order(std::size_t i, const std::vector<std::int32_t>& others, std::vector<std::int32_t>& out) {
    keyed_.clear();
    for (std::int32_t j : others) {
      const Vec3 d = separation(i, j);
      keyed_.emplace_back(-d.z() / d.norm(), j);
    }
    std::sort(keyed_.begin(), keyed_.end());
    out.clear();
    for (const auto& [key, j] : keyed_) out.push_back(j);
  }

  // The first prefix of `ordered` (skipping `excluded`) whose frictionless balance carries the
  // weight: its three (largest) positive forces, ids ascending.
  std::optional<Triple> solve(std::size_t i, const std::vector<std::int32_t>& ordered,
                              const std::vector<std::int32_t>& excluded) {
    normals_.clear();
    ids_.clear();
    for (std::int32_t j : ordered) {
      if (std::find(excluded.begin(), excluded.end(), j) != excluded.end()) continue;
      normals_.push_back(separation(i, j).normalized());
      ids_.push_back(j);
      // Fewer than three normals never carry the weight (rank 3 is needed without the floor).
      if (normals_.size() < 3) continue;
      solveSupportForces(normals_, forces_);
      if (!carriesWeight(forces_)) continue;
      std::vector<int> active = forces_.active;
      std::sort(active.begin(), active.end(), [&](int a, int b) {
        return forces_.force[static_cast<std::size_t>(a)] > forces_.force[static_cast<std::size_t>(b)];
      });
      if (active.size() < 3) continue;  // rank 3 means three positive forces; kept as a guard
      Triple t{};
      for (std::size_t q = 0; q < 3; ++q) t[q] = ids_[static_cast<std::size_t>(active[q])];
      std::sort(t.begin(), t.end());
      return t;
    }
    return std::nullopt;
  }

 private:
  Vec3 separation(std::size_t i, std::int32_t j) const {
    return box_.minimumImage(centres_[i] - centres_[static_cast<std::size_t>(j)]);
  }
  std::span<const Vec3> centres_;
  const PeriodicBox& box_;
  std::vector<std::pair<double, std::int32_t>> keyed_;
  std::vector<Vec3> normals_;
  std::vector<std::int32_t> ids_;
  SupportForces forces_;
};

bool lists(const Triple& t, std::int32_t id) { return t[0] == id || t[1] == id || t[2] == id; }

}  // namespace

InferredSupports inferSupports(std::span<const Vec3> centres, std::int32_t n_mobile, const PeriodicBox& box,
                               std::span<const std::pair<std::int32_t, std::int32_t>> contacts, FrictionPolicy policy) {
  const auto n = static_cast<std::size_t>(n_mobile);
  std::vector<std::vector<std::int32_t>> touching(n);
  std::vector<char> on_floor(n, 0);
  for (const auto& [a, b] : contacts) {
    if (b == kFloorId) {
      if (a < n_mobile) on_floor[static_cast<std::size_t>(a)] = 1;
      continue;
    }
    if (a < n_mobile) touching[static_cast<std::size_t>(a)].push_back(b);
    if (b < n_mobile) touching[static_cast<std::size_t>(b)].push_back(a);
  }
  InferredSupports out;
  out.supports.assign(n, {kUnstableId, kUnstableId, kUnstableId});
  out.kind.assign(n, SupportKind::Rattler);
  LowestFirst rule(centres, box);
  std::vector<std::vector<std::int32_t>> ordered(n);
  std::vector<std::vector<std::int32_t>> excluded(n);

  // Pass 1: every sphere on the lowest prefix of its contacts that holds it.
  for (std::size_t i = 0; i < n; ++i) {
    if (on_floor[i]) {
      out.supports[i] = {kFloorId, kFloorId, kFloorId};
      out.kind[i] = SupportKind::Floor;
      continue;
    }
    if (touching[i].empty()) continue;
    rule.order(i, touching[i], ordered[i]);
    if (const auto t = rule.solve(i, ordered[i], excluded[i])) {
      out.supports[i] = *t;
      out.kind[i] = SupportKind::Balanced;
    } else {
      out.kind[i] = SupportKind::FrictionHeld;
    }
  }

  // Pass 2: two spheres that support each other stay so only if neither is held without the
  // other. Of the two ways to free the pair (each sphere re-solved without the other), the one
  // whose new supports form fewer new mutual pairs wins, the lower sphere on a tie (for it the
  // other is a support from above, a wedge, where for the higher one it is a support from below).
  // A new mutual pair is resolved in turn; every change only adds an exclusion, so it ends.
  const auto isBalanced = [&](std::size_t i) { return out.kind[i] == SupportKind::Balanced; };
  const auto mutualPairs = [&](std::size_t i, const Triple& t) {
    int pairs = 0;
    for (std::int32_t s : t)
      pairs += s >= 0 && s < n_mobile && isBalanced(static_cast<std::size_t>(s)) &&
               lists(out.supports[static_cast<std::size_t>(s)], static_cast<std::int32_t>(i));
    return pairs;
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (!isBalanced(i)) continue;
      for (std::int32_t j_id : out.supports[i]) {
        if (j_id < 0 || j_id >= n_mobile) continue;
        const auto j = static_cast<std::size_t>(j_id);
        if (!isBalanced(j) || !lists(out.supports[j], static_cast<std::int32_t>(i))) continue;
        const bool i_lower = centres[i].z() < centres[j].z() || (centres[i].z() == centres[j].z() && i < j);
        const std::size_t lower = i_lower ? i : j, higher = i_lower ? j : i;
        struct Option {
          std::size_t sphere, without;
          std::optional<Triple> supports;
          int new_pairs = 0;
        };
        Option options[2] = {{lower, higher, {}, 0}, {higher, lower, {}, 0}};
        for (Option& o : options) {
          excluded[o.sphere].push_back(static_cast<std::int32_t>(o.without));
          o.supports = rule.solve(o.sphere, ordered[o.sphere], excluded[o.sphere]);
          excluded[o.sphere].pop_back();
          if (o.supports) o.new_pairs = mutualPairs(o.sphere, *o.supports);
        }
        const Option* best = nullptr;
        for (const Option& o : options)
          if (o.supports && (!best || o.new_pairs < best->new_pairs)) best = &o;
        if (!best) continue;  // neither is held without the other: a true mutual support
        excluded[best->sphere].push_back(static_cast<std::int32_t>(best->without));
        out.supports[best->sphere] = *best->supports;
        changed = true;
        break;  // i's supports may have changed: look at them again on the next sweep
      }
    }
  }

  for (std::size_t i = 0; i < n; ++i) {
    switch (out.kind[i]) {
      case SupportKind::Floor:
        ++out.counts.floor;
        break;
      case SupportKind::Balanced:
        ++out.counts.balanced;
        break;
      case SupportKind::Rattler:
        ++out.counts.rattlers;
        break;
      case SupportKind::FrictionHeld:
        ++out.counts.friction_held;
        if (touching[i].size() <= 2) ++out.counts.friction_held_with_two_or_fewer;
        if (policy == FrictionPolicy::Nearest && ordered[i].size() >= 3) {
          Triple t{ordered[i][0], ordered[i][1], ordered[i][2]};
          std::sort(t.begin(), t.end());
          out.supports[i] = t;
        }
        break;
    }
  }
  return out;
}

}  // namespace arches::importer
