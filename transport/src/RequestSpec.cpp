// Parsing of the descriptor-group list into an AnalysisRequest.
#include "arches/transport/RequestSpec.h"

#include <sstream>
#include <stdexcept>

namespace arches::transport {

v1::AnalysisRequest parseRequestSpec(const std::string& spec) {
  v1::AnalysisRequest request;
  std::stringstream in(spec);
  std::string group;
  bool any = false;
  while (std::getline(in, group, ',')) {
    if (group.empty()) continue;
    any = true;
    if (group == "all") {
      request.set_sphere_states(true);
      request.set_bridges(true);
      request.set_bridge_geometry(true);
      request.set_tetrahedra(true);
      request.set_packing_fraction(true);
      request.set_crystallinity(true);
    } else if (group == "states")
      request.set_sphere_states(true);
    else if (group == "bridges")
      request.set_bridges(true);
    else if (group == "geometry") {
      request.set_bridges(true);  // geometry is computed per bridge
      request.set_bridge_geometry(true);
    } else if (group == "tetrahedra")
      request.set_tetrahedra(true);
    else if (group == "phi")
      request.set_packing_fraction(true);
    else if (group == "crystallinity")
      request.set_crystallinity(true);
    else
      throw std::invalid_argument("unknown descriptor group '" + group +
                                  "' (expected all, states, bridges, geometry, tetrahedra, phi, crystallinity)");
  }
  if (!any) throw std::invalid_argument("empty analysis request '" + spec + "'");
  request.set_axis_method(v1::AXIS_METHOD_EXACT);
  return request;
}

std::string describeRequest(const v1::AnalysisRequest& r) {
  std::string out;
  auto add = [&](bool on, const char* name) {
    if (!on) return;
    if (!out.empty()) out += ',';
    out += name;
  };
  add(r.sphere_states(), "states");
  add(r.bridges(), "bridges");
  add(r.bridge_geometry(), "geometry");
  add(r.tetrahedra(), "tetrahedra");
  add(r.packing_fraction(), "phi");
  add(r.crystallinity(), "crystallinity");
  add(r.pair_distribution(), "pair_distribution");
  return out.empty() ? "none" : out;
}

}  // namespace arches::transport
