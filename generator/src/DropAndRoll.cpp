// DropAndRoll: one sphere's turn as a chain of exact analytic segments (docs/physics.md §3).
#include "arches/generator/DropAndRoll.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "arches/generator/MotionPaths.h"

namespace arches::generator {

DropAndRoll::DropAndRoll(Packing& packing, CellList& cells, DropAndRollOptions options, std::uint64_t nudge_seed)
    : packing_(packing),
      cells_(cells),
      options_(options),
      sigma_(packing.sigma()),
      tolerance_(packing.sigma() * options.contact_tolerance),
      nudges_(nudge_seed) {
  if (!(options.contact_tolerance > 0 && options.contact_tolerance < 1e-3))
    throw InvalidGeometry("contact tolerance " + std::to_string(options.contact_tolerance) +
                          " σ must lie in (0, 1e-3)");
  if (options.max_segments < 1)
    throw InvalidGeometry("max_segments " + std::to_string(options.max_segments) + " must be positive");
}

namespace {

// Indices of the `count` largest forces among `active`, largest first, ties in `active` order
// (what a stable sort by decreasing force would put first), without allocating.
template <std::size_t K>
std::array<int, K> strongest(const SupportForces& forces, std::span<const int> active) {
  std::array<int, K> pick{};
  std::array<bool, 16> taken_small{};
  std::vector<bool> taken_large;
  if (active.size() > taken_small.size()) taken_large.assign(active.size(), false);
  auto taken = [&](std::size_t j) -> bool {
    return active.size() > taken_small.size() ? taken_large[j] : taken_small[j];
  };
  for (std::size_t k = 0; k < K; ++k) {
    std::size_t best = active.size();
    for (std::size_t j = 0; j < active.size(); ++j) {
      if (taken(j)) continue;
      if (best == active.size() ||
          forces.force[static_cast<std::size_t>(active[j])] > forces.force[static_cast<std::size_t>(active[best])])
        best = j;
    }
    if (active.size() > taken_small.size())
      taken_large[best] = true;
    else
      taken_small[best] = true;
    pick[k] = active[best];
  }
  return pick;
}

}  // namespace

std::vector<Contact> DropAndRoll::contactsAt(int self, const Vec3& p) const {
  std::vector<Contact> out;
  collectContacts(self, p, out);
  return out;
}

void DropAndRoll::collectContacts(int self, const Vec3& p, std::vector<Contact>& out) const {
  out.clear();
  const double reach = sigma_ + tolerance_;
  // Rejects on the squared distance first, with a margin far above rounding, so the square
  // root and the exact test below are only paid near contact.
  const double reject2 = reach * reach * (1 + 1e-9);
  // Most candidates of the cells are out of reach; while p lies within half a box of it, so
  // that every separation from a stored (wrapped) centre is within 1.5 box sides, they are
  // rejected branch-free first, with a wider margin still; the survivors take the exact path.
  const PeriodicBox& box = packing_.box();
  const PeriodicXY period(box);
  const bool near_box = period.servesPoint(p);
  const double prefilter2 = reject2 * (1 + 1e-6);
  cells_.forEachNear(p, reach, [&](int id) {
    if (id == self) return;
    if (near_box && squaredSeparationNear(packing_.position(id), p, period) > prefilter2) return;
    const Vec3 q = packing_.box().imageNear(packing_.position(id), p);
    const Vec3 d = p - q;
    if (d.squaredNorm() > reject2) return;
    const double r = d.norm();
    if (r <= reach && r > 0) out.push_back({id, q, d / r});
  });
  if (p.z() - sigma_ / 2 <= tolerance_) out.push_back({kFloorId, Vec3(p.x(), p.y(), 0.0), Vec3::UnitZ()});
  // Cell order depends on the history of insertions; sort so the NNLS sees the canonical order.
  std::sort(out.begin(), out.end(),
            [&](const Contact& a, const Contact& b) { return packing_.contactPrecedes(a.id, b.id); });
}

SupportIds DropAndRoll::supportsFrom(std::span<const Contact> contacts, const SupportForces& forces) const {
  for (int k : forces.active)
    if (contacts[static_cast<std::size_t>(k)].id == kFloorId) return {kFloorId, kFloorId, kFloorId};
  if (!carriesWeight(forces)) return {kUnstableId, kUnstableId, kUnstableId};
  // More than three positive forces only in degenerate balances: keep the three largest.
  const std::array<int, 3> order = strongest<3>(forces, forces.active);
  SupportIds ids{};
  for (int k = 0; k < 3; ++k)
    ids[static_cast<std::size_t>(k)] = contacts[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])].id;
  std::sort(ids.begin(), ids.end(), [&](int a, int b) { return packing_.contactPrecedes(a, b); });
  return ids;
}

