// Exports one stored configuration: with its bridge labels in formats OVITO opens (a LAMMPS text
// dump, columns id type x y z radius bridge, and extended XYZ, Lattice and pbc="T T F"), or chosen
// bridges unwrapped into one piece by the analyzer (JSON lines).
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "arches/store/Sqlite.h"
#include "arches/v1/configuration.pb.h"

namespace arches::store {

struct ExportData {
  v1::Configuration config;
  std::int64_t analysis_id = 0;      // 0: no analysis stored, every bridge label is -1
  std::vector<std::int64_t> bridge;  // per sphere (mobile then base); -1 for base spheres
};

// Loads (run, sequence) and the bridge labels of `analysis_id`, or of the configuration's
// first analysis when none is given. Throws StoreError naming what is missing.
ExportData loadForExport(Database& db, const std::string& run_id, std::uint64_t sequence,
                         std::optional<std::int64_t> analysis_id = std::nullopt);

// type 1 = mobile, 2 = base; ids are 1-based (LAMMPS convention) = sphere id + 1. The radius
// column is each sphere's own (diameters / base_diameters of the message, else diameter / 2), as
// in the XYZ export.
void writeLammpsDump(std::ostream& out, const ExportData& data);
// species M (mobile) and B (base); Properties=species:S:1:pos:R:3:radius:R:1:bridge:I:1:fixed:I:1
void writeExtendedXyz(std::ostream& out, const ExportData& data);
// One JSON object per line for each bridge label asked for: its member and base ids and their
// centres unwrapped into one connected image by the analyzer (PeriodicUnwrapper, the code behind
// the stored θ and M), each one's diameter (member_diameters, base_diameters; null for the
// floor), the wraps flag and the unwrapped centre of mass. Labels are the analyzer's
// (0 = largest), the ones the stored analysis uses; throws StoreError for a label that does not exist.
void writeBridgeGeometry(std::ostream& out, const ExportData& data, const std::vector<std::uint32_t>& labels);

}  // namespace arches::store
