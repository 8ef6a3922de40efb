// Converts a generator Packing and its supports to the arches.v1.Configuration message. The
// packing's ids are the message's (configuration.proto: mobile 0..N-1, base N..N+B-1, FLOOR,
// UNSTABLE), so positions, supports and contacts are copied as they are.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "arches/generator/DropAndRoll.h"
#include "arches/generator/Packing.h"
#include "arches/v1/configuration.pb.h"

namespace arches::generator {

struct RunInfo {
  v1::GenerationKind kind = v1::GENERATION_KIND_SEQUENTIAL;
  std::uint64_t seed = 0;
  double amplitude = 0;
  std::string run_id;
  std::uint64_t sequence = 0;
  std::uint64_t cycle = 0;
  std::map<std::string, std::string> parameters;  // every other run parameter, as text
};

// supports: one triple per mobile sphere, by id, written as given (the drop and roll lists each
// in Packing::contactPrecedes order). contact_distance: pairs at most this far apart (and
// spheres at most contact_distance − σ/2 above the floor) are listed as contacts.
v1::Configuration toConfiguration(const Packing& packing, const std::vector<SupportIds>& supports, const RunInfo& info,
                                  double contact_distance);

// Every touching pair in the packing, each once as (i, j) with i < j or (i, kFloorId), sorted:
// the message's contact list.
std::vector<std::pair<int, int>> touchingPairs(const Packing& packing, double contact_distance);

// The generator's version string for GenerationInfo.
std::string generatorVersion();

}  // namespace arches::generator
