// EventChain: straight event chains under gravity among hard spheres, a floor and a frozen base.
#include "arches/generator/EventChain.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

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
  rebuilds += o.rebuilds;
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
  if (!(o.skin > 0 && o.skin <= 2))
    throw InvalidGeometry("event-chain Verlet skin " + text(o.skin) + " σ must lie in (0, 2]");
}

EventChain::EventChain(Packing& packing, CellList& cells) : packing_(packing), cells_(cells), sigma_(packing.sigma()) {}

namespace {

// Distance to contact with q for a sphere at p moving along `direction`, or a negative value when
// q cannot be met: across the axis the minimum image (boxes are at least 2σ wide, so at most one
// image lies within σ across); along it the nearest image ahead, in (0, L] on a periodic axis
// (stored centres lie in [0, L), so one shift suffices). An image level with or behind p recedes.
// Contact where the separation reaches σ: ahead − √(σ² − across²); below 0 only for a
// rounding-level overlap with a sphere ahead, which is met at once so that it cannot deepen.
template <int kDirection>
inline double contactDistance(const Vec3& p, const Vec3& q, double sigma2, const PeriodicXY& period) {
  constexpr int kAxis = kDirection / 2;
  constexpr double kSign = (kDirection & 1) ? -1.0 : 1.0;
  // x and y by minimum image together, with lane masks instead of branches (as
  // squaredSeparationNear): whether a neighbour lies across the periodic edge is a coin toss.
  using Lanes = PeriodicXY::Lanes;
  using Mask = PeriodicXY::Mask;
  Lanes d = Lanes{q.x(), q.y()} - Lanes{p.x(), p.y()};
  d -= Lanes(Mask(d > period.half) & Mask(period.side));
  d += Lanes(Mask(d < -period.half) & Mask(period.side));
  const double dz = q.z() - p.z();
  double ahead, across2;
  if constexpr (kAxis == 2) {
    ahead = kSign * dz;
    across2 = d[0] * d[0] + d[1] * d[1];
  } else {
    // The minimum image ahead or, when it lies behind, the next image ahead (in (0, L]).
    ahead = kSign * d[kAxis];
    ahead += ahead <= 0 ? period.side[kAxis] : 0.0;
    const double other = d[1 - kAxis];
    across2 = other * other + dz * dz;
  }
  if (!(ahead > 0) || across2 >= sigma2) return -1;
  return std::max(0.0, ahead - std::sqrt(sigma2 - across2));
}

// Calls f with the direction as a compile-time constant, so each scan is compiled per axis.
template <class F>
inline void dispatch(int direction, F&& f) {
  switch (direction) {
    case 0:
      f(std::integral_constant<int, 0>{});
      break;
    case 1:
      f(std::integral_constant<int, 1>{});
      break;
    case 2:
      f(std::integral_constant<int, 2>{});
      break;
    case 3:
      f(std::integral_constant<int, 3>{});
      break;
    case 4:
      f(std::integral_constant<int, 4>{});
      break;
    default:
      f(std::integral_constant<int, 5>{});
      break;
  }
}

// Nearer, or as near with the lower id: the choice does not depend on the order of a scan.
inline bool better(double s, int id, const EventChain::Hit& best) {
  return s < best.distance || (s == best.distance && best.id >= 0 && id < best.id);
}

// A coordinate moved at most a few boxes out of [0, L), back into it.
inline double wrapped(double x, double l) {
  if (x >= 0 && x < l) return x;
  if (x < 0 && x >= -l) {
    x += l;
    return x >= l ? 0 : x;  // −tiny + l rounds to l
  }
  if (x >= l && x < 2 * l) return x - l;
  return PeriodicBox::wrapCoordinate(x, l);
}

}  // namespace

