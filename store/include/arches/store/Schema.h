// The store's versioned schema: an ordered list of migrations, each applied once in its own
// transaction and recorded in schema_migrations. docs/pipeline.md documents every table.
#pragma once

#include <string>
#include <vector>

#include "arches/store/Sqlite.h"

namespace arches::store {

struct Migration {
  int version;
  std::string description;
  std::string sql;
};

const std::vector<Migration>& migrations();
int latestSchemaVersion();

// Applies the migrations the database lacks; returns the resulting version. Throws StoreError
// if the file was written by a newer store (unknown version) or a migration fails.
int migrate(Database& db);
int currentSchemaVersion(Database& db);

}  // namespace arches::store