SupportIds DropAndRoll::supportsOf(int id) const {
  const auto contacts = contactsAt(id, packing_.position(id));
  std::vector<Vec3> normals;
  for (const auto& c : contacts) normals.push_back(c.normal);
  return supportsFrom(contacts, solveSupportForces(normals));
}

Vec3 DropAndRoll::randomHorizontal() {
  const double angle = kTwoPi * nudges_.uniform();
  return {std::cos(angle), std::sin(angle), 0.0};
}

namespace {

// The minimum-norm solution of J·x = r for one to three rows. Rows are unit vectors, so for
// three the inverse is the cross products over the determinant and for two the 2 × 2 normal
// equations; near-dependent rows, and four, go to the complete orthogonal decomposition (which
// the closed forms agree with up to rounding and cost a small fraction of).
template <class Jacobian, class Residual>
Vec3 minimumNormStep(const Jacobian& jac, const Residual& res) {
  constexpr double kWellConditioned = 1e-8;
  const auto m = jac.rows();
  if (m == 1) {
    const Vec3 a = jac.row(0).transpose();
    const double aa = a.squaredNorm();
    if (aa > 0) return a * (res[0] / aa);
  } else if (m == 2) {
    const Vec3 a = jac.row(0).transpose(), b = jac.row(1).transpose();
    const double aa = a.squaredNorm(), bb = b.squaredNorm(), ab = a.dot(b);
    const double det = aa * bb - ab * ab;
    if (det > kWellConditioned * aa * bb)
      return a * ((bb * res[0] - ab * res[1]) / det) + b * ((aa * res[1] - ab * res[0]) / det);
  } else if (m == 3) {
    const Vec3 a = jac.row(0).transpose(), b = jac.row(1).transpose(), c = jac.row(2).transpose();
    const Vec3 bc = b.cross(c), ca = c.cross(a), ab = a.cross(b);
    const double det = a.dot(bc);
    if (std::abs(det) > std::sqrt(kWellConditioned) * a.norm() * b.norm() * c.norm())
      return (res[0] * bc + res[1] * ca + res[2] * ab) / det;
  }
  return jac.completeOrthogonalDecomposition().solve(res);
}

}  // namespace

Vec3 DropAndRoll::snap(Vec3 p, std::span<const Contact> constraints, std::span<const double> distance) const {
  // Gauss–Newton on |p − qⱼ| = dⱼ (and z = σ/2): ≤ 3 rows, a correction of rounding size, so two
  // minimum-norm steps reach machine precision. Fixed maximum sizes keep it off the heap.
  constexpr int kMaxRows = 4;
  const auto m = static_cast<Eigen::Index>(constraints.size());
  if (m == 0) return p;
  if (m > kMaxRows)
    throw std::invalid_argument("drop and roll: snap onto " + std::to_string(m) + " constraints, at most 4 supported");
  for (int iteration = 0; iteration < 3; ++iteration) {
    Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxRows, 3> jac(m, 3);
    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRows, 1> res(m);
    for (Eigen::Index j = 0; j < m; ++j) {
      const auto& c = constraints[static_cast<std::size_t>(j)];
      if (c.id == kFloorId) {
        jac.row(j) = Vec3::UnitZ().transpose();
        res[j] = p.z() - sigma_ / 2;
      } else {
        const Vec3 d = p - c.position;
        const double r = d.norm();
        jac.row(j) = (d / r).transpose();
        res[j] = r - (distance.empty() ? sigma_ : distance[static_cast<std::size_t>(j)]);
      }
    }
    // Already exact: the step would be zero, and so would every later one.
    if ((res.array() == 0.0).all()) break;
    const Vec3 step = minimumNormStep(jac, res);
    if (!step.allFinite()) break;
    p -= step;
  }
  return p;
}

