// LAMMPS dump, extended XYZ and unwrapped-bridge JSON writers.
#include "arches/store/Exporter.h"

#include <algorithm>
#include <cmath>
#include <iomanip>

#include "arches/analyzer/BridgeFinder.h"
#include "arches/analyzer/ConfigurationView.h"
#include "arches/analyzer/PeriodicUnwrapper.h"
#include "arches/analyzer/SupportGraph.h"
#include "arches/schema/ConfigurationIO.h"
#include "arches/schema/ConfigurationValidator.h"

namespace arches::store {

namespace {

struct Bounds {
  double xlo, xhi, ylo, yhi, zlo, zhi;
};

// Radius of sphere k of a kind: its own where the configuration lists diameters, else diameter / 2.
double radiusOf(const v1::Configuration& c, const google::protobuf::RepeatedField<double>& diameters, int k) {
  return 0.5 * (diameters.empty() ? c.diameter() : diameters[k]);
}

// x and y span the periodic cell; it starts at 0 unless the generator centred it. z spans every
// sphere, each with its own radius.
Bounds boundsOf(const v1::Configuration& c) {
  double xmin = 0, ymin = 0, zmin = 0, zmax = 0;
  bool first = true;
  auto scan = [&](const auto& pos, const google::protobuf::RepeatedField<double>& diameters) {
    for (int i = 0; i + 2 < pos.size(); i += 3) {
      const double r = radiusOf(c, diameters, i / 3);
      if (first) {
        xmin = pos[i], ymin = pos[i + 1], zmin = pos[i + 2] - r, zmax = pos[i + 2] + r;
        first = false;
      }
      xmin = std::min(xmin, pos[i]);
      ymin = std::min(ymin, pos[i + 1]);
      zmin = std::min(zmin, pos[i + 2] - r);
      zmax = std::max(zmax, pos[i + 2] + r);
    }
  };
  scan(c.positions(), c.diameters());
  scan(c.base_positions(), c.base_diameters());
  const double x0 = xmin < -1e-9 * c.diameter() ? -0.5 * c.box().lx() : 0.0;
  const double y0 = ymin < -1e-9 * c.diameter() ? -0.5 * c.box().ly() : 0.0;
  return {x0, x0 + c.box().lx(), y0, y0 + c.box().ly(), std::min(0.0, zmin), zmax};
}

template <class F>
void forEachSphere(const ExportData& d, F f) {
  const int n = d.config.positions_size() / 3;
  const int nb = d.config.base_positions_size() / 3;
  for (int i = 0; i < n + nb; ++i) {
    const bool fixed = i >= n;
    const auto& p = fixed ? d.config.base_positions() : d.config.positions();
    const int k = fixed ? i - n : i;
    const double r = radiusOf(d.config, fixed ? d.config.base_diameters() : d.config.diameters(), k);
    f(i, fixed, p[3 * k], p[3 * k + 1], p[3 * k + 2], r, d.bridge[static_cast<std::size_t>(i)]);
  }
}

}  // namespace

ExportData loadForExport(Database& db, const std::string& run_id, std::uint64_t sequence,
                         std::optional<std::int64_t> analysis_id) {
  Statement find = db.prepare("SELECT config_id, raw FROM configurations WHERE run_id = ?1 AND sequence = ?2");
  find.bind(1, run_id).bind(2, static_cast<std::int64_t>(sequence));
  if (!find.step())
    throw StoreError("no configuration " + run_id + "#" + std::to_string(sequence) + " in " + db.path());
  const std::int64_t config_id = find.columnInt(0);
  ExportData d;
  const std::string raw = find.columnBlob(1);
  schema::parseBinary(raw.data(), raw.size(), d.config,
                      "stored configuration " + run_id + "#" + std::to_string(sequence));
  const int n = d.config.positions_size() / 3;
  d.bridge.assign(static_cast<std::size_t>(n + d.config.base_positions_size() / 3), -1);
  if (!analysis_id) {
    Statement first = db.prepare("SELECT MIN(analysis_id) FROM configuration_results WHERE config_id = ?1");
    first.bind(1, config_id);
    if (first.step() && !first.columnIsNull(0)) analysis_id = first.columnInt(0);
  } else {
    Statement has = db.prepare("SELECT 1 FROM configuration_results WHERE config_id = ?1 AND analysis_id = ?2");
    has.bind(1, config_id).bind(2, *analysis_id);
    if (!has.step())
      throw StoreError("configuration " + run_id + "#" + std::to_string(sequence) + " has no analysis " +
                       std::to_string(*analysis_id));
  }
  if (analysis_id) {
    d.analysis_id = *analysis_id;
    Statement labels = db.prepare(
        "SELECT sphere_id, bridge FROM spheres WHERE analysis_id = ?1 AND config_id = ?2 AND fixed = 0 "
        "AND bridge IS NOT NULL");
    labels.bind(1, *analysis_id).bind(2, config_id);
    while (labels.step()) {
      const auto id = labels.columnInt(0);
      if (id >= 0 && id < n) d.bridge[static_cast<std::size_t>(id)] = labels.columnInt(1);
    }
  }
  return d;
}

void writeLammpsDump(std::ostream& out, const ExportData& d) {
  const Bounds b = boundsOf(d.config);
  out << std::setprecision(17);
  out << "ITEM: TIMESTEP\n" << d.config.cycle() << "\n";
  out << "ITEM: NUMBER OF ATOMS\n" << d.bridge.size() << "\n";
  out << "ITEM: BOX BOUNDS pp pp ff\n";
  out << b.xlo << ' ' << b.xhi << '\n' << b.ylo << ' ' << b.yhi << '\n' << b.zlo << ' ' << b.zhi << '\n';
  out << "ITEM: ATOMS id type x y z radius bridge\n";
  forEachSphere(d, [&](int i, bool fixed, double x, double y, double z, double r, std::int64_t bridge) {
    out << i + 1 << ' ' << (fixed ? 2 : 1) << ' ' << x << ' ' << y << ' ' << z << ' ' << r << ' ' << bridge << '\n';
  });
}

void writeExtendedXyz(std::ostream& out, const ExportData& d) {
  const Bounds b = boundsOf(d.config);
  out << std::setprecision(17);
  out << d.bridge.size() << '\n';
  out << "Lattice=\"" << (b.xhi - b.xlo) << " 0 0 0 " << (b.yhi - b.ylo) << " 0 0 0 " << (b.zhi - b.zlo) << "\" ";
  out << "Origin=\"" << b.xlo << ' ' << b.ylo << ' ' << b.zlo << "\" ";
  out << "Properties=species:S:1:pos:R:3:radius:R:1:bridge:I:1:fixed:I:1 pbc=\"T T F\" ";
  out << "run=\"" << d.config.run_id() << "\" sequence=" << d.config.sequence() << " cycle=" << d.config.cycle()
      << " analysis=" << d.analysis_id << '\n';
  forEachSphere(d, [&](int, bool fixed, double x, double y, double z, double r, std::int64_t bridge) {
    out << (fixed ? 'B' : 'M') << ' ' << x << ' ' << y << ' ' << z << ' ' << r << ' ' << bridge << ' '
        << (fixed ? 1 : 0) << '\n';
  });
}

void writeBridgeGeometry(std::ostream& out, const ExportData& data, const std::vector<std::uint32_t>& labels) {
  const std::string where = data.config.run_id() + "#" + std::to_string(data.config.sequence());
  try {
    schema::validate(data.config);
  } catch (const std::exception& e) {
    throw StoreError("stored configuration " + where + " is not valid: " + e.what());
  }
  const analyzer::ConfigurationView view(data.config);
  analyzer::SupportGraph graph;
  graph.compute(view);
  analyzer::BridgeFinder bridges;
  bridges.compute(view, graph);
  // Every label is checked before anything is written, so an error leaves no partial output; with a
  // stored analysis, its labels must be the ones recomputed here (another analyzer version could
  // number them otherwise).
  for (const std::uint32_t label : labels) {
    if (label >= bridges.numBridges())
      throw StoreError("configuration " + where + " has " + std::to_string(bridges.numBridges()) +
                       " bridges, no label " + std::to_string(label));
    if (data.analysis_id == 0) continue;
    for (const std::int32_t m : bridges.members(label))
      if (data.bridge[static_cast<std::size_t>(m)] != static_cast<std::int64_t>(label))
        throw StoreError("bridge " + std::to_string(label) + " of " + where + ": sphere " + std::to_string(m) +
                         " is in bridge " + std::to_string(data.bridge[static_cast<std::size_t>(m)]) + " in analysis " +
                         std::to_string(data.analysis_id) + " (written by another analyzer version?)");
  }
  analyzer::PeriodicUnwrapper unwrapper;
  const auto point = [&out](const Vec3& p) { out << '[' << p.x() << ',' << p.y() << ',' << p.z() << ']'; };
  out << std::setprecision(17);
  for (const std::uint32_t label : labels) {
    unwrapper.compute(view, graph, bridges, label);
    Vec3 com = Vec3::Zero();
    for (const Vec3& p : unwrapper.members()) com += p;
    com /= static_cast<double>(unwrapper.members().size());
    out << "{\"label\":" << label << ",\"analysis_id\":" << data.analysis_id << ",\"members\":[";
    for (std::size_t k = 0; k < bridges.members(label).size(); ++k) out << (k ? "," : "") << bridges.members(label)[k];
    out << "],\"member_positions\":[";
    for (std::size_t k = 0; k < unwrapper.members().size(); ++k) {
      if (k) out << ',';
      point(unwrapper.members()[k]);
    }
    // base and base_positions are aligned: the floor (id -1) has no centre and gets null.
    out << "],\"base\":[";
    for (std::size_t k = 0; k < bridges.base(label).size(); ++k) out << (k ? "," : "") << bridges.base(label)[k];
    out << "],\"base_positions\":[";
    std::size_t next = 0;
    for (std::size_t k = 0; k < bridges.base(label).size(); ++k) {
      if (k) out << ',';
      if (bridges.base(label)[k] == kFloorId)
        out << "null";
      else
        point(unwrapper.base()[next++]);
    }
    // Each sphere's own diameter, aligned with members and base (null for the floor).
    out << "],\"member_diameters\":[";
    for (std::size_t k = 0; k < bridges.members(label).size(); ++k)
      out << (k ? "," : "") << view.diameter(bridges.members(label)[k]);
    out << "],\"base_diameters\":[";
    for (std::size_t k = 0; k < bridges.base(label).size(); ++k) {
      const std::int32_t id = bridges.base(label)[k];
      out << (k ? "," : "");
      if (id == kFloorId)
        out << "null";
      else
        out << view.diameter(id);
    }
    out << "],\"wraps\":" << (unwrapper.wraps() ? "true" : "false") << ",\"centre_of_mass\":";
    point(com);
    out << "}\n";
  }
}

}  // namespace arches::store
