// The LAMMPS and extended XYZ readers: columns in any order, every malformed input named.
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "arches/importer/ExtendedXyz.h"
#include "arches/importer/LammpsDump.h"

using namespace arches::importer;
using ::testing::HasSubstr;

namespace {

std::optional<ParticleFrame> readDump(const std::string& text, const std::string& radius_column = "") {
  std::istringstream in(text);
  LammpsDumpReader reader(in, "test.dump", radius_column);
  return reader.next();
}

std::string errorOf(const std::string& text) {
  try {
    std::istringstream in(text);
    LammpsDumpReader reader(in, "test.dump");
    while (reader.next()) {
    }
  } catch (const ImportError& e) {
    return e.what();
  }
  return "";
}

const std::string kHeader =
    "ITEM: TIMESTEP\n500\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp fm\n0 4\n-1 3\n0 10\n";

}  // namespace

TEST(LammpsDump, ReadsColumnsInAnyOrderAndSeveralFrames) {
  const std::string frame = kHeader + "ITEM: ATOMS z type radius id x y vx\n0.5 1 0.5 7 1 2 0\n1.5 2 0.25 3 2 1 0\n";
  std::istringstream in(frame + "\n" + frame);
  LammpsDumpReader reader(in, "test.dump");
  const auto a = reader.next();
  ASSERT_TRUE(a);
  EXPECT_EQ(a->timestep, 500);
  EXPECT_TRUE(a->box.periodic[0] && a->box.periodic[1] && !a->box.periodic[2]);
  EXPECT_DOUBLE_EQ(a->box.lo[1], -1);
  ASSERT_EQ(a->atoms.size(), 2u);
  EXPECT_EQ(a->atoms[0].id, 7);
  EXPECT_EQ(a->atoms[1].type, "2");
  EXPECT_DOUBLE_EQ(a->atoms[1].position.x(), 2);
  EXPECT_DOUBLE_EQ(a->atoms[1].position.z(), 1.5);
  EXPECT_DOUBLE_EQ(a->atoms[1].radius, 0.25);
  const auto b = reader.next();
  ASSERT_TRUE(b);
  EXPECT_EQ(b->index, 1u);
  EXPECT_FALSE(reader.next());
}

TEST(LammpsDump, ScaledCoordinatesAndDiameterColumn) {
  const auto f = readDump(kHeader + "ITEM: ATOMS id xs ys zs diameter\n1 0.5 0.25 0.1 1\n2 0 0 0.2 2\n");
  ASSERT_TRUE(f);
  EXPECT_DOUBLE_EQ(f->atoms[0].position.x(), 2);
  EXPECT_DOUBLE_EQ(f->atoms[0].position.y(), 0);  // −1 + 0.25 × 4
  EXPECT_DOUBLE_EQ(f->atoms[0].position.z(), 1);
  EXPECT_DOUBLE_EQ(f->atoms[1].radius, 1);
  EXPECT_TRUE(std::isnan(readDump(kHeader + "ITEM: ATOMS id x y z\n1 0 0 1\n2 1 1 1\n")->atoms[0].radius));
  EXPECT_DOUBLE_EQ(readDump(kHeader + "ITEM: ATOMS id x y z c_r\n1 0 0 1 0.3\n2 1 1 1 0.4\n", "c_r")->atoms[1].radius,
                   0.4);
}

TEST(LammpsDump, MalformedInputIsNamedWithItsLine) {
  EXPECT_THAT(errorOf(kHeader + "ITEM: ATOMS id type x y z\n1 1 0 0 1\n"), HasSubstr("1 of 2 atoms (truncated"));
  EXPECT_THAT(errorOf(kHeader + "ITEM: ATOMS id type x y\n1 1 0 0\n2 1 0 0\n"), HasSubstr("no position columns"));
  EXPECT_THAT(errorOf(kHeader + "ITEM: ATOMS type x y z\n1 0 0 1\n1 0 0 1\n"), HasSubstr("no id column"));
  EXPECT_THAT(errorOf(kHeader + "ITEM: ATOMS id x y z\n1 0 nan 1\n2 0 0 1\n"),
              HasSubstr("test.dump:10: atom 1: y = 'nan'"));
  EXPECT_THAT(errorOf(kHeader + "ITEM: ATOMS id x y z\n1 0 0 1\n1 0 0 2\n"), HasSubstr("appears twice"));
  EXPECT_THAT(errorOf(kHeader + "ITEM: ATOMS id x y z\n1 0 0 1\n2 0 0\n"), HasSubstr("3 values for 4 columns"));
  EXPECT_THAT(errorOf(kHeader + "ITEM: ATOMS id x y z radius\n1 0 0 1 -1\n2 0 0 1 1\n"), HasSubstr("positive"));
  EXPECT_THAT(errorOf("ITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS xy xz yz pp pp ff\n"),
              HasSubstr("triclinic"));
  EXPECT_THAT(errorOf("ITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp ff\n0 1\n0 1\n"),
              HasSubstr("ends inside a frame"));
  EXPECT_THAT(errorOf("hello\n"), HasSubstr("expected an ITEM: line"));
  EXPECT_THAT(errorOf("ITEM: TIMESTEP\n1\nITEM: ATOMS id x y z\n"), HasSubstr("before the frame's"));
}

