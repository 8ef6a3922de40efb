// The drop-and-roll engine: moves one sphere along its steepest-descent path under gravity and
// non-overlap (fall, roll on one, roll on two) through exact contact events, until it is
// stable or a path budget is spent. Shared by the sequential deposit (budget ∞) and the
// shaking cycle's non-sequential drop and roll (bounded budget δ per turn).
//
// Each turn starts from the geometry as it is (contacts recomputed, so neighbours may have
// moved or be unstable themselves); within a turn nothing else moves. The active supports
// come from the exact NNLS of SupportForces, never from rules of thumb; a new contact is
// snapped to exactly σ; one contact tolerance, a distance, is used throughout.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "arches/core/CellList.h"
#include "arches/core/Random.h"
#include "arches/core/SupportForces.h"
#include "arches/generator/Packing.h"

namespace arches::generator {

// Two spheres touch if their gap is at most this fraction of σ (also the floor): the one contact
// tolerance of the generator, its output and its checkers. Contacts are made at exactly σ and
// kept at the distance they were made, so it only has to cover round-off, with room: coordinates
// below ~50σ carry rounding of ≤ 1e-14σ, and ⟨Z⟩ and the bridge statistics are the same from
// 1e-12 to 1e-8 (docs/numerics.md).
inline constexpr double kDefaultContactTolerance = 1e-12;

// What a turn that ends stable does with supports it found within the tolerance rather than by
// an event of the turn (an event's contact is made at exactly σ either way).
enum class RestingSupports {
  // The sphere is moved onto them at exactly σ, a correction of at most two tolerances: the
  // sequential deposit, where nothing rests on the sphere that moves.
  SnapToContact,
  // The sphere stays where it came to rest: the shaking stage, where a resting sphere's support
  // can carry other spheres, and the correction pressed them into it by up to 2.4e-9σ
  // (docs/shaking.md).
  KeepAsFound,
};

struct DropAndRollOptions {
  double contact_tolerance = kDefaultContactTolerance;
  // Analytic segments allowed in one turn before the sphere is declared stuck.
  int max_segments = 10000;
  RestingSupports resting_supports = RestingSupports::SnapToContact;
};

// A sphere or the floor touching the mover: `position` is the minimum image of the other
// sphere nearest the mover (for the floor, the mover's foot point at z = 0).
struct Contact {
  int id;  // sphere id or kFloorId
  Vec3 position;
  Vec3 normal;  // unit, from the contact toward the mover's centre
};

enum class TurnStatus {
  Stable,           // at rest on three supports (or the floor)
  BudgetExhausted,  // path budget spent while still moving
  SegmentLimit,     // max_segments reached (reported as unstable)
  Jammed,           // held by two supports whose forces balance the weight, with no way down
                    // that enters no other contact (reported as unstable; rare, see docs/numerics.md)
};

// Sphere ids in Packing::contactPrecedes order, or {kFloorId ×3}, or {kUnstableId ×3}.
using SupportIds = std::array<int, 3>;

struct TurnResult {
  TurnStatus status = TurnStatus::SegmentLimit;
  SupportIds supports{kUnstableId, kUnstableId, kUnstableId};
  double path_length = 0;  // in units of length (σ = packing.sigma())
  int segments = 0;
  // Segments whose balance gave no admissible path (a rank-deficient triple, a pair with a
  // vertical axis or 2σ apart, or a path starting into a contact it does not roll on) and rolled
  // on other supports instead (docs/numerics.md): counted to show they are rare.
  int degenerate = 0;
  Vec3 start = Vec3::Zero();  // the centre at the start of the turn (for tracing a turn back)
};

class DropAndRoll {
 public:
  // The packing and the cell list must hold the same spheres; both are updated by move().
  DropAndRoll(Packing& packing, CellList& cells, DropAndRollOptions options, std::uint64_t nudge_seed);

  // Moves mobile sphere `id` along at most `budget` of path length.
  TurnResult move(int id, double budget = std::numeric_limits<double>::infinity());

  // Every sphere (and the floor) within the contact tolerance of point p, excluding `self`, in
  // Packing::contactPrecedes order.
  std::vector<Contact> contactsAt(int self, const Vec3& p) const;
  // Three-contact stability test at the sphere's current position: its supports, or kUnstableId ×3.
  SupportIds supportsOf(int id) const;

  double contactDistance() const { return sigma_ * (1 + options_.contact_tolerance); }
  const DropAndRollOptions& options() const { return options_; }

 private:
  struct Segment {
    Vec3 end;
    double length;
    int hit_id;  // sphere entering contact, kFloorId, or kNoHit
    Vec3 hit_position;
    bool jammed;  // no admissible path: the turn ends where it is
  };
  static constexpr int kNoHit = -100;

  // contactsAt into a caller's buffer (cleared first), so a turn reuses one allocation.
  void collectContacts(int self, const Vec3& p, std::vector<Contact>& out) const;
  Segment fall(int self, const Vec3& p, std::span<const Contact> contacts, double budget) const;
  Segment roll(int self, const Vec3& p, std::span<const Contact> contacts, std::span<const int> rolling_on,
               const SupportForces& forces, double budget, int& degenerate);
  // Moves p so that it sits at distance[j] from each listed sphere (σ where `distance` is
  // empty; z = σ/2 for the floor); at most 4 constraints.
  Vec3 snap(Vec3 p, std::span<const Contact> constraints, std::span<const double> distance = {}) const;
  SupportIds supportsFrom(std::span<const Contact> contacts, const SupportForces& forces) const;
  Vec3 randomHorizontal();

  Packing& packing_;
  CellList& cells_;
  DropAndRollOptions options_;
  double sigma_;
  double tolerance_;  // contact tolerance as a distance
  Random nudges_;
  // Per-segment work storage, kept between turns so the engine does not allocate per segment.
  std::vector<Contact> contacts_;
  std::vector<Vec3> normals_;
  SupportForces forces_;
};

}  // namespace arches::generator
