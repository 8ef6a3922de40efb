// The end-of-run report printed by `arches-store summary`: per run and analysis, how many
// configurations, mean φ and <Z> both ways, bridge counts, and where the data is.
#pragma once

#include <optional>
#include <ostream>
#include <string>

#include "arches/store/Sqlite.h"

namespace arches::store {

void printSummary(std::ostream& out, Database& db, const std::optional<std::string>& run_id = std::nullopt);

}  // namespace arches::store
