// Structural and numerical checks every receiver runs before trusting a Configuration.
#pragma once

#include <stdexcept>
#include <string>

#include "arches/v1/configuration.pb.h"

namespace arches::schema {

// Names the offending field and value, e.g. "supports[17] = 2300 is out of range [-2, 2240)".
struct InvalidConfiguration : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct ValidationOptions {
  bool require_mobile_spheres = true;  // an empty configuration is an error
  bool check_contacts = true;
};

// Throws InvalidConfiguration on the first problem found. Checks: schema version, box and
// diameter finite and positive, array lengths multiples of 3 (pairs for contacts), finite
// coordinates, three supports per mobile sphere, support ids in range, no self-support,
// no repeated support, UNSTABLE all-or-nothing, contact ids in range, per-sphere diameter lists
// empty or complete with finite values within 10³ of `diameter`.
void validate(const v1::Configuration& config, const ValidationOptions& options = {});

}  // namespace arches::schema
