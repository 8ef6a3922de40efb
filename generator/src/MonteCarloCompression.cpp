// MonteCarloCompression: Metropolis trial moves of single spheres under gravity and non-overlap.
#include "arches/generator/MonteCarloCompression.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace arches::generator {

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
  // Stored positions are wrapped into the box and p is within a step of one, so every
  // separation lies within (−1.5 L, 1.5 L): one conditional shift gives the minimum image, which
  // is the hot path of the whole cycle (a division and nearbyint per neighbour otherwise).
  const double lx = packing_.box().lx, ly = packing_.box().ly;
  const double hx = lx / 2, hy = ly / 2;
  bool hit = false;
  cells_.forEachNear(p, sigma_, [&](int id) {
    if (hit || id == self) return;
    const Vec3& q = packing_.position(id);
    double dx = q.x() - p.x(), dy = q.y() - p.y();
    const double dz = q.z() - p.z();
    if (dx > hx) dx -= lx;
    else if (dx < -hx) dx += lx;
    if (dy > hy) dy -= ly;
    else if (dy < -hy) dy += ly;
    hit = dx * dx + dy * dy + dz * dz < sigma2_;
  });
  return hit;
}

SweepCount MonteCarlo::sweep(Random& random, double step, double temperature) {
  SweepCount count;
  const std::size_t n_mobile = packing_.mobileCount();
  if (n_mobile == 0) return count;
  const auto first = static_cast<double>(packing_.baseCount());
  const double floor_z = sigma_ / 2;
  const double width = 2 * step * sigma_;
  const bool thermal = std::isfinite(temperature);
  for (std::size_t trial = 0; trial < n_mobile; ++trial) {
    // 53-bit uniform × n keeps the choice unbiased to far below anything measurable.
    const int id = static_cast<int>(first + std::floor(random.uniform() * static_cast<double>(n_mobile)));
    const Vec3& old = packing_.position(id);
    const Vec3 d((random.uniform() - 0.5) * width, (random.uniform() - 0.5) * width, (random.uniform() - 0.5) * width);
    ++count.trials;
    const Vec3 p = old + d;
    if (p.z() < floor_z) continue;
    // The Metropolis test is cheaper than the overlap test, so it goes first; it draws a
    // number only for uphill moves, which keeps the stream a function of the state alone.
    if (thermal && d.z() > 0 && !(random.uniform() < std::exp(-d.z() / (temperature * sigma_)))) continue;
    if (overlaps(id, p)) continue;
    packing_.setPosition(id, p);
    cells_.move(id, packing_.position(id));
    ++count.accepted;
  }
  return count;
}

CompressionReport MonteCarlo::compress(Random& random, const MonteCarloOptions& options, double step) {
  CompressionReport report;
  step = std::clamp(step, options.min_step, options.max_step);
  for (int s = 0; s < options.sweeps; ++s) {
    const SweepCount c = sweep(random, step, options.temperature);
    report.moves.trials += c.trials;
    report.moves.accepted += c.accepted;
    report.last_acceptance = c.acceptance();
    if (options.adapt_step) {
      // Ratio rule: acceptance falls roughly in proportion to the step at these densities.
      const double ratio = std::clamp(c.acceptance() / options.target_acceptance, 0.5, 1.5);
      step = std::clamp(step * ratio, options.min_step, options.max_step);
    }
  }
  report.final_step = step;
  return report;
}

}  // namespace arches::generator
