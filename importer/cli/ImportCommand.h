// arches-import: other codes' packings (LAMMPS / LIGGGHTS dumps, extended XYZ) into arches
// Configuration files, with supports inferred from the contacts.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "arches/importer/ImportedConfiguration.h"

namespace arches::importer::cli {

// Process exit codes of arches-import (also in --help and docs/importing.md).
inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;  // an unexpected error (a bug)
inline constexpr int kExitUsage = 2;     // bad command line
inline constexpr int kExitInput = 3;     // an input that cannot be read or is not a valid packing
inline constexpr int kExitOutput = 4;    // the output cannot be written, or exists and --overwrite was not given

inline constexpr const char* kExitCodesHelp =
    "Exit codes: 0 done; 1 unexpected error; 2 bad arguments; 3 an input that cannot be read or is not a valid "
    "packing (truncated, missing columns, NaN, overlapping spheres, atoms outside the box); 4 the output cannot be "
    "written, or exists and --overwrite was not given.";

struct ImportCommandOptions {
  std::string input, format = "auto", output, contacts, contact_first, contact_second, radius_column,
                     friction = "exclude";
  std::vector<std::string> base_types;
  double base_below = NAN, floor = NAN, diameter = NAN;
  ImportOptions import;
  bool overwrite = false;
};

void addImportOptions(CLI::App& app, ImportCommandOptions& options);
int runImport(ImportCommandOptions& options);

}  // namespace arches::importer::cli