EventChain::Hit EventChain::nearestHit(int self, const Vec3& p, ChainDirection direction, double reach) const {
  const int d = static_cast<int>(direction);
  const int axis = d / 2;
  const double sign = (d & 1) ? -1.0 : 1.0;
  const double sigma2 = sigma_ * sigma_;
  const PeriodicXY period(packing_.box());
  // Every sphere that can be met within `reach` has an image whose centre is ahead by at most
  // reach + σ along the axis and within σ across it: the box searched.
  Vec3 centre = p, half(sigma_, sigma_, sigma_);
  centre[axis] += sign * 0.5 * (reach + sigma_);
  half[axis] = 0.5 * (reach + sigma_);
  Hit best{reach, -1};
  const auto scan = [&](auto direction) {
    cells_.forEachInBox(centre, half, [&](int j) {
      if (j == self) return;
      const double s = contactDistance<decltype(direction)::value>(p, packing_.position(j), sigma2, period);
      if (s >= 0 && better(s, j, best)) best = {s, j};
    });
  };
  dispatch(d, scan);
  return best;
}

EventChain::Hit EventChain::nearestListed(std::size_t m, const Vec3& p, int direction, double reach) const {
  const double sigma2 = sigma_ * sigma_;
  const PeriodicXY period(packing_.box());
  // A listed sphere whose reference distance exceeds σ + best + d_m + max d cannot be met before
  // the best so far (triangle inequality), and the lists are sorted: the scan stops there. The
  // bound is compared as a float rounded up against reference distances rounded down.
  const double slack = sigma_ + moved_[m] + max_moved_;
  const auto cutFor = [&](double best) {
    const double cut = slack + best;
    const double exact = cut * cut * (1 + 1e-9);
    float f = static_cast<float>(exact);
    if (static_cast<double>(f) < exact) f = std::nextafter(f, std::numeric_limits<float>::infinity());
    return f;
  };
  Hit best{reach, -1};
  float cut2 = cutFor(reach);
  const auto scan = [&](auto d) {
    for (const Neighbour* k = neighbours_.data() + first_[m]; k->reference_distance2 <= cut2; ++k) {
      const double s = contactDistance<decltype(d)::value>(p, packing_.position(k->id), sigma2, period);
      if (s >= 0 && better(s, k->id, best)) {
        best = {s, k->id};
        cut2 = cutFor(s);
      }
    }
  };
  dispatch(direction, scan);
  return best;
}

void EventChain::syncCells() {
  if (!cells_stale_) return;
  for (std::size_t i = packing_.baseCount(); i < packing_.size(); ++i)
    cells_.move(static_cast<int>(i), packing_.position(static_cast<int>(i)));
  cells_stale_ = false;
}

