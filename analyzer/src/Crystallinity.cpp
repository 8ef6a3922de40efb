// Steinhardt q6 bond order, solid-like bonds, crystalline clusters, Q6, the crystal's bond
// orientation, and g(r).
#include "arches/analyzer/Crystallinity.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "arches/analyzer/ConfigurationStatistics.h"

namespace arches::analyzer {

namespace {

using Harmonics = std::array<std::complex<double>, 7>;

// The associated Legendre recurrence for l = 6 with its divisions done once: P_6^m(cos θ) =
// sin^m θ · p_m(cos θ), p_m at l = m is (−1)^m (2m − 1)!!, at l = m + 1 it is (2m + 1) x p_m, and
// above, p_l = a(l, m) x p_{l−1} − b(l, m) p_{l−2} with a = (2l − 1)/(l − m), b = (l + m − 1)/(l − m)
// (Condon–Shortley phase). norm(m) = √((2l + 1)/4π · (l − m)!/(l + m)!).
struct Legendre6 {
  std::array<double, 7> start{}, norm{};
  std::array<std::array<double, 7>, 7> a{}, b{};
  Legendre6() {
    double pmm = 1;
    for (int m = 0; m <= 6; ++m) {
      if (m > 0) pmm = -pmm * (2 * m - 1);
      start[static_cast<std::size_t>(m)] = pmm;
      double ratio = 1;  // (6 − m)! / (6 + m)!
      for (int k = 6 - m + 1; k <= 6 + m; ++k) ratio /= k;
      norm[static_cast<std::size_t>(m)] = std::sqrt(13.0 / (4.0 * std::numbers::pi) * ratio);
      for (int l = m + 2; l <= 6; ++l) {
        a[static_cast<std::size_t>(l)][static_cast<std::size_t>(m)] = (2.0 * l - 1) / (l - m);
        b[static_cast<std::size_t>(l)][static_cast<std::size_t>(m)] = (l + m - 1.0) / (l - m);
      }
    }
  }
};

const Legendre6& legendre6() {
  static const Legendre6 table;
  return table;
}

// Σ_{m=−6..6} a_m conj(b_m) from the m ≥ 0 halves: the −m terms are the conjugates of the +m
// terms, so the sum is real.
double fullDot(const Harmonics& a, const Harmonics& b) {
  double rest = 0;
  for (std::size_t m = 1; m < 7; ++m) rest += a[m].real() * b[m].real() + a[m].imag() * b[m].imag();
  return a[0].real() * b[0].real() + a[0].imag() * b[0].imag() + 2.0 * rest;
}

std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

// The neighbour grid stores every cell of the bed's bounding box; a configuration whose spheres
// are spread so thinly that the grid would need far more cells than spheres is not a packing,
// and the descriptor is left undefined rather than allocating for empty space.
constexpr double kMaxCellsPerSphere = 64;
constexpr double kMinCellBudget = 1 << 20;

}  // namespace

Harmonics sphericalHarmonics6(const Vec3& u) {
  // sin^m θ e^{imφ} = (u_x + i u_y)^m puts back the sin^m θ factor without a trigonometric call.
  const double x = u.z();
  const std::complex<double> e(u.x(), u.y());
  const Legendre6& t = legendre6();
  Harmonics y;
  std::complex<double> power(1.0, 0.0);
  for (std::size_t m = 0; m <= 6; ++m) {
    double p = t.start[m];
    if (m < 6) {
      double prev = p, cur = x * static_cast<double>(2 * m + 1) * p;  // l = m + 1
      for (std::size_t l = m + 2; l <= 6; ++l) {
        const double next = t.a[l][m] * x * cur - t.b[l][m] * prev;
        prev = cur;
        cur = next;
      }
      p = cur;
    }
    y[m] = t.norm[m] * p * power;
    power *= e;
  }
  return y;
}

bool Crystallinity::buildCells(const ConfigurationView& view, double min_cell) {
  const std::int32_t total = view.nMobile() + view.nBase();
  const PeriodicBox& box = view.box();
  positions_.resize(static_cast<std::size_t>(total));
  double top = 0;
  in_box_ = true;
  for (std::int32_t id = 0; id < total; ++id) {
    const Vec3 p = view.position(id);
    positions_[static_cast<std::size_t>(id)] = p;
    top = std::max(top, p.z());
    in_box_ = in_box_ && p.x() >= 0 && p.x() < box.lx && p.y() >= 0 && p.y() < box.ly;
  }
  const double cells = std::floor(box.lx / min_cell) * std::floor(box.ly / min_cell) * (std::floor(top / min_cell) + 1);
  if (!(cells <= std::max(kMinCellBudget, kMaxCellsPerSphere * total))) return false;
  cells_.reset(box, min_cell);
  for (std::int32_t id = 0; id < total; ++id) cells_.insert(id, positions_[static_cast<std::size_t>(id)]);
  return true;
}

std::int32_t Crystallinity::root(std::int32_t a) {
  while (parent_[static_cast<std::size_t>(a)] != a) {
    auto& p = parent_[static_cast<std::size_t>(a)];
    p = parent_[static_cast<std::size_t>(p)];  // path halving
    a = p;
  }
  return a;
}

CrystallinityResult Crystallinity::compute(const ConfigurationView& view, const CrystallinityThresholds& t) {
  if (!(std::isfinite(t.cutoff) && t.cutoff > 0))
    throw std::invalid_argument("crystallinity: cut-off " + number(t.cutoff) + " σ must be positive");
  if (!(t.bond >= -1.0 && t.bond <= 1.0))
    throw std::invalid_argument("crystallinity: bond threshold " + number(t.bond) + " must lie in [-1, 1]");
  if (t.min_bonds < 1) throw std::invalid_argument("crystallinity: min bonds must be at least 1");

  CrystallinityResult r;
  const std::int32_t n = view.nMobile();
  const auto un = static_cast<std::size_t>(n);
  const PeriodicBox& box = view.box();
  // Pairs are neighbours closer than the cut-off times their mean diameter (dᵢ + dⱼ)/2, the
  // first minimum of g(r) scaling with the contact distance of each kind of pair
  // (docs/crystallinity.md); the search reaches the largest such distance. One size: t.cutoff σ.
  const bool one_size = view.monodisperse();
  const double rc = t.cutoff * view.maxDiameter();
  q6_.assign(un, 0.0);
  solid_.assign(un, 0);
  crystal_.assign(un, -1);
  // Minimum image finds every neighbour only while the cut-off is below half of each periodic side.
  if ((box.periodic_x && !(2 * rc < box.lx)) || (box.periodic_y && !(2 * rc < box.ly)) || !(rc <= box.lx) ||
      !(rc <= box.ly) || n == 0)
    return r;
  if (!buildCells(view, 0.5 * rc) && !buildCells(view, rc)) return r;
  r.defined = true;

  // Neighbour pairs with a mobile sphere (base–base pairs shape no mobile q6), each found once: a
  // sphere looks in its own layer of cells for larger ids and in the layers above for every id,
  // so the pair of spheres in different layers is found from the lower one only. Cells of half the
  // cut-off (whole ones where the grid would be too large for the spheres) leave about half the
  // candidates of whole ones. With both sides periodic and every centre inside the box, every
  // separation lies within 1.5 box sides, where squaredSeparationNear gives minimum image without
  // branches. pair_i_ holds the mobile end of each pair.
  pair_i_.clear();
  pair_j_.clear();
  const double rc2 = rc * rc;
  const bool fast = box.periodic_x && box.periodic_y && in_box_;
  const PeriodicXY period(box);
  const std::int32_t spheres = n + view.nBase();
  for (std::int32_t i = 0; i < spheres; ++i) {
    const Vec3& p = positions_[static_cast<std::size_t>(i)];
    const bool mobile = i < n;
    const int own = cells_.layerOf(p.z()), top = cells_.layerOf(p.z() + rc);
    for (int layer = own; layer <= top; ++layer)
      cells_.forEachInLayer(layer, p, rc, [&](int j) {
        if ((layer == own && j <= i) || (!mobile && j >= n)) return;
        const Vec3& q = positions_[static_cast<std::size_t>(j)];
        const double d2 = fast ? squaredSeparationNear(q, p, period) : box.minimumImage(q - p).squaredNorm();
        double reach2 = rc2;
        if (!one_size) {
          const double reach = t.cutoff * (0.5 * (view.diameter(i) + view.diameter(j)));
          reach2 = reach * reach;
        }
        // A coincident centre gives no bond direction.
        if (d2 < reach2 && d2 > 0) {
          pair_i_.push_back(mobile ? i : j);
          pair_j_.push_back(mobile ? j : i);
        }
      });
  }

  // The sum of Y_6m over each mobile sphere's bonds. Y_6m(−u) = Y_6m(u) for even l, so one
  // evaluation serves both ends of a bond.
  qsum_.assign(un, Harmonics{});
  neighbours_.assign(un, 0);
  for (std::size_t k = 0; k < pair_i_.size(); ++k) {
    const auto i = static_cast<std::size_t>(pair_i_[k]), j = static_cast<std::size_t>(pair_j_[k]);
    const Harmonics y = sphericalHarmonics6(box.minimumImage(positions_[j] - positions_[i]).normalized());
    for (std::size_t m = 0; m < 7; ++m) qsum_[i][m] += y[m];
    ++neighbours_[i];
    if (j < un) {
      for (std::size_t m = 0; m < 7; ++m) qsum_[j][m] += y[m];
      ++neighbours_[j];
    }
  }

  // Global Q6: the mean of Y_6m over every mobile-centred bond (bonds to base spheres included).
  Harmonics total{};
  std::uint64_t bonds = 0, with_neighbours = 0;
  for (std::size_t i = 0; i < un; ++i) {
    for (std::size_t m = 0; m < 7; ++m) total[m] += qsum_[i][m];
    bonds += neighbours_[i];
  }
  if (bonds > 0) {
    for (auto& v : total) v /= static_cast<double>(bonds);
    r.q6_global = std::sqrt(4.0 * std::numbers::pi / 13.0 * fullDot(total, total));
  }
  r.neighbours_mean = static_cast<double>(bonds) / n;

  // q6m(i) = ⟨Y_6m⟩ over i's bonds, kept in qsum_; q6 = (4π/13 Σ_m |q6m|²)^½.
  norm2_.assign(un, 0.0);
  double q6_sum = 0;
  for (std::size_t i = 0; i < un; ++i) {
    if (neighbours_[i] == 0) continue;
    for (auto& v : qsum_[i]) v /= static_cast<double>(neighbours_[i]);
    norm2_[i] = fullDot(qsum_[i], qsum_[i]);
    q6_[i] = std::sqrt(4.0 * std::numbers::pi / 13.0 * norm2_[i]);
    q6_sum += q6_[i];
    ++with_neighbours;
  }
  if (with_neighbours > 0) r.q6_mean = q6_sum / static_cast<double>(with_neighbours);

  // Solid-like bonds: mobile pairs whose normalised q6(i)·q6(j)* exceeds the threshold.
  for (std::size_t k = 0; k < pair_i_.size(); ++k) {
    const auto i = static_cast<std::size_t>(pair_i_[k]), j = static_cast<std::size_t>(pair_j_[k]);
    if (j >= un) continue;
    const double scale = std::sqrt(norm2_[i] * norm2_[j]);
    if (!(scale > 0)) continue;
    if (fullDot(qsum_[i], qsum_[j]) / scale > t.bond) {
      ++solid_[i];
      ++solid_[j];
    }
  }

  // Crystalline clusters: crystalline spheres joined when they are neighbours (union–find whose
  // root is always the smallest member).
  parent_.resize(un);
  for (std::int32_t i = 0; i < n; ++i) parent_[static_cast<std::size_t>(i)] = i;
  const auto crystalline = [&](std::size_t i) { return solid_[i] >= t.min_bonds; };
  for (std::size_t k = 0; k < pair_i_.size(); ++k) {
    const auto i = static_cast<std::size_t>(pair_i_[k]), j = static_cast<std::size_t>(pair_j_[k]);
    if (j >= un || !crystalline(i) || !crystalline(j)) continue;
    const std::int32_t a = root(pair_i_[k]), b = root(pair_j_[k]);
    if (a != b) parent_[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    // How the crystal lies in the box: horizontal bonds, and those along x or y.
    const Vec3 u = box.minimumImage(positions_[j] - positions_[i]).normalized();
    ++r.crystal_bonds;
    if (std::abs(u.z()) < kHorizontalCos) {
      ++r.crystal_bonds_horizontal;
      double azimuth = std::fmod(std::atan2(u.y(), u.x()) * 180.0 / std::numbers::pi, 90.0);
      if (azimuth < 0) azimuth += 90.0;
      r.crystal_bonds_aligned += std::min(azimuth, 90.0 - azimuth) < kAlignedDegrees;
    }
  }
  cluster_size_.assign(un, 0);
  for (std::int32_t i = 0; i < n; ++i) {
    if (!crystalline(static_cast<std::size_t>(i))) continue;
    ++r.n_crystalline;
    const std::int32_t c = root(i);
    crystal_[static_cast<std::size_t>(i)] = c;
    ++cluster_size_[static_cast<std::size_t>(c)];
  }
  std::int32_t largest = -1;
  for (std::int32_t i = 0; i < n; ++i)
    if (cluster_size_[static_cast<std::size_t>(i)] > static_cast<std::int32_t>(r.largest_crystal)) {
      r.largest_crystal = static_cast<std::uint32_t>(cluster_size_[static_cast<std::size_t>(i)]);
      largest = i;
    }
  if (largest >= 0) {
    r.largest_crystal_z_min = std::numeric_limits<double>::infinity();
    r.largest_crystal_z_max = -std::numeric_limits<double>::infinity();
    for (std::int32_t i = 0; i < n; ++i)
      if (crystal_[static_cast<std::size_t>(i)] == largest) {
        r.largest_crystal_z_min = std::min(r.largest_crystal_z_min, view.position(i).z());
        r.largest_crystal_z_max = std::max(r.largest_crystal_z_max, view.position(i).z());
      }
  }
  r.crystalline_fraction = static_cast<double>(r.n_crystalline) / n;
  return r;
}

bool Crystallinity::pairDistribution(const ConfigurationView& view, double r_max, double bin, double margin,
                                     std::vector<double>& g) {
  if (!(std::isfinite(r_max) && r_max > 0 && std::isfinite(bin) && bin > 0 && bin <= r_max))
    throw std::invalid_argument("pair distribution: range " + number(r_max) + " σ and bin " + number(bin) +
                                " σ must be positive, the bin no wider than the range");
  const double sigma = view.sigma();
  const PeriodicBox& box = view.box();
  const double rm = r_max * sigma, dr = bin * sigma;
  const auto bins = static_cast<std::size_t>(std::lround(r_max / bin));
  g.assign(bins, 0.0);
  const double z_lo = margin * sigma;
  const double z_hi = ConfigurationStatistics::highestMobileCentre(view) - margin * sigma;
  if (!(z_hi > z_lo)) return false;
  if ((box.periodic_x && !(2 * rm < box.lx)) || (box.periodic_y && !(2 * rm < box.ly)) || !(rm <= box.lx) ||
      !(rm <= box.ly))
    return false;
  if (!buildCells(view, rm)) return false;
  counts_.assign(bins, 0);
  std::uint64_t centres = 0;
  const double rm2 = rm * rm;
  for (std::int32_t i = 0; i < view.nMobile(); ++i) {
    const Vec3& p = positions_[static_cast<std::size_t>(i)];
    if (!(p.z() >= z_lo && p.z() <= z_hi)) continue;
    ++centres;
    cells_.forEachNear(p, rm, [&](int j) {
      if (j == i) return;
      const double d2 = box.minimumImage(positions_[static_cast<std::size_t>(j)] - p).squaredNorm();
      if (!(d2 < rm2)) return;
      const auto k = std::min(static_cast<std::size_t>(std::sqrt(d2) / dr), bins - 1);
      ++counts_[k];
    });
  }
  if (centres == 0) return false;
  const double density = static_cast<double>(centres) / (box.lx * box.ly * (z_hi - z_lo));
  for (std::size_t k = 0; k < bins; ++k) {
    const double a = static_cast<double>(k) * dr, b = static_cast<double>(k + 1) * dr;
    const double shell = 4.0 / 3.0 * std::numbers::pi * (b * b * b - a * a * a);
    g[k] = static_cast<double>(counts_[k]) / (static_cast<double>(centres) * density * shell);
  }
  return true;
}

}  // namespace arches::analyzer
