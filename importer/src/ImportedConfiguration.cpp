// ParticleFrame → Configuration: base, box, floor, ids, contacts, supports.
#include "arches/importer/ImportedConfiguration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_map>

#include "arches/core/CellList.h"
#include "arches/core/Ids.h"
#include "arches/schema/ConfigurationValidator.h"
#include "arches/schema/SchemaVersion.h"

namespace arches::importer {

namespace {

std::string num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}

const char* policyName(FrictionPolicy p) { return p == FrictionPolicy::Exclude ? "exclude" : "nearest"; }

}  // namespace

v1::Configuration importFrame(const ParticleFrame& frame, const ContactFrame* contact_frame,
                              const ImportOptions& options, ImportReport& report) {
  report = {};
  const std::string where = frame.source + " frame " + std::to_string(frame.index);
  const auto fail = [&](const std::string& what) { throw ImportError(where + ": " + what); };
  if (frame.atoms.empty()) fail("no atoms");
  if (frame.box.periodic[2]) fail("z is periodic; arches needs an open or fixed z above a floor");
  const double lx = frame.box.side(0), ly = frame.box.side(1);

  // Radii: from the source, or every sphere the given diameter.
  const bool have_radii = !std::isnan(frame.atoms.front().radius);
  if (!have_radii && !options.diameter) fail("the frame has no radius column; give the sphere diameter");
  const auto radiusOf = [&](const Atom& a) { return options.diameter ? *options.diameter / 2 : a.radius; };

  const double floor_z = options.floor.value_or(frame.box.lo[2]);
  const auto isBase = [&](const Atom& a) {
    return options.base_types.count(a.type) > 0 || (options.base_below && a.position.z() < *options.base_below);
  };

  // Message order: mobile spheres by source id, then base spheres by source id.
  std::vector<const Atom*> mobile, base;
  for (const Atom& a : frame.atoms) (isBase(a) ? base : mobile).push_back(&a);
  const auto by_id = [](const Atom* a, const Atom* b) { return a->id < b->id; };
  std::sort(mobile.begin(), mobile.end(), by_id);
  std::sort(base.begin(), base.end(), by_id);
  if (mobile.empty()) fail("every atom was taken as base; no mobile sphere is left");
  std::vector<const Atom*> atoms(mobile);
  atoms.insert(atoms.end(), base.begin(), base.end());
  const auto n_mobile = static_cast<std::int32_t>(mobile.size());
  const auto n_total = static_cast<std::int32_t>(atoms.size());
  std::unordered_map<std::int64_t, std::int32_t> message_id;
  message_id.reserve(atoms.size());
  for (std::int32_t i = 0; i < n_total; ++i) message_id[atoms[static_cast<std::size_t>(i)]->id] = i;
  report.source_ids.reserve(atoms.size());
  for (const Atom* a : atoms) report.source_ids.push_back(a->id);

  const PeriodicBox box{lx, ly, frame.box.periodic[0], frame.box.periodic[1]};
  std::vector<Vec3> centres(atoms.size());
  std::vector<double> radius(atoms.size());
  double max_radius = 0, mobile_diameter_sum = 0;
  for (std::int32_t i = 0; i < n_total; ++i) {
    const Atom& a = *atoms[static_cast<std::size_t>(i)];
    const auto k = static_cast<std::size_t>(i);
    radius[k] = radiusOf(a);
    max_radius = std::max(max_radius, radius[k]);
    if (i < n_mobile) mobile_diameter_sum += 2 * radius[k];
    Vec3 p =
        box.wrap(Vec3(a.position.x() - frame.box.lo[0], a.position.y() - frame.box.lo[1], a.position.z() - floor_z));
    for (int d = 0; d < 2; ++d) {
      const bool periodic = d == 0 ? box.periodic_x : box.periodic_y;
      if (!periodic && (p[d] < 0 || p[d] > (d == 0 ? lx : ly)))
        fail("atom " + std::to_string(a.id) + " lies outside the box in " + (d == 0 ? "x" : "y") +
             ", which is not periodic");
    }
    if (i < n_mobile && p.z() < radius[k] * (1 - options.overlap_tolerance))
      fail("atom " + std::to_string(a.id) + " (centre " + num(a.position.z()) +
           ") reaches below the floor at z = " + num(floor_z));
    centres[k] = p;
  }

  // The length unit: the given diameter, or the mobile spheres' mean; per-sphere lists only when
  // the sizes differ.
  const double sigma = options.diameter ? *options.diameter : mobile_diameter_sum / static_cast<double>(n_mobile);
  bool polydisperse = false;
  for (double r : radius) polydisperse |= std::abs(2 * r - sigma) > 1e-12 * sigma;

  if ((box.periodic_x && lx < 2 * max_radius) || (box.periodic_y && ly < 2 * max_radius))
    fail("a periodic box side is shorter than the largest sphere diameter");

  const double touch = 1 + options.contact_tolerance, overlap = 1 - options.overlap_tolerance;
  std::vector<std::pair<std::int32_t, std::int32_t>> contacts;
  const auto checkPair = [&](std::int32_t i, std::int32_t j, double d) {
    const double reach = radius[static_cast<std::size_t>(i)] + radius[static_cast<std::size_t>(j)];
    report.max_overlap = std::max(report.max_overlap, (reach - d) / reach);
    if (d < reach * overlap)
      fail("atoms " + std::to_string(atoms[static_cast<std::size_t>(i)]->id) + " and " +
           std::to_string(atoms[static_cast<std::size_t>(j)]->id) + " overlap by " + num(100 * (reach - d) / reach) +
           " % of their contact distance (more than the overlap tolerance)");
    return d <= reach * touch;
  };
  // The geometric search also checks every close pair for overlaps, so it runs with a contact
  // list too.
  {
    CellList cells(box, 2 * max_radius * touch);
    for (std::int32_t i = 0; i < n_total; ++i) cells.insert(i, centres[static_cast<std::size_t>(i)]);
    for (std::int32_t i = 0; i < n_total; ++i) {
      const Vec3& p = centres[static_cast<std::size_t>(i)];
      cells.forEachNear(p, 2 * max_radius * touch, [&](int j) {
        if (j <= i) return;
        const double d = box.minimumImage(centres[static_cast<std::size_t>(j)] - p).norm();
        if (checkPair(i, j, d) && !contact_frame) contacts.emplace_back(i, j);
      });
    }
  }
  if (contact_frame) {
    for (const auto& [a, b] : contact_frame->pairs) {
      const auto ia = message_id.find(a), ib = message_id.find(b);
      if (ia == message_id.end() || ib == message_id.end())
        fail("contact (" + std::to_string(a) + ", " + std::to_string(b) + ") of " + contact_frame->source +
             " names an atom the frame does not have");
      if (ia->second == ib->second)
        fail("contact (" + std::to_string(a) + ", " + std::to_string(a) + ") is a self-pair");
      const std::int32_t i = std::min(ia->second, ib->second), j = std::max(ia->second, ib->second);
      const double d =
          box.minimumImage(centres[static_cast<std::size_t>(j)] - centres[static_cast<std::size_t>(i)]).norm();
      if (!checkPair(i, j, d)) ++report.listed_not_touching;
      contacts.emplace_back(i, j);
    }
    std::sort(contacts.begin(), contacts.end());
    contacts.erase(std::unique(contacts.begin(), contacts.end()), contacts.end());
  }
  for (std::int32_t i = 0; i < n_total; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (centres[k].z() - radius[k] <= options.contact_tolerance * radius[k]) {
      contacts.emplace_back(i, kFloorId);
      ++report.floor_contacts;
    }
  }
  std::sort(contacts.begin(), contacts.end());
  report.contacts = contacts.size();
  std::size_t mobile_ends = 0;
  for (const auto& [a, b] : contacts)
    if (b != kFloorId) mobile_ends += (a < n_mobile) + (b < n_mobile);
  report.mobile_sphere_contacts = static_cast<double>(mobile_ends) / static_cast<double>(n_mobile);

  const InferredSupports inferred = inferSupports(centres, n_mobile, box, contacts, options.friction);
  report.supports = inferred.counts;
  report.n_mobile = mobile.size();
  report.n_base = base.size();

  v1::Configuration c;
  c.set_schema_version(kSchemaVersion);
  std::string file = frame.source.substr(frame.source.find_last_of('/') + 1);
  c.set_run_id(options.run_id.empty() ? "import-" + file : options.run_id);
  c.set_sequence(frame.index);
  c.set_cycle(static_cast<std::uint64_t>(std::max<std::int64_t>(frame.timestep, 0)));
  c.mutable_box()->set_lx(lx);
  c.mutable_box()->set_ly(ly);
  c.mutable_box()->set_periodic_x(box.periodic_x);
  c.mutable_box()->set_periodic_y(box.periodic_y);
  c.set_diameter(sigma);
  for (std::int32_t i = 0; i < n_total; ++i) {
    auto* xyz = i < n_mobile ? c.mutable_positions() : c.mutable_base_positions();
    for (int d = 0; d < 3; ++d) xyz->Add(centres[static_cast<std::size_t>(i)][d]);
    if (polydisperse)
      (i < n_mobile ? c.mutable_diameters() : c.mutable_base_diameters())->Add(2 * radius[static_cast<std::size_t>(i)]);
  }
  for (const auto& s : inferred.supports)
    for (std::int32_t id : s) c.add_supports(id);
  for (const auto& [a, b] : contacts) {
    c.add_contacts(a);
    c.add_contacts(b);
  }
  auto* g = c.mutable_generation();
  g->set_kind(v1::GENERATION_KIND_IMPORTED);
  g->set_generator_version(std::string("arches-import ") + ARCHES_VERSION);
  auto& params = *g->mutable_parameters();
  params["source"] = frame.source;
  params["format"] = options.format;
  params["floor"] = num(floor_z);
  std::string types;
  for (const auto& t : options.base_types) types += (types.empty() ? "" : ",") + t;
  params["base_types"] = types;
  params["base_below"] = options.base_below ? num(*options.base_below) : "";
  params["contacts_from"] = contact_frame ? contact_frame->source : "geometry";
  params["contact_tolerance"] = num(options.contact_tolerance);
  params["overlap_tolerance"] = num(options.overlap_tolerance);
  params["friction_policy"] = policyName(options.friction);
  params["support_rule"] = "lowest-first frictionless balance";
  schema::validate(c);
  return c;
}

}  // namespace arches::importer
