// An arches packing written as the store's LAMMPS export and imported without its supports gives
// the supports back: exactly for a sequential deposit; for a shaken one the bridges agree in number.
#include <sstream>

#include <gtest/gtest.h>

#include "arches/analyzer/Analyzer.h"
#include "arches/generator/SequentialDeposit.h"
#include "arches/generator/Shaking.h"
#include "arches/importer/ImportedConfiguration.h"
#include "arches/importer/LammpsDump.h"
#include "arches/store/Exporter.h"

using namespace arches;

namespace {

v1::Configuration roundTrip(const v1::Configuration& original, importer::ImportReport& report) {
  store::ExportData data;
  data.config = original;
  data.bridge.assign(static_cast<std::size_t>(original.positions_size() / 3 + original.base_positions_size() / 3), -1);
  std::stringstream dump;
  store::writeLammpsDump(dump, data);
  importer::LammpsDumpReader reader(dump, "export.dump");
  const auto frame = reader.next();
  EXPECT_TRUE(frame);
  importer::ImportOptions options;
  options.base_types = {"2"};  // the export's type of base spheres
  options.format = "lammps-dump";
  return importer::importFrame(*frame, nullptr, options, report);
}

}  // namespace

TEST(ImportRoundTrip, SequentialDepositGivesItsSupportsBackExactly) {
  for (std::uint64_t seed : {1u, 2u}) {
    generator::SequentialParameters params;
    params.n = 600;
    params.box = PeriodicBox{5, 5};
    params.seed = seed;
    const v1::Configuration original = generator::toConfiguration(params, generator::runSequentialDeposit(params));
    importer::ImportReport report;
    const v1::Configuration imported = roundTrip(original, report);
    ASSERT_EQ(imported.positions_size(), original.positions_size());
    ASSERT_EQ(imported.base_positions_size(), original.base_positions_size());
    EXPECT_EQ(report.supports.balanced + report.supports.floor, params.n);
    for (int i = 0; i < original.positions_size(); ++i) ASSERT_EQ(imported.positions(i), original.positions(i));
    for (int i = 0; i < original.positions_size() / 3; ++i) {
      std::array<int, 3> a{original.supports(3 * i), original.supports(3 * i + 1), original.supports(3 * i + 2)};
      std::array<int, 3> b{imported.supports(3 * i), imported.supports(3 * i + 1), imported.supports(3 * i + 2)};
      std::sort(a.begin(), a.end());
      std::sort(b.begin(), b.end());
      EXPECT_EQ(a, b) << "seed " << seed << " sphere " << i;
    }
    EXPECT_EQ(imported.generation().kind(), v1::GENERATION_KIND_IMPORTED);
    EXPECT_EQ(imported.generation().parameters().at("format"), "lammps-dump");
  }
}

TEST(ImportRoundTrip, ShakenPackingKeepsItsBridges) {
  generator::ShakingParameters params;
  generator::applyPreset("phi0.580", params);
  params.initial.n = 600;
  params.initial.box = PeriodicBox{5, 5};
  params.cycles = 3;
  generator::ShakingRun run(params);
  for (int k = 0; k < 3; ++k) run.runCycle();
  const v1::Configuration original = run.configuration();
  importer::ImportReport report;
  const v1::Configuration imported = roundTrip(original, report);
  const auto request = analyzer::defaultRequest();
  const auto a = analyzer::analyze(original, request), b = analyzer::analyze(imported, request);
  ASSERT_GT(a.n_bridges(), 20u);
  // Mutual supports the geometry forces are found again: the bridge count within 10 %.
  EXPECT_NEAR(static_cast<double>(b.n_bridges()), static_cast<double>(a.n_bridges()), 0.1 * a.n_bridges());
  EXPECT_NEAR(b.z_mean_eq1(), a.z_mean_eq1(), 0.05);
}
