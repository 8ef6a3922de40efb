// arches-import as a user runs it: files in, one Configuration per frame out, and every bad input
// refused with its exit code and no output left behind.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "arches/schema/ConfigurationIO.h"
#include "arches/schema/ConfigurationValidator.h"

namespace {

std::string temp(const std::string& name) { return ::testing::TempDir() + "arches_import_" + name; }

int run(const std::string& args) {
  const std::string command = std::string(ARCHES_IMPORT_EXE) + " " + args + " >/dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = temp(name);
  std::ofstream(path) << text;
  return path;
}

// Four mobile spheres in a column on a flat floor and a base sphere of type 2 beside them.
std::string dump(const std::string& atoms_header, const std::string& atoms, int count = 5, int timestep = 0) {
  return "ITEM: TIMESTEP\n" + std::to_string(timestep) + "\nITEM: NUMBER OF ATOMS\n" + std::to_string(count) +
         "\nITEM: BOX BOUNDS pp pp fm\n0 4\n0 4\n0 10\nITEM: ATOMS " + atoms_header + "\n" + atoms;
}
const std::string kAtoms = "1 1 1 1 0.5 0.5\n2 1 2 1 0.5 0.5\n3 1 1 2 0.5 0.5\n4 1 2 2 0.5 0.5\n5 2 3 3 0.5 0.5\n";

}  // namespace

TEST(ImportCli, WritesOneConfigurationPerFrame) {
  const std::string in =
      write("two.dump", dump("id type x y z radius", kAtoms) + dump("id type x y z radius", kAtoms, 5, 10));
  const std::string out = temp("two.pb");
  ASSERT_EQ(run(in + " --base-type 2 --overwrite -o " + out), 0);
  const auto configs = arches::schema::readConfigurations(out);
  ASSERT_EQ(configs.size(), 2u);
  EXPECT_EQ(configs[1].cycle(), 10u);
  EXPECT_EQ(configs[1].sequence(), 1u);
  EXPECT_EQ(configs[0].positions_size(), 12);
  EXPECT_EQ(configs[0].base_positions_size(), 3);
  EXPECT_EQ(configs[0].supports(0), -1);  // on the floor
  EXPECT_EQ(configs[0].generation().kind(), arches::v1::GENERATION_KIND_IMPORTED);
  EXPECT_EQ(configs[0].generation().parameters().at("source"), in);
  EXPECT_NO_THROW(arches::schema::validate(configs[0]));
  EXPECT_EQ(run(in + " --base-type 2 -o " + out), 4);  // exists, no --overwrite
}

TEST(ImportCli, BadInputIsRefusedAndLeavesNoOutput) {
  const std::string out = temp("bad.pb");
  std::filesystem::remove(out);
  const auto refused = [&](const std::string& name, const std::string& text, const std::string& extra = "") {
    return run(write(name, text) + " --overwrite -o " + out + " " + extra);
  };
  EXPECT_EQ(refused("trunc.dump", dump("id type x y z radius", "1 1 1 1 0.5 0.5\n")), 3);
  EXPECT_EQ(refused("nocols.dump",
                    dump("id type x y radius", "1 1 1 1 0.5\n2 1 2 1 0.5\n3 1 1 2 0.5\n4 1 2 2 0.5\n5 2 3 3 0.5\n")),
            3);
  EXPECT_EQ(refused("nan.dump",
                    dump("id type x y z radius",
                         "1 1 1 1 nan 0.5\n2 1 2 1 0.5 0.5\n3 1 1 2 0.5 0.5\n4 1 2 2 0.5 0.5\n5 2 3 3 0.5 0.5\n")),
            3);
  EXPECT_EQ(refused("overlap.dump",
                    dump("id type x y z radius",
                         "1 1 1 1 0.5 0.5\n2 1 1.5 1 0.5 0.5\n3 1 1 2 0.5 0.5\n4 1 2 2 0.5 0.5\n5 2 3 3 0.5 0.5\n")),
            3);
  EXPECT_EQ(refused("below.dump",
                    dump("id type x y z radius",
                         "1 1 1 1 0.2 0.5\n2 1 2 1 0.5 0.5\n3 1 1 2 0.5 0.5\n4 1 2 2 0.5 0.5\n5 2 3 3 0.5 0.5\n")),
            3);
  EXPECT_EQ(refused("noradius.dump",
                    dump("id type x y z", "1 1 1 1 0.5\n2 1 2 1 0.5\n3 1 1 2 0.5\n4 1 2 2 0.5\n5 2 3 3 0.5\n")),
            3);
  EXPECT_EQ(refused("allbase.dump", dump("id type x y z radius", kAtoms), "--base-type 1 --base-type 2"), 3);
  EXPECT_EQ(refused("empty.dump", ""), 3);
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(out + ".partial"));
  // Outside a non-periodic side.
  EXPECT_EQ(refused("outside.dump",
                    "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff pp fm\n0 4\n0 4\n0 10\n"
                    "ITEM: ATOMS id x y z radius\n1 5 1 0.5 0.5\n"),
            3);
  EXPECT_EQ(run("/nonexistent.dump -o " + out), 2);
  EXPECT_EQ(run(write("ok.dump", dump("id type x y z radius", kAtoms)) + " -o " + out + " --friction sticky"), 2);
  // Without a radius column, --diameter gives every sphere's size.
  EXPECT_EQ(
      refused("diam.dump", dump("id type x y z", "1 1 1 1 0.5\n2 1 2 1 0.5\n3 1 1 2 0.5\n4 1 2 2 0.5\n5 2 3 3 0.5\n"),
              "--diameter 1"),
      0);
}

