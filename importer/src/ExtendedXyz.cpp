// Extended XYZ reader: the comment line's key=value pairs decide the columns and the box.
#include "arches/importer/ExtendedXyz.h"

#include <algorithm>
#include <cctype>
#include <map>

#include "TextFields.h"

namespace arches::importer {

namespace {

// key=value and key="quoted value" pairs of the comment line; keys compared case-insensitively
// (ASE writes Lattice, some writers lattice).
std::map<std::string, std::string> keyValues(const std::string& line) {
  std::map<std::string, std::string> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t key_start = i;
    while (i < line.size() && line[i] != '=' && line[i] != ' ' && line[i] != '\t') ++i;
    std::string key = line.substr(key_start, i - key_start);
    for (char& c : key) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    std::string value;
    if (i < line.size() && line[i] == '=') {
      ++i;
      if (i < line.size() && line[i] == '"') {
        const std::size_t end = line.find('"', i + 1);
        value = line.substr(i + 1, end == std::string::npos ? std::string::npos : end - i - 1);
        i = end == std::string::npos ? line.size() : end + 1;
      } else {
        const std::size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
        value = line.substr(start, i - start);
      }
    }
    if (!key.empty()) out[key] = value;
  }
  return out;
}

}  // namespace

ExtendedXyzReader::ExtendedXyzReader(std::istream& in, std::string source) : lines_(in, std::move(source)) {}

void ExtendedXyzReader::fail(const std::string& what) const { lines_.fail(what); }

std::optional<ParticleFrame> ExtendedXyzReader::next() {
  std::string line;
  if (!lines_.nextNonBlank(line)) return std::nullopt;
  const auto count_fields = text::split(line);
  const auto count = count_fields.size() == 1 ? text::parseInteger(count_fields[0]) : std::nullopt;
  if (!count || *count < 0) fail("expected the number of atoms, found '" + line.substr(0, 60) + "'");
  if (!lines_.next(line)) fail("the file ends before the comment line");
  const auto kv = keyValues(line);

  ParticleFrame frame;
  frame.source = lines_.source();
  frame.index = frames_;
  const auto lattice = kv.find("lattice");
  if (lattice == kv.end()) fail("the comment line has no Lattice=\"...\" (the box is needed)");
  const auto cell = text::split(lattice->second);
  if (cell.size() != 9) fail("Lattice has " + std::to_string(cell.size()) + " numbers, 9 expected");
  double m[9];
  for (int k = 0; k < 9; ++k) {
    const auto v = text::parseNumber(cell[static_cast<std::size_t>(k)]);
    if (!v) fail("Lattice value '" + std::string(cell[static_cast<std::size_t>(k)]) + "' is not a finite number");
    m[k] = *v;
  }
  if (m[1] != 0 || m[2] != 0 || m[3] != 0 || m[5] != 0 || m[6] != 0 || m[7] != 0)
    fail("only orthogonal Lattice vectors are supported");
  double origin[3] = {0, 0, 0};
  if (const auto o = kv.find("origin"); o != kv.end()) {
    const auto f = text::split(o->second);
    if (f.size() != 3) fail("Origin needs three numbers");
    for (int k = 0; k < 3; ++k) {
      const auto v = text::parseNumber(f[static_cast<std::size_t>(k)]);
      if (!v) fail("Origin value is not a finite number");
      origin[k] = *v;
    }
  }
  const double side[3] = {m[0], m[4], m[8]};
  bool pbc[3] = {true, true, true};  // the convention when pbc is absent and a Lattice is given
  if (const auto p = kv.find("pbc"); p != kv.end()) {
    const auto f = text::split(p->second);
    if (f.size() != 3) fail("pbc needs three flags (e.g. \"T T F\")");
    for (int k = 0; k < 3; ++k) pbc[k] = f[static_cast<std::size_t>(k)] == "T" || f[static_cast<std::size_t>(k)] == "1";
  }
  for (int k = 0; k < 3; ++k) {
    if (!(side[k] > 0)) fail("Lattice side " + std::to_string(k) + " is not positive");
    frame.box.lo[k] = origin[k];
    frame.box.hi[k] = origin[k] + side[k];
    frame.box.periodic[k] = pbc[k];
  }

  // Properties=name:type:count:...; the default is species:S:1:pos:R:3.
  std::string properties = "species:S:1:pos:R:3";
  if (const auto p = kv.find("properties"); p != kv.end()) properties = p->second;
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const std::size_t colon = properties.find(':', start);
    parts.push_back(properties.substr(start, colon == std::string::npos ? std::string::npos : colon - start));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  if (parts.size() % 3 != 0) fail("Properties is not a list of name:type:count triples");
  int pos_col = -1, type_col = -1, radius_col = -1, columns = 0;
  for (std::size_t k = 0; k < parts.size(); k += 3) {
    const auto n = text::parseInteger(parts[k + 2]);
    if (!n || *n < 1) fail("Properties count '" + parts[k + 2] + "' is not a positive integer");
    const std::string& name = parts[k];
    if (name == "pos" && *n == 3) pos_col = columns;
    if ((name == "species" || name == "type") && *n == 1) type_col = columns;
    if (name == "radius" && *n == 1) radius_col = columns;
    columns += static_cast<int>(*n);
  }
  if (pos_col < 0) fail("Properties has no pos:R:3 column");

  frame.atoms.reserve(static_cast<std::size_t>(*count));
  for (std::int64_t a = 0; a < *count; ++a) {
    if (!lines_.next(line))
      fail("the file ends after " + std::to_string(a) + " of " + std::to_string(*count) + " atoms (truncated)");
    const auto f = text::split(line);
    if (static_cast<int>(f.size()) != columns)
      fail("atom line has " + std::to_string(f.size()) + " values for " + std::to_string(columns) + " columns");
    Atom atom;
    atom.id = a + 1;
    atom.type = type_col >= 0 ? std::string(f[static_cast<std::size_t>(type_col)]) : "1";
    for (int k = 0; k < 3; ++k) {
      const auto v = text::parseNumber(f[static_cast<std::size_t>(pos_col + k)]);
      if (!v) fail("atom " + std::to_string(atom.id) + ": a coordinate is not a finite number");
      atom.position[k] = *v;
      frame.position_digits =
          std::max(frame.position_digits, text::significantDigits(f[static_cast<std::size_t>(pos_col + k)]));
    }
    if (radius_col >= 0) {
      const auto v = text::parseNumber(f[static_cast<std::size_t>(radius_col)]);
      if (!v || !(*v > 0)) fail("atom " + std::to_string(atom.id) + ": radius is not a positive finite number");
      atom.radius = *v;
    }
    frame.atoms.push_back(std::move(atom));
  }
  ++frames_;
  return frame;
}

}  // namespace arches::importer