DropAndRoll::Segment DropAndRoll::fall(int self, const Vec3& p, std::span<const Contact> contacts,
                                       double budget) const {
  auto touching = [&](int id) {
    return std::any_of(contacts.begin(), contacts.end(), [&](const Contact& c) { return c.id == id; });
  };
  Segment seg{p, 0.0, kNoHit, Vec3::Zero(), false};
  double best = p.z() - sigma_ / 2;  // the floor
  int best_id = kFloorId;
  Vec3 best_q = Vec3(p.x(), p.y(), 0.0);
  // Scan layers downward; a sphere in layer k lies below (k+1)·h, so nothing there can stop the
  // fall above (k+1)·h + σ.
  const double h = cells_.layerHeight();
  for (int k = std::min(cells_.layerOf(p.z()), cells_.layerCount() - 1); k >= 0; --k) {
    if (p.z() - best >= (k + 1) * h + sigma_) break;
    cells_.forEachInLayer(k, p, sigma_, [&](int id) {
      if (id == self) return;
      const Vec3 q = packing_.box().imageNear(packing_.position(id), p);
      const auto t = fallEntry(p, q, sigma_);
      if (!t) return;
      // A sphere already touching is ignored only for a grazing touch at path length ≈ 0.
      if (*t < 0 || (*t <= tolerance_ && touching(id))) return;
      if (*t < best || (*t == best && packing_.contactPrecedes(id, best_id))) best = *t, best_id = id, best_q = q;
    });
  }
  if (best >= budget) {
    seg.length = budget;
    seg.end.z() -= budget;
    return seg;
  }
  seg.length = best;
  seg.hit_id = best_id;
  seg.hit_position = best_q;
  if (best_id == kFloorId) {
    seg.end.z() = sigma_ / 2;
  } else {
    const double dx = p.x() - best_q.x(), dy = p.y() - best_q.y();
    seg.end.z() = best_q.z() + std::sqrt(std::max(0.0, sigma_ * sigma_ - dx * dx - dy * dy));
  }
  return seg;
}

