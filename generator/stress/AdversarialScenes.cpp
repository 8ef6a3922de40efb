// The adversarial constructions. All are built around (3, 3) inside a 6σ box, within 2.5σ of it
// horizontally, so that translating them (across the seam, or to x ≈ 10³σ) keeps every
// neighbour relation.
#include "AdversarialScenes.h"

#include <cmath>
#include <stdexcept>

#include "arches/core/CellList.h"

namespace arches::generator::stress {

namespace {

constexpr double kPi = 3.14159265358979323846;

double logUniform(Random& rng, double lo_exp, double hi_exp) { return std::pow(10.0, rng.uniform(lo_exp, hi_exp)); }

Vec3 randomUnit(Random& rng) {
  const double z = rng.uniform(-1, 1), a = rng.uniform(0, 2 * kPi), r = std::sqrt(1 - z * z);
  return {r * std::cos(a), r * std::sin(a), z};
}

// Two unit vectors completing u to an orthonormal frame.
void frame(const Vec3& u, Vec3& e1, Vec3& e2) {
  e1 = (std::abs(u.z()) < 0.9 ? u.cross(Vec3::UnitZ()) : u.cross(Vec3::UnitX())).normalized();
  e2 = u.cross(e1);
}

// A gap from the contact up to and around the tolerance: exactly 0, inside it, at it, or a hair
// on either side of it; `t` is the tolerance as a distance.
double gapNearTolerance(Random& rng, double t) {
  switch (static_cast<int>(rng.uniform() * 5)) {
    case 0:
      return 0.0;
    case 1:
      return t * rng.uniform();
    case 2:
      return t;
    case 3:
      return t * (1 - logUniform(rng, -9, -3));
    default:
      return t * (1 + logUniform(rng, -9, -3));
  }
}

bool clearOf(const std::vector<Vec3>& spheres, const Vec3& p, double min_distance) {
  for (const Vec3& q : spheres)
    if ((q - p).norm() < min_distance) return false;
  return p.z() >= 0.5;
}

// Adds spheres at the given gaps from points near p, where they keep clear of everything else.
void addNeighbours(Random& rng, Scene& s, const Vec3& near, int count, double t) {
  for (int k = 0, attempts = 0; k < count && attempts < 200; ++attempts) {
    const Vec3 q = near + (1 + gapNearTolerance(rng, t)) * randomUnit(rng);
    std::vector<Vec3> all = s.frozen;
    all.push_back(s.mover);
    if (!clearOf(all, q, 1.0) || std::abs(q.x() - 3) > 2.5 || std::abs(q.y() - 3) > 2.5) continue;
    s.frozen.push_back(q);
    ++k;
  }
}

Scene nearlyTwoSigma(Random& rng, double t) {
  Scene s;
  const double eps = logUniform(rng, -14, -2);
  s.parameter = eps;
  const double d = 2 * (1 - eps);
  const double elevation = rng.uniform(-kPi / 3, kPi / 3), azimuth = rng.uniform(0, 2 * kPi);
  const Vec3 u(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
  const Vec3 mid(3, 3, 3);
  const Vec3 a = mid - u * (d / 2), b = mid + u * (d / 2);
  s.frozen = {a, b};
  // The mover at 1 + g from each, at a random angle about the axis.
  const double ra = 1 + gapNearTolerance(rng, t), rb = 1 + gapNearTolerance(rng, t);
  const double axial = (ra * ra - rb * rb + d * d) / (2 * d);
  const double radial = std::sqrt(std::max(0.0, ra * ra - axial * axial));
  Vec3 e1, e2;
  frame(u, e1, e2);
  const double psi = rng.uniform(0, 2 * kPi);
  s.mover = a + axial * u + radial * (std::cos(psi) * e1 + std::sin(psi) * e2);
  // Neighbours at the tolerance from the start and from points along the tiny circle.
  for (int k = 0; k < 3; ++k) {
    const double along = psi + rng.uniform(-kPi, kPi);
    addNeighbours(rng, s, a + axial * u + radial * (std::cos(along) * e1 + std::sin(along) * e2), 1, t);
  }
  addNeighbours(rng, s, s.mover, 1, t);
  if (rng.uniform() < 0.5) s.budget = 0.3;
  return s;
}

Scene nearlyCollinear(Random& rng, double t) {
  Scene s;
  const double eps = logUniform(rng, -14, -2);
  s.parameter = eps;
  const double turn = rng.uniform(0, 2 * kPi), height = rng.uniform(0.5, 2);
  const Vec3 along(std::cos(turn), std::sin(turn), 0), across(-std::sin(turn), std::cos(turn), 0);
  const Vec3 c = Vec3(3, 3, height) - along;
  // A touching row with the middle nudged off the line, or the ends opened by a hair.
  const double spread = rng.uniform() < 0.5 ? 1.0 : 1 + logUniform(rng, -14, -6);
  s.frozen = {c, c + spread * along + eps * across, c + 2 * spread * along};
  const Vec3 targets[] = {s.frozen[0],
                          s.frozen[1],
                          s.frozen[2],
                          (s.frozen[0] + s.frozen[1]) / 2,
                          (s.frozen[1] + s.frozen[2]) / 2,
                          (s.frozen[0] + s.frozen[1] + s.frozen[2]) / 3};
  const Vec3 aim = targets[static_cast<int>(rng.uniform() * 6)] + eps * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), 0);
  s.mover = Vec3(aim.x(), aim.y(), height + 3);
  addNeighbours(rng, s, s.frozen[1] + Vec3(0, 0, 1), 1, t);
  return s;
}

Scene floorAndBase(Random& rng, double t) {
  Scene s;
  const double lift =
      rng.uniform() < 0.3 ? 0.0 : (rng.uniform() < 0.5 ? logUniform(rng, -14, -6) : gapNearTolerance(rng, t));
  s.parameter = lift;
  s.frozen = {Vec3(3, 3, 0.5 + lift)};
  if (rng.uniform() < 0.5) {
    // A second floor sphere, so the mover may end in the gap touching both and the floor.
    const double turn = rng.uniform(0, 2 * kPi), spread = 1 + rng.uniform(0, 1);
    s.frozen.push_back(Vec3(3 + spread * std::cos(turn), 3 + spread * std::sin(turn), 0.5 + gapNearTolerance(rng, t)));
  }
  const double turn = rng.uniform(0, 2 * kPi), offset = rng.uniform(0, 1);
  s.mover = Vec3(3 + offset * std::cos(turn), 3 + offset * std::sin(turn), 3);
  if (rng.uniform() < 0.5) s.mover.z() = 0.5 + gapNearTolerance(rng, t) + 1e-3 * rng.uniform();
  if (!clearOf(s.frozen, s.mover, 1.0)) s.mover.z() = 3;
  return s;
}

Scene neighbourAtTolerance(Random& rng, double t, const DropAndRollOptions& options) {
  Scene s;
  // A floor pocket, rotated at random, and a mover dropped somewhere over it.
  const double turn = rng.uniform(0, 2 * kPi);
  for (int k = 0; k < 3; ++k) {
    const double a = turn + 2 * kPi * k / 3;
    s.frozen.emplace_back(3 + std::cos(a) / std::sqrt(3.0), 3 + std::sin(a) / std::sqrt(3.0), 0.5);
  }
  s.mover = Vec3(3 + rng.uniform(-0.8, 0.8), 3 + rng.uniform(-0.8, 0.8), 2.5);
  // Where the undisturbed turn passes after a random share of its path.
  Scene dry = s;
  const SceneOutcome full = runScene(dry, options, 1);
  dry.budget = std::max(1e-6, full.turn.path_length * rng.uniform());
  Packing packing(dry.box, 1.0, 1);
  CellList cells(dry.box, 1.0);
  for (const Vec3& q : dry.frozen) cells.insert(packing.addBase(q), q);
  const int id = 0;
  packing.setPosition(id, dry.mover);
  cells.insert(id, packing.position(id));
  DropAndRoll engine(packing, cells, options, 1);
  engine.move(id, dry.budget);
  const Vec3 on_path = packing.box().imageNear(packing.position(id), Vec3(3, 3, 0));
  const double offset = (rng.uniform() < 0.5 ? -1 : 1) * logUniform(rng, -9, 0);
  s.parameter = offset;
  for (int attempts = 0; attempts < 200; ++attempts) {
    const Vec3 q = on_path + (1 + t * (1 + offset)) * randomUnit(rng);
    std::vector<Vec3> all = s.frozen;
    all.push_back(s.mover);
    if (clearOf(all, q, 1.0)) {
      s.frozen.push_back(q);
      break;
    }
  }
  return s;
}

Scene translated(Scene s, const Vec3& shift, PeriodicBox box) {
  s.box = box;
  for (Vec3& q : s.frozen) q = box.wrap(q + shift);
  s.mover = box.wrap(s.mover + shift);
  return s;
}

Scene baseScene(Random& rng, double t, const DropAndRollOptions& options) {
  switch (static_cast<int>(rng.uniform() * 4)) {
    case 0:
      return nearlyTwoSigma(rng, t);
    case 1:
      return nearlyCollinear(rng, t);
    case 2:
      return neighbourAtTolerance(rng, t, options);
    default:
      return floorAndBase(rng, t);
  }
}

}  // namespace