TEST(LammpsDump, CountsThePrecisionOfThePositions) {
  EXPECT_EQ(readDump(kHeader + "ITEM: ATOMS id x y z\n1 0.5 1.25 12.3457\n2 1 1 1e-05\n")->position_digits, 6);
  EXPECT_EQ(readDump(kHeader + "ITEM: ATOMS id x y z\n1 0.5 1.25 12.345678901234567\n2 1 1 1\n")->position_digits, 17);
}

TEST(LammpsDump, BoundaryFlagsSurviveLongBoundsLines) {
  // LAMMPS writes the bounds as %.16e; the flags must not be read from the overwritten header line.
  const auto f = readDump(
      "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp fm\n"
      "0.0000000000000000e+00 6.0000000000000000e+00\n0.0000000000000000e+00 6.0000000000000000e+00\n"
      "0.0000000000000000e+00 1.1009999999999999e+02\nITEM: ATOMS id x y z\n1 1 1 1\n");
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->box.periodic[0]);
  EXPECT_TRUE(f->box.periodic[1]);
  EXPECT_FALSE(f->box.periodic[2]);
  const auto g = readDump(
      "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff pp ff\n"
      "0.0000000000000000e+00 6.0000000000000000e+00\n0.0000000000000000e+00 6.0000000000000000e+00\n"
      "0.0000000000000000e+00 1.1009999999999999e+02\nITEM: ATOMS id x y z\n1 1 1 1\n");
  EXPECT_FALSE(g->box.periodic[0]);
  EXPECT_TRUE(g->box.periodic[1]);
}

TEST(LammpsLocalDump, ReadsPairsByNamedColumns) {
  std::istringstream in(
      "ITEM: TIMESTEP\n500\nITEM: NUMBER OF ENTRIES\n2\nITEM: BOX BOUNDS pp pp ff\n0 1\n0 1\n0 1\n"
      "ITEM: ENTRIES c_f c_p[1] c_p[2]\n0.5 3 7\n0.1 4.0 2.0\n");
  LammpsLocalDumpReader reader(in, "pairs.dump", "c_p[1]", "c_p[2]");
  const auto f = reader.next();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->timestep, 500);
  ASSERT_EQ(f->pairs.size(), 2u);
  EXPECT_EQ(f->pairs[0], std::make_pair(std::int64_t{3}, std::int64_t{7}));
  EXPECT_EQ(f->pairs[1], std::make_pair(std::int64_t{4}, std::int64_t{2}));
  EXPECT_FALSE(reader.next());
}

TEST(ExtendedXyz, ReadsLatticeOriginPbcAndProperties) {
  std::istringstream in(
      "2\nLattice=\"4 0 0 0 5 0 0 0 9\" Origin=\"-2 0 0\" Properties=species:S:1:pos:R:3:radius:R:1:bridge:I:1 "
      "pbc=\"T T F\" run=\"x y\"\nB 1 2 0.5 0.5 -1\nM 0 1 1.5 0.5 3\n");
  ExtendedXyzReader reader(in, "test.xyz");
  const auto f = reader.next();
  ASSERT_TRUE(f);
  EXPECT_DOUBLE_EQ(f->box.lo[0], -2);
  EXPECT_DOUBLE_EQ(f->box.hi[0], 2);
  EXPECT_DOUBLE_EQ(f->box.hi[1], 5);
  EXPECT_FALSE(f->box.periodic[2]);
  ASSERT_EQ(f->atoms.size(), 2u);
  EXPECT_EQ(f->atoms[0].type, "B");
  EXPECT_EQ(f->atoms[1].id, 2);
  EXPECT_DOUBLE_EQ(f->atoms[1].position.z(), 1.5);
  EXPECT_FALSE(reader.next());
}

TEST(ExtendedXyz, MalformedInputIsNamed) {
  const auto error = [](const std::string& text) -> std::string {
    try {
      std::istringstream in(text);
      ExtendedXyzReader reader(in, "t.xyz");
      while (reader.next()) {
      }
    } catch (const ImportError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_THAT(error("2\nProperties=pos:R:3\n0 0 0\n1 1 1\n"), HasSubstr("no Lattice"));
  EXPECT_THAT(error("2\nLattice=\"4 1 0 0 5 0 0 0 9\"\n0 0 0\n1 1 1\n"), HasSubstr("orthogonal"));
  EXPECT_THAT(error("3\nLattice=\"4 0 0 0 5 0 0 0 9\" Properties=pos:R:3\n0 0 0\n1 1 1\n"), HasSubstr("truncated"));
  EXPECT_THAT(error("x\n"), HasSubstr("number of atoms"));
}
