// ShakingDropAndRoll: bottom-up sweeps of bounded drop-and-roll turns with destabilisation.
#include "arches/generator/ShakingDropAndRoll.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace arches::generator {

namespace {

// A turn counts as a move (destabilising what rests on the mover) when the centre shifts by more
// than this many contact tolerances. Below about 1e-3, re-snapping a mutually supported pair that
// already sits at σ shifts it by rounding alone and the pair would destabilise itself forever;
// above 1, a sphere could stay recorded on a support it no longer touches.
constexpr double kMoveThreshold = 1e-3;

}  // namespace

void validate(const ShakingDropAndRollOptions& o) {
  if (!(o.path_budget > 0))
    throw InvalidGeometry("drop-and-roll path budget δ = " + std::to_string(o.path_budget) + " σ must be positive");
  if (o.max_sweeps < 1)
    throw InvalidGeometry("drop-and-roll sweep cap " + std::to_string(o.max_sweeps) + " must be positive");
}

ShakingDropAndRoll::ShakingDropAndRoll(Packing& packing, DropAndRoll& engine, ShakingDropAndRollOptions options)
    : packing_(packing), engine_(engine), options_(options) {
  validate(options_);
}

void ShakingDropAndRoll::setSupports(int mobile, const SupportIds& s, std::vector<SupportIds>& supports) {
  supports[static_cast<std::size_t>(mobile)] = s;
  for (int j : s)
    if (j >= 0) dependents_[static_cast<std::size_t>(j)].push_back(mobile);
}

void ShakingDropAndRoll::clearSupports(int mobile, std::vector<SupportIds>& supports) {
  SupportIds& s = supports[static_cast<std::size_t>(mobile)];
  for (int j : s) {
    if (j < 0) continue;
    auto& d = dependents_[static_cast<std::size_t>(j)];
    const auto it = std::find(d.begin(), d.end(), mobile);
    if (it != d.end()) {
      *it = d.back();
      d.pop_back();
    }
  }
  s = {kUnstableId, kUnstableId, kUnstableId};
}

double ShakingDropAndRoll::height(int mobile) const { return packing_.position(mobile).z(); }

void ShakingDropAndRoll::orderSweep() {
  // Bottom-up order, ties by id: the order is a parameter of the physics (docs/physics.md §2), so it
  // is pinned down exactly rather than left to the container.
  std::sort(current_.begin(), current_.end(), [&](int a, int b) {
    const double za = height(a), zb = height(b);
    return za < zb || (za == zb && a < b);
  });
}

void ShakingDropAndRoll::requeue(int mobile) {
  const auto m = static_cast<std::size_t>(mobile);
  if (queued_[m]) return;
  queued_[m] = 1;
  next_.push_back(mobile);
}

ShakingDropAndRollReport ShakingDropAndRoll::run(std::vector<SupportIds>& supports, const TurnObserver& observer) {
  const std::size_t n_mobile = packing_.mobileCount();
  if (supports.size() != n_mobile)
    throw std::invalid_argument("drop and roll: " + std::to_string(supports.size()) + " support triples for " +
                                std::to_string(n_mobile) + " mobile spheres");
  ShakingDropAndRollReport report;
  dependents_.assign(packing_.size(), {});
  queued_.assign(n_mobile, 0);
  current_.clear();
  next_.clear();
  for (std::size_t m = 0; m < n_mobile; ++m) {
    const SupportIds s = supports[m];
    if (s[0] == kUnstableId) {
      queued_[m] = 1;
      next_.push_back(static_cast<int>(m));
    } else {
      supports[m] = {kUnstableId, kUnstableId, kUnstableId};
      setSupports(static_cast<int>(m), s, supports);
    }
  }
  const double moved_threshold = kMoveThreshold * engine_.options().contact_tolerance * packing_.sigma();
  while (!next_.empty() && report.sweeps < options_.max_sweeps) {
    std::swap(current_, next_);
    next_.clear();
    orderSweep();
    for (int m : current_) queued_[static_cast<std::size_t>(m)] = 0;
    ++report.sweeps;
    for (const int m : current_) {
      const Vec3 before = packing_.position(m);
      const TurnResult turn = engine_.move(m, options_.path_budget);
      ++report.turns;
      report.segments += static_cast<std::size_t>(turn.segments);
      report.path_length += turn.path_length;
      // Compare positions, not the path length: a zero-length event or the engine's final snap
      // onto the supports shifts the centre by up to ~2 tolerances, which would leave a resting
      // sphere's recorded contact beyond the tolerance. Shifts at rounding level must not count
      // (kMoveThreshold).
      if ((packing_.position(m) - before).norm() > moved_threshold) {
        // Everything resting on the mover has lost a support; it moves again in the next sweep.
        auto& resting = dependents_[static_cast<std::size_t>(m)];
        while (!resting.empty()) {
          const int d = resting.back();
          clearSupports(d, supports);  // removes d from `resting` too
          ++report.destabilised;
          requeue(d);
        }
      }
      if (turn.status == TurnStatus::Stable)
        setSupports(m, turn.supports, supports);
      else
        requeue(m);
      if (observer) observer(m, turn);
    }
  }
  report.unstable = 0;
  for (const auto& s : supports) report.unstable += s[0] == kUnstableId;
  return report;
}

}  // namespace arches::generator
