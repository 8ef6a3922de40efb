// MonteCarlo: Metropolis trial moves of single spheres under gravity and non-overlap.
#include "arches/generator/MonteCarlo.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace arches::generator {

bool metropolisAccepts(double u, double x) {
  // Taylor bounds 1 − x + x²/2 − x³/6 <= exp(−x) <= 1 − x + x²/2 (x >= 0) decide whenever u is
  // clear of them by far more than the rounding of either side, so the answer is the one
  // u < std::exp(−x) gives, bit for bit; exp is paid only in the band between, which at the
  // compression's steps (x < 1) holds about one uphill trial in 80.
  constexpr double kMargin = 1e-12;
  const double upper = 1 - x + 0.5 * x * x;
  if (u >= upper + kMargin) return false;
  const double lower = upper - x * x * x / 6;
  if (u < lower - kMargin) return true;
  return u < std::exp(-x);
}

void validate(const MonteCarloOptions& o) {
  if (o.sweeps < 0) throw InvalidGeometry("Monte Carlo sweeps " + std::to_string(o.sweeps) + " must not be negative");
  if (!(o.temperature > 0))
    throw InvalidGeometry("Monte Carlo temperature " + std::to_string(o.temperature) + " must be positive");
  if (!(o.target_acceptance > 0 && o.target_acceptance < 1))
    throw InvalidGeometry("Monte Carlo target acceptance " + std::to_string(o.target_acceptance) +
                          " must lie in (0, 1)");
  if (!(o.min_step > 0 && o.min_step <= o.max_step && o.max_step <= 1))
    throw InvalidGeometry("Monte Carlo step bounds [" + std::to_string(o.min_step) + ", " + std::to_string(o.max_step) +
                          "] σ must satisfy 0 < min <= max <= 1");
  if (!(o.initial_step >= o.min_step && o.initial_step <= o.max_step))
    throw InvalidGeometry("Monte Carlo initial step " + std::to_string(o.initial_step) +
                          " σ lies outside the step bounds");
}

MonteCarlo::MonteCarlo(Packing& packing, CellList& cells)
    : packing_(packing), cells_(cells), sigma_(packing.sigma()), sigma2_(packing.sigma() * packing.sigma()) {}

bool MonteCarlo::overlaps(int self, const Vec3& p) const {
  if (cells_stale_) throw std::logic_error("MonteCarlo::overlaps called while the cell list is being updated");
  bool hit = false;
  cells_.forEachNear(p, sigma_, [&](int id) {
    if (hit || id == self) return;
    hit = packing_.box().minimumImage(packing_.position(id) - p).squaredNorm() < sigma2_;
  });
  return hit;
}

void MonteCarlo::syncCells() {
  if (!cells_stale_) return;
  const std::size_t n_mobile = packing_.mobileCount();
  for (std::size_t i = 0; i < n_mobile; ++i) cells_.move(static_cast<int>(i), packing_.position(static_cast<int>(i)));
  cells_stale_ = false;
}

