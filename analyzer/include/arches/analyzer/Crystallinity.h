// Local bond order of a packing (Steinhardt q6, ten Wolde–Frenkel solid-like bonds): which mobile
// spheres sit in a crystalline environment, the largest crystal, the global Q6 and how the
// crystal's bonds lie in the box; and g(r), the diagnostic that places the neighbour cut-off.
// Definitions and thresholds: docs/crystallinity.md; conventions: docs/analyzer.md.
#pragma once

#include <array>
#include <complex>
#include <cstdint>
#include <span>
#include <vector>

#include "arches/analyzer/ConfigurationView.h"
#include "arches/core/CellList.h"

namespace arches::analyzer {

inline constexpr double kDefaultCrystalCutoff = 1.30;  // σ: the first minimum of g(r)
inline constexpr double kDefaultCrystalBond = 0.7;     // ten Wolde–Frenkel's threshold on q6·q6*
inline constexpr std::uint32_t kDefaultCrystalMinBonds = 7;
// A crystal bond is horizontal when |cos θ| to the vertical is below this, and aligned when its
// azimuth is within kAlignedDegrees of x or y.
inline constexpr double kHorizontalCos = 0.15;
inline constexpr double kAlignedDegrees = 10.0;
// g(r): out to this distance in bins of this width (units σ), centres this far above the floor
// and below the highest mobile centre.
inline constexpr double kPairDistributionMax = 2.5;
inline constexpr double kPairDistributionBin = 0.02;
inline constexpr double kPairDistributionMargin = 3.0;

struct CrystallinityThresholds {
  double cutoff = kDefaultCrystalCutoff;  // units σ
  double bond = kDefaultCrystalBond;
  std::uint32_t min_bonds = kDefaultCrystalMinBonds;
};

struct CrystallinityResult {
  // False, with everything else 0, when the cut-off is not below half of each periodic side
  // (minimum image would miss neighbours) or the spheres are spread too thinly for a neighbour grid.
  bool defined = false;
  std::uint32_t n_crystalline = 0;
  double crystalline_fraction = 0;
  std::uint32_t largest_crystal = 0;
  double largest_crystal_z_min = 0, largest_crystal_z_max = 0;  // 0 without a crystal
  double q6_global = 0;
  double q6_mean = 0;
  double neighbours_mean = 0;
  std::uint32_t crystal_bonds = 0, crystal_bonds_horizontal = 0, crystal_bonds_aligned = 0;
};

// Y_6^m(u) for m = 0..6 of a unit vector u (Condon–Shortley phase); Y_6^{-m} = (−1)^m conj(Y_6^m).
std::array<std::complex<double>, 7> sphericalHarmonics6(const Vec3& u);

// Reusable: keeps its cell list and scratch arrays between calls. Not thread-safe.
class Crystallinity {
 public:
  // Neighbours are the pairs closer than cutoff × σ, or, when the spheres differ in size, cutoff ×
  // the pair's mean diameter (dᵢ + dⱼ)/2 (minimum image along the periodic sides, none in z), base
  // spheres included, so the first layer sees the base below it; only mobile spheres
  // get a q6 and are classified. Throws std::invalid_argument naming a threshold outside
  // cutoff > 0, −1 ≤ bond ≤ 1, min_bonds ≥ 1.
  CrystallinityResult compute(const ConfigurationView& view, const CrystallinityThresholds& thresholds);

  // After compute(), per mobile sphere: q6 (0 without neighbours), solid-like bonds, and the
  // crystalline cluster it belongs to, named by the cluster's smallest sphere id (−1 when the
  // sphere is not crystalline).
  std::span<const double> q6() const { return q6_; }
  std::span<const std::uint32_t> solidBonds() const { return solid_; }
  std::span<const std::int32_t> crystal() const { return crystal_; }

  // g(r) of the mobile centres in [margin, highest mobile centre − margin] against every sphere,
  // normalised by the slab's own number density (ideal-gas shells), into g (resized to
  // round(r_max / bin) bins). Lengths in σ; with spheres of several sizes, the total g(r) of every
  // pair, whatever its kinds. False, and all zero, when the slab is empty or, as in
  // compute(), r_max is not below half of each periodic side. Throws std::invalid_argument unless
  // 0 < bin ≤ r_max.
  bool pairDistribution(const ConfigurationView& view, double r_max, double bin, double margin, std::vector<double>& g);

 private:
  bool buildCells(const ConfigurationView& view, double min_cell);
  std::int32_t root(std::int32_t a);

  CellList cells_{PeriodicBox{}, 1.0};
  std::vector<Vec3> positions_;                // by sphere id
  bool in_box_ = false;                        // every centre inside [0, lx) × [0, ly)
  std::vector<std::int32_t> pair_i_, pair_j_;  // neighbour pairs, each once, pair_i_ the mobile end
  std::vector<std::array<std::complex<double>, 7>> qsum_;
  std::vector<std::uint32_t> neighbours_;
  std::vector<double> norm2_, q6_;
  std::vector<std::uint32_t> solid_;
  std::vector<std::int32_t> parent_, cluster_size_, crystal_;
  std::vector<std::uint64_t> counts_;
};

}  // namespace arches::analyzer
