// Whole-configuration statistics of the paper: p(α), <Z> two ways, N(n), tetrahedron volumes,
// and the bulk packing fraction in a slab away from the base and the free surface.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "arches/analyzer/BridgeFinder.h"
#include "arches/analyzer/ConfigurationView.h"
#include "arches/analyzer/SupportGraph.h"

namespace arches::analyzer {

struct SphereStateStatistics {
  std::array<std::int64_t, 4> alpha_count{};  // stabilised spheres in state α (on the floor: α = 0)
  std::array<double, 4> p_alpha{};            // over stabilised spheres; all zero if none is
  double z_eq1 = 0;                           // 2 Σ (3 − α/2) p(α)
  double z_contacts = 0;                      // 2 × distinct support contacts / stabilised spheres
  std::int32_t n_stabilised = 0;
  std::int32_t n_unstabilised = 0;
};

struct SlabPackingFraction {
  double phi = 0;
  bool defined = false;  // false when z_max ≤ z_min
  double z_min = 0, z_max = 0;
  double base_top = 0, free_surface = 0;
};

class ConfigurationStatistics {
 public:
  // Distinct support contacts are counted pair by pair (a mutual pair is one contact, seen from
  // both spheres); a sphere on the flat floor has three FLOOR slots and counts three, as Eq. 1
  // gives every stabilised sphere three supports. Both <Z> then agree exactly.
  static SphereStateStatistics sphereStates(const ConfigurationView& view, const SupportGraph& graph);

  // N(n) for n = 0..n_max over stabilised bridges (unstabilised lone spheres are left out, so
  // Σ n N(n) = number of stabilised spheres); index 0 is always 0.
  static void sizeCounts(const BridgeFinder& bridges, std::vector<std::uint32_t>& counts);

  // V = |(a − r)·((b − r) × (c − r))| / 6 for every sphere r resting on three spheres (minimum
  // image); NaN for unstabilised spheres and spheres on the floor.
  // volumes must hold nMobile() entries.
  static void tetrahedronVolumes(const ConfigurationView& view, std::span<double> volumes);

  // φ in the slab [base_top + margin, free_surface − margin]: exact sphere volume inside the slab
  // (spherical caps, each sphere with its own radius) over Lx Ly × thickness. base_top is the
  // highest base sphere top, centre + its radius (0 without base spheres); free_surface is the
  // mean, over columns of side ≥ 2σ, of the highest mobile sphere top in the column (σ/2 above
  // the highest centre for one size). margin is in units of σ.
  SlabPackingFraction packingFraction(const ConfigurationView& view, double margin_sigma);
  // φ of the mobile spheres between z_min < z_max: exact sphere–slab volumes, each sphere with its
  // own radius, over Lx Ly (z_max − z_min). The slab φ above is this on its own window, which
  // starts above the top of the base, so leaving the base spheres out changes nothing there.
  static double packingFractionBetween(const ConfigurationView& view, double z_min, double z_max);
  // φ(z) of the mobile spheres (each with its own radius) in the slabs [z0 + k dz, z0 + (k + 1) dz), k < slabs.
  static std::vector<double> packingFractionProfile(const ConfigurationView& view, double z0, double dz,
                                                    std::size_t slabs);
  // Height of the highest mobile centre (0 without mobile spheres).
  static double highestMobileCentre(const ConfigurationView& view);

 private:
  std::vector<double> column_top_;
};

// Mode of a Gaussian kernel density estimate (width `bandwidth`) on a grid of `step` over
// [lo, hi]: the peak of a distribution without the noise of its tallest narrow bin.
double smoothedMode(std::span<const double> values, double bandwidth, double lo, double hi, double step);

}  // namespace arches::analyzer
