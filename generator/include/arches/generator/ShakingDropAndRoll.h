// Stage 3 of a shaking cycle: the non-sequential drop and roll (docs/physics.md §2). Sweeps over the
// unstable spheres, bottom-up by height, each moving at most a path length δ per turn along its
// exact descent path (DropAndRoll with a budget), so spheres roll on neighbours that are still
// unstable and can come to support one another. A sphere whose support moves is unstable again
// and takes its next turn in the next sweep.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "arches/generator/DropAndRoll.h"
#include "arches/generator/Packing.h"

namespace arches::generator {

struct ShakingDropAndRollOptions {
  // Path budget δ per turn (σ); infinity makes every turn a full sequential drop and roll. 0.5 puts
  // ⟨Z⟩ in the paper's 4.6 ± 0.1 at N = 2200 (0.2 gives 4.48; docs/shaking.md).
  double path_budget = 0.5;
  // Sweeps before the stage gives up; spheres still unstable then are reported, never hidden.
  int max_sweeps = 5000;
};

// Throws InvalidGeometry naming the bad value.
void validate(const ShakingDropAndRollOptions& options);

struct ShakingDropAndRollReport {
  int sweeps = 0;
  std::size_t turns = 0;
  std::size_t segments = 0;
  double path_length = 0;        // summed over all turns (σ)
  std::size_t destabilised = 0;  // times a stable sphere lost its rest because a support moved
  std::size_t unstable = 0;      // spheres not stabilised when the stage ended
  bool converged() const { return unstable == 0; }
};

// Called after every turn (tests use it to watch the potential energy).
using TurnObserver = std::function<void(int id, const TurnResult& turn)>;

class ShakingDropAndRoll {
 public:
  // engine must act on `packing` (and its cell list).
  ShakingDropAndRoll(Packing& packing, DropAndRoll& engine, ShakingDropAndRollOptions options);

  // supports: one triple per mobile sphere, by id;
  // entries equal to kUnstableId ×3 are the spheres to move, the others are taken as resting on
  // the listed supports. On return every entry holds the sphere's supports or kUnstableId ×3.
  ShakingDropAndRollReport run(std::vector<SupportIds>& supports, const TurnObserver& observer = {});

 private:
  void setSupports(int mobile, const SupportIds& s, std::vector<SupportIds>& supports);
  void clearSupports(int mobile, std::vector<SupportIds>& supports);

  Packing& packing_;
  DropAndRoll& engine_;
  ShakingDropAndRollOptions options_;
  // dependents_[j]: ids of the mobile spheres resting on sphere j (reverse supports).
  std::vector<std::vector<int>> dependents_;
  double height(int mobile) const;
  // Puts current_ in bottom-up order by height, ties by id.
  void orderSweep();
  // Queues a sphere for the next sweep unless it is already queued there.
  void requeue(int mobile);

  std::vector<char> queued_;  // waiting in next_
  std::vector<int> current_, next_;
};

}  // namespace arches::generator
