// Test helper: builds small Configuration messages by hand, referring to base spheres before
// the number of mobile spheres (and so their ids) is known; spheres of other sizes than σ = 1
// give the message its per-sphere diameter lists.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "arches/analyzer/ConfigurationView.h"
#include "arches/core/Ids.h"
#include "arches/schema/SchemaVersion.h"
#include "arches/v1/configuration.pb.h"

namespace arches::analyzer::testing {

// A support reference: a mobile sphere, a base sphere, the floor or "unstable".
struct Ref {
  enum Kind { Mobile, Base, Floor, Unstable } kind;
  std::int32_t index = 0;
};
inline Ref M(std::int32_t i) { return {Ref::Mobile, i}; }
inline Ref B(std::int32_t j) { return {Ref::Base, j}; }
inline constexpr Ref kFloor{Ref::Floor, 0};
inline constexpr Ref kUnstable{Ref::Unstable, 0};

class ConfigurationBuilder {
 public:
  explicit ConfigurationBuilder(double lx = 6, double ly = 6, bool periodic = true)
      : lx_(lx), ly_(ly), periodic_(periodic) {}

  std::int32_t base(const Vec3& p) {
    base_.push_back(p);
    return static_cast<std::int32_t>(base_.size() - 1);
  }
  std::int32_t mobile(const Vec3& p, std::array<Ref, 3> supports = {kUnstable, kUnstable, kUnstable}) {
    mobile_.push_back(p);
    supports_.push_back(supports);
    return static_cast<std::int32_t>(mobile_.size() - 1);
  }
  void setSupports(std::int32_t i, std::array<Ref, 3> supports) { supports_[i] = supports; }
  // Once any sphere of a kind has a diameter of its own, the message lists every sphere of that
  // kind (σ for the others).
  void setMobileDiameter(std::int32_t i, double d) { setDiameter(mobile_diameters_, i, d); }
  void setBaseDiameter(std::int32_t j, double d) { setDiameter(base_diameters_, j, d); }
  Vec3& mobilePosition(std::int32_t i) { return mobile_[i]; }
  Vec3& basePosition(std::int32_t j) { return base_[j]; }

  v1::Configuration build() const {
    v1::Configuration c;
    c.set_schema_version(kSchemaVersion);
    c.set_run_id("hand-built");
    c.mutable_box()->set_lx(lx_);
    c.mutable_box()->set_ly(ly_);
    c.mutable_box()->set_periodic_x(periodic_);
    c.mutable_box()->set_periodic_y(periodic_);
    c.set_diameter(1.0);
    const auto n = static_cast<std::int32_t>(mobile_.size());
    for (const Vec3& p : mobile_)
      for (int k = 0; k < 3; ++k) c.add_positions(p[k]);
    for (const Vec3& p : base_)
      for (int k = 0; k < 3; ++k) c.add_base_positions(p[k]);
    for (const auto& s : supports_)
      for (const Ref& r : s) c.add_supports(resolve(r, n));
    if (!mobile_diameters_.empty())
      for (std::size_t i = 0; i < mobile_.size(); ++i)
        c.add_diameters(i < mobile_diameters_.size() ? mobile_diameters_[i] : 1.0);
    if (!base_diameters_.empty())
      for (std::size_t j = 0; j < base_.size(); ++j)
        c.add_base_diameters(j < base_diameters_.size() ? base_diameters_[j] : 1.0);
    return c;
  }

 private:
  static void setDiameter(std::vector<double>& list, std::int32_t k, double d) {
    if (list.size() <= static_cast<std::size_t>(k)) list.resize(static_cast<std::size_t>(k) + 1, 1.0);
    list[static_cast<std::size_t>(k)] = d;
  }

  static std::int32_t resolve(const Ref& r, std::int32_t n) {
    switch (r.kind) {
      case Ref::Mobile:
        return r.index;
      case Ref::Base:
        return n + r.index;
      case Ref::Floor:
        return kFloorId;
      case Ref::Unstable:
        return kUnstableId;
    }
    return kUnstableId;
  }

  double lx_, ly_;
  bool periodic_;
  std::vector<Vec3> mobile_, base_;
  std::vector<std::array<Ref, 3>> supports_;
  std::vector<double> mobile_diameters_, base_diameters_;
};

}  // namespace arches::analyzer::testing