namespace {

// Depth below σ that a grazing touch may reach by rounding alone (a few ulps of σ).
constexpr double kRoundOffDepth = 1e-14;

// The smallest distance between q and any point of the path's full circle.
double circleClosestApproach(const CirclePath& path, const Vec3& q) {
  const Vec3 w = path.centre - q;
  const double u = w.dot(path.e1), v = w.dot(path.e2);
  const double in_plane = std::hypot(u, v);
  const double out_of_plane = std::sqrt(std::max(0.0, w.squaredNorm() - in_plane * in_plane));
  return std::hypot(out_of_plane, in_plane - path.radius);
}

// Newton on the path's angle for the event where the mover meets q at σ (or, for the floor, its
// centre reaches σ/2): the closed-form root is accurate to about the rounding of its
// coefficients over the crossing's slope, and two or three steps take the distance to σ within
// round-off. A step that does not reduce the residual is not taken, and the refinement moves
// the sphere along the path by at most `reach` in all: at a grazing crossing the slope vanishes,
// the root's position is ill-conditioned while its distance is not, and a long step could carry
// the sphere past the next event.
double refineEntry(const CirclePath& path, int id, const Vec3& q, double phi, double sigma, double reach) {
  const double start = phi;
  auto residual = [&](double angle, double& slope) {
    const Vec3 x = path.point(angle);
    const Vec3 t = path.radius * (-std::sin(angle) * path.e1 + std::cos(angle) * path.e2);
    if (id == kFloorId) {
      slope = t.z();
      return x.z() - sigma / 2;
    }
    const Vec3 d = x - q;
    const double r = d.norm();
    slope = d.dot(t) / r;
    return r - sigma;
  };
  double slope = 0;
  double g = residual(phi, slope);
  for (int iteration = 0; iteration < 4 && g != 0 && slope != 0; ++iteration) {
    const double next = std::max(0.0, phi - g / slope);
    if (!(path.radius * std::abs(next - start) <= reach)) break;
    double next_slope = 0;
    const double next_g = residual(next, next_slope);
    if (!(std::abs(next_g) < std::abs(g))) break;
    phi = next, g = next_g, slope = next_slope;
  }
  return phi;
}

}  // namespace