std::vector<Family> allFamilies() {
  return {Family::NearlyTwoSigma, Family::NearlyCollinear, Family::NeighbourAtTolerance,
          Family::FloorAndBase,   Family::AcrossTheSeam,   Family::FarFromOrigin};
}

std::string familyName(Family family) {
  switch (family) {
    case Family::NearlyTwoSigma:
      return "supports nearly 2σ apart";
    case Family::NearlyCollinear:
      return "nearly collinear supports";
    case Family::NeighbourAtTolerance:
      return "neighbour at the tolerance from the path";
    case Family::FloorAndBase:
      return "floor and a base sphere at once";
    case Family::AcrossTheSeam:
      return "across the periodic seam";
    case Family::FarFromOrigin:
      return "at x ≈ 10³σ";
  }
  return "unknown";
}

Scene makeScene(Family family, Random& rng, double tolerance) {
  DropAndRollOptions options;
  options.contact_tolerance = tolerance;
  options.resting_supports = RestingSupports::KeepAsFound;
  switch (family) {
    case Family::NearlyTwoSigma:
      return nearlyTwoSigma(rng, tolerance);
    case Family::NearlyCollinear:
      return nearlyCollinear(rng, tolerance);
    case Family::NeighbourAtTolerance:
      return neighbourAtTolerance(rng, tolerance, options);
    case Family::FloorAndBase:
      return floorAndBase(rng, tolerance);
    case Family::AcrossTheSeam: {
      // The mover's start within half a σ of the corner, in either direction.
      Scene s = baseScene(rng, tolerance, options);
      const Vec3 shift(-s.mover.x() + rng.uniform(-0.5, 0.5), -s.mover.y() + rng.uniform(-0.5, 0.5), 0);
      return translated(s, shift, s.box);
    }
    case Family::FarFromOrigin: {
      Scene s = baseScene(rng, tolerance, options);
      return translated(s, Vec3(1024 - 3 + rng.uniform(-2, 2), 0, 0), PeriodicBox{1024, 6});
    }
  }
  throw std::invalid_argument("unknown scene family");
}

SceneOutcome runScene(const Scene& scene, const DropAndRollOptions& options, std::uint64_t nudge_seed) {
  Packing packing(scene.box, 1.0, 1);
  CellList cells(scene.box, 1.0);
  for (const Vec3& q : scene.frozen) {
    const int id = packing.addBase(q);
    cells.insert(id, packing.position(id));
  }
  const int id = 0;
  packing.setPosition(id, scene.mover);
  cells.insert(id, packing.position(id));
  DropAndRoll engine(packing, cells, options, nudge_seed);
  SceneOutcome out;
  out.turn = engine.move(id, scene.budget);
  out.clearance = clearanceOf(
      packing, id,
      out.turn.status == TurnStatus::Stable ? out.turn.supports : SupportIds{kUnstableId, kUnstableId, kUnstableId});
  return out;
}

}  // namespace arches::generator::stress
