// p(α), <Z>, N(n), tetrahedron volumes and the slab packing fraction.
#include "arches/analyzer/ConfigurationStatistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace arches::analyzer {

SphereStateStatistics ConfigurationStatistics::sphereStates(const ConfigurationView& view, const SupportGraph& graph) {
  SphereStateStatistics s;
  const std::int32_t n = view.nMobile();
  std::array<std::int64_t, 4> count{};
  std::int64_t contacts = 0;
  for (std::int32_t i = 0; i < n; ++i) {
    const std::int32_t a = graph.alpha()[i];
    if (a == kUnstabilisedAlpha) continue;
    ++count[a];
    // Count the contact (i, s) here unless s is a sphere with a smaller id that already counted
    // the same contact from its side (s rests on i too).
    const std::int32_t* sup = view.supports(i);
    for (int k = 0; k < 3; ++k) {
      const std::int32_t id = sup[k];
      if (view.isMobile(id) && id < i) {
        const std::int32_t* t = view.supports(id);
        if (t[0] == i || t[1] == i || t[2] == i) continue;
      }
      ++contacts;
    }
  }
  s.alpha_count = count;
  s.n_unstabilised = graph.nUnstabilised();
  s.n_stabilised = n - s.n_unstabilised;
  if (s.n_stabilised == 0) return s;
  const double ns = s.n_stabilised;
  for (int a = 0; a < 4; ++a) {
    s.p_alpha[a] = static_cast<double>(count[a]) / ns;
    s.z_eq1 += 2.0 * (3.0 - a / 2.0) * s.p_alpha[a];
  }
  s.z_contacts = 2.0 * static_cast<double>(contacts) / ns;
  return s;
}

void ConfigurationStatistics::sizeCounts(const BridgeFinder& bridges, std::vector<std::uint32_t>& counts) {
  // Labels are sorted largest first, so the first stabilised bridge fixes the length.
  counts.clear();
  for (std::uint32_t l = 0; l < bridges.numBridges(); ++l) {
    if (bridges.unstabilised(l)) continue;
    const std::uint32_t n = bridges.size(l);
    if (counts.size() <= n) counts.resize(n + 1, 0);
    ++counts[n];
  }
  if (counts.empty()) counts.push_back(0);
}

