// EventChain: straight event chains under gravity among hard spheres, a floor and a frozen base.
#include "arches/generator/EventChain.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace arches::generator {

namespace {

// Moves shorter than this (σ) count towards a jam; a thousand in a row end the chain.
constexpr double kStalledMove = 1e-12;
constexpr int kMaxStalledMoves = 1000;

std::string text(double v) { return std::to_string(v); }

}  // namespace

void EventChainReport::add(const EventChainReport& o) {
  chains += o.chains;
  events += o.events;
  passes += o.passes;
  base_reversals += o.base_reversals;
  floor_reversals += o.floor_reversals;
  lifts += o.lifts;
  jammed_chains += o.jammed_chains;
  displacement += o.displacement;
}

void validate(const EventChainOptions& o) {
  if (!(o.temperature > 0 && std::isfinite(o.temperature)))
    throw InvalidGeometry("event-chain temperature " + text(o.temperature) + " must be positive and finite");
  if (!(o.chain_length > 0 && std::isfinite(o.chain_length)))
    throw InvalidGeometry("event-chain length " + text(o.chain_length) + " σ must be positive and finite");
  if (!(o.displacement_per_sphere >= 0 && std::isfinite(o.displacement_per_sphere)))
    throw InvalidGeometry("event-chain displacement per sphere " + text(o.displacement_per_sphere) +
                          " σ must be finite and non-negative");
  if (!(o.max_segment > 0 && o.max_segment <= 4))
    throw InvalidGeometry("event-chain search segment " + text(o.max_segment) + " σ must lie in (0, 4]");
}

EventChain::EventChain(Packing& packing, CellList& cells) : packing_(packing), cells_(cells), sigma_(packing.sigma()) {}

EventChain::Hit EventChain::nearestHit(int self, const Vec3& p, ChainDirection direction, double reach) const {
  const int d = static_cast<int>(direction);
  const int axis = d / 2;
  const double sign = (d & 1) ? -1.0 : 1.0;
  const double sigma2 = sigma_ * sigma_;
  const PeriodicBox& box = packing_.box();
  const double side[2] = {box.lx, box.ly};
  // Every sphere that can be met within `reach` has an image whose centre is ahead by at most
  // reach + σ along the axis and within σ across it: the box searched.
  Vec3 centre = p, half(sigma_, sigma_, sigma_);
  centre[axis] += sign * 0.5 * (reach + sigma_);
  half[axis] = 0.5 * (reach + sigma_);
  Hit best{reach, -1};
  cells_.forEachInBox(centre, half, [&](int j) {
    if (j == self) return;
    const Vec3& q = packing_.position(j);
    // Across the axis: minimum image (boxes are at least 2σ wide, so at most one image of j lies
    // within σ across). Along it: the nearest image ahead, a in (0, L] for a periodic axis
    // (stored centres lie in [0, L), so one shift suffices); an image level with or behind the
    // centre is receding, never met.
    double across2 = 0, ahead = 0;
    for (int k = 0; k < 3; ++k) {
      double dk = q[k] - p[k];
      if (k == axis) {
        ahead = sign * dk;
        if (k < 2 && ahead <= 0) ahead += side[k];
        continue;
      }
      if (k < 2) dk = oneBoxImage(dk, side[k], 0.5 * side[k]);
      across2 += dk * dk;
    }
    if (!(ahead > 0) || across2 >= sigma2) return;
    // Contact where the separation reaches σ: ahead − √(σ² − across²). Negative only for a
    // rounding-level overlap with a sphere ahead: met at once, so it cannot deepen.
    const double s = std::max(0.0, ahead - std::sqrt(sigma2 - across2));
    if (s < best.distance) best = {s, j};
  });
  return best;
}

void EventChain::chain(Random& random, int sphere, ChainDirection direction, double length,
                       const EventChainOptions& options, EventChainReport& report) {
  ++report.chains;
  const double floor_z = sigma_ / 2;
  const double lift_scale = options.temperature * sigma_;  // mean distance to a lift: 1 / (βmg)
  const double max_segment = options.max_segment * sigma_;
  int active = sphere;
  int dir = static_cast<int>(direction);
  double remaining = length * sigma_;
  int stalled = 0;
  enum class Stop { SearchEnd, Sphere, Base, Floor, Lift };
  while (remaining > 0) {
    ++report.events;
    const int axis = dir / 2;
    const double sign = (dir & 1) ? -1.0 : 1.0;
    Vec3 p = packing_.position(active);
    double step = std::min(remaining, max_segment);
    Stop stop = Stop::SearchEnd;
    if (dir == static_cast<int>(ChainDirection::PlusZ)) {
      // The weight's factor objects to rising at rate βmg per unit length: an exponential
      // distance, drawn afresh for every segment (memoryless, so this is the same law).
      const double lift = -std::log1p(-random.uniform()) * lift_scale;
      if (lift < step) step = lift, stop = Stop::Lift;
    } else if (dir == static_cast<int>(ChainDirection::MinusZ)) {
      const double to_floor = std::max(0.0, p.z() - floor_z);
      if (to_floor <= step) step = to_floor, stop = Stop::Floor;
    }
    const Hit hit = nearestHit(active, p, static_cast<ChainDirection>(dir), step);
    if (hit.id >= 0) {
      step = hit.distance;
      stop = packing_.isBase(hit.id) ? Stop::Base : Stop::Sphere;
    }
    p[axis] += sign * step;
    if (stop == Stop::Floor) p.z() = floor_z;  // exactly on the floor, never below by rounding
    packing_.setPosition(active, p);           // wraps x and y
    cells_.move(active, packing_.position(active));
    remaining -= step;
    report.displacement += step;
    if (step < kStalledMove * sigma_) {
      if (++stalled > kMaxStalledMoves) {
        ++report.jammed_chains;
        return;
      }
    } else {
      stalled = 0;
    }
    switch (stop) {
      case Stop::SearchEnd:
        break;
      case Stop::Sphere:
        ++report.passes;
        active = hit.id;
        break;
      case Stop::Base:
        ++report.base_reversals;
        dir ^= 1;
        break;
      case Stop::Floor:
        ++report.floor_reversals;
        dir ^= 1;
        break;
      case Stop::Lift:
        ++report.lifts;
        dir = static_cast<int>(ChainDirection::MinusZ);
        break;
    }
  }
}

std::size_t EventChain::chainsFor(const EventChainOptions& options, std::size_t mobile) {
  const double chains =
      std::round(options.displacement_per_sphere * static_cast<double>(mobile) / options.chain_length);
  return std::max<std::size_t>(1, static_cast<std::size_t>(chains));
}

EventChainReport EventChain::run(Random& random, const EventChainOptions& options, std::size_t chains) {
  validate(options);
  EventChainReport report;
  const std::size_t n_mobile = packing_.mobileCount();
  if (n_mobile == 0) return report;
  const auto n_base = static_cast<int>(packing_.baseCount());
  for (std::size_t c = 0; c < chains; ++c) {
    const auto m = static_cast<int>(random.uniform() * static_cast<double>(n_mobile));
    const auto d = static_cast<ChainDirection>(static_cast<int>(random.uniform() * 6));
    chain(random, n_base + m, d, options.chain_length, options, report);
  }
  return report;
}

EventChainReport EventChain::compress(Random& random, const EventChainOptions& options) {
  validate(options);
  return run(random, options, chainsFor(options, packing_.mobileCount()));
}

}  // namespace arches::generator
