// The compiled half of the Python package `arches` (arches._arches): numpy arrays in, Configuration
// and Analysis messages through the C++ libraries, numpy arrays and plain Python objects out.
//
// The binding only converts. Validation, contacts, the support inference and every descriptor are
// the libraries' (arches_schema, arches_importer, arches_analyzer); the checks here are the ones
// that must come before a conversion can even be made (array shapes, finite numbers). Per-element
// work is C++ loops over numpy buffers, never Python objects, and the GIL is released while a
// library computes, so other Python threads run meanwhile.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "arches/analyzer/Analyzer.h"
#include "arches/core/Ids.h"
#include "arches/importer/ExtendedXyz.h"
#include "arches/importer/ImportedConfiguration.h"
#include "arches/importer/LammpsDump.h"
#include "arches/schema/ConfigurationIO.h"
#include "arches/schema/ConfigurationValidator.h"
#include "arches/schema/SchemaVersion.h"

namespace py = pybind11;

namespace arches::pymodule {

namespace {

using F64 = py::array_t<double, py::array::c_style | py::array::forcecast>;
using I32 = py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>;
using I64 = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

[[noreturn]] void valueError(const std::string& what) { throw py::value_error(what); }

// `obj` as a C-contiguous array of `cols` columns (cols = 0: one dimension); an empty input of any
// shape is an empty array. Names the argument and the shape it got on a mismatch.
template <class Array>
Array table(const py::handle& obj, py::ssize_t cols, const std::string& name) {
  Array a = Array::ensure(obj);
  if (!a) valueError(name + " must be a numeric array");
  if (a.size() == 0) return cols ? Array(std::vector<py::ssize_t>{0, cols}) : Array(py::ssize_t{0});
  const bool ok = cols ? (a.ndim() == 2 && a.shape(1) == cols) : a.ndim() == 1;
  if (!ok) {
    std::string shape = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) shape += (d ? ", " : "") + std::to_string(a.shape(d));
    shape += a.ndim() == 1 ? ",)" : ")";
    valueError(name + " must have shape " + (cols ? "(n, " + std::to_string(cols) + ")" : std::string("(n,)")) +
               ", got " + shape);
  }
  return a;
}

py::ssize_t rowsOf(const py::array& a, py::ssize_t cols) { return cols && a.size() ? a.shape(0) : a.size(); }

void requireFinite(const F64& a, const std::string& name, py::ssize_t cols) {
  const double* p = a.data();
  for (py::ssize_t k = 0; k < a.size(); ++k)
    if (!std::isfinite(p[k])) {
      const py::ssize_t c = cols ? cols : 1;
      valueError(name + "[" + std::to_string(k / c) + "]" + (cols ? "[" + std::to_string(k % c) + "]" : "") + " = " +
                 std::to_string(p[k]) + " is not finite");
    }
}

template <class T, class Src>
py::array_t<T> array(const Src* data, std::size_t n, py::ssize_t cols = 0) {
  py::array_t<T> a =
      cols ? py::array_t<T>({static_cast<py::ssize_t>(n) / cols, cols}) : py::array_t<T>(static_cast<py::ssize_t>(n));
  T* out = a.mutable_data();
  for (std::size_t k = 0; k < n; ++k) out[k] = static_cast<T>(data[k]);
  return a;
}

template <class T, class Field>
py::array_t<T> fromField(const Field& field, py::ssize_t cols = 0) {
  return array<T>(field.data(), static_cast<std::size_t>(field.size()), cols);
}

importer::FrictionPolicy frictionPolicy(const std::string& name) {
  if (name == "exclude") return importer::FrictionPolicy::Exclude;
  if (name == "nearest") return importer::FrictionPolicy::Nearest;
  valueError("friction must be 'exclude' or 'nearest', got '" + name + "'");
}

v1::AnalysisRequest makeRequest(const std::vector<std::string>& only, const std::string& axis,
                                std::uint32_t axis_exact_max_base, std::uint32_t axis_samples, double slab_margin) {
  v1::AnalysisRequest r = analyzer::defaultRequest();
  if (!only.empty()) {
    r.set_sphere_states(false);
    r.set_bridges(false);
    r.set_bridge_geometry(false);
    r.set_tetrahedra(false);
    r.set_packing_fraction(false);
    for (const std::string& name : only) {
      if (name == "sphere_states")
        r.set_sphere_states(true);
      else if (name == "bridges")
        r.set_bridges(true);
      else if (name == "bridge_geometry")
        r.set_bridge_geometry(true);
      else if (name == "tetrahedra")
        r.set_tetrahedra(true);
      else if (name == "packing_fraction")
        r.set_packing_fraction(true);
      else
        valueError("request: unknown descriptor '" + name +
                   "' (sphere_states, bridges, bridge_geometry, tetrahedra, packing_fraction)");
    }
  }
  if (axis == "exact")
    r.set_axis_method(v1::AXIS_METHOD_EXACT);
  else if (axis == "sampled")
    r.set_axis_method(v1::AXIS_METHOD_SAMPLED);
  else
    valueError("axis must be 'exact' or 'sampled', got '" + axis + "'");
  if (slab_margin < 0 || !std::isfinite(slab_margin)) valueError("slab_margin must be finite and non-negative");
  r.set_axis_exact_max_base(axis_exact_max_base);
  r.set_axis_samples(axis_samples);
  r.set_slab_margin(slab_margin);
  return r;
}

// ---- messages → Python ----------------------------------------------------------------------

py::object optionalArray(const google::protobuf::RepeatedField<double>& field) {
  if (field.empty()) return py::none();
  return fromField<double>(field);
}

py::dict configurationDict(const v1::Configuration& c) {
  py::dict d;
  d["run_id"] = c.run_id();
  d["sequence"] = c.sequence();
  d["cycle"] = c.cycle();
  d["box"] = py::make_tuple(c.box().lx(), c.box().ly());
  d["periodic"] = py::make_tuple(c.box().periodic_x(), c.box().periodic_y());
  d["diameter"] = c.diameter();
  d["positions"] = fromField<double>(c.positions(), 3);
  d["base_positions"] = fromField<double>(c.base_positions(), 3);
  d["diameters"] = optionalArray(c.diameters());
  d["base_diameters"] = optionalArray(c.base_diameters());
  d["supports"] = fromField<std::int32_t>(c.supports(), 3);
  d["contacts"] = fromField<std::int32_t>(c.contacts(), 2);
  py::dict g;
  g["kind"] = v1::GenerationKind_Name(c.generation().kind());
  g["seed"] = c.generation().seed();
  g["amplitude"] = c.generation().amplitude();
  g["generator_version"] = c.generation().generator_version();
  py::dict params;
  for (const auto& [k, v] : c.generation().parameters()) params[py::str(k)] = v;
  g["parameters"] = params;
  d["generation"] = g;
  return d;
}

// One numpy column per descriptor, written in a single pass over the bridges straight into the
// arrays' buffers (a sequential deposit has one bridge per sphere, so this loop is as long as N).
py::dict bridgeColumns(const v1::Analysis& a) {
  const auto nb = static_cast<py::ssize_t>(a.bridges_size());
  py::ssize_t n_members = 0, n_base_ids = 0;
  for (const v1::Bridge& b : a.bridges()) n_members += b.members_size(), n_base_ids += b.base_size();
  const auto column = [&](auto tag, py::ssize_t rows, py::ssize_t cols = 0) {
    using T = decltype(tag);
    return cols ? py::array_t<T>({rows, cols}) : py::array_t<T>(rows);
  };
  auto label = column(std::int64_t{}, nb), size = column(std::int64_t{}, nb), n_base = column(std::int64_t{}, nb),
       mutual = column(std::int64_t{}, nb), method = column(std::int64_t{}, nb);
  auto string_like = column(bool{}, nb), wraps = column(bool{}, nb), axis_defined = column(bool{}, nb),
       unstabilised = column(bool{}, nb);
  auto com = column(double{}, nb, 3), axis = column(double{}, nb, 3), theta = column(double{}, nb),
       inertia = column(double{}, nb), sharpness = column(double{}, nb), inertia_sum = column(double{}, nb),
       sharpness_sum = column(double{}, nb);
  auto members = column(std::int32_t{}, n_members), base = column(std::int32_t{}, n_base_ids);
  auto member_offsets = column(std::int64_t{}, nb + 1), base_offsets = column(std::int64_t{}, nb + 1);
  std::int64_t *lab = label.mutable_data(), *siz = size.mutable_data(), *nba = n_base.mutable_data(),
               *mut = mutual.mutable_data(), *met = method.mutable_data(), *mo = member_offsets.mutable_data(),
               *bo = base_offsets.mutable_data();
  bool *str = string_like.mutable_data(), *wra = wraps.mutable_data(), *def = axis_defined.mutable_data(),
       *uns = unstabilised.mutable_data();
  double *cm = com.mutable_data(), *ax = axis.mutable_data(), *th = theta.mutable_data(), *in = inertia.mutable_data(),
         *sh = sharpness.mutable_data(), *ins = inertia_sum.mutable_data(), *shs = sharpness_sum.mutable_data();
  std::int32_t *mem = members.mutable_data(), *bas = base.mutable_data();
  mo[0] = bo[0] = 0;
  for (py::ssize_t l = 0; l < nb; ++l) {
    const v1::Bridge& b = a.bridges(static_cast<int>(l));
    lab[l] = b.label();
    siz[l] = b.size();
    nba[l] = b.n_base();
    mut[l] = b.mutual_pairs();
    met[l] = b.axis_method();
    str[l] = b.string_like();
    wra[l] = b.wraps();
    def[l] = b.axis_defined();
    uns[l] = b.unstabilised();
    cm[3 * l] = b.com_x(), cm[3 * l + 1] = b.com_y(), cm[3 * l + 2] = b.com_z();
    ax[3 * l] = b.axis_x(), ax[3 * l + 1] = b.axis_y(), ax[3 * l + 2] = b.axis_z();
    th[l] = b.theta();
    in[l] = b.inertia();
    sh[l] = b.sharpness();
    ins[l] = b.inertia_sum();
    shs[l] = b.sharpness_sum();
    mem = std::copy(b.members().begin(), b.members().end(), mem);
    bas = std::copy(b.base().begin(), b.base().end(), bas);
    mo[l + 1] = mo[l] + b.members_size();
    bo[l + 1] = bo[l] + b.base_size();
  }
  py::dict d;
  d["label"] = label;
  d["size"] = size;
  d["n_base"] = n_base;
  d["mutual_pairs"] = mutual;
  d["string_like"] = string_like;
  d["wraps"] = wraps;
  d["axis_defined"] = axis_defined;
  d["unstabilised"] = unstabilised;
  d["axis_method"] = method;
  d["com"] = com;
  d["axis"] = axis;
  d["theta"] = theta;
  d["inertia"] = inertia;
  d["sharpness"] = sharpness;
  d["inertia_sum"] = inertia_sum;
  d["sharpness_sum"] = sharpness_sum;
  d["members"] = members;
  d["member_offsets"] = member_offsets;
  d["base"] = base;
  d["base_offsets"] = base_offsets;
  return d;
}

py::dict analysisDict(const v1::Analysis& a) {
  const v1::AnalysisRequest& r = a.request();
  const bool bridges = r.bridges() || r.bridge_geometry();
  py::dict d;
  d["run_id"] = a.run_id();
  d["sequence"] = a.sequence();
  d["cycle"] = a.cycle();
  d["n_mobile"] = a.n_mobile();
  d["n_stabilised"] = a.n_stabilised();
  d["n_unstabilised"] = a.n_unstabilised();
  d["alpha"] = r.sphere_states() ? py::object(fromField<std::int32_t>(a.sphere_alpha())) : py::none();
  d["bridge"] = bridges ? py::object(fromField<std::int32_t>(a.sphere_bridge())) : py::none();
  d["tetrahedron_volume"] = r.tetrahedra() ? py::object(fromField<double>(a.tetrahedron_volume())) : py::none();
  d["p_alpha"] = r.sphere_states() ? py::object(fromField<double>(a.p_alpha())) : py::none();
  d["z_mean_eq1"] = a.z_mean_eq1();
  d["z_mean_contacts"] = a.z_mean_contacts();
  d["phi_bulk"] = a.phi_bulk();
  d["phi_defined"] = a.phi_defined();
  d["slab_z_min"] = a.slab_z_min();
  d["slab_z_max"] = a.slab_z_max();
  d["base_top_z"] = a.base_top_z();
  d["free_surface_z"] = a.free_surface_z();
  d["n_bridges"] = a.n_bridges();
  d["size_counts"] = fromField<std::int64_t>(a.size_counts());
  d["bridges"] = bridges ? py::object(bridgeColumns(a)) : py::none();
  d["analyzer_version"] = a.analyzer_version();
  d["compute_seconds"] = a.compute_seconds();
  return d;
}

py::dict reportDict(const importer::ImportReport& r) {
  py::dict d;
  d["n_mobile"] = r.n_mobile;
  d["n_base"] = r.n_base;
  d["contacts"] = r.contacts;
  d["floor_contacts"] = r.floor_contacts;
  d["listed_not_touching"] = r.listed_not_touching;
  d["max_overlap"] = r.max_overlap;
  d["on_floor"] = r.supports.floor;
  d["balanced"] = r.supports.balanced;
  d["friction_held"] = r.supports.friction_held;
  d["friction_held_on_two_or_fewer"] = r.supports.friction_held_with_two_or_fewer;
  d["rattlers"] = r.supports.rattlers;
  return d;
}

// ---- Python → frames ------------------------------------------------------------------------

py::dict frameDict(const importer::ParticleFrame& f) {
  const std::size_t n = f.atoms.size();
  py::array_t<std::int64_t> ids(static_cast<py::ssize_t>(n));
  py::array_t<double> positions({static_cast<py::ssize_t>(n), py::ssize_t{3}});
  py::array_t<double> radii(static_cast<py::ssize_t>(n));
  py::list types(n);
  auto* id = ids.mutable_data();
  auto* p = positions.mutable_data();
  auto* rad = radii.mutable_data();
  for (std::size_t k = 0; k < n; ++k) {
    const importer::Atom& a = f.atoms[k];
    id[k] = a.id;
    for (int c = 0; c < 3; ++c) p[3 * k + static_cast<std::size_t>(c)] = a.position[c];
    rad[k] = a.radius;
    types[k] = py::str(a.type);
  }
  py::dict d;
  d["source"] = f.source;
  d["index"] = f.index;
  d["timestep"] = f.timestep;
  d["ids"] = ids;
  d["types"] = types;
  d["positions"] = positions;
  d["radii"] = radii;
  d["box_lo"] = array<double>(f.box.lo, 3);
  d["box_hi"] = array<double>(f.box.hi, 3);
  d["periodic"] = py::make_tuple(f.box.periodic[0], f.box.periodic[1], f.box.periodic[2]);
  return d;
}

template <class T>
T item(const py::dict& d, const char* key, T fallback) {
  return d.contains(key) ? d[key].cast<T>() : fallback;
}

importer::ParticleFrame frameFromDict(const py::dict& d) {
  for (const char* key : {"ids", "positions", "box_lo", "box_hi"})
    if (!d.contains(key)) valueError(std::string("frame has no '") + key + "'");
  const F64 positions = table<F64>(d["positions"], 3, "frame['positions']");
  requireFinite(positions, "frame['positions']", 3);
  const py::ssize_t n = rowsOf(positions, 3);
  const I64 ids = table<I64>(d["ids"], 0, "frame['ids']");
  if (ids.size() != n)
    valueError("frame['ids'] has " + std::to_string(ids.size()) + " entries for " + std::to_string(n) + " atoms");
  F64 radii;
  const bool have_radii = d.contains("radii") && !d["radii"].is_none();
  if (have_radii) {
    radii = table<F64>(d["radii"], 0, "frame['radii']");
    if (radii.size() != n) valueError("frame['radii'] must have one entry per atom");
  }
  const F64 lo = table<F64>(d["box_lo"], 0, "frame['box_lo']"), hi = table<F64>(d["box_hi"], 0, "frame['box_hi']");
  if (lo.size() != 3 || hi.size() != 3) valueError("frame['box_lo'] and frame['box_hi'] need three values each");
  requireFinite(lo, "frame['box_lo']", 0);
  requireFinite(hi, "frame['box_hi']", 0);

  importer::ParticleFrame f;
  f.source = item<std::string>(d, "source", "frame");
  f.index = item<std::size_t>(d, "index", 0);
  f.timestep = item<std::int64_t>(d, "timestep", 0);
  std::vector<bool> periodic{true, true, false};
  if (d.contains("periodic")) periodic = d["periodic"].cast<std::vector<bool>>();
  if (periodic.size() != 3) valueError("frame['periodic'] needs three flags (x, y, z)");
  for (int k = 0; k < 3; ++k) {
    f.box.lo[k] = lo.data()[k];
    f.box.hi[k] = hi.data()[k];
    f.box.periodic[k] = periodic[static_cast<std::size_t>(k)];
  }
  f.atoms.resize(static_cast<std::size_t>(n));
  const bool have_types = d.contains("types") && !d["types"].is_none();
  if (have_types && py::len(d["types"]) != static_cast<std::size_t>(n))
    valueError("frame['types'] must have one entry per atom");
  std::size_t k = 0;
  if (have_types)
    for (const py::handle t : d["types"]) f.atoms[k++].type = py::str(t).cast<std::string>();
  for (k = 0; k < f.atoms.size(); ++k) {
    importer::Atom& a = f.atoms[k];
    a.id = ids.data()[k];
    a.position = Vec3(positions.data()[3 * k], positions.data()[3 * k + 1], positions.data()[3 * k + 2]);
    a.radius = have_radii ? radii.data()[k] : NAN;
  }
  return f;
}

importer::ContactFrame contactsFromArray(const py::handle& obj, const std::string& name, bool drop_floor) {
  const I64 pairs = table<I64>(obj, 2, name);
  importer::ContactFrame c;
  c.source = name;
  const std::int64_t* p = pairs.data();
  for (py::ssize_t k = 0; k < rowsOf(pairs, 2); ++k) {
    const std::int64_t a = p[2 * k], b = p[2 * k + 1];
    if (drop_floor && (a == kFloorId || b == kFloorId)) continue;  // floor contacts come from the geometry
    if (drop_floor && (a < 0 || b < 0))
      valueError(name + "[" + std::to_string(k) + "] = (" + std::to_string(a) + ", " + std::to_string(b) +
                 ") names no sphere");
    c.pairs.emplace_back(a, b);
  }
  return c;
}

// ---- the entry points -----------------------------------------------------------------------

// Per thread, reused between calls as arches-analyzer reuses them between configurations: the
// analyzer's scratch buffers, the message's arrays and the analysis's sub-messages (one per
// bridge) are allocated once, not at every call.
struct Workspace {
  analyzer::Analyzer analyzer;
  v1::Configuration config;
  v1::Analysis analysis;
};

Workspace& threadWorkspace() {
  thread_local Workspace workspace;
  return workspace;
}

py::dict analyzeArrays(const py::object& positions_obj, double lx, double ly, bool periodic_x, bool periodic_y,
                       const py::object& base_obj, double diameter, const py::object& diameters_obj,
                       const py::object& base_diameters_obj, const py::object& supports_obj,
                       const py::object& contacts_obj, double contact_tolerance, double overlap_tolerance,
                       const std::string& friction, const std::vector<std::string>& only, const std::string& axis,
                       std::uint32_t axis_exact_max_base, std::uint32_t axis_samples, double slab_margin,
                       const std::string& run_id, std::uint64_t sequence, std::uint64_t cycle) {
  const v1::AnalysisRequest request = makeRequest(only, axis, axis_exact_max_base, axis_samples, slab_margin);
  const F64 positions = table<F64>(positions_obj, 3, "positions");
  const py::ssize_t n = rowsOf(positions, 3);
  if (n == 0) valueError("positions is empty: there is no mobile sphere to analyse");
  requireFinite(positions, "positions", 3);
  const F64 base = base_obj.is_none() ? F64(py::ssize_t{0}) : table<F64>(base_obj, 3, "base_positions");
  requireFinite(base, "base_positions", 3);
  const py::ssize_t nb = rowsOf(base, 3);
  if (!std::isfinite(lx) || !std::isfinite(ly) || lx <= 0 || ly <= 0)
    valueError("box = (" + std::to_string(lx) + ", " + std::to_string(ly) + ") must be finite and positive");
  if (!std::isfinite(diameter) || diameter <= 0) valueError("diameter must be finite and positive");
  std::optional<F64> diameters, base_diameters;
  if (!diameters_obj.is_none()) {
    diameters = table<F64>(diameters_obj, 0, "diameters");
    if (diameters->size() != n)
      valueError("diameters must have one entry per mobile sphere (" + std::to_string(n) + ")");
    requireFinite(*diameters, "diameters", 0);
  }
  if (!base_diameters_obj.is_none()) {
    base_diameters = table<F64>(base_diameters_obj, 0, "base_diameters");
    if (base_diameters->size() != nb) valueError("base_diameters must have one entry per base sphere");
    requireFinite(*base_diameters, "base_diameters", 0);
  }

  Workspace& w = threadWorkspace();
  v1::Configuration& config = w.config;
  v1::Analysis& analysis = w.analysis;
  config.Clear();
  py::object inference = py::none();
  if (!supports_obj.is_none()) {
    // Supports given: the message as it stands; the analyzer validates it.
    const I32 supports = table<I32>(supports_obj, 3, "supports");
    if (rowsOf(supports, 3) != n)
      valueError("supports must have one row per mobile sphere (" + std::to_string(n) + ")");
    config.set_schema_version(kSchemaVersion);
    config.set_run_id(run_id);
    config.set_sequence(sequence);
    config.set_cycle(cycle);
    config.mutable_box()->set_lx(lx);
    config.mutable_box()->set_ly(ly);
    config.mutable_box()->set_periodic_x(periodic_x);
    config.mutable_box()->set_periodic_y(periodic_y);
    config.set_diameter(diameter);
    config.mutable_positions()->Add(positions.data(), positions.data() + positions.size());
    config.mutable_base_positions()->Add(base.data(), base.data() + base.size());
    config.mutable_supports()->Add(supports.data(), supports.data() + supports.size());
    if (!contacts_obj.is_none()) {
      const I32 contacts = table<I32>(contacts_obj, 2, "contacts");
      config.mutable_contacts()->Add(contacts.data(), contacts.data() + contacts.size());
    }
    if (diameters) config.mutable_diameters()->Add(diameters->data(), diameters->data() + diameters->size());
    if (base_diameters)
      config.mutable_base_diameters()->Add(base_diameters->data(), base_diameters->data() + base_diameters->size());
    py::gil_scoped_release release;
    w.analyzer.analyze(config, request, analysis);
  } else {
    // No supports: the arrays become a frame with ids 0..N+B-1 in the message's order, and the
    // importer finds the contacts (or takes the given ones) and infers the supports.
    importer::ParticleFrame frame;
    frame.source = "arrays";
    frame.index = sequence;
    frame.timestep = static_cast<std::int64_t>(cycle);
    frame.box.hi[0] = lx;
    frame.box.hi[1] = ly;
    frame.box.periodic[0] = periodic_x;
    frame.box.periodic[1] = periodic_y;
    frame.atoms.resize(static_cast<std::size_t>(n + nb));
    double top = 0, largest = diameter;
    for (py::ssize_t i = 0; i < n + nb; ++i) {
      importer::Atom& a = frame.atoms[static_cast<std::size_t>(i)];
      const bool mobile = i < n;
      const double* p = mobile ? positions.data() + 3 * i : base.data() + 3 * (i - n);
      a.id = i;
      a.type = mobile ? "mobile" : "base";
      a.position = Vec3(p[0], p[1], p[2]);
      top = std::max(top, p[2]);
      if (diameters || base_diameters) {
        const std::optional<F64>& d = mobile ? diameters : base_diameters;
        a.radius = (d ? d->data()[mobile ? i : i - n] : diameter) / 2;
        largest = std::max(largest, 2 * a.radius);
      }
    }
    frame.box.hi[2] = top + largest;
    importer::ImportOptions options;
    options.base_types = {"base"};
    options.floor = 0.0;
    if (!diameters && !base_diameters) options.diameter = diameter;
    options.contact_tolerance = contact_tolerance;
    options.overlap_tolerance = overlap_tolerance;
    options.friction = frictionPolicy(friction);
    options.run_id = run_id;
    options.format = "arrays";
    std::optional<importer::ContactFrame> contacts;
    if (!contacts_obj.is_none()) contacts = contactsFromArray(contacts_obj, "contacts", true);
    importer::ImportReport report;
    {
      py::gil_scoped_release release;
      config = importer::importFrame(frame, contacts ? &*contacts : nullptr, options, report);
      w.analyzer.analyze(config, request, analysis);
    }
    inference = reportDict(report);
  }
  py::dict d = analysisDict(analysis);
  d["n_base"] = config.base_positions_size() / 3;
  d["supports"] = fromField<std::int32_t>(config.supports(), 3);
  d["contacts"] = fromField<std::int32_t>(config.contacts(), 2);
  d["inference"] = inference;
  return d;
}

py::dict importArrays(const py::dict& frame_dict, const std::vector<std::string>& base_types,
                      std::optional<double> base_below, std::optional<double> floor, std::optional<double> diameter,
                      double contact_tolerance, double overlap_tolerance, const std::string& friction,
                      const py::object& contacts_obj, const std::string& run_id, const std::string& format) {
  importer::ParticleFrame frame = frameFromDict(frame_dict);
  importer::ImportOptions options;
  options.base_types = std::set<std::string>(base_types.begin(), base_types.end());
  options.base_below = base_below;
  options.floor = floor;
  options.diameter = diameter;
  options.contact_tolerance = contact_tolerance;
  options.overlap_tolerance = overlap_tolerance;
  options.friction = frictionPolicy(friction);
  options.run_id = run_id;
  options.format = format;
  std::optional<importer::ContactFrame> contacts;
  if (!contacts_obj.is_none()) contacts = contactsFromArray(contacts_obj, "contacts", false);
  importer::ImportReport report;
  v1::Configuration config;
  {
    py::gil_scoped_release release;
    config = importer::importFrame(frame, contacts ? &*contacts : nullptr, options, report);
  }
  py::dict d = configurationDict(config);
  d["ids"] = array<std::int64_t>(report.source_ids.data(), report.source_ids.size());
  d["timestep"] = frame.timestep;
  d["report"] = reportDict(report);
  return d;
}

std::ifstream openOrRaise(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    errno = errno ? errno : ENOENT;
    PyErr_SetFromErrnoWithFilename(PyExc_OSError, path.c_str());
    throw py::error_already_set();
  }
  return in;
}

