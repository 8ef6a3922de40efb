// A read-only, copy-free view of a validated Configuration: sphere positions and diameters by id
// (the message's id space, arches/core/Ids.h), supports, and the periodic box
// (arches/core/PeriodicBox.h).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "arches/core/Ids.h"
#include "arches/core/PeriodicBox.h"
#include "arches/v1/configuration.pb.h"

namespace arches::analyzer {

// The view borrows the message: it must outlive the view and must have passed
// arches::schema::validate (ids are then safe to index with).
class ConfigurationView {
 public:
  explicit ConfigurationView(const v1::Configuration& config)
      : mobile_(config.positions().data()),
        base_(config.base_positions().data()),
        supports_(config.supports().data()),
        n_mobile_(config.positions_size() / 3),
        n_base_(config.base_positions_size() / 3),
        sigma_(config.diameter()),
        mobile_diameters_(config.diameters_size() ? config.diameters().data() : nullptr),
        base_diameters_(config.base_diameters_size() ? config.base_diameters().data() : nullptr),
        box_{config.box().lx(), config.box().ly(), config.box().periodic_x(), config.box().periodic_y()} {
    // The range over the spheres there are; a kind without a list has `diameter`. A list equal
    // to `diameter` throughout is the same packing as no list, and takes the same path.
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    const auto include = [&](const google::protobuf::RepeatedField<double>& d, std::int32_t spheres) {
      if (spheres == 0) return;
      if (d.empty()) {
        lo = std::min(lo, sigma_);
        hi = std::max(hi, sigma_);
      }
      for (double x : d) {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    };
    include(config.diameters(), n_mobile_);
    include(config.base_diameters(), n_base_);
    if (!(lo <= hi)) lo = hi = sigma_;
    min_diameter_ = lo;
    max_diameter_ = hi;
    monodisperse_ = lo == sigma_ && hi == sigma_;
  }

  std::int32_t nMobile() const { return n_mobile_; }
  std::int32_t nBase() const { return n_base_; }
  // The length unit: `diameter` (σ), the one size of a monodisperse packing. Tolerances and the
  // widths that are not a sphere's own (slab margins, columns, bins) are in units of it.
  double sigma() const { return sigma_; }
  const PeriodicBox& box() const { return box_; }

  // Every sphere, mobile and base, has diameter sigma(). The analysis then never reads the
  // per-sphere lists, so it is that of the same message without them, bit for bit.
  bool monodisperse() const { return monodisperse_; }
  // Diameter and radius of a mobile (0..N-1) or base (N..N+B-1) sphere.
  double diameter(std::int32_t id) const {
    if (monodisperse_) return sigma_;
    if (id < n_mobile_) return mobile_diameters_ ? mobile_diameters_[id] : sigma_;
    return base_diameters_ ? base_diameters_[id - n_mobile_] : sigma_;
  }
  double radius(std::int32_t id) const { return 0.5 * diameter(id); }
  // Centre distance at which spheres i and j touch: rᵢ + rⱼ (σ for one size).
  double contactDistance(std::int32_t i, std::int32_t j) const { return radius(i) + radius(j); }
  // The smallest and largest diameter of any sphere (both sigma() when monodisperse).
  double minDiameter() const { return min_diameter_; }
  double maxDiameter() const { return max_diameter_; }

  // Centre of a mobile (0..N-1) or base (N..N+B-1) sphere.
  Vec3 position(std::int32_t id) const {
    const double* p = id < n_mobile_ ? mobile_ + 3 * id : base_ + 3 * (id - n_mobile_);
    return {p[0], p[1], p[2]};
  }
  // The three support slots of mobile sphere i.
  const std::int32_t* supports(std::int32_t i) const { return supports_ + 3 * i; }
  bool isStabilised(std::int32_t i) const { return supports_[3 * i] != kUnstableId; }
  bool isMobile(std::int32_t id) const { return id >= 0 && id < n_mobile_; }
  // Floor and UNSTABLE are not spheres and have no position.
  static bool isSphere(std::int32_t id) { return id >= 0; }

 private:
  const double* mobile_;
  const double* base_;
  const std::int32_t* supports_;
  std::int32_t n_mobile_, n_base_;
  double sigma_;
  const double* mobile_diameters_;
  const double* base_diameters_;
  PeriodicBox box_;
  double min_diameter_ = 0, max_diameter_ = 0;
  bool monodisperse_ = true;
};

}  // namespace arches::analyzer