DropAndRoll::Segment DropAndRoll::roll(int self, const Vec3& p, std::span<const Contact> contacts,
                                       std::span<const int> rolling_on, const SupportForces& forces, double budget,
                                       int& degenerate) {
  auto other_normals_ok = [&](const Vec3& direction) {
    for (std::size_t k = 0; k < contacts.size(); ++k) {
      if (std::find(rolling_on.begin(), rolling_on.end(), static_cast<int>(k)) != rolling_on.end()) continue;
      if (contacts[k].normal.dot(direction) < 0) return false;
    }
    return true;
  };
  // A path may not start into a contact it does not roll on: the event search cannot see an
  // entry at zero path length, so the sphere would pass through that neighbour. It enters at
  // first order (rate n·e₂ below −kEnteringRate per unit path; slower entries are undone by the
  // curvature within a penetration of order rate² σ, far below round-off), or, when the rate
  // is no larger than that, at second order (the distance's curvature along the path negative).
  constexpr double kEnteringRate = 1e-8;
  auto enters_none = [&](const CirclePath& path, std::span<const int> set) {
    for (std::size_t k = 0; k < contacts.size(); ++k) {
      if (std::find(set.begin(), set.end(), static_cast<int>(k)) != set.end()) continue;
      const Vec3& n = contacts[k].normal;
      const double rate = n.dot(path.e2);
      if (rate < -kEnteringRate) return false;
      if (rate >= kEnteringRate) continue;
      // d²/dφ² of |p − q|² at φ = 0 is 2ρ(ρ − (p − q)·e₁); of the height, −ρ e₁z.
      const double curvature =
          contacts[k].id == kFloorId ? -path.e1.z() : path.radius - (p - contacts[k].position).dot(path.e1);
      if (curvature < 0) return false;
    }
    return true;
  };
  std::optional<CirclePath> chosen_path;
  std::array<int, 2> chosen{-1, -1};
  auto accept = [&](std::span<const int> set, const CirclePath& candidate) {
    chosen_path = candidate;
    chosen = {set[0], set.size() > 1 ? set[1] : -1};
  };
  const Contact& a = contacts[static_cast<std::size_t>(rolling_on[0])];
  // The direction along a two-sphere circle only needs choosing exactly at its top.
  double sign = 1.0;
  if (rolling_on.size() == 1) {
    // On top of a (no downhill direction): a random horizontal nudge that leaves the other contacts.
    Vec3 nudge = randomHorizontal();
    for (int attempt = 0; attempt < 64 && !other_normals_ok(nudge); ++attempt) nudge = randomHorizontal();
    const CirclePath single = rollOnOne(p, a.position, (p - a.position).norm(), nudge, tolerance_);
    if (enters_none(single, rolling_on)) accept(rolling_on, single);
  } else {
    const Contact& b = contacts[static_cast<std::size_t>(rolling_on[1])];
    sign = nudges_.uniform() < 0.5 ? 1.0 : -1.0;
    auto circle = rollOnTwo(p, a.position, b.position, sigma_, sign);
    if (circle && circle->e2.z() == 0 && !other_normals_ok(circle->e2))
      circle = rollOnTwo(p, a.position, b.position, sigma_, -sign);
    if (circle && enters_none(*circle, rolling_on)) accept(rolling_on, *circle);
  }
  if (!chosen_path) {
    // The balance's rolling set gives no path (a pair 2σ apart or on a vertical axis) or one that
    // starts into another contact (near a sphere's top, where the descent direction vanishes and
    // a nudge picks it). Roll on one sphere of the set alone, else on one of them and another
    // contact, the stronger first, whichever path enters no contact it does not roll on.
    ++degenerate;
    std::array<int, 2> set{rolling_on[0], rolling_on.size() > 1 ? rolling_on[1] : -1};
    if (set[1] >= 0 && forces.force[static_cast<std::size_t>(set[1])] > forces.force[static_cast<std::size_t>(set[0])])
      std::swap(set[0], set[1]);
    const std::size_t members = set[1] >= 0 ? 2 : 1;
    // A candidate must also make progress: a pair whose circle releases at once gives nothing.
    auto admissible = [&](const CirclePath& candidate, std::span<const int> on) {
      return candidate.end_angle > 0 && enters_none(candidate, on);
    };
    for (std::size_t i = 0; i < members && members == 2 && !chosen_path; ++i) {
      const Vec3& q = contacts[static_cast<std::size_t>(set[i])].position;
      const CirclePath single = rollOnOne(p, q, (p - q).norm(), randomHorizontal(), tolerance_);
      if (admissible(single, std::span<const int>(&set[i], 1))) accept(std::span<const int>(&set[i], 1), single);
    }
    for (std::size_t i = 0; i < members && !chosen_path; ++i)
      for (std::size_t c = 0; c < contacts.size() && !chosen_path; ++c) {
        const int other = static_cast<int>(c);
        if (other == set[0] || other == set[1] || contacts[c].id == kFloorId) continue;
        const std::array<int, 2> two{set[i], other};
        const auto circle =
            rollOnTwo(p, contacts[static_cast<std::size_t>(set[i])].position, contacts[c].position, sigma_, sign);
        if (circle && admissible(*circle, two)) accept(two, *circle);
      }
    // Within round-off of a sphere's top the downhill side is a matter of rounding, not of
    // gravity: the sphere may roll over the top (rising by less than round-off) and down the
    // other side, away from the contact that blocks the side it leans to.
    for (std::size_t i = 0; i < members && !chosen_path; ++i) {
      const Vec3& q = contacts[static_cast<std::size_t>(set[i])].position;
      CirclePath over = rollOnOne(p, q, (p - q).norm(), randomHorizontal(), tolerance_);
      const double from_top = kTwoPi / 4 - over.end_angle;  // θ₀, the start's angle from the top
      if (!(from_top * from_top <= 2 * kRoundOffDepth)) continue;
      over.e2 = -over.e2;
      over.end_angle = kTwoPi / 4 + from_top;
      if (admissible(over, std::span<const int>(&set[i], 1))) accept(std::span<const int>(&set[i], 1), over);
    }
    // Every way out runs into a contact: the weight rests on the set alone (its forces balance
    // it to round-off), an equilibrium with no descent. The sphere stays where it is.
    if (!chosen_path) return Segment{p, 0.0, kNoHit, Vec3::Zero(), true};
  }
  rolling_on = std::span<const int>(chosen.data(), chosen[1] < 0 ? 1 : 2);
  const CirclePath path = *chosen_path;
  auto touching = [&](int id) {
    return std::any_of(contacts.begin(), contacts.end(), [&](const Contact& c) { return c.id == id; });
  };
  auto on_path = [&](int id) {
    for (int k : rolling_on)
      if (contacts[static_cast<std::size_t>(k)].id == id) return true;
    return false;
  };
  double best = std::min(path.end_angle, budget / path.radius);
  int best_id = kNoHit;
  Vec3 best_q = Vec3::Zero();
  const double grazing = tolerance_ / path.radius;  // path length ≈ 0, as an angle on this circle
  auto consider = [&](int id, const Vec3& q) {
    const double phi = id == kFloorId ? circleHeightEntry(path, sigma_ / 2) : circleEntry(path, q, sigma_);
    if (phi == kNoEvent) return;
    if (phi <= grazing && touching(id)) return;
    // A touching sphere whose distance along the whole circle never drops below σ by more than
    // round-off is grazed, not met: its crossings are the rounding of a double root at the
    // start, and stopping there would end the segment at zero length again and again.
    if (touching(id)) {
      const double deepest = id == kFloorId
                                 ? path.centre.z() - path.radius * std::hypot(path.e1.z(), path.e2.z()) - sigma_ / 2
                                 : circleClosestApproach(path, q) - sigma_;
      if (deepest >= -kRoundOffDepth * sigma_) return;
    }
    if (phi < best || (phi == best && best_id != kNoHit && packing_.contactPrecedes(id, best_id)))
      best = phi, best_id = id, best_q = q;
  };
  const double reach = path.radius + sigma_ + tolerance_;
  // A sphere farther than ρ + σ from the circle's centre cannot meet the path; the margin keeps
  // the squared test conservative, so only spheres that could give an event are solved for.
  const double reject2 = reach * reach * (1 + 1e-9);
  const PeriodicBox& box = packing_.box();
  // Any image other than the nearest lies at least half a box side away in x or y: when that
  // exceeds the reach (every box of 4σ or more), the nearest image is the only candidate.
  const bool other_images = !(box.lx > 2 * reach && box.ly > 2 * reach);
  if (!other_images && best <= kTwoPi / 2) {
    // Only the arc up to the present best angle matters: an arc of at most half a circle lies in
    // the ball on its chord, so a sphere can meet it only within half a chord + σ of the chord's
    // midpoint (≈ 1.25σ at δ = σ/2, against ρ + σ ≈ 2σ around the circle's centre).
    const Vec3 start = path.point(0), end = path.point(best);
    const Vec3 mid = (start + end) / 2;
    const double arc_reach = (end - start).norm() / 2 * (1 + 1e-9) + sigma_ + tolerance_ * 2;
    const double arc_reject2 = arc_reach * arc_reach;
    // Within arc reach of mid there is at most one image of a sphere, the one nearest mid, so
    // candidates whose nearest image is out of arc reach can go first, branch-free (see
    // collectContacts); the margin leaves the exact tests below to decide the rest.
    const PeriodicXY period(box);
    const bool near_box = period.servesPoint(mid);
    const double prefilter2 = arc_reject2 * (1 + 1e-6);
    cells_.forEachNear(mid, arc_reach, [&](int id) {
      if (near_box && squaredSeparationNear(packing_.position(id), mid, period) > prefilter2) return;
      if (id == self || on_path(id)) return;
      const Vec3 q0 = packing_.box().imageNear(packing_.position(id), path.centre);
      if ((q0 - mid).squaredNorm() <= arc_reject2 && (q0 - path.centre).squaredNorm() <= reject2) consider(id, q0);
    });
  } else
    cells_.forEachNear(path.centre, reach, [&](int id) {
      if (id == self || on_path(id)) return;
      const Vec3 q0 = packing_.box().imageNear(packing_.position(id), path.centre);
      if (!other_images) {
        if ((q0 - path.centre).squaredNorm() <= reject2) consider(id, q0);
        return;
      }
      // Small boxes can hold two images of one sphere within reach of the circle.
      for (int sx = -1; sx <= 1; ++sx)
        for (int sy = -1; sy <= 1; ++sy) {
          const Vec3 q = q0 + Vec3(sx * box.lx, sy * box.ly, 0.0);
          if ((sx != 0 || sy != 0) && (q - path.centre).norm() > reach) continue;
          consider(id, q);
        }
    });
  if (path.centre.z() - path.radius - sigma_ / 2 <= tolerance_) consider(kFloorId, Vec3::Zero());

  // The end point stays on the path, so the spheres rolled on keep the distances the path
  // keeps (to round-off, whatever the circle's radius); a new contact's angle is refined on the
  // path, not by moving off it onto all constraints at once, which is ill-conditioned on small
  // circles (normals of a pair 2σ apart are nearly opposite).
  const double phi = best_id == kNoHit ? best : refineEntry(path, best_id, best_q, best, sigma_, tolerance_);
  Segment seg{path.point(phi), path.radius * phi, best_id, best_q, false};
  return seg;
}

