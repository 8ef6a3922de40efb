// Every check a receiver needs before indexing arrays with ids taken from a message.
#include "arches/schema/ConfigurationValidator.h"

#include <cmath>
#include <string>

#include "arches/core/Ids.h"
#include "arches/schema/SchemaVersion.h"

namespace arches::schema {

namespace {

[[noreturn]] void fail(const std::string& what) { throw InvalidConfiguration("invalid configuration: " + what); }

std::string num(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

// Beyond 10⁹ diameters from the origin a coordinate's rounding exceeds 1e-7σ and wrapping it
// into the box loses its position; no packing puts a sphere there.
constexpr double kMaxCoordinateInDiameters = 1e9;

void checkCoordinates(const google::protobuf::RepeatedField<double>& xyz, const char* name, double diameter) {
  if (xyz.size() % 3 != 0)
    fail(std::string(name) + " has " + std::to_string(xyz.size()) + " values, not a multiple of 3");
  for (int k = 0; k < xyz.size(); ++k) {
    if (!std::isfinite(xyz[k]))
      fail(std::string(name) + "[" + std::to_string(k) + "] = " + num(xyz[k]) + " is not finite");
    if (std::abs(xyz[k]) > kMaxCoordinateInDiameters * diameter)
      fail(std::string(name) + "[" + std::to_string(k) + "] = " + num(xyz[k]) +
           " is more than 10⁹ diameters from the origin");
  }
}

// A sphere diameter list is empty (every sphere has `diameter`) or one value per sphere, each
// finite and within a factor 10³ of `diameter`: beyond that the cell lists the analysis sizes
// by the largest sphere would scan ~10⁹ cells of the smallest.
constexpr double kMaxDiameterRatio = 1e3;

void checkDiameters(const google::protobuf::RepeatedField<double>& d, long long spheres, const char* name,
                    double diameter) {
  if (d.empty()) return;
  if (d.size() != spheres)
    fail(std::string(name) + " has " + std::to_string(d.size()) + " values for " + std::to_string(spheres) +
         " spheres (give none, or one per sphere)");
  for (int k = 0; k < d.size(); ++k)
    if (!(std::isfinite(d[k]) && d[k] > 0 && d[k] <= kMaxDiameterRatio * diameter &&
          d[k] * kMaxDiameterRatio >= diameter))
      fail(std::string(name) + "[" + std::to_string(k) + "] = " + num(d[k]) +
           " must be finite and positive, within a factor 1000 of diameter = " + num(diameter));
}

}  // namespace

void validate(const v1::Configuration& config, const ValidationOptions& options) {
  if (config.schema_version() != kSchemaVersion)
    fail("schema_version " + std::to_string(config.schema_version()) + " is not the supported " +
         std::to_string(kSchemaVersion));
  if (!config.has_box()) fail("box is missing");
  const auto& box = config.box();
  if (!(std::isfinite(box.lx()) && box.lx() > 0)) fail("box.lx = " + num(box.lx()) + " must be finite and positive");
  if (!(std::isfinite(box.ly()) && box.ly() > 0)) fail("box.ly = " + num(box.ly()) + " must be finite and positive");
  if (!(std::isfinite(config.diameter()) && config.diameter() > 0))
    fail("diameter = " + num(config.diameter()) + " must be finite and positive");
  if ((box.periodic_x() && box.lx() < config.diameter()) || (box.periodic_y() && box.ly() < config.diameter()))
    fail("a periodic box side is shorter than the sphere diameter");
  // Far beyond any packing (10⁶σ is 10¹² spheres in one layer); larger boxes only overflow the
  // column and cell counts the analysis derives from them.
  constexpr double kMaxBoxSideInDiameters = 1e6;
  if (box.lx() / config.diameter() > kMaxBoxSideInDiameters || box.ly() / config.diameter() > kMaxBoxSideInDiameters)
    fail("box " + num(box.lx()) + " × " + num(box.ly()) + " is more than 10⁶ diameters (" + num(config.diameter()) +
         ") wide");

  checkCoordinates(config.positions(), "positions", config.diameter());
  checkCoordinates(config.base_positions(), "base_positions", config.diameter());
  const long long n_mobile = config.positions_size() / 3;
  const long long n_base = config.base_positions_size() / 3;
  if (options.require_mobile_spheres && n_mobile == 0) fail("no mobile spheres (empty configuration)");
  if (n_mobile + n_base > (1ll << 30)) fail("too many spheres: " + std::to_string(n_mobile + n_base));
  checkDiameters(config.diameters(), n_mobile, "diameters", config.diameter());
  checkDiameters(config.base_diameters(), n_base, "base_diameters", config.diameter());

  if (config.supports_size() != 3 * n_mobile)
    fail("supports has " + std::to_string(config.supports_size()) + " entries; 3 × " + std::to_string(n_mobile) +
         " mobile spheres = " + std::to_string(3 * n_mobile) + " expected");
  const long long id_end = n_mobile + n_base;
  for (long long i = 0; i < n_mobile; ++i) {
    const int row = static_cast<int>(3 * i);  // i < n_mobile, itself the size of a repeated field
    const int s[3] = {config.supports(row), config.supports(row + 1), config.supports(row + 2)};
    int unstable = 0, floor = 0;
    for (int k = 0; k < 3; ++k) {
      // Built only on failure: this loop runs for every sphere of every analysed frame.
      const auto where = [&] {
        return "supports[" + std::to_string(3 * i + k) + "] (sphere " + std::to_string(i) +
               ") = " + std::to_string(s[k]);
      };
      if (s[k] < kUnstableId || s[k] >= id_end)
        fail(where() + " is out of range [" + std::to_string(kUnstableId) + ", " + std::to_string(id_end) + ")");
      if (s[k] == i) fail(where() + ": a sphere cannot support itself");
      unstable += s[k] == kUnstableId;
      floor += s[k] == kFloorId;
    }
    if (unstable != 0 && unstable != 3) fail("sphere " + std::to_string(i) + " mixes UNSTABLE (-2) with real supports");
    if (floor != 0 && floor != 3)
      fail("sphere " + std::to_string(i) +
           " mixes FLOOR (-1) with sphere supports; a floor contact carries the whole weight");
    if (unstable == 0 && floor == 0 && (s[0] == s[1] || s[0] == s[2] || s[1] == s[2]))
      fail("sphere " + std::to_string(i) + " lists the same support twice");
  }

  if (!options.check_contacts) return;
  if (config.contacts_size() % 2 != 0)
    fail("contacts has " + std::to_string(config.contacts_size()) + " entries, not a whole number of pairs");
  for (int k = 0; k < config.contacts_size(); k += 2) {
    const int a = config.contacts(k), b = config.contacts(k + 1);
    const auto where = [&] {
      return "contact " + std::to_string(k / 2) + " (" + std::to_string(a) + ", " + std::to_string(b) + ")";
    };
    if (a < 0 || a >= id_end) fail(where() + ": first id out of range [0, " + std::to_string(id_end) + ")");
    if (b < kFloorId || b >= id_end) fail(where() + ": second id out of range [-1, " + std::to_string(id_end) + ")");
    if (a == b) fail(where() + ": a sphere cannot touch itself");
  }
}

}  // namespace arches::schema
