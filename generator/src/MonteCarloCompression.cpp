// MonteCarloCompression: Metropolis trial moves of single spheres under gravity and non-overlap.
#include "arches/generator/MonteCarloCompression.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace arches::generator {

namespace {

// Separations between stored positions (in [0, L)) and points within a step of them lie in
// (−1.5 L, 1.5 L): one conditional shift gives the minimum image (no division, no nearbyint).
inline double nearestImage(double d, double l, double half) {
  if (d > half) return d - l;
  if (d < -half) return d + l;
  return d;
}

// A coordinate at most a step outside [0, L), wrapped with the result of Packing's general wrap
// (floor of a division per coordinate) in one conditional shift.
inline double wrapNear(double x, double l) {
  if (x < 0) {
    x += l;
    if (x >= l) x = 0;  // −tiny + l rounds to l
  } else if (x >= l) {
    x -= l;
  }
  return x;
}

}  // namespace

void validate(const MonteCarloOptions& o) {
  if (o.sweeps < 0) throw InvalidGeometry("Monte Carlo sweeps " + std::to_string(o.sweeps) + " must not be negative");
  if (!(o.temperature > 0)) throw InvalidGeometry("Monte Carlo temperature " + std::to_string(o.temperature) + " must be positive");
  if (!(o.target_acceptance > 0 && o.target_acceptance < 1))
    throw InvalidGeometry("Monte Carlo target acceptance " + std::to_string(o.target_acceptance) + " must lie in (0, 1)");
  if (!(o.min_step > 0 && o.min_step <= o.max_step && o.max_step <= 1))
    throw InvalidGeometry("Monte Carlo step bounds [" + std::to_string(o.min_step) + ", " + std::to_string(o.max_step) +
                          "] σ must satisfy 0 < min <= max <= 1");
  if (!(o.initial_step >= o.min_step && o.initial_step <= o.max_step))
    throw InvalidGeometry("Monte Carlo initial step " + std::to_string(o.initial_step) + " σ lies outside the step bounds");
}

MonteCarlo::MonteCarlo(Packing& packing, CellList& cells)
    : packing_(packing), cells_(cells), sigma_(packing.sigma()), sigma2_(packing.sigma() * packing.sigma()) {}

bool MonteCarlo::overlaps(int self, const Vec3& p) const {
  if (cells_stale_) throw std::logic_error("MonteCarlo::overlaps called while the cell list is being updated");
  bool hit = false;
  cells_.forEachNear(p, sigma_, [&](int id) {
    if (hit || id == self) return;
    hit = packing_.minimumImage(packing_.position(id) - p).squaredNorm() < sigma2_;
  });
  return hit;
}

void MonteCarlo::syncCells() {
  if (!cells_stale_) return;
  const std::size_t n_base = packing_.baseCount(), n_total = packing_.size();
  for (std::size_t i = n_base; i < n_total; ++i) cells_.move(static_cast<int>(i), packing_.position(static_cast<int>(i)));
  cells_stale_ = false;
}

void MonteCarlo::buildNeighbours(double step) {
  syncCells();
  const std::size_t n_base = packing_.baseCount(), n_mobile = packing_.mobileCount();
  // A skin of a few steps keeps rebuilds to every few tens of sweeps at the adapted steps.
  skin_ = 0.3 * sigma_ + 4 * std::sqrt(3.0) * step * sigma_;
  const double reach = sigma_ + skin_, reach2 = reach * reach;
  first_.assign(n_mobile + 1, 0);
  ids_.clear();
  reference_.resize(n_mobile);
  for (std::size_t m = 0; m < n_mobile; ++m) {
    const int id = static_cast<int>(n_base + m);
    const Vec3& p = packing_.position(id);
    reference_[m] = p;
    first_[m] = ids_.size();
    by_distance_.clear();
    cells_.forEachNear(p, reach, [&](int j) {
      if (j == id) return;
      const double d2 = packing_.minimumImage(packing_.position(j) - p).squaredNorm();
      if (d2 <= reach2) by_distance_.emplace_back(d2, j);
    });
    // Nearest first: most rejected trials hit one of the closest spheres, so the overlap test
    // stops after a check or two instead of half the list. Ties by id keep the order exact.
    std::sort(by_distance_.begin(), by_distance_.end());
    for (const auto& entry : by_distance_) ids_.push_back(entry.second);
  }
  first_[n_mobile] = ids_.size();
  max_displacement_ = 0;
  max_displacement2_ = 0;
  built_ = true;
}

