// Selection of stored configurations for replay.
#include "arches/store/ReplaySelection.h"

#include <charconv>
#include <stdexcept>

namespace arches::store {

std::string ReplaySelection::describe() const {
  std::string out;
  auto add = [&](const std::string& part) { out += (out.empty() ? "" : " ") + part; };
  if (run_id) add("run=" + *run_id);
  if (cycle_min || cycle_max)
    add("cycles=" + (cycle_min ? std::to_string(*cycle_min) : "") + ":" + (cycle_max ? std::to_string(*cycle_max) : ""));
  if (where) {
    std::string w = "where=" + *where;
    for (std::size_t i = 0; i < params.size(); ++i) w += " :p" + std::to_string(i + 1) + "=" + params[i];
    add(w);
  }
  return out.empty() ? "all configurations" : out;
}

void parseCycleRange(const std::string& text, ReplaySelection& selection) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw std::invalid_argument("cycle range '" + text + "' is not of the form a:b");
  auto parse = [&](const std::string& part) -> std::optional<std::uint64_t> {
    if (part.empty()) return std::nullopt;
    std::uint64_t v = 0;
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
    if (ec != std::errc() || end != part.data() + part.size())
      throw std::invalid_argument("cycle '" + part + "' in range '" + text + "' is not a non-negative integer");
    return v;
  };
  selection.cycle_min = parse(text.substr(0, colon));
  selection.cycle_max = parse(text.substr(colon + 1));
  if (selection.cycle_min && selection.cycle_max && *selection.cycle_min > *selection.cycle_max)
    throw std::invalid_argument("cycle range '" + text + "' is empty");
}

std::uint64_t forEachSelected(Database& db, const ReplaySelection& selection,
                              const std::function<void(const StoredConfiguration&)>& visit) {
  std::string sql =
      "SELECT c.config_id, c.run_id, c.sequence, c.raw FROM configurations c "
      "WHERE (:run IS NULL OR c.run_id = :run) AND (:cmin IS NULL OR c.cycle >= :cmin) "
      "AND (:cmax IS NULL OR c.cycle <= :cmax)";
  if (selection.where) {
    if (selection.where->find(';') != std::string::npos)
      throw std::invalid_argument("replay condition '" + *selection.where + "' contains ';'");
    sql += " AND c.config_id IN (SELECT config_id FROM configuration_stats WHERE (" + *selection.where + "))";
  }
  sql += " ORDER BY c.run_id, c.sequence";
  Statement stmt = db.prepare(sql);
  if (!stmt.readOnly()) throw std::invalid_argument("replay condition '" + selection.where.value_or("") + "' is not read-only");
  if (selection.run_id) stmt.bind(stmt.parameterIndex(":run"), *selection.run_id);
  if (selection.cycle_min) stmt.bind(stmt.parameterIndex(":cmin"), static_cast<std::int64_t>(*selection.cycle_min));
  if (selection.cycle_max) stmt.bind(stmt.parameterIndex(":cmax"), static_cast<std::int64_t>(*selection.cycle_max));
  for (std::size_t i = 0; i < selection.params.size(); ++i) {
    const std::string name = ":p" + std::to_string(i + 1);
    const int index = stmt.parameterIndex(name);
    if (index == 0) throw std::invalid_argument("replay condition does not use parameter " + name);
    const std::string& value = selection.params[i];
    // Numbers are bound as numbers so comparisons with REAL/INTEGER columns behave.
    std::int64_t as_int = 0;
    const auto [iend, iec] = std::from_chars(value.data(), value.data() + value.size(), as_int);
    if (iec == std::errc() && iend == value.data() + value.size()) {
      stmt.bind(index, as_int);
      continue;
    }
    try {
      std::size_t used = 0;
      const double as_double = std::stod(value, &used);
      if (used == value.size()) {
        stmt.bind(index, as_double);
        continue;
      }
    } catch (const std::exception&) {  // not a number: bind as text
    }
    stmt.bind(index, std::string_view(value));
  }
  std::uint64_t count = 0;
  while (stmt.step()) {
    StoredConfiguration c;
    c.config_id = stmt.columnInt(0);
    c.run_id = stmt.columnText(1);
    c.sequence = static_cast<std::uint64_t>(stmt.columnInt(2));
    c.raw = stmt.columnBlob(3);
    visit(c);
    ++count;
  }
  return count;
}

}  // namespace arches::store
