// A ParticleFrame made into a Configuration message: the base chosen, the box and floor put where
// the schema wants them (x, y in [0, L), the floor at z = 0), ids in the message's order, the
// contacts found or taken from a contact dump, and the supports inferred (SupportInference.h).
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "arches/importer/ParticleFrame.h"
#include "arches/importer/SupportInference.h"
#include "arches/v1/configuration.pb.h"

namespace arches::importer {

struct ImportOptions {
  std::set<std::string> base_types;  // atoms of these types are the fixed base
  std::optional<double> base_below;  // and/or atoms whose centre lies below this height (source units)
  std::optional<double> floor;       // height of the flat floor (source units); default: the box's zlo
  std::optional<double> diameter;    // every sphere's diameter when the source has no radius column
  // Two spheres touch when their distance is at most (rᵢ + rⱼ)(1 + contact_tolerance); a sphere
  // touches the floor when its lowest point is within contact_tolerance·rᵢ of it.
  double contact_tolerance = 1e-6;
  // Spheres closer than (rᵢ + rⱼ)(1 − overlap_tolerance) are an error: not a packing of hard
  // spheres, or the radius column is wrong. DEM contacts overlap by far less than the default.
  double overlap_tolerance = 0.02;
  FrictionPolicy friction = FrictionPolicy::Exclude;
  std::string run_id;  // default: "import-" + file name
  std::string format;  // recorded: "lammps-dump" or "extended-xyz"
};

struct ImportReport {
  std::size_t n_mobile = 0, n_base = 0, contacts = 0, floor_contacts = 0;
  // Touching spheres (mobile or base, the floor not counted) per mobile sphere: the ⟨Z⟩ a DEM code's
  // contact count (LAMMPS `compute contact/atom`) gives for the same spheres.
  double mobile_sphere_contacts = 0;
  std::size_t listed_not_touching = 0;  // contact-dump pairs farther apart than touching
  double max_overlap = 0;               // largest (rᵢ + rⱼ − d)/(rᵢ + rⱼ) found
  SupportCounts supports;
  // The source's atom id of every sphere in the message's order (mobile, then base): maps the
  // analysis's per-sphere results back to the source's atoms.
  std::vector<std::int64_t> source_ids;
};

// Throws ImportError naming what is wrong: no mobile sphere, a missing radius, a periodic z, a
// sphere below the floor or outside a non-periodic side, overlaps beyond the tolerance, a contact
// pair naming an unknown atom. `contacts` (optional) replaces the geometric search for sphere
// pairs; floor contacts are always found from the geometry.
v1::Configuration importFrame(const ParticleFrame& frame, const ContactFrame* contacts, const ImportOptions& options,
                              ImportReport& report);

}  // namespace arches::importer