TurnResult DropAndRoll::move(int id, double budget) {
  if (!packing_.isMobile(id))
    throw std::invalid_argument("drop and roll: " + std::to_string(id) + " is not a mobile sphere id");
  if (!(budget > 0))
    throw std::invalid_argument("drop and roll: path budget " + std::to_string(budget) + " must be positive");
  TurnResult result;
  Vec3 p = packing_.position(id);
  result.start = p;
  double remaining = budget;
  const std::vector<Contact>& contacts = contacts_;
  const SupportForces& forces = forces_;
  for (result.segments = 0; result.segments < options_.max_segments; ++result.segments) {
    collectContacts(id, p, contacts_);
    normals_.clear();
    for (const auto& c : contacts) normals_.push_back(c.normal);
    solveSupportForces(normals_, forces_);
    const SupportIds supports = supportsFrom(contacts, forces);
    if (supports[0] != kUnstableId) {
      result.status = TurnStatus::Stable;
      result.supports = supports;
      // Supports found within the tolerance (not by an event of this turn) are snapped to
      // exactly σ too; the correction is at most the tolerance.
      std::array<Contact, 3> resting;
      std::size_t m = 0;
      for (const auto& c : contacts)
        if (m < resting.size() && std::find(supports.begin(), supports.end(), c.id) != supports.end()) resting[m++] = c;
      if (supports[0] == kFloorId) m = std::min<std::size_t>(m, 1);
      const Vec3 snapped = snap(p, std::span<const Contact>(resting.data(), m));
      if (options_.resting_supports == RestingSupports::SnapToContact && (snapped - p).norm() <= 2 * tolerance_)
        p = packing_.box().wrap(snapped);  // 2×: rounding of the gap itself
      break;
    }
    if (!(remaining > 0)) {
      result.status = TurnStatus::BudgetExhausted;
      break;
    }
    std::span<const int> rolling_on(forces.active);
    std::array<int, 2> two_largest{};
    if (rolling_on.size() > 2) {
      // Rank-deficient balance that does not carry the weight: keep the two largest forces.
      two_largest = strongest<2>(forces, forces.active);
      rolling_on = std::span<const int>(two_largest);
      ++result.degenerate;
    }
    const Segment seg = rolling_on.empty() ? fall(id, p, contacts, remaining)
                                           : roll(id, p, contacts, rolling_on, forces, remaining, result.degenerate);
    if (seg.jammed) {
      result.status = TurnStatus::Jammed;
      break;
    }
    p = packing_.box().wrap(seg.end);
    result.path_length += seg.length;
    remaining -= seg.length;
    if (!p.allFinite())
      throw std::runtime_error("drop and roll: sphere " + std::to_string(id) + " reached a non-finite position");
  }
  packing_.setPosition(id, p);
  cells_.move(id, packing_.position(id));
  return result;
}

}  // namespace arches::generator
