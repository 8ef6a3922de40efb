// Event-chain Monte Carlo (Bernard, Krauth & Wilson 2009; Michel, Kapfer & Krauth 2014) for the
// shaking cycle's compression: the same equilibrium as MonteCarlo's Metropolis compression —
// hard spheres, periodic x and y, centres at z >= σ/2, frozen base spheres, weight m g z at
// temperature T — sampled by straight chains instead of single-sphere trials.
//
// A chain moves one active sphere at a time along one of ±x, ±y, ±z, and has a fixed total
// displacement ℓ. Events, each the first of its kind along the line (docs/physics.md §2.6 gives
// the global-balance argument for every rule):
//   - contact with a mobile sphere: the activity passes to it, same direction;
//   - contact with a base sphere or the floor: the active sphere reverses (e → −e);
//   - moving +z, the weight's factor: an event at an exponential distance of mean Tσ, after which
//     the active sphere moves −z (moving −z the weight never objects).
// Nothing is rejected and there is no step. The collision search scans Verlet lists (every sphere
// within σ + skin when they were built, nearest first), or the cell list along the segment ahead
// (CellList::forEachInBox); both find the same event, so the chains do not depend on the choice.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "arches/core/CellList.h"
#include "arches/core/Random.h"
#include "arches/generator/Packing.h"

namespace arches::generator {

struct EventChainOptions {
  double temperature = 0.01;             // units of m g σ, as MonteCarloOptions::temperature (βmg = 1/(Tσ))
  double chain_length = 1.0;             // ℓ: total displacement of one chain (σ)
  double displacement_per_sphere = 1.0;  // compress(): round(D·N / ℓ) chains, so D·N of displacement (σ)
  double max_segment = 0.5;              // longest stretch searched for a collision at once (σ)
  bool neighbour_lists = true;           // false: search the cell list itself (tests compare the two)
  double skin = 0.5;                     // Verlet skin (σ)
};

// Throws InvalidGeometry naming the bad value.
void validate(const EventChainOptions& options);

struct EventChainReport {
  std::size_t chains = 0;
  std::size_t events = 0;          // every stop along a chain (collisions, reversals, lifts, searches)
  std::size_t passes = 0;          // activity passed to another mobile sphere
  std::size_t base_reversals = 0;  // reversed on a base sphere
  std::size_t floor_reversals = 0;
  std::size_t lifts = 0;          // +z turned to −z by the weight's factor
  std::size_t jammed_chains = 0;  // ended early: the activity went round a jammed line (see run())
  std::size_t rebuilds = 0;       // of the Verlet lists
  double displacement = 0;        // total over all chains (σ)
  void add(const EventChainReport& other);
};

// Directions of a chain: +x, −x, +y, −y, +z, −z (axis = d / 2, negative when d is odd).
enum class ChainDirection : int { PlusX = 0, MinusX, PlusY, MinusY, PlusZ, MinusZ };

class EventChain {
 public:
  // The packing and the cell list must hold the same spheres; both are up to date whenever run()
  // or compress() returns (with Verlet lists the cell list is brought up to date only before each
  // rebuild and at the end).
  EventChain(Packing& packing, CellList& cells);

  // `chains` chains, each of total displacement options.chain_length, from a uniformly drawn
  // mobile sphere and a uniformly drawn one of the six directions, at options.temperature.
  // A chain whose activity makes more than a thousand consecutive moves shorter than 1e-12σ is
  // in a jammed line (spheres held between base spheres or periodic images along its axis, each
  // pass and reversal of zero length): the exact dynamics would stay at this configuration for
  // the rest of the chain, so the chain ends there, leaving it as it is.
  EventChainReport run(Random& random, const EventChainOptions& options, std::size_t chains);
  // run() with round(D·N / ℓ) chains (D = options.displacement_per_sphere, at least one chain).
  EventChainReport compress(Random& random, const EventChainOptions& options);
  static std::size_t chainsFor(const EventChainOptions& options, std::size_t mobile);

  // The nearest sphere met by `self`, centred at p, moving along `direction` by at most `reach`
  // (σ): its id and the distance to contact, or id −1 and `reach` when nothing is met; of two met
  // at the same distance, the lower id. A sphere already overlapping by rounding and ahead is met
  // at distance 0, so overlaps never deepen. From the cell list.
  struct Hit {
    double distance;
    int id;
  };
  Hit nearestHit(int self, const Vec3& p, ChainDirection direction, double reach) const;

 private:
  void chain(Random& random, int sphere, int direction, const EventChainOptions& options, EventChainReport& report);
  // Verlet lists: mobile m's list holds every sphere within σ + skin of it at the build, sorted
  // nearest first. A sphere that moved at most d_m since the build, moving s further, can only
  // meet spheres listed for it while s + d_m + max d <= skin (triangle inequality), which the
  // chain keeps by ending a search at that distance or rebuilding.
  void build(const EventChainOptions& options);
  Hit nearestListed(std::size_t mobile, const Vec3& p, int direction, double reach) const;
  void syncCells();

  Packing& packing_;
  CellList& cells_;
  double sigma_;
  bool lists_ = true;
  double skin_ = 0;
  struct Neighbour {
    int id;
    float reference_distance2;  // rounded down; ascending per list, the last a sentinel (id −1, ∞)
  };
  std::vector<std::uint32_t> first_;
  std::vector<Neighbour> neighbours_;
  std::vector<Vec3> reference_;  // mobile positions at the build
  std::vector<double> moved_;    // |position − reference| per mobile sphere (minimum image)
  double max_moved_ = 0;
  std::vector<std::pair<double, int>> by_distance_;  // scratch of build()
  bool cells_stale_ = false;
};

}  // namespace arches::generator