// An open file and a reader over it, iterated from Python one frame at a time.
template <class Reader, class Frame>
class Frames {
 public:
  template <class... Args>
  Frames(const std::string& path, Args&&... args)
      : in_(std::make_unique<std::ifstream>(openOrRaise(path))),
        reader_(std::make_unique<Reader>(*in_, path, std::forward<Args>(args)...)) {}
  std::optional<Frame> next() {
    py::gil_scoped_release release;
    return reader_->next();
  }

 private:
  std::unique_ptr<std::ifstream> in_;
  std::unique_ptr<Reader> reader_;
};

using DumpFrames = Frames<importer::LammpsDumpReader, importer::ParticleFrame>;
using XyzFrames = Frames<importer::ExtendedXyzReader, importer::ParticleFrame>;
using ContactFrames = Frames<importer::LammpsLocalDumpReader, importer::ContactFrame>;

py::dict contactFrameDict(const importer::ContactFrame& c) {
  std::vector<std::int64_t> flat;
  flat.reserve(2 * c.pairs.size());
  for (const auto& [a, b] : c.pairs) flat.push_back(a), flat.push_back(b);
  py::dict d;
  d["source"] = c.source;
  d["timestep"] = c.timestep;
  d["pairs"] = array<std::int64_t>(flat.data(), flat.size(), 2);
  return d;
}