void EventChain::build(const EventChainOptions& options) {
  syncCells();
  const std::size_t n_base = packing_.baseCount(), n_mobile = packing_.mobileCount();
  skin_ = options.skin * sigma_;
  reference_.resize(n_mobile);
  moved_.assign(n_mobile, 0);
  max_moved_ = 0;
  if (!lists_) {
    for (std::size_t m = 0; m < n_mobile; ++m) reference_[m] = packing_.position(static_cast<int>(n_base + m));
    return;
  }
  const double reach = sigma_ + skin_, reach2 = reach * reach;
  first_.assign(n_mobile + 1, 0);
  neighbours_.clear();
  for (std::size_t m = 0; m < n_mobile; ++m) {
    const int id = static_cast<int>(n_base + m);
    const Vec3& p = packing_.position(id);
    reference_[m] = p;
    first_[m] = static_cast<std::uint32_t>(neighbours_.size());
    by_distance_.clear();
    cells_.forEachNear(p, reach, [&](int j) {
      if (j == id) return;
      const double d2 = packing_.box().minimumImage(packing_.position(j) - p).squaredNorm();
      if (d2 <= reach2) by_distance_.emplace_back(d2, j);
    });
    std::sort(by_distance_.begin(), by_distance_.end());
    for (const auto& [d2, j] : by_distance_) {
      float lower = static_cast<float>(d2);
      if (static_cast<double>(lower) > d2) lower = std::nextafter(lower, 0.0f);
      neighbours_.push_back({j, lower});
    }
    neighbours_.push_back({-1, std::numeric_limits<float>::infinity()});
  }
  if (neighbours_.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("event chains: " + std::to_string(neighbours_.size()) +
                            " neighbour entries exceed 32-bit offsets");
  first_[n_mobile] = static_cast<std::uint32_t>(neighbours_.size());
}

void EventChain::chain(Random& random, int sphere, int dir, const EventChainOptions& options,
                       EventChainReport& report) {
  ++report.chains;
  const auto n_base = static_cast<int>(packing_.baseCount());
  const double floor_z = sigma_ / 2;
  const double lift_scale = options.temperature * sigma_;  // mean rise between lifts: 1 / (βmg)
  const double max_segment = options.max_segment * sigma_;
  const double lx = packing_.box().lx, ly = packing_.box().ly;
  const int plus_z = static_cast<int>(ChainDirection::PlusZ), minus_z = static_cast<int>(ChainDirection::MinusZ);
  int active = sphere;
  double remaining = options.chain_length * sigma_;
  // The weight's factors object to rising at the one rate βmg whichever sphere rises, so the
  // lifts are a Poisson process in the chain's rise: one exponential distance, used up by every
  // +z move and drawn afresh after each lift.
  double lift_left = -1;
  int stalled = 0;
  enum class Stop { SearchEnd, Sphere, Base, Floor, Lift };
  while (remaining > 0) {
    ++report.events;
    const int axis = dir / 2;
    const double sign = (dir & 1) ? -1.0 : 1.0;
    const auto m = static_cast<std::size_t>(active - n_base);
    Vec3 p = packing_.position(active);
    double step = std::min(remaining, max_segment);
    Stop stop = Stop::SearchEnd;
    if (dir == plus_z) {
      if (lift_left < 0) lift_left = -std::log1p(-random.uniform()) * lift_scale;
      if (lift_left < step) step = lift_left, stop = Stop::Lift;
    } else if (dir == minus_z) {
      const double to_floor = std::max(0.0, p.z() - floor_z);
      if (to_floor <= step) step = to_floor, stop = Stop::Floor;
    }
    // The lists are complete for a move of s while s + d_m + max d <= skin (build()).
    double complete = skin_ - moved_[m] - max_moved_;
    if (complete < step && complete < 0.25 * skin_) {
      build(options);
      ++report.rebuilds;
      complete = skin_;
    }
    if (complete < step) step = complete, stop = Stop::SearchEnd;
    const Hit hit =
        lists_ ? nearestListed(m, p, dir, step) : nearestHit(active, p, static_cast<ChainDirection>(dir), step);
    if (hit.id >= 0) {
      step = hit.distance;
      stop = packing_.isBase(hit.id) ? Stop::Base : Stop::Sphere;
    }
    p[axis] += sign * step;
    if (axis == 0) p.x() = wrapped(p.x(), lx);
    if (axis == 1) p.y() = wrapped(p.y(), ly);
    if (stop == Stop::Floor) p.z() = floor_z;  // exactly on the floor, never below by rounding
    packing_.setWrappedPosition(active, p);
    if (lists_)
      cells_stale_ = true;
    else
      cells_.move(active, p);
    const Vec3 shift = packing_.box().minimumImage(p - reference_[m]);
    moved_[m] = shift.norm();
    max_moved_ = std::max(max_moved_, moved_[m]);
    if (dir == plus_z) lift_left -= step;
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
        lift_left = -1;
        dir = minus_z;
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
  lists_ = options.neighbour_lists;
  build(options);  // the packing may have changed since the last run
  const auto n_base = static_cast<int>(packing_.baseCount());
  for (std::size_t c = 0; c < chains; ++c) {
    const auto m = static_cast<int>(random.uniform() * static_cast<double>(n_mobile));
    const auto d = static_cast<int>(random.uniform() * 6);
    chain(random, n_base + m, d, options, report);
  }
  syncCells();
  return report;
}

EventChainReport EventChain::compress(Random& random, const EventChainOptions& options) {
  validate(options);
  return run(random, options, chainsFor(options, packing_.mobileCount()));
}

}  // namespace arches::generator
