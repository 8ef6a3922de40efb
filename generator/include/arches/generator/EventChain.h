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
// Nothing is rejected and there is no step. The collision search uses the cell list along the
// segment ahead (CellList::forEachInBox), and the cell list is kept exact after every event.
#pragma once

#include <cstddef>
#include <cstdint>

#include "arches/core/CellList.h"
#include "arches/core/Random.h"
#include "arches/generator/Packing.h"

namespace arches::generator {

struct EventChainOptions {
  double temperature = 0.01;             // units of m g σ, as MonteCarloOptions::temperature (βmg = 1/(Tσ))
  double chain_length = 1.0;             // ℓ: total displacement of one chain (σ)
  double displacement_per_sphere = 1.0;  // compress(): round(D·N / ℓ) chains, so D·N of displacement (σ)
  double max_segment = 0.5;              // longest stretch searched for a collision at once (σ)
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
  std::size_t jammed_chains = 0;  // ended early: the activity went round a jammed line (see chain())
  double displacement = 0;        // total over all chains (σ)
  void add(const EventChainReport& other);
};

// Directions of a chain: +x, −x, +y, −y, +z, −z (axis = d / 2, negative when d is odd).
enum class ChainDirection : int { PlusX = 0, MinusX, PlusY, MinusY, PlusZ, MinusZ };

class EventChain {
 public:
  // The packing and the cell list must hold the same spheres; both are updated by every event.
  EventChain(Packing& packing, CellList& cells);

  // One chain of total displacement `length` (σ) starting with mobile sphere `sphere` (packing id),
  // at options.temperature, searching options.max_segment ahead at a time.
  // A chain whose activity makes more than a thousand consecutive moves shorter than 1e-12σ is
  // in a jammed line (spheres held between base spheres or periodic images along its axis, each
  // pass and reversal of zero length): the exact dynamics would stay at this configuration for
  // the rest of the chain, so the chain ends there, leaving it as it is.
  void chain(Random& random, int sphere, ChainDirection direction, double length, const EventChainOptions& options,
             EventChainReport& report);

  // `chains` chains, each of options.chain_length, from a uniformly drawn mobile sphere and a
  // uniformly drawn one of the six directions.
  EventChainReport run(Random& random, const EventChainOptions& options, std::size_t chains);
  // run() with round(D·N / ℓ) chains (D = options.displacement_per_sphere, at least one chain).
  EventChainReport compress(Random& random, const EventChainOptions& options);
  static std::size_t chainsFor(const EventChainOptions& options, std::size_t mobile);

  // The nearest sphere met by `self`, centred at p, moving along `direction` by at most `reach`
  // (σ): its id and the distance to contact, or id −1 and `reach` when nothing is met. A sphere
  // already overlapping by rounding and ahead is met at distance 0, so overlaps never deepen.
  struct Hit {
    double distance;
    int id;
  };
  Hit nearestHit(int self, const Vec3& p, ChainDirection direction, double reach) const;

 private:
  Packing& packing_;
  CellList& cells_;
  double sigma_;
};

}  // namespace arches::generator