void ConfigurationStatistics::tetrahedronVolumes(const ConfigurationView& view, std::span<double> volumes) {
  const PeriodicBox& box = view.box();
  for (std::int32_t i = 0; i < view.nMobile(); ++i) {
    const std::int32_t* s = view.supports(i);
    if (s[0] < 0 || s[1] < 0 || s[2] < 0) {
      volumes[i] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    const Vec3 r = view.position(i);
    const Vec3 a = box.minimumImage(view.position(s[0]) - r);
    const Vec3 b = box.minimumImage(view.position(s[1]) - r);
    const Vec3 c = box.minimumImage(view.position(s[2]) - r);
    volumes[i] = std::abs(a.dot(b.cross(c))) / 6.0;
  }
}

namespace {

// Volume of a sphere of radius R centred at height c that lies between z = lo and z = hi.
double sliceVolume(double c, double radius, double lo, double hi) {
  const double t1 = std::max(lo, c - radius) - c;
  const double t2 = std::min(hi, c + radius) - c;
  if (t2 <= t1) return 0.0;
  const auto primitive = [radius](double t) { return radius * radius * t - t * t * t / 3.0; };
  return std::numbers::pi * (primitive(t2) - primitive(t1));
}

}  // namespace

SlabPackingFraction ConfigurationStatistics::packingFraction(const ConfigurationView& view, double margin_sigma) {
  SlabPackingFraction f;
  const double sigma = view.sigma();
  const PeriodicBox& box = view.box();
  const std::int32_t n = view.nMobile(), nb = view.nBase();
  // Tops are centre + own radius. With one size the radius is added once after the maximum and
  // the mean, as it always was; per sphere it goes into each top (a small sphere's centre can lie
  // higher than a large one's whose top is higher).
  const bool one_size = view.monodisperse();
  const double radius = 0.5 * sigma;
  const auto own = [&](std::int32_t id) { return one_size ? 0.0 : view.radius(id); };
  const double shared = one_size ? radius : 0.0;

  f.base_top = 0.0;
  if (nb > 0) {
    double top = -std::numeric_limits<double>::infinity();
    for (std::int32_t b = 0; b < nb; ++b) top = std::max(top, view.position(n + b).z() + own(n + b));
    f.base_top = top + shared;
  }

  // Free surface: columns at least 2σ wide, so each holds several top spheres, and the mean of
  // their highest tops smooths the rough top layer.
  // At most 1024 a side (boxes beyond 2048σ get wider columns), so a box as wide as validation
  // allows cannot ask for an impossible grid.
  constexpr double kMaxColumns = 1024;
  const int ncx = static_cast<int>(std::clamp(std::floor(box.lx / (2.0 * sigma)), 1.0, kMaxColumns));
  const int ncy = static_cast<int>(std::clamp(std::floor(box.ly / (2.0 * sigma)), 1.0, kMaxColumns));
  column_top_.assign(static_cast<std::size_t>(ncx) * ncy, -std::numeric_limits<double>::infinity());
  for (std::int32_t i = 0; i < n; ++i) {
    const Vec3 p = box.wrap(view.position(i));
    // Clamped before the conversion: a wrapped coordinate can sit a rounding outside the box.
    const int cx = static_cast<int>(std::clamp(std::floor(p.x() / box.lx * ncx), 0.0, ncx - 1.0));
    const int cy = static_cast<int>(std::clamp(std::floor(p.y() / box.ly * ncy), 0.0, ncy - 1.0));
    double& top = column_top_[static_cast<std::size_t>(cy) * ncx + cx];
    top = std::max(top, p.z() + own(i));
  }
  double sum = 0;
  int filled = 0;
  for (double top : column_top_)
    if (std::isfinite(top)) {
      sum += top;
      ++filled;
    }
  f.free_surface = filled > 0 ? sum / filled + shared : f.base_top;

  f.z_min = f.base_top + margin_sigma * sigma;
  f.z_max = f.free_surface - margin_sigma * sigma;
  if (!(f.z_max > f.z_min)) return f;
  f.phi = packingFractionBetween(view, f.z_min, f.z_max);
  f.defined = true;
  return f;
}

double ConfigurationStatistics::packingFractionBetween(const ConfigurationView& view, double z_min, double z_max) {
  double volume = 0;
  for (std::int32_t id = 0; id < view.nMobile(); ++id)
    volume += sliceVolume(view.position(id).z(), view.radius(id), z_min, z_max);
  return volume / (view.box().lx * view.box().ly * (z_max - z_min));
}

std::vector<double> ConfigurationStatistics::packingFractionProfile(const ConfigurationView& view, double z0, double dz,
                                                                    std::size_t slabs) {
  std::vector<double> out(slabs, 0.0);
  for (std::int32_t i = 0; i < view.nMobile(); ++i) {
    const double zc = view.position(i).z(), radius = view.radius(i);
    const auto first = static_cast<long long>(std::floor((zc - radius - z0) / dz));
    const auto last = static_cast<long long>(std::floor((zc + radius - z0) / dz));
    for (long long k = std::max(0ll, first); k <= last && k < static_cast<long long>(slabs); ++k)
      out[static_cast<std::size_t>(k)] +=
          sliceVolume(zc, radius, z0 + static_cast<double>(k) * dz, z0 + static_cast<double>(k + 1) * dz);
  }
  for (double& v : out) v /= view.box().lx * view.box().ly * dz;
  return out;
}

double ConfigurationStatistics::highestMobileCentre(const ConfigurationView& view) {
  double top = 0;
  for (std::int32_t i = 0; i < view.nMobile(); ++i) top = std::max(top, view.position(i).z());
  return top;
}

double smoothedMode(std::span<const double> values, double bandwidth, double lo, double hi, double step) {
  double mode = lo, best = -1;
  for (double x = lo; x <= hi; x += step) {
    double density = 0;
    for (double v : values) density += std::exp(-0.5 * (v - x) * (v - x) / (bandwidth * bandwidth));
    if (density > best) best = density, mode = x;
  }
  return mode;
}

}  // namespace arches::analyzer
