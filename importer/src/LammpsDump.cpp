// LAMMPS text dump readers: one frame at a time, every line checked.
#include "arches/importer/LammpsDump.h"

#include <algorithm>
#include <unordered_set>

#include "TextFields.h"

namespace arches::importer {

namespace {

constexpr std::string_view kItem = "ITEM:";

bool startsWith(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

// "pp" → periodic; f, s, m (and mixed pairs such as fm) → not periodic.
bool periodicFlag(const std::string& flag) { return flag == "pp"; }

// The items both dump kinds share: TIMESTEP, NUMBER OF <counted>, and TIME and UNITS (skipped).
// Returns false for any other item, leaving it to the caller.
struct FrameHeader {
  std::int64_t timestep = 0, count = 0;
  bool have_timestep = false, have_count = false;
};
bool readSharedItem(TextLines& lines, const std::vector<std::string_view>& words, std::string& line,
                    const char* counted, FrameHeader& header) {
  if (words[0] == "TIMESTEP") {
    header.timestep = lines.requireInteger(line, "the timestep", false);
    header.have_timestep = true;
  } else if (words[0] == "TIME" || words[0] == "UNITS") {
    lines.require(line, "its value");
  } else if (words.size() >= 3 && words[0] == "NUMBER" && words[1] == "OF" && words[2] == counted) {
    header.count = lines.requireInteger(line, std::string("the number of ") + counted, true);
    header.have_count = true;
  } else {
    return false;
  }
  return true;
}

}  // namespace

LammpsDumpReader::LammpsDumpReader(std::istream& in, std::string source, std::string radius_column)
    : lines_(in, std::move(source)), radius_column_(std::move(radius_column)) {}

void LammpsDumpReader::fail(const std::string& what) const { lines_.fail(what); }

std::optional<ParticleFrame> LammpsDumpReader::next() {
  std::string line;
  // Blank lines between frames are skipped; the end of the file here is the clean end.
  if (!lines_.nextNonBlank(line)) return std::nullopt;
  ParticleFrame frame;
  frame.source = lines_.source();
  frame.index = frames_;
  FrameHeader header;
  bool have_box = false;
  const auto need = [&](const char* what) { lines_.require(line, what); };
  while (true) {
    if (!startsWith(line, kItem)) fail("expected an ITEM: line, found '" + line.substr(0, 60) + "'");
    const std::string_view item = std::string_view(line).substr(kItem.size());
    const auto words = text::split(item);
    if (words.empty()) fail("empty ITEM: line");
    if (readSharedItem(lines_, words, line, "ATOMS", header)) {
      // TIMESTEP, NUMBER OF ATOMS, TIME, UNITS
    } else if (words.size() >= 2 && words[0] == "BOX" && words[1] == "BOUNDS") {
      // Orthogonal boxes carry three boundary flags; triclinic ones add "xy xz yz" first.
      // Copied: the views into `line` do not survive reading the bounds lines into it.
      const std::vector<std::string> flags(words.begin() + 2, words.end());
      if (!flags.empty() && flags[0] == "xy") fail("triclinic boxes are not supported (BOX BOUNDS xy xz yz)");
      if (flags.size() != 3) fail("BOX BOUNDS needs three boundary flags (e.g. pp pp fm)");
      for (int k = 0; k < 3; ++k) {
        frame.box.periodic[k] = periodicFlag(flags[static_cast<std::size_t>(k)]);
        need("a box bounds line");
        const auto f = text::split(line);
        const auto lo = f.size() >= 2 ? text::parseNumber(f[0]) : std::nullopt;
        const auto hi = f.size() >= 2 ? text::parseNumber(f[1]) : std::nullopt;
        if (!lo || !hi || !(*hi > *lo)) fail("box bounds '" + line + "' are not two finite numbers lo < hi");
        frame.box.lo[k] = *lo;
        frame.box.hi[k] = *hi;
      }
      have_box = true;
    } else if (words[0] == "ATOMS") {
      if (!header.have_timestep || !header.have_count || !have_box)
        fail("ITEM: ATOMS before the frame's TIMESTEP, NUMBER OF ATOMS and BOX BOUNDS");
      break;
    } else {
      fail("unknown item 'ITEM:" + std::string(item) + "'");
    }
    need("the next ITEM");
  }

  // Columns.
  const auto columns = text::split(std::string_view(line).substr(kItem.size()));
  std::vector<std::string> names(columns.begin() + 1, columns.end());
  const auto find = [&](std::string_view name) -> int {
    const auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
  };
  int pos[3] = {-1, -1, -1};
  bool scaled = false;
  const char* axis[3] = {"x", "y", "z"};
  for (const char* suffix : {"", "u", "s", "su"}) {
    int found[3];
    for (int k = 0; k < 3; ++k) found[k] = find(std::string(axis[k]) + suffix);
    if (found[0] >= 0 && found[1] >= 0 && found[2] >= 0) {
      std::copy(found, found + 3, pos);
      scaled = suffix[0] == 's';
      break;
    }
  }
  if (pos[0] < 0) fail("ITEM: ATOMS has no position columns (x y z, xu yu zu, xs ys zs or xsu ysu zsu)");
  const int id_col = find("id"), type_col = find("type");
  if (id_col < 0) fail("ITEM: ATOMS has no id column");
  int radius_col = -1;
  bool is_diameter = false;
  if (!radius_column_.empty()) {
    radius_col = find(radius_column_);
    if (radius_col < 0) fail("ITEM: ATOMS has no column '" + radius_column_ + "'");
  } else if ((radius_col = find("radius")) < 0 && (radius_col = find("diameter")) >= 0) {
    is_diameter = true;
  }

  frame.timestep = header.timestep;
  const std::int64_t count = header.count;
  frame.atoms.reserve(static_cast<std::size_t>(count));
  std::unordered_set<std::int64_t> seen;
  for (std::int64_t a = 0; a < count; ++a) {
    if (!lines_.next(line))
      fail("the file ends after " + std::to_string(a) + " of " + std::to_string(count) + " atoms (truncated dump)");
    const auto f = text::split(line);
    if (f.size() != names.size())
      fail("atom line has " + std::to_string(f.size()) + " values for " + std::to_string(names.size()) + " columns");
    Atom atom;
    const auto id = text::parseInteger(f[static_cast<std::size_t>(id_col)]);
    if (!id) fail("atom id '" + std::string(f[static_cast<std::size_t>(id_col)]) + "' is not an integer");
    atom.id = *id;
    if (!seen.insert(atom.id).second) fail("atom id " + std::to_string(atom.id) + " appears twice in the frame");
    atom.type = type_col >= 0 ? std::string(f[static_cast<std::size_t>(type_col)]) : "1";
    for (int k = 0; k < 3; ++k) {
      const auto v = text::parseNumber(f[static_cast<std::size_t>(pos[k])]);
      if (!v)
        fail("atom " + std::to_string(atom.id) + ": " + names[static_cast<std::size_t>(pos[k])] + " = '" +
             std::string(f[static_cast<std::size_t>(pos[k])]) + "' is not a finite number");
      atom.position[k] = scaled ? frame.box.lo[k] + *v * frame.box.side(k) : *v;
      frame.position_digits =
          std::max(frame.position_digits, text::significantDigits(f[static_cast<std::size_t>(pos[k])]));
    }
    if (radius_col >= 0) {
      const auto v = text::parseNumber(f[static_cast<std::size_t>(radius_col)]);
      if (!v || !(*v > 0))
        fail("atom " + std::to_string(atom.id) + ": " + names[static_cast<std::size_t>(radius_col)] + " = '" +
             std::string(f[static_cast<std::size_t>(radius_col)]) + "' is not a positive finite number");
      atom.radius = is_diameter ? *v / 2 : *v;
    }
    frame.atoms.push_back(std::move(atom));
  }
  ++frames_;
  return frame;
}

LammpsLocalDumpReader::LammpsLocalDumpReader(std::istream& in, std::string source, std::string first,
                                             std::string second)
    : lines_(in, std::move(source)), first_(std::move(first)), second_(std::move(second)) {}

void LammpsLocalDumpReader::fail(const std::string& what) const { lines_.fail(what); }

std::optional<ContactFrame> LammpsLocalDumpReader::next() {
  std::string line;
  if (!lines_.nextNonBlank(line)) return std::nullopt;
  ContactFrame frame;
  frame.source = lines_.source();
  FrameHeader header;
  const auto need = [&](const char* what) { lines_.require(line, what); };
  while (true) {
    if (!startsWith(line, kItem)) fail("expected an ITEM: line, found '" + line.substr(0, 60) + "'");
    const auto words = text::split(std::string_view(line).substr(kItem.size()));
    if (words.empty()) fail("empty ITEM: line");
    if (readSharedItem(lines_, words, line, "ENTRIES", header)) {
      // TIMESTEP, NUMBER OF ENTRIES, TIME, UNITS
    } else if (words.size() >= 2 && words[0] == "BOX" && words[1] == "BOUNDS") {
      for (int k = 0; k < 3; ++k) need("a box bounds line");
    } else if (words[0] == "ENTRIES") {
      if (!header.have_timestep || !header.have_count)
        fail("ITEM: ENTRIES before the frame's TIMESTEP and NUMBER OF ENTRIES");
      break;
    } else if (words[0] == "ATOMS") {
      fail("this is an atom dump (ITEM: ATOMS); a contact dump has ITEM: ENTRIES");
    } else {
      fail("unknown item 'ITEM:" + std::string(words[0]) + "'");
    }
    need("the next ITEM");
  }
  const auto columns = text::split(std::string_view(line).substr(kItem.size()));
  const std::vector<std::string> names(columns.begin() + 1, columns.end());
  int a_col = 0, b_col = 1;
  if (!first_.empty() || !second_.empty()) {
    const auto find = [&](const std::string& name) {
      const auto it = std::find(names.begin(), names.end(), name);
      if (it == names.end()) fail("ITEM: ENTRIES has no column '" + name + "'");
      return static_cast<int>(it - names.begin());
    };
    a_col = find(first_);
    b_col = find(second_);
  }
  if (names.size() < 2) fail("ITEM: ENTRIES needs at least two columns (the atom ids of each pair)");
  frame.timestep = header.timestep;
  const std::int64_t count = header.count;
  frame.pairs.reserve(static_cast<std::size_t>(count));
  for (std::int64_t e = 0; e < count; ++e) {
    if (!lines_.next(line))
      fail("the file ends after " + std::to_string(e) + " of " + std::to_string(count) + " entries (truncated dump)");
    const auto f = text::split(line);
    if (f.size() != names.size())
      fail("entry has " + std::to_string(f.size()) + " values for " + std::to_string(names.size()) + " columns");
    const auto a = text::parseInteger(f[static_cast<std::size_t>(a_col)]);
    const auto b = text::parseInteger(f[static_cast<std::size_t>(b_col)]);
    if (!a || !b) fail("entry '" + line.substr(0, 60) + "': the pair's atom ids are not integers");
    frame.pairs.emplace_back(*a, *b);
  }
  return frame;
}

}  // namespace arches::importer
