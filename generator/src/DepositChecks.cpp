// DepositChecks: invariants, φ(z), tetrahedron volumes and α from a Configuration message.
#include "arches/generator/DepositChecks.h"

#include <algorithm>
#include <cmath>

#include "arches/generator/CellList.h"
#include "arches/generator/Packing.h"
#include "arches/generator/SupportForces.h"

namespace arches::generator {

namespace {

Vec3 at(const google::protobuf::RepeatedField<double>& xyz, int i) {
  return {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
}

// All spheres of the message in message-id order (mobile, then base).
std::vector<Vec3> allCentres(const v1::Configuration& c) {
  std::vector<Vec3> out;
  for (int i = 0; i < c.positions_size() / 3; ++i) out.push_back(at(c.positions(), i));
  for (int i = 0; i < c.base_positions_size() / 3; ++i) out.push_back(at(c.base_positions(), i));
  return out;
}

// Volume of a sphere of radius r centred at height zc between z = a and z = b.
double sphereSlabVolume(double zc, double r, double a, double b) {
  const double lo = std::max(a, zc - r), hi = std::min(b, zc + r);
  if (!(hi > lo)) return 0.0;
  auto primitive = [&](double z) {
    const double u = z - zc;
    return M_PI * (r * r * u - u * u * u / 3);
  };
  return primitive(hi) - primitive(lo);
}

}  // namespace

bool InvariantReport::geometryOk() const {
  return non_finite == 0 && outside_box == 0 && below_floor == 0 && supports_not_touching == 0 && failed_stability == 0 &&
         overlapping_pairs == 0;
}

bool InvariantReport::ok() const { return geometryOk() && unstable_marked == 0; }

InvariantReport checkInvariants(const v1::Configuration& c, double tolerance) {
  InvariantReport r;
  const double sigma = c.diameter();
  const double tol = tolerance * sigma;
  const Box box{c.box().lx(), c.box().ly()};
  const Packing geometry(box, sigma);
  const auto centres = allCentres(c);
  const int n = c.positions_size() / 3;
  r.spheres = static_cast<std::size_t>(n);
  for (double v : c.positions()) r.non_finite += !std::isfinite(v);
  for (double v : c.base_positions()) r.non_finite += !std::isfinite(v);
  if (r.non_finite) return r;
  CellList cells(box, sigma);
  for (std::size_t i = 0; i < centres.size(); ++i) cells.insert(static_cast<int>(i), centres[i]);
  for (int i = 0; i < n; ++i) {
    const Vec3& p = centres[static_cast<std::size_t>(i)];
    r.outside_box += !(p.x() >= 0 && p.x() < box.lx && p.y() >= 0 && p.y() < box.ly);
    r.below_floor += p.z() < sigma / 2 - tol;
  }
  // Pairs involving at least one mobile sphere (the base is built separately and checked by its own tests).
  for (int i = 0; i < n; ++i) {
    const Vec3& p = centres[static_cast<std::size_t>(i)];
    cells.forEachNear(p, sigma, [&](int j) {
      if (j == i || (j < n && j < i)) return;
      const double d = geometry.minimumImage(centres[static_cast<std::size_t>(j)] - p).norm();
      r.max_overlap = std::max(r.max_overlap, (sigma - d) / sigma);
      r.overlapping_pairs += d < sigma - tol;
    });
  }
  for (int i = 0; i < n; ++i) {
    const Vec3& p = centres[static_cast<std::size_t>(i)];
    const int s[3] = {c.supports(3 * i), c.supports(3 * i + 1), c.supports(3 * i + 2)};
    if (s[0] == -2) { ++r.unstable_marked; continue; }
    if (s[0] == -1) {
      ++r.floor_supported;
      const double gap = std::abs(p.z() - sigma / 2);
      r.max_support_gap = std::max(r.max_support_gap, gap / sigma);
      r.supports_not_touching += gap > tol;
      continue;
    }
    std::vector<Vec3> normals;
    for (int k : s) {
      const Vec3 d = geometry.minimumImage(p - centres[static_cast<std::size_t>(k)]);
      const double gap = std::abs(d.norm() - sigma);
      r.max_support_gap = std::max(r.max_support_gap, gap / sigma);
      r.supports_not_touching += gap > tol;
      normals.push_back(d.normalized());
    }
    const SupportForces f = solveSupportForces(normals);
    r.failed_stability += !(carriesWeight(f) && f.active.size() == 3);
  }
  return r;
}

double packingFraction(const v1::Configuration& c, double zlo, double zhi) {
  const double r = c.diameter() / 2;
  double volume = 0;
  for (int i = 0; i < c.positions_size() / 3; ++i) volume += sphereSlabVolume(c.positions(3 * i + 2), r, zlo, zhi);
  return volume / (c.box().lx() * c.box().ly() * (zhi - zlo));
}

std::vector<double> packingFractionProfile(const v1::Configuration& c, double z0, double dz, std::size_t slabs) {
  std::vector<double> out(slabs, 0.0);
  const double r = c.diameter() / 2;
  const double area = c.box().lx() * c.box().ly();
  for (int i = 0; i < c.positions_size() / 3; ++i) {
    const double zc = c.positions(3 * i + 2);
    const auto first = static_cast<long long>(std::floor((zc - r - z0) / dz));
    const auto last = static_cast<long long>(std::floor((zc + r - z0) / dz));
    for (long long k = std::max(0ll, first); k <= last && k < static_cast<long long>(slabs); ++k)
      out[static_cast<std::size_t>(k)] += sphereSlabVolume(zc, r, z0 + static_cast<double>(k) * dz, z0 + static_cast<double>(k + 1) * dz);
  }
  for (double& v : out) v /= area * dz;
  return out;
}

double topHeight(const v1::Configuration& c) {
  double top = 0;
  for (int i = 0; i < c.positions_size() / 3; ++i) top = std::max(top, c.positions(3 * i + 2));
  return top;
}

std::vector<double> tetrahedronVolumes(const v1::Configuration& c) {
  const Packing geometry(Box{c.box().lx(), c.box().ly()}, c.diameter());
  const auto centres = allCentres(c);
  const double s3 = c.diameter() * c.diameter() * c.diameter();
  std::vector<double> out;
  for (int i = 0; i < c.positions_size() / 3; ++i) {
    if (c.supports(3 * i) < 0) continue;
    const Vec3& p = centres[static_cast<std::size_t>(i)];
    Vec3 e[3];
    for (int k = 0; k < 3; ++k) e[k] = geometry.minimumImage(centres[static_cast<std::size_t>(c.supports(3 * i + k))] - p);
    out.push_back(std::abs(e[0].dot(e[1].cross(e[2]))) / 6 / s3);
  }
  return out;
}

double smoothedMode(const std::vector<double>& values, double bandwidth, double lo, double hi, double step) {
  double mode = lo, best = -1;
  for (double x = lo; x <= hi; x += step) {
    double density = 0;
    for (double v : values) density += std::exp(-0.5 * (v - x) * (v - x) / (bandwidth * bandwidth));
    if (density > best) best = density, mode = x;
  }
  return mode;
}

MutualSupport mutualSupport(const v1::Configuration& c) {
  MutualSupport m;
  const int n = c.positions_size() / 3;
  auto supports = [&](int i, int j) {
    for (int k = 0; k < 3; ++k) if (c.supports(3 * i + k) == j) return true;
    return false;
  };
  for (int i = 0; i < n; ++i) {
    if (c.supports(3 * i) < 0) continue;
    int alpha = 0;
    for (int k = 0; k < 3; ++k) {
      const int j = c.supports(3 * i + k);
      alpha += j >= 0 && j < n && supports(j, i);
    }
    ++m.count[alpha];
  }
  return m;
}

double MutualSupport::meanZ() const {
  const double total = static_cast<double>(count[0] + count[1] + count[2] + count[3]);
  if (total == 0) return 0;
  double alpha = 0;
  for (int a = 0; a < 4; ++a) alpha += a * static_cast<double>(count[a]);
  return 6 - alpha / total;
}

}  // namespace arches::generator
