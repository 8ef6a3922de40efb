// The one command of arches-import: read every frame, import it, append it to the output.
#include "ImportCommand.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include <spdlog/spdlog.h>

#include "arches/importer/ExtendedXyz.h"
#include "arches/importer/LammpsDump.h"
#include "arches/schema/ConfigurationIO.h"

namespace arches::importer::cli {

namespace {

// "lammps" for a file whose first non-blank line is an ITEM:, "xyz" for one that starts with a count.
std::string detectFormat(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) break;
  if (line.rfind("ITEM:", 0) == 0) return "lammps";
  return "xyz";
}

std::string reportLine(const ParticleFrame& frame, const ImportReport& r) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer,
                "{\"frame\": %zu, \"timestep\": %lld, \"n_mobile\": %zu, \"n_base\": %zu, \"contacts\": %zu, "
                "\"floor_contacts\": %zu, \"mobile_sphere_contacts\": %.4f, \"on_floor\": %zu, \"balanced\": %zu, "
                "\"friction_held\": %zu, "
                "\"friction_held_on_two_or_fewer\": %zu, \"rattlers\": %zu, \"listed_not_touching\": %zu, "
                "\"max_overlap\": %.3g}",
                frame.index, static_cast<long long>(frame.timestep), r.n_mobile, r.n_base, r.contacts, r.floor_contacts,
                r.mobile_sphere_contacts, r.supports.floor, r.supports.balanced, r.supports.friction_held,
                r.supports.friction_held_with_two_or_fewer, r.supports.rattlers, r.listed_not_touching, r.max_overlap);
  return buffer;
}

}  // namespace

void addImportOptions(CLI::App& app, ImportCommandOptions& o) {
  app.add_option("input", o.input, "LAMMPS / LIGGGHTS text dump or extended XYZ file (one or many frames)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("-o,--output", o.output, "length-delimited Configuration file to write (one per frame)")->required();
  app.add_flag("--overwrite", o.overwrite, "replace an existing output");
  app.add_option("--format", o.format, "input format")
      ->check(CLI::IsMember({"auto", "lammps", "xyz"}))
      ->capture_default_str();
  app.add_option("--base-type", o.base_types,
                 "atoms of this type (LAMMPS type, XYZ species) are the fixed base; repeatable");
  app.add_option("--base-below", o.base_below,
                 "atoms with the centre below this height are the fixed base (source units)");
  app.add_option("--floor", o.floor, "height of the flat floor (source units; default: the box's lower z bound)");
  app.add_option("--diameter", o.diameter, "every sphere's diameter, when the input has no radius column")
      ->check(CLI::PositiveNumber);
  app.add_option("--radius-column", o.radius_column,
                 "LAMMPS column holding the radius (default: radius, else diameter/2)");
  app.add_option("--contacts", o.contacts,
                 "LAMMPS local dump of the contacting pairs (compute pair/local or property/local), frames matched by "
                 "timestep; default: contacts found from the geometry")
      ->check(CLI::ExistingFile);
  app.add_option("--contact-columns", o.contact_first,
                 "the two ENTRIES columns holding a pair's atom ids, as A,B (default: the first two)");
  app.add_option("--contact-tolerance", o.import.contact_tolerance,
                 "spheres touch at distance <= (ri + rj)(1 + this); the floor within this × ri")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.5));
  app.add_option("--overlap-tolerance", o.import.overlap_tolerance,
                 "spheres closer than (ri + rj)(1 - this) are an error")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--friction", o.friction,
                 "spheres no frictionless balance of their contacts holds: exclude (UNSTABLE, in no bridge) or nearest "
                 "(their three lowest contacts as supports)")
      ->check(CLI::IsMember({"exclude", "nearest"}))
      ->capture_default_str();
  app.add_option("--run-id", o.import.run_id, "run id of the imported configurations (default: import-<file name>)");
  app.footer(std::string("Writes one Configuration per frame and prints one JSON line per frame on stdout: the "
                         "support counts (on_floor, balanced, friction_held, rattlers) and the contact checks.\n") +
             kExitCodesHelp);
}