v1::Configuration parse(const py::bytes& raw) {
  const std::string_view bytes = raw;
  v1::Configuration config;
  schema::parseBinary(bytes.data(), bytes.size(), config, "configuration bytes");
  schema::validate(config);
  return config;
}

// A reader class as a Python iterator: each __next__ is one frame converted by `convert`.
template <class Frames, class Convert>
void addIteration(py::class_<Frames>& cls, Convert convert) {
  cls.def("__iter__", [](Frames& f) -> Frames& { return f; });
  cls.def("__next__", [convert](Frames& f) {
    auto frame = f.next();
    if (!frame) throw py::stop_iteration();
    return convert(*frame);
  });
}

}  // namespace

}  // namespace arches::pymodule

PYBIND11_MODULE(_arches, m) {
  using namespace arches;
  using namespace arches::pymodule;
  m.doc() = "The compiled half of the arches package: the C++ analyzer and importer over numpy arrays";
  // Bad input of every library is a ValueError naming what is wrong (InvalidConfiguration derives
  // from std::invalid_argument, which pybind11 already maps to ValueError).
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const importer::ImportError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const schema::DecodeError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  m.def("analyze", &analyzeArrays, py::arg("positions"), py::arg("lx"), py::arg("ly"), py::arg("periodic_x"),
        py::arg("periodic_y"), py::arg("base_positions"), py::arg("diameter"), py::arg("diameters"),
        py::arg("base_diameters"), py::arg("supports"), py::arg("contacts"), py::arg("contact_tolerance"),
        py::arg("overlap_tolerance"), py::arg("friction"), py::arg("only"), py::arg("axis"),
        py::arg("axis_exact_max_base"), py::arg("axis_samples"), py::arg("slab_margin"), py::arg("run_id"),
        py::arg("sequence"), py::arg("cycle"), "Analyse arrays; see arches.analyze");
  m.def("import_frame", &importArrays, py::arg("frame"), py::arg("base_types"), py::arg("base_below"), py::arg("floor"),
        py::arg("diameter"), py::arg("contact_tolerance"), py::arg("overlap_tolerance"), py::arg("friction"),
        py::arg("contacts"), py::arg("run_id"), py::arg("format"),
        "A frame made into a configuration; see arches.import_frame");
  m.def(
      "configuration_from_bytes", [](const py::bytes& raw) { return configurationDict(parse(raw)); }, py::arg("raw"),
      "A serialised arches.v1.Configuration (e.g. configurations.raw of the store) as arrays");
  m.def(
      "read_configurations",
      [](const std::string& path) {
        std::vector<v1::Configuration> configs;
        {
          py::gil_scoped_release release;
          configs = schema::readConfigurations(path);
        }
        py::list out;
        for (const auto& c : configs) out.append(configurationDict(c));
        return out;
      },
      py::arg("path"), "Every configuration of a length-delimited .pb or JSON file, as arrays");

  py::class_<DumpFrames> dump_frames(m, "LammpsDumpFrames");
  dump_frames.def(py::init<const std::string&, std::string>(), py::arg("path"), py::arg("radius_column") = "");
  addIteration(dump_frames, [](const importer::ParticleFrame& f) { return frameDict(f); });
  py::class_<XyzFrames> xyz_frames(m, "XyzFrames");
  xyz_frames.def(py::init<const std::string&>(), py::arg("path"));
  addIteration(xyz_frames, [](const importer::ParticleFrame& f) { return frameDict(f); });
  py::class_<ContactFrames> contact_frames(m, "LammpsContactFrames");
  contact_frames.def(py::init<const std::string&, std::string, std::string>(), py::arg("path"), py::arg("first") = "",
                     py::arg("second") = "");
  addIteration(contact_frames, [](const importer::ContactFrame& f) { return contactFrameDict(f); });
  m.attr("schema_version") = kSchemaVersion;
  m.attr("version") = schema::versionString();
}
