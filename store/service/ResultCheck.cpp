// Consistency checks between an Analysis and the Configuration it claims to describe.
#include "ResultCheck.h"

#include <cmath>
#include <set>
#include <string>

#include "arches/schema/ConfigurationIO.h"
#include "arches/schema/ConfigurationValidator.h"
#include "arches/transport/Rejections.h"

namespace arches::store {

namespace {
using transport::RejectedMessage;

[[noreturn]] void inconsistent(const std::string& what) { throw RejectedMessage("inconsistent", what); }

void checkLength(const char* field, int size, std::int64_t n) {
  if (size != 0 && size != n)
    inconsistent(std::string(field) + " has " + std::to_string(size) + " entries for " + std::to_string(n) +
                 " mobile spheres");
}
}  // namespace

void checkResult(const v1::AnalysedResult& result, v1::Configuration& config) {
  if (result.stream_id().empty()) inconsistent("result has an empty stream_id");
  try {
    schema::parseBinary(result.configuration().data(), result.configuration().size(), config, "result configuration");
    schema::validate(config);
  } catch (const schema::DecodeError& e) {
    throw RejectedMessage("invalid-configuration", e.what());
  } catch (const schema::InvalidConfiguration& e) {
    throw RejectedMessage("invalid-configuration", e.what());
  }
  const v1::Analysis& a = result.analysis();
  const std::int64_t n = config.positions_size() / 3;
  const std::int64_t n_all = n + config.base_positions_size() / 3;
  if (a.run_id() != config.run_id())
    inconsistent("analysis run_id '" + a.run_id() + "' differs from the configuration's '" + config.run_id() + "'");
  if (a.sequence() != config.sequence())
    inconsistent("analysis sequence " + std::to_string(a.sequence()) + " differs from the configuration's " +
                 std::to_string(config.sequence()));
  if (a.n_mobile() != n)
    inconsistent("analysis n_mobile " + std::to_string(a.n_mobile()) + " for a configuration of " + std::to_string(n) +
                 " mobile spheres");
  if (a.n_unstabilised() > n)
    inconsistent("n_unstabilised " + std::to_string(a.n_unstabilised()) + " > " + std::to_string(n));
  checkLength("sphere_alpha", a.sphere_alpha_size(), n);
  checkLength("sphere_bridge", a.sphere_bridge_size(), n);
  checkLength("tetrahedron_volume", a.tetrahedron_volume_size(), n);
  if (a.p_alpha_size() != 0 && a.p_alpha_size() != 4)
    inconsistent("p_alpha has " + std::to_string(a.p_alpha_size()) + " entries, expected 4");
  for (int i = 0; i < a.sphere_alpha_size(); ++i)
    if (a.sphere_alpha(i) < -1 || a.sphere_alpha(i) > 3)
      inconsistent("sphere_alpha[" + std::to_string(i) + "] = " + std::to_string(a.sphere_alpha(i)) +
                   " is outside [-1, 3]");
  // The crystallinity counts nest: crystal ⊆ crystalline ⊆ mobile, aligned ⊆ horizontal ⊆ crystal bonds.
  if (a.n_crystalline() > n || a.largest_crystal() > a.n_crystalline())
    inconsistent("largest_crystal " + std::to_string(a.largest_crystal()) + ", n_crystalline " +
                 std::to_string(a.n_crystalline()) + " for " + std::to_string(n) + " mobile spheres");
  if (!(a.crystalline_fraction() >= 0 && a.crystalline_fraction() <= 1))
    inconsistent("crystalline_fraction " + std::to_string(a.crystalline_fraction()) + " is outside [0, 1]");
  if (a.crystal_bonds_aligned() > a.crystal_bonds_horizontal() || a.crystal_bonds_horizontal() > a.crystal_bonds())
    inconsistent("crystal bonds: " + std::to_string(a.crystal_bonds_aligned()) + " aligned, " +
                 std::to_string(a.crystal_bonds_horizontal()) + " horizontal of " + std::to_string(a.crystal_bonds()));
  if (a.bridges_size() != 0 && static_cast<std::uint32_t>(a.bridges_size()) != a.n_bridges())
    inconsistent("n_bridges " + std::to_string(a.n_bridges()) + " but " + std::to_string(a.bridges_size()) +
                 " bridge records");
  for (int i = 0; i < a.sphere_bridge_size(); ++i)
    if (a.sphere_bridge(i) >= a.n_bridges())
      inconsistent("sphere_bridge[" + std::to_string(i) + "] = " + std::to_string(a.sphere_bridge(i)) +
                   " >= n_bridges " + std::to_string(a.n_bridges()));
  std::set<std::uint32_t> labels;
  for (int b = 0; b < a.bridges_size(); ++b) {
    const v1::Bridge& bridge = a.bridges(b);
    const std::string name = "bridges[" + std::to_string(b) + "]";
    if (bridge.label() >= a.n_bridges() || !labels.insert(bridge.label()).second)
      inconsistent(name + " label " + std::to_string(bridge.label()) + " is repeated or >= n_bridges");
    if (bridge.size() != static_cast<std::uint32_t>(bridge.members_size()))
      inconsistent(name + " size " + std::to_string(bridge.size()) + " but " + std::to_string(bridge.members_size()) +
                   " members");
    for (const auto m : bridge.members())
      if (m >= n)
        inconsistent(name + " member " + std::to_string(m) + " is not a mobile sphere (N = " + std::to_string(n) + ")");
    for (const auto id : bridge.base())
      if (id < -1 || id >= n_all)
        inconsistent(name + " base id " + std::to_string(id) + " is outside [-1, " + std::to_string(n_all) + ")");
  }
}

}  // namespace arches::store