int runImport(ImportCommandOptions& o) {
  ImportOptions options = o.import;
  options.base_types.insert(o.base_types.begin(), o.base_types.end());
  if (!std::isnan(o.base_below)) options.base_below = o.base_below;
  if (!std::isnan(o.floor)) options.floor = o.floor;
  if (!std::isnan(o.diameter)) options.diameter = o.diameter;
  options.friction = o.friction == "nearest" ? FrictionPolicy::Nearest : FrictionPolicy::Exclude;
  std::string first, second;
  if (!o.contact_first.empty()) {
    const auto comma = o.contact_first.find(',');
    if (comma == std::string::npos || o.contacts.empty()) {
      spdlog::error("--contact-columns needs A,B and a --contacts file");
      return kExitUsage;
    }
    first = o.contact_first.substr(0, comma);
    second = o.contact_first.substr(comma + 1);
  }
  const std::string format = o.format == "auto" ? detectFormat(o.input) : o.format;
  options.format = format == "lammps" ? "lammps-dump" : "extended-xyz";

  namespace fs = std::filesystem;
  std::error_code ec;
  if (!o.overwrite && fs::exists(o.output, ec) && fs::file_size(o.output, ec) > 0) {
    spdlog::error("{} exists; give --overwrite to replace it", o.output);
    return kExitOutput;
  }
  // Written beside the output and renamed at the end, so a failed import leaves no partial file.
  const std::string partial = o.output + ".partial";
  std::ofstream out(partial, std::ios::binary | std::ios::trunc);
  if (!out) {
    spdlog::error("cannot write {}", partial);
    return kExitOutput;
  }
  std::size_t frames = 0;
  try {
    std::ifstream in(o.input);
    if (!in) throw ImportError(o.input + ": cannot be opened");
    std::unique_ptr<LammpsDumpReader> dump;
    std::unique_ptr<ExtendedXyzReader> xyz;
    if (format == "lammps")
      dump = std::make_unique<LammpsDumpReader>(in, o.input, o.radius_column);
    else
      xyz = std::make_unique<ExtendedXyzReader>(in, o.input);
    std::ifstream contact_in;
    std::unique_ptr<LammpsLocalDumpReader> contact_reader;
    if (!o.contacts.empty()) {
      contact_in.open(o.contacts);
      if (!contact_in) throw ImportError(o.contacts + ": cannot be opened");
      contact_reader = std::make_unique<LammpsLocalDumpReader>(contact_in, o.contacts, first, second);
    }
    while (true) {
      auto frame = dump ? dump->next() : xyz->next();
      if (!frame) break;
      std::optional<ContactFrame> contacts;
      if (contact_reader) {
        // Contact frames are matched by timestep; frames of the contact dump without an atom frame are skipped.
        do {
          contacts = contact_reader->next();
        } while (contacts && contacts->timestep < frame->timestep);
        if (!contacts || contacts->timestep != frame->timestep)
          throw ImportError(o.contacts + ": no contact frame for timestep " + std::to_string(frame->timestep) + " of " +
                            o.input);
      }
      // Contacts found from rounded positions miss most DEM contacts (they overlap by ≈ 10⁻⁵σ).
      if (!contact_reader && frame->position_digits > 0 && frame->position_digits <= 8 && frames == 0)
        spdlog::warn(
            "{}: positions have at most {} significant digits; contacts closer than the rounding cannot be found. "
            "Write the dump at full precision (LAMMPS: dump_modify ID format float %.17g), give a contact list "
            "(--contacts), or raise --contact-tolerance",
            o.input, frame->position_digits);
      ImportReport report;
      const v1::Configuration c = importFrame(*frame, contacts ? &*contacts : nullptr, options, report);
      schema::writeDelimited(out, c);
      std::printf("%s\n", reportLine(*frame, report).c_str());
      ++frames;
    }
    if (frames == 0) throw ImportError(o.input + ": no frame");
  } catch (const std::exception& e) {  // ImportError, or a frame the schema's validator refuses
    out.close();
    fs::remove(partial, ec);
    spdlog::error("{}", e.what());
    return kExitInput;
  }
  out.close();
  if (!out) {
    fs::remove(partial, ec);
    spdlog::error("writing {} failed", partial);
    return kExitOutput;
  }
  fs::rename(partial, o.output, ec);
  if (ec) {
    spdlog::error("cannot rename {} to {}: {}", partial, o.output, ec.message());
    return kExitOutput;
  }
  spdlog::info("{} frame(s) written to {}", frames, o.output);
  return kExitOk;
}

}  // namespace arches::importer::cli