namespace {

// The low 21 bits of v moved to every third bit (bit k to bit 3k), so that interleaving three
// cell coordinates gives the cell's position along a Z-order (Morton) curve.
std::uint64_t spreadBy3(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

}  // namespace

void MonteCarlo::orderVisits() {
  // Cells of one diameter, taken along the curve: consecutive visits stay in one neighbourhood,
  // whose positions and lists the caches then hold. Ties (one cell) go by id.
  const std::size_t n_mobile = packing_.mobileCount();
  std::vector<std::pair<std::uint64_t, std::uint32_t>> by_code(n_mobile);
  const auto cell = [&](double x) {
    return static_cast<std::uint64_t>(std::clamp(std::floor(x / sigma_), 0.0, double{0x1fffff}));
  };
  for (std::size_t m = 0; m < n_mobile; ++m) {
    const Vec3& p = packing_.position(static_cast<int>(m));
    by_code[m] = {spreadBy3(cell(p.x())) | spreadBy3(cell(p.y())) << 1 | spreadBy3(cell(p.z())) << 2,
                  static_cast<std::uint32_t>(m)};
  }
  std::sort(by_code.begin(), by_code.end());
  visit_order_.resize(n_mobile);
  for (std::size_t k = 0; k < n_mobile; ++k) visit_order_[k] = by_code[k].second;
}

void MonteCarlo::buildNeighbours(double step) {
  syncCells();
  const std::size_t n_mobile = packing_.mobileCount();
  // The skin keeps rebuilds to one every one or two hundred sweeps at the adapted steps. The
  // scan stops at the contact shell plus twice the largest displacement, so a wider skin costs
  // little per trial; 0.45σ beat 0.3σ and 0.6σ on the dense presets (docs/shaking.md, "Cost").
  skin_ = 0.45 * sigma_ + 4 * std::sqrt(3.0) * step * sigma_;
  const double reach = sigma_ + skin_, reach2 = reach * reach, reach2_margin = reach2 * (1 + 1e-6);
  const PeriodicXY period(packing_.box());
  first_.assign(n_mobile + 1, 0);
  neighbours_.clear();
  reference_.resize(n_mobile);
  // Curve sweeps visit the spheres along the curve, so their lists are laid out in that order:
  // consecutive visits then read consecutive memory (docs/shaking.md, "The lists along the curve
  // too"). A list is found by first_[id] and ends at its sentinel, so the layout changes nothing
  // else.
  const bool along_curve = curve_sweeps_ && visit_order_.size() == n_mobile;
  for (std::size_t k = 0; k < n_mobile; ++k) {
    const std::size_t m = along_curve ? visit_order_[k] : k;
    const int id = static_cast<int>(m);
    const Vec3& p = packing_.position(id);
    reference_[m] = p;
    first_[m] = static_cast<std::uint32_t>(neighbours_.size());
    by_distance_.clear();
    cells_.forEachNear(p, reach, [&](int j) {
      if (j == id) return;
      // Most candidates of the cells lie beyond reach: reject those branch-free first, with a
      // margin far above rounding; the survivors get the exact distance the list keeps.
      if (squaredSeparationNear(packing_.position(j), p, period) > reach2_margin) return;
      const double d2 = packing_.box().minimumImage(packing_.position(j) - p).squaredNorm();
      if (d2 <= reach2) by_distance_.emplace_back(d2, j);
    });
    // Nearest first: most rejected trials hit one of the closest spheres, so the overlap test
    // stops after a check or two instead of half the list. Ties by id keep the order exact.
    std::sort(by_distance_.begin(), by_distance_.end());
    for (const auto& [d2, j] : by_distance_) {
      // Rounded down to a float, so the stored distance never exceeds the true one.
      float lower = static_cast<float>(d2);
      if (static_cast<double>(lower) > d2) lower = std::nextafter(lower, 0.0f);
      neighbours_.push_back({j, lower});
    }
    neighbours_.push_back({-1, std::numeric_limits<float>::infinity()});  // ends every scan
  }
  if (neighbours_.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("Monte Carlo: " + std::to_string(neighbours_.size()) +
                            " neighbour entries exceed 32-bit offsets");
  first_[n_mobile] = static_cast<std::uint32_t>(neighbours_.size());
  max_displacement_ = 0;
  max_displacement2_ = 0;
  built_ = true;
}

inline bool MonteCarlo::overlapsNeighbour(std::size_t m, const Vec3& p, float cut2) const {
  // Stored positions are wrapped into the box and p is within a step of one, so every
  // separation lies within (−1.5 L, 1.5 L), as squaredSeparationNear needs.
  const PeriodicXY period(packing_.box());
  // The list ends in a sentinel whose reference distance is infinite, so the reach test alone
  // ends the scan: the list is sorted by reference distance, and from there on nothing can be
  // reached.
  for (const Neighbour* k = neighbours_.data() + first_[m]; k->reference_distance2 < cut2; ++k)
    if (squaredSeparationNear(packing_.position(k->id), p, period) < sigma2_) return true;
  return false;
}

SweepCount MonteCarlo::sweep(Random& random, double step, double temperature) {
  // A lone sweep (the cycle's randomisation, at a step several times the compression's) is
  // cheaper on the cell list than building Verlet lists with a skin for that step, which the
  // compression would then carry for hundreds of sweeps; the decisions are the same.
  syncCells();
  const SweepCount count = runSweep(random, step, temperature, NeighbourSource::Cells);
  if (count.accepted > 0) built_ = false;  // the lists no longer know where the spheres are
  return count;
}

SweepCount MonteCarlo::runSweep(Random& shared_random, double step, double temperature, NeighbourSource source) {
  // A local copy keeps the generator's state in registers across the loop (written back below).
  Random random = shared_random;
  const bool lists = source == NeighbourSource::VerletLists;
  SweepCount count;
  const std::size_t n_mobile = packing_.mobileCount();
  if (n_mobile == 0) return count;
  const auto n_mobile_real = static_cast<double>(n_mobile);
  const double floor_z = sigma_ / 2;
  const double width = 2 * step * sigma_;
  const bool thermal = std::isfinite(temperature);
  const double reach = std::sqrt(3.0) * step * sigma_;  // farthest a trial can land
  const double lx = packing_.box().lx, ly = packing_.box().ly;
  const double hx = lx / 2, hy = ly / 2;
  // A trial centre is within max d + reach of its sphere's reference position and a neighbour
  // within max d of its own, so a neighbour whose reference distance is at least
  // σ + 2·max d + reach cannot overlap it (triangle inequality; the factor covers rounding).
  // Right after a rebuild that is the contact shell only, instead of the whole skin.
  // The scan compares it with the float reference distances, so it is kept as the smallest float
  // not below it: for a float r, r < that ⟺ r < the double, so the scan stops where it did.
  const auto cutFor = [&](double max_d) {
    const double cut = sigma_ + 2 * max_d + reach;
    const double cut2_exact = cut * cut * (1 + 1e-9);
    float cut2_float = static_cast<float>(cut2_exact);
    if (static_cast<double>(cut2_float) < cut2_exact)
      cut2_float = std::nextafter(cut2_float, std::numeric_limits<float>::infinity());
    return cut2_float;
  };
  float cut2 = cutFor(max_displacement_);
  // The lists are rebuilt when the largest displacement since the build could let a trial reach
  // past the skin; that only changes when a move sets a new largest displacement.
  const auto listsStale = [&] { return !built_ || 2 * max_displacement_ + reach >= skin_; };
  bool rebuild_due = lists && listsStale();
  // Curve sweeps take the spheres in visit_order_, one each; otherwise each trial draws one.
  const bool curve = lists && curve_sweeps_;
  // 53-bit uniform × n keeps the choice unbiased to far below anything measurable.
  // The product is non-negative, so truncation is the floor (and cheaper without SSE4.1).
  const auto drawMobile = [&] { return static_cast<std::size_t>(random.uniform() * n_mobile_real); };
  std::size_t mobile = curve ? visit_order_[0] : drawMobile();
  for (std::size_t trial = 0; trial < n_mobile; ++trial) {
    if (rebuild_due) {
      buildNeighbours(step);
      cut2 = cutFor(max_displacement_);
      rebuild_due = listsStale();
    }
    const std::size_t self_mobile = mobile;
    const int self = static_cast<int>(self_mobile);
    const Vec3& old = packing_.position(self);
    // Drawn z, y, x: the order GCC gave the constructor's arguments when this was one expression
    // (an order C++ leaves unspecified), kept so that every earlier run's trajectory stays the same
    // and the stream no longer depends on the compiler.
    const double dz = (random.uniform() - 0.5) * width;
    const double dy = (random.uniform() - 0.5) * width;
    const double dx = (random.uniform() - 0.5) * width;
    const Vec3 d(dx, dy, dz);
    ++count.trials;
    Vec3 p = old + d;
    bool allowed = p.z() >= floor_z;
    // The Metropolis test is cheaper than the overlap test, so it goes first; it draws a
    // number only for uphill moves, which keeps the stream a function of the state alone.
    if (allowed && thermal && d.z() > 0) allowed = metropolisAccepts(random.uniform(), d.z() / (temperature * sigma_));
    // This trial's numbers are all drawn, so the next trial's sphere is known: start loading
    // its list and position now, while this overlap test runs (random picks miss the cache).
    if (trial + 1 < n_mobile) {
      mobile = curve ? visit_order_[trial + 1] : drawMobile();
      __builtin_prefetch(&packing_.position(static_cast<int>(mobile)));
      if (lists) __builtin_prefetch(neighbours_.data() + first_[mobile]);
    }
    if (!allowed) continue;
    if (lists ? overlapsNeighbour(self_mobile, p, cut2) : overlaps(self, p)) continue;
    p.x() = PeriodicBox::wrapCoordinateNear(p.x(), lx);
    p.y() = PeriodicBox::wrapCoordinateNear(p.y(), ly);
    packing_.setWrappedPosition(self, p);
    ++count.accepted;
    if (!lists) {
      cells_.move(self, p);
      continue;
    }
    cells_stale_ = true;  // the cell list is brought up to date before anything reads it
    const Vec3& reference = reference_[self_mobile];
    const double mx = oneBoxImage(p.x() - reference.x(), lx, hx), my = oneBoxImage(p.y() - reference.y(), ly, hy);
    const double mz = p.z() - reference.z();
    const double moved2 = mx * mx + my * my + mz * mz;
    if (moved2 > max_displacement2_) {
      max_displacement2_ = moved2;
      max_displacement_ = std::sqrt(moved2);
      cut2 = cutFor(max_displacement_);
      rebuild_due = listsStale();
    }
  }
  shared_random = random;
  return count;
}

CompressionReport MonteCarlo::compress(Random& random, const MonteCarloOptions& options, double step) {
  CompressionReport report;
  step = std::clamp(step, options.min_step, options.max_step);
  curve_sweeps_ = options.curve_sweeps;
  if (curve_sweeps_) orderVisits();
  for (int s = 0; s < options.sweeps; ++s) {
    const SweepCount c = runSweep(random, step, options.temperature, NeighbourSource::VerletLists);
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