TEST(ImportCli, ReadsLiggghtsDumpsWithTheirContactLists) {
  // The layout LIGGGHTS's tutorials write: `dump custom ... id type type x y z ix iy iz vx vy vz fx
  // fy fz omegax omegay omegaz radius` (type twice), walls `ff` in z, and the contacts from
  // `compute pgl all pair/gran/local pos id force` with `dump local ... c_pgl[1] ... c_pgl[12]`: six
  // positions, then the two ids and a periodicity flag, then the force. The column names pick the ids.
  const std::string header =
      "ITEM: TIMESTEP\n2000\nITEM: NUMBER OF ATOMS\n5\nITEM: BOX BOUNDS pp pp ff\n0 4\n0 4\n0 10\n"
      "ITEM: ATOMS id type type x y z ix iy iz vx vy vz fx fy fz omegax omegay omegaz radius\n";
  const std::string tail = " 0 0 0 0 0 0 0 0 0 0 0 0 0.5\n";
  // Mobile 1 on the floor; mobile 2 on top of it; base sphere 5 (type 2) apart.
  const std::string atoms = "1 1 1 1 1 0.5" + tail + "2 1 1 1 1 1.5" + tail + "3 1 1 3 1 0.5" + tail + "4 1 1 3 3 0.5" +
                            tail + "5 2 2 1 3 0.5" + tail;
  const std::string in = write("liggghts.dump", header + atoms);
  std::string entries = "ITEM: ENTRIES";
  for (int c = 1; c <= 12; ++c) entries += " c_pgl[" + std::to_string(c) + "]";
  const std::string pairs = write("liggghts_pairs.dump",
                                  "ITEM: TIMESTEP\n2000\nITEM: NUMBER OF ENTRIES\n1\nITEM: BOX BOUNDS pp pp ff\n0 4\n0 "
                                  "4\n0 10\n" +
                                      entries + "\n1 1 0.5 1 1 1.5 2 1 0 0 0 -1.2\n");
  const std::string out = temp("liggghts.pb");
  ASSERT_EQ(
      run(in + " --base-type 2 --contacts " + pairs + " --contact-columns c_pgl[7],c_pgl[8] --overwrite -o " + out), 0);
  const auto configs = arches::schema::readConfigurations(out);
  ASSERT_EQ(configs.size(), 1u);
  EXPECT_EQ(configs[0].cycle(), 2000u);
  EXPECT_EQ(configs[0].positions_size(), 12);
  EXPECT_EQ(configs[0].base_positions_size(), 3);
  EXPECT_EQ(configs[0].supports(0), -1) << "sphere 1 rests on the floor";
  // Sphere 2 rests on sphere 1 alone: one contact cannot hold it without friction.
  EXPECT_NO_THROW(arches::schema::validate(configs[0]));
  // The default columns (the first two, positions) are no ids: refused as input.
  EXPECT_EQ(run(in + " --base-type 2 --contacts " + pairs + " --overwrite -o " + out), 3);
}