bool MonteCarlo::overlapsNeighbour(std::size_t m, const Vec3& p) const {
  // Stored positions are wrapped into the box and p is within a step of one, so every
  // separation lies within (−1.5 L, 1.5 L): one conditional shift gives the minimum image, which
  // is the hot path of the whole cycle (a division and nearbyint per neighbour otherwise).
  const double lx = packing_.box().lx, ly = packing_.box().ly;
  const double hx = lx / 2, hy = ly / 2;
  for (std::size_t k = first_[m]; k < first_[m + 1]; ++k) {
    const Vec3& q = packing_.position(ids_[k]);
    double dx = q.x() - p.x(), dy = q.y() - p.y();
    const double dz = q.z() - p.z();
    dx = nearestImage(dx, lx, hx);
    dy = nearestImage(dy, ly, hy);
    if (dx * dx + dy * dy + dz * dz < sigma2_) return true;
  }
  return false;
}

SweepCount MonteCarlo::sweep(Random& random, double step, double temperature) {
  const SweepCount count = sweepDeferringCells(random, step, temperature);
  syncCells();
  return count;
}

SweepCount MonteCarlo::sweepDeferringCells(Random& random, double step, double temperature) {
  SweepCount count;
  const std::size_t n_mobile = packing_.mobileCount();
  if (n_mobile == 0) return count;
  const auto first = static_cast<double>(packing_.baseCount());
  const double floor_z = sigma_ / 2;
  const double width = 2 * step * sigma_;
  const bool thermal = std::isfinite(temperature);
  const double reach = std::sqrt(3.0) * step * sigma_;  // farthest a trial can land
  const double lx = packing_.box().lx, ly = packing_.box().ly;
  const double hx = lx / 2, hy = ly / 2;
  for (std::size_t trial = 0; trial < n_mobile; ++trial) {
    if (!built_ || 2 * max_displacement_ + reach >= skin_) buildNeighbours(step);
    // 53-bit uniform × n keeps the choice unbiased to far below anything measurable.
    const int id = static_cast<int>(first + std::floor(random.uniform() * static_cast<double>(n_mobile)));
    const Vec3& old = packing_.position(id);
    const Vec3 d((random.uniform() - 0.5) * width, (random.uniform() - 0.5) * width, (random.uniform() - 0.5) * width);
    ++count.trials;
    Vec3 p = old + d;
    if (p.z() < floor_z) continue;
    // The Metropolis test is cheaper than the overlap test, so it goes first; it draws a
    // number only for uphill moves, which keeps the stream a function of the state alone.
    if (thermal && d.z() > 0 && !(random.uniform() < std::exp(-d.z() / (temperature * sigma_)))) continue;
    const auto mobile = static_cast<std::size_t>(id - static_cast<int>(first));
    if (overlapsNeighbour(mobile, p)) continue;
    p.x() = wrapNear(p.x(), lx);
    p.y() = wrapNear(p.y(), ly);
    packing_.setWrappedPosition(id, p);
    cells_stale_ = true;  // the cell list is brought up to date before anything reads it
    ++count.accepted;
    const Vec3& reference = reference_[mobile];
    const double mx = nearestImage(p.x() - reference.x(), lx, hx), my = nearestImage(p.y() - reference.y(), ly, hy);
    const double mz = p.z() - reference.z();
    const double moved2 = mx * mx + my * my + mz * mz;
    if (moved2 > max_displacement2_) {
      max_displacement2_ = moved2;
      max_displacement_ = std::sqrt(moved2);
    }
  }
  return count;
}

CompressionReport MonteCarlo::compress(Random& random, const MonteCarloOptions& options, double step) {
  CompressionReport report;
  step = std::clamp(step, options.min_step, options.max_step);
  for (int s = 0; s < options.sweeps; ++s) {
    const SweepCount c = sweepDeferringCells(random, step, options.temperature);
    report.moves.trials += c.trials;
    report.moves.accepted += c.accepted;
    report.last_acceptance = c.acceptance();
    if (options.adapt_step) {
      // Ratio rule: acceptance falls roughly in proportion to the step at these densities.
      const double ratio = std::clamp(c.acceptance() / options.target_acceptance, 0.5, 1.5);
      step = std::clamp(step * ratio, options.min_step, options.max_step);
    }
  }
  syncCells();
  report.final_step = step;
  return report;
}

}  // namespace arches::generator
