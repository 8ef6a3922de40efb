// LAMMPS dump and extended XYZ: the headers OVITO reads and one line per sphere with its bridge;
// the unwrapped-bridge JSON and its refusals.
#include <gtest/gtest.h>

#include <sstream>

#include "StoreFixtures.h"
#include "arches/store/Exporter.h"
#include "arches/store/SqliteWriter.h"

namespace arches::store {
namespace {

ExportData stored(testing::TempDatabase& tmp) {
  Database db(tmp.path);
  SqliteWriter writer(db);
  const auto c = testing::smallConfiguration("r", 2);
  writer.store(writer.ensureStream("s", v1::STREAM_KIND_RUN, {}).analysis_id, testing::smallResult("s", 0, c), c);
  return loadForExport(db, "r", 2);
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(Exporter, LammpsDump) {
  testing::TempDatabase tmp;
  std::ostringstream out;
  writeLammpsDump(out, stored(tmp));
  const auto l = lines(out.str());
  ASSERT_EQ(l.size(), 9u + 4u);
  EXPECT_EQ(l[0], "ITEM: TIMESTEP");
  EXPECT_EQ(l[1], "20");
  EXPECT_EQ(l[3], "4");
  EXPECT_EQ(l[4], "ITEM: BOX BOUNDS pp pp ff");
  EXPECT_EQ(l[5], "0 4");
  EXPECT_EQ(l[8], "ITEM: ATOMS id type x y z radius bridge");
  EXPECT_EQ(l[9], "1 1 0.5 0.5 0.5 0.5 0");
  EXPECT_EQ(l[10], "2 1 1.5 0.5 0.5 0.5 1");
  EXPECT_EQ(l[12], "4 2 3 3 0.5 0.5 -1") << "base sphere: type 2, no bridge";
}

TEST(Exporter, ExtendedXyz) {
  testing::TempDatabase tmp;
  std::ostringstream out;
  writeExtendedXyz(out, stored(tmp));
  const auto l = lines(out.str());
  ASSERT_EQ(l.size(), 2u + 4u);
  EXPECT_EQ(l[0], "4");
  EXPECT_NE(l[1].find("Lattice=\"4 0 0 0 4 0 0 0 "), std::string::npos);
  EXPECT_NE(l[1].find("pbc=\"T T F\""), std::string::npos);
  EXPECT_NE(l[1].find("Properties=species:S:1:pos:R:3:radius:R:1:bridge:I:1:fixed:I:1"), std::string::npos);
  EXPECT_EQ(l[4], "M 1 0.5 1.3 0.5 0 0");
  EXPECT_EQ(l[5], "B 3 3 0.5 0.5 -1 1");
}

TEST(Exporter, MissingConfigurationOrAnalysisIsNamed) {
  testing::TempDatabase tmp;
  stored(tmp);
  Database db(tmp.path);
  EXPECT_THROW(loadForExport(db, "r", 99), StoreError);
  EXPECT_THROW(loadForExport(db, "r", 2, 42), StoreError);
}

// The fixture's spheres 0 and 1 rest on the floor and 2 on 0, 1 and the base sphere: three lone
// spheres for the analyzer (labels 0, 1, 2 by member), while the fixture's stored analysis puts
// sphere 2 in bridge 0.
TEST(Exporter, BridgeGeometryIsTheAnalyzersAndAlignsTheFloor) {
  testing::TempDatabase tmp;
  std::ostringstream out;
  writeBridgeGeometry(out, stored(tmp), {0, 1});
  const auto l = lines(out.str());
  ASSERT_EQ(l.size(), 2u);
  EXPECT_NE(l[0].find("\"label\":0,"), std::string::npos) << l[0];
  EXPECT_NE(l[0].find("\"members\":[0],\"member_positions\":[[0.5,0.5,0.5]]"), std::string::npos) << l[0];
  EXPECT_NE(l[0].find("\"base\":[-1],\"base_positions\":[null]"), std::string::npos) << l[0];
  EXPECT_NE(l[1].find("\"members\":[1]"), std::string::npos) << l[1];
}

TEST(Exporter, BridgeGeometryRefusesUnknownOrDifferentlyNumberedLabelsBeforeWriting) {
  testing::TempDatabase tmp;
  const ExportData data = stored(tmp);
  for (const std::vector<std::uint32_t>& labels : {std::vector<std::uint32_t>{0, 7}, {2}}) {
    std::ostringstream out;
    EXPECT_THROW(writeBridgeGeometry(out, data, labels), StoreError);
    EXPECT_TRUE(out.str().empty()) << out.str();
  }
}

// The fixture with spheres of four sizes (exact in binary, so the 17-digit text is short).
ExportData storedPolydisperse(testing::TempDatabase& tmp) {
  Database db(tmp.path);
  SqliteWriter writer(db);
  auto c = testing::smallConfiguration("p", 3);
  for (double d : {1.0, 0.75, 1.25}) c.add_diameters(d);
  c.add_base_diameters(1.5);
  writer.store(writer.ensureStream("s", v1::STREAM_KIND_RUN, {}).analysis_id, testing::smallResult("s", 0, c), c);
  return loadForExport(db, "p", 3);
}

TEST(Exporter, EachSphereKeepsItsOwnDiameterThroughTheStore) {
  testing::TempDatabase tmp;
  const ExportData d = storedPolydisperse(tmp);
  ASSERT_EQ(d.config.diameters_size(), 3) << "the stored bytes keep the lists";
  EXPECT_EQ(d.config.diameters(1), 0.75);
  ASSERT_EQ(d.config.base_diameters_size(), 1);
  EXPECT_EQ(d.config.base_diameters(0), 1.5);

  std::ostringstream dump;
  writeLammpsDump(dump, d);
  const auto l = lines(dump.str());
  ASSERT_EQ(l.size(), 9u + 4u);
  EXPECT_EQ(l[7].rfind("-0.25 ", 0), 0u) << "z reaches the bottom of the largest sphere: " << l[7];
  EXPECT_EQ(l[9], "1 1 0.5 0.5 0.5 0.5 0");
  EXPECT_EQ(l[10], "2 1 1.5 0.5 0.5 0.375 1");
  EXPECT_EQ(l[12], "4 2 3 3 0.5 0.75 -1");

  std::ostringstream xyz;
  writeExtendedXyz(xyz, d);
  const auto x = lines(xyz.str());
  ASSERT_EQ(x.size(), 2u + 4u);
  EXPECT_EQ(x[3], "M 1.5 0.5 0.5 0.375 1 0");
  EXPECT_EQ(x[5], "B 3 3 0.5 0.75 -1 1");

  // The analyzer's bridges 0 (sphere 0 on the floor) and 2 (sphere 2 on 0, 1 and the base sphere).
  std::ostringstream bridges;
  writeBridgeGeometry(bridges, d, {0});
  EXPECT_NE(bridges.str().find("\"member_diameters\":[1],\"base_diameters\":[null]"), std::string::npos)
      << bridges.str();
}

TEST(Exporter, BridgeGeometryGivesTheDiametersOfMembersAndBase) {
  testing::TempDatabase tmp;
  ExportData d = storedPolydisperse(tmp);
  d.analysis_id = 0;  // label by the analyzer alone (the fixture's stored labels are another numbering)
  std::ostringstream out;
  writeBridgeGeometry(out, d, {2});
  EXPECT_NE(out.str().find("\"members\":[2]"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("\"member_diameters\":[1.25],\"base_diameters\":[1,0.75,1.5]"), std::string::npos)
      << out.str();
  // One size: every diameter is `diameter`.
  testing::TempDatabase other;
  std::ostringstream plain;
  writeBridgeGeometry(plain, stored(other), {0});
  EXPECT_NE(plain.str().find("\"member_diameters\":[1],\"base_diameters\":[null]"), std::string::npos) << plain.str();
}

}  // namespace
}  // namespace arches::store
