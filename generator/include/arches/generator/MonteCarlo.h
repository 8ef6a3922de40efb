// Hard-sphere Metropolis Monte Carlo in gravity: the shaking cycle's randomisation (infinite
// temperature, overlap test only) and its low-temperature compression (docs/physics.md §2 stage 2).
// Single-sphere trial moves checked against a cell list; the inner loop allocates nothing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "arches/core/CellList.h"
#include "arches/core/Random.h"
#include "arches/generator/Packing.h"
#include "arches/generator/WorkerTeam.h"

namespace arches::generator {

struct MonteCarloOptions {
  int sweeps = 500;                // sweeps of N trial moves per cycle
  double temperature = 0.01;       // units of m g σ; acceptance min(1, exp(−Δz/T))
  double target_acceptance = 0.4;  // the step is retuned after every sweep toward this
  bool adapt_step = true;          // false: keep initial_step fixed (for benchmarks)
  double initial_step = 0.05;      // half-width of the cubic trial displacement (σ)
  double min_step = 1e-5;          // bounds of the adapted step (σ)
  double max_step = 0.5;
  // Study: each compression sweep visits every mobile sphere once, in the order of a Z-order curve
  // through 1σ cells fixed at the start of the compression, instead of N uniform random picks.
  bool curve_sweeps = false;
  // Slab decomposition (a one-dimensional checkerboard, as HOOMD-blue's HPMC splits a box into
  // cells): 0 is the whole box. An even count K >= 2 cuts the box, at every compression sweep,
  // into K equal slabs across x (even sweeps) or y (odd sweeps) at a uniformly random offset; the
  // even-numbered slabs move first, then the odd-numbered ones, each slab's spheres making as many
  // trials as the slab holds, from a random stream of the slab's own, and a move that would leave
  // its slab is refused. Each refusal is symmetric, so every move keeps detailed balance. Slabs of
  // one colour are a slab apart, so when a slab is wider than σ plus twice the Verlet skin no
  // sphere of one can see a sphere of another, and they can run at once without changing a move.
  int slabs = 0;
  // Threads that run one colour's slabs at once (slabs >= 4). The moves do not depend on it.
  int threads = 1;
};

inline constexpr int kMaxSlabs = 1024;

struct SweepCount {
  std::size_t trials = 0;
  std::size_t accepted = 0;
  double acceptance() const { return trials ? static_cast<double>(accepted) / static_cast<double>(trials) : 0.0; }
};

struct CompressionReport {
  SweepCount moves;       // over all sweeps
  double final_step = 0;  // step after the last adaptation (σ)
  double last_acceptance = 0;
  // Slabs: phases (one colour of one sweep, between list rebuilds) run on one thread and at once.
  std::size_t serial_phases = 0, concurrent_phases = 0;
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
  // Scans the list only up to reference distances below √cut2 (see runSweep), reading the
  // positions from the packing or, for slabs, from the line-per-sphere copy.
  template <bool kOwnCopy>
  bool overlapsNeighbour(std::size_t mobile, const Vec3& p, float cut2) const;
  // Accepted moves leave the cell list behind (the Verlet lists do not need it, so a move costs
  // no cell lookup); syncCells() moves every mobile sphere to its cell before the lists are rebuilt
  // and before sweep() or compress() return, so callers always see an exact cell list.
  // With the Verlet lists, accepted moves are deferred in the cell list as above; with the cell
  // list alone (sweep()), each accepted move updates it at once.
  enum class NeighbourSource { VerletLists, Cells };
  SweepCount runSweep(Random& random, double step, double temperature, NeighbourSource source);
  void syncCells();
  void orderVisits();

  // One stream of trial moves: a whole-box sweep, or one slab's share of a phase.
  struct Slab {
    int axis = -1;  // 0: x, 1: y; -1: no slab (the whole box)
    int index = 0, count = 0;
    double offset = 0, length = 0, per_length = 0;  // slabs start at offset + k·length/count
    int of(double coordinate) const;                // the slab of a wrapped coordinate
  };
  struct TrialStream {
    explicit TrialStream(const Random& r) : random(r) {}
    Random random;
    const std::uint32_t* visits = nullptr;  // the spheres to visit; nullptr: every mobile sphere
    std::size_t n_visits = 0;
    bool in_order = false;  // visit visits[k] at trial k; otherwise draw each trial's sphere
    std::size_t trials = 0, done = 0;
    std::size_t next = 0;  // the next trial's sphere, once drawn
    bool next_drawn = false;
    Slab slab;
    double max_displacement = 0, max_displacement2 = 0;  // since the lists were built
    SweepCount count;
  };
  // Makes the stream's remaining trials. The whole box (kSlab false) rebuilds the lists when they
  // go stale; a slab cannot (others may be running), so it returns false at that point instead
  // and the caller rebuilds and resumes it. Returns true when every trial is made.
  template <bool kLists, bool kSlab, bool kOwnCopy>
  bool runTrials(TrialStream& stream, double step, double temperature);
  CompressionReport compressInSlabs(Random& random, const MonteCarloOptions& options, double step);
  // Runs the streams of one colour to the end, rebuilding the lists between rounds as they need.
  void runPhase(std::vector<TrialStream>& streams, double step, double temperature, double slab_width,
                CompressionReport& report);
  bool listsStale(double max_displacement, double step) const;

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
  // Neighbours of mobile m: neighbours_[first_[m] .. first_[m + 1]), the last a sentinel (id −1,
  // infinite distance) that ends every scan.
  std::vector<std::uint32_t> first_;
  std::vector<Neighbour> neighbours_;
  std::vector<Vec3> reference_;  // mobile positions when the lists were built
  struct BuildChunk {            // scratch of buildNeighbours: one range of spheres' lists
    std::vector<Neighbour> neighbours;
    std::vector<std::uint32_t> first;
    std::vector<std::pair<double, int>> by_distance;
  };
  std::vector<BuildChunk> build_chunks_;
  double skin_ = 0;
  double max_displacement_ = 0;   // largest displacement of a mobile sphere since the build
  double max_displacement2_ = 0;  // its square (compared per move without a square root)
  bool cells_stale_ = false;
  bool curve_sweeps_ = false;
  std::vector<std::uint32_t> visit_order_;  // mobile ids along the curve (curve_sweeps)
  bool built_ = false;
  std::unique_ptr<WorkerTeam> team_;         // slabs with threads > 1
  std::vector<std::uint32_t> slab_members_;  // scratch of compressInSlabs: mobile ids by slab
  std::vector<std::size_t> slab_start_;
  // Slabs move spheres whose ids interleave in memory: in the packing's array a sphere of one
  // slab shares a cache line with spheres of another, and two threads writing them took every
  // gain of the second one. So slabs run by a team move a copy with one cache line per sphere,
  // written back to the packing before each list rebuild and at the end.
  struct alignas(64) OwnPosition {
    Vec3 p;
  };
  std::vector<OwnPosition> own_positions_;
  void copyOwnPositionsToPacking();
};

inline constexpr double kInfiniteTemperature = std::numeric_limits<double>::infinity();

}  // namespace arches::generator
