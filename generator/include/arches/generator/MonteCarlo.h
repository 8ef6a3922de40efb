// Hard-sphere Metropolis Monte Carlo in gravity: the shaking cycle's randomisation (infinite
// temperature, overlap test only) and its low-temperature compression (docs/physics.md §2 stage 2).
// Single-sphere trial moves checked against a cell list; the inner loop allocates nothing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "arches/core/CellList.h"
#include "arches/core/Random.h"
#include "arches/generator/Packing.h"

namespace arches::generator {

struct MonteCarloOptions {
  int sweeps = 500;                // sweeps of N trial moves per cycle
  double temperature = 0.01;       // units of m g σ; acceptance min(1, exp(−Δz/T))
  double target_acceptance = 0.4;  // the step is retuned after every sweep toward this
  bool adapt_step = true;          // false: keep initial_step fixed (for benchmarks)
  double initial_step = 0.05;      // half-width of the cubic trial displacement (σ)
  double min_step = 1e-5;          // bounds of the adapted step (σ)
  double max_step = 0.5;
  // Each compression sweep visits every mobile sphere once, in the order of a Z-order curve through
  // 1σ cells fixed at the start of the compression, instead of N uniform random picks. Off by
  // default (another trajectory); with 870 sweeps it keeps the presets' φ, and its cost per sphere
  // stays flat to 10⁵ spheres (docs/shaking.md, "Visiting along a curve").
  bool curve_sweeps = false;
};

struct SweepCount {
  std::size_t trials = 0;
  std::size_t accepted = 0;
  double acceptance() const { return trials ? static_cast<double>(accepted) / static_cast<double>(trials) : 0.0; }
};

struct CompressionReport {
  SweepCount moves;       // over all sweeps
  double final_step = 0;  // step after the last adaptation (σ)
  double last_acceptance = 0;
};

// Throws InvalidGeometry naming the bad value.
void validate(const MonteCarloOptions& options);

// The Metropolis decision u < exp(−x) for an uphill move (x = Δz / T >= 0, u uniform in [0, 1)),
// exactly as written but mostly without calling exp.
bool metropolisAccepts(double u, double x);

class MonteCarlo {
 public:
  // The packing and the cell list must hold the same spheres; both are updated on acceptance.
  MonteCarlo(Packing& packing, CellList& cells);

  // One sweep: mobileCount() trial moves on mobile spheres chosen uniformly at random, each a
  // uniform displacement in the cube [−step, step]³ (in σ). Rejected if it overlaps any sphere or
  // takes the centre below σ/2; otherwise accepted with min(1, exp(−Δz / temperature)) —
  // temperature = ∞ is the hard-sphere (infinite-temperature) randomisation.
  SweepCount sweep(Random& random, double step, double temperature);

  // `options.sweeps` sweeps starting from `step`, retuning it after every sweep by the ratio of
  // the measured to the target acceptance (clamped, so one bad sweep cannot collapse it).
  CompressionReport compress(Random& random, const MonteCarloOptions& options, double step);

  // True if a sphere centred at p would overlap any sphere other than `self` (distance < σ),
  // from the cell list (independent of the neighbour lists below; tests use it as the check).
  bool overlaps(int self, const Vec3& p) const;

 private:
  // Verlet lists: every sphere within σ + skin of each mobile sphere when the lists were built.
  // A trial at most √3·step from a sphere that moved at most d_i since then can only meet
  // spheres that moved at most d_j, so the lists stay complete while 2·max d + √3·step < skin;
  // the overlap test then gives exactly the cell-list answer, so results do not depend on them.
  void buildNeighbours(double step);
  // Scans the list only up to reference distances below √cut2 (see runSweep).
  bool overlapsNeighbour(std::size_t mobile, const Vec3& p, float cut2) const;
  // With the Verlet lists, accepted moves leave the cell list behind (the lists do not need it, so
  // a move costs no cell lookup); syncCells() moves every mobile sphere to its cell before the
  // lists are rebuilt and before sweep() or compress() return, so callers always see an exact cell
  // list. With the cell list alone (sweep()), each accepted move updates it at once.
  enum class NeighbourSource { VerletLists, Cells };
  SweepCount runSweep(Random& random, double step, double temperature, NeighbourSource source);
  void syncCells();
  void orderVisits();

  Packing& packing_;
  CellList& cells_;
  double sigma_;
  double sigma2_;
  // One list entry: 8 bytes, so a list takes few cache lines (trials pick spheres at random,
  // and the compression's cost is mostly waiting for memory).
  struct Neighbour {
    int id;
    float reference_distance2;  // squared distance at the build, rounded down; ascending per list
  };
  // Neighbours of mobile m: from neighbours_[first_[m]] up to a sentinel (id −1, infinite
  // distance) that ends every scan. The lists lie in id order, or along the curve for curve sweeps.
  std::vector<std::uint32_t> first_;
  std::vector<Neighbour> neighbours_;
  std::vector<Vec3> reference_;                      // mobile positions when the lists were built
  std::vector<std::pair<double, int>> by_distance_;  // scratch of buildNeighbours
  double skin_ = 0;
  double max_displacement_ = 0;   // largest displacement of a mobile sphere since the build
  double max_displacement2_ = 0;  // its square (compared per move without a square root)
  bool cells_stale_ = false;
  bool curve_sweeps_ = false;
  std::vector<std::uint32_t> visit_order_;  // mobile ids along the curve (curve_sweeps)
  bool built_ = false;
};

inline constexpr double kInfiniteTemperature = std::numeric_limits<double>::infinity();

}  // namespace arches::generator
