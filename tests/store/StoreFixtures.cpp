// Fixtures shared by the store tests.
#include "StoreFixtures.h"

#include <unistd.h>
#include <atomic>
#include <cmath>

namespace arches::store::testing {

v1::Configuration smallConfiguration(const std::string& run, std::uint64_t sequence) {
  v1::Configuration c;
  c.set_schema_version(1);
  c.set_run_id(run);
  c.set_sequence(sequence);
  c.set_cycle(10 * sequence);
  c.mutable_box()->set_lx(4);
  c.mutable_box()->set_ly(4);
  c.mutable_box()->set_periodic_x(true);
  c.mutable_box()->set_periodic_y(true);
  c.set_diameter(1);
  for (double v : {0.5, 0.5, 0.5, 1.5, 0.5, 0.5, 1.0, 0.5, 1.3}) c.add_positions(v);
  for (double v : {3.0, 3.0, 0.5}) c.add_base_positions(v);
  for (int v : {-1, -1, -1, -1, -1, -1, 0, 1, 3}) c.add_supports(v);
  for (int v : {0, -1, 1, -1, 0, 2, 1, 2, 2, 3}) c.add_contacts(v);
  c.mutable_generation()->set_kind(v1::GENERATION_KIND_SHAKEN);
  c.mutable_generation()->set_seed(42);
  c.mutable_generation()->set_amplitude(0.1);
  (*c.mutable_generation()->mutable_parameters())["delta"] = "0.5";
  (*c.mutable_generation()->mutable_parameters())["quote\"d"] = "a\\b";
  return c;
}

v1::AnalysedResult smallResult(const std::string& stream, std::uint64_t item, const v1::Configuration& config) {
  v1::AnalysedResult r;
  r.set_stream_id(stream);
  r.set_item(item);
  r.set_kind(v1::STREAM_KIND_RUN);
  r.set_worker("test");
  r.set_configuration(config.SerializeAsString());
  v1::Analysis& a = *r.mutable_analysis();
  a.set_run_id(config.run_id());
  a.set_sequence(config.sequence());
  a.mutable_request()->set_sphere_states(true);
  a.mutable_request()->set_bridges(true);
  a.mutable_request()->set_bridge_geometry(true);
  a.mutable_request()->set_packing_fraction(true);
  a.mutable_request()->set_crystallinity(true);
  a.set_n_mobile(3);
  a.set_n_stabilised(3);
  for (double p : {0.5, 0.5, 0.0, 0.0}) a.add_p_alpha(p);
  a.set_z_mean_eq1(5.5);
  a.set_z_mean_contacts(5.0);
  a.set_phi_defined(true);
  a.set_phi_bulk(0.58 + 0.001 * static_cast<double>(config.sequence()));
  // Spheres 0 and 2 a crystal of two, joined by the one crystal bond, horizontal and along x.
  a.set_crystallinity_defined(true);
  a.set_n_crystalline(2);
  a.set_crystalline_fraction(2.0 / 3.0);
  a.set_largest_crystal(2);
  a.set_largest_crystal_z_min(0.5);
  a.set_largest_crystal_z_max(0.5);
  a.set_q6_global(0.25);
  a.set_q6_mean(0.5);
  a.set_q6_neighbours_mean(4.0 / 3.0);
  a.set_crystal_bonds(1);
  a.set_crystal_bonds_horizontal(1);
  a.set_crystal_bonds_aligned(1);
  for (int alpha : {1, 0, 1}) a.add_sphere_alpha(alpha);
  for (unsigned b : {0u, 1u, 0u}) a.add_sphere_bridge(b);
  a.set_n_bridges(2);
  auto* b0 = a.add_bridges();
  b0->set_label(0);
  b0->set_size(2);
  b0->add_members(0);
  b0->add_members(2);
  b0->add_base(-1);
  b0->set_n_base(1);
  b0->set_axis_defined(true);
  b0->set_axis_z(1);
  b0->set_theta(0.25);
  b0->set_inertia(0.1);
  b0->set_sharpness(1.5);
  b0->set_inertia_sum(0.2);                     // n M
  b0->set_sharpness_sum(1.5 / std::sqrt(2.0));  // sharpness / √n
  auto* b1 = a.add_bridges();
  b1->set_label(1);
  b1->set_size(1);
  b1->add_members(1);
  b1->add_base(-1);
  b1->set_n_base(1);
  return r;
}

TempDatabase::TempDatabase() {
  static std::atomic<int> counter{0};
  path = (std::filesystem::temp_directory_path() /
          ("arches-store-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".db"))
             .string();
  std::filesystem::remove(path);
}

TempDatabase::~TempDatabase() {
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
}

}  // namespace arches::store::testing
