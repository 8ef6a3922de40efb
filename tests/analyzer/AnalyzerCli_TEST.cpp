// arches-analyzer analyze as a user runs it: good files, every kind of bad file, exit codes.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "arches/schema/ConfigurationIO.h"

namespace arches::analyzer {
namespace {

using ::testing::HasSubstr;

struct CliRun {
  int code;
  std::string out, err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Unique per test and process: ctest runs the tests of this file in parallel.
std::string temp(const std::string& name) {
  return ::testing::TempDir() + "arches_cli_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
         std::to_string(::getpid()) + "_" + name;
}

CliRun run(const std::string& args) {
  const std::string out = temp("stdout"), err = temp("stderr");
  const std::string cmd = std::string(ARCHES_ANALYZER_EXE) + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

std::string write(const std::string& name, const std::string& bytes) {
  const std::string path = temp(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

const std::string kExample = std::string(ARCHES_EXAMPLES_DIR) + "/small_bridges.json";

v1::Configuration example() { return schema::readConfigurations(kExample).at(0); }

std::string delimited(const v1::Configuration& c) {
  std::ostringstream s;
  schema::writeDelimited(s, c);
  return s.str();
}

TEST(AnalyzerCli, HelpExitsZero) {
  const CliRun r = run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_THAT(r.out, HasSubstr("analyze"));
  EXPECT_EQ(run("analyze --help").code, 0);
}

TEST(AnalyzerCli, AnalysesTheBundledExample) {
  const std::string out = temp("example.json");
  const CliRun r = run("analyze --input " + kExample + " --output " + out + " --pretty");
  ASSERT_EQ(r.code, 0) << r.err;
  v1::Analysis a;
  schema::fromJson(slurp(out), a);
  EXPECT_EQ(a.n_mobile(), static_cast<unsigned>(example().positions_size() / 3));
  EXPECT_GT(a.bridges(0).size(), 1u);
  EXPECT_NEAR(a.z_mean_eq1(), a.z_mean_contacts(), 1e-12);
}

TEST(AnalyzerCli, BinaryStreamOfTwoGivesAJsonArray) {
  const std::string path = write("two.pb", delimited(example()) + delimited(example()));
  const CliRun r = run("analyze --input " + path + " --only sphere_states");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.front(), '[');
  EXPECT_THAT(r.out, HasSubstr("\"bridges\":[]"));  // asked for sphere states only
}

TEST(AnalyzerCli, CrystallinityOnRequestWithItsThresholds) {
  const CliRun plain = run("analyze --input " + kExample);
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_THAT(plain.out, HasSubstr("\"crystallinity\":false"));
  const CliRun all = run("analyze --input " + kExample + " --only all --crystal-min-bonds 9 --crystal-cutoff 1.25");
  ASSERT_EQ(all.code, 0) << all.err;
  v1::Analysis a;
  schema::fromJson(all.out, a);
  EXPECT_TRUE(a.request().crystallinity() && a.request().bridge_geometry() && a.request().packing_fraction());
  EXPECT_FALSE(a.request().pair_distribution());
  EXPECT_EQ(a.request().crystal_min_bonds(), 9u);
  EXPECT_DOUBLE_EQ(a.request().crystal_cutoff(), 1.25);
  EXPECT_TRUE(a.crystallinity_defined());
  EXPECT_GT(a.q6_neighbours_mean(), 0.0);
  EXPECT_EQ(run("analyze --input " + kExample + " --only crystallinity --crystal-bond 1.5").code, 2);
  EXPECT_EQ(run("analyze --input " + kExample + " --only crystallinity --crystal-cutoff -1").code, 2);
}

TEST(AnalyzerCli, UsageErrorsExitTwo) {
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("analyze").code, 2);  // --input is required
  const CliRun r = run("analyze --input " + kExample + " --only bridges,colour");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("colour"));
  EXPECT_EQ(run("analyze --input " + kExample + " --axis guess").code, 2);
}

TEST(AnalyzerCli, UnreadableInputExitsThree) {
  CliRun r = run("analyze --input /nonexistent/file.pb");
  EXPECT_EQ(r.code, 3);
  EXPECT_THAT(r.err, HasSubstr("/nonexistent/file.pb"));

  const std::string bytes = delimited(example());
  r = run("analyze --input " + write("truncated.pb", bytes.substr(0, bytes.size() / 2)));
  EXPECT_EQ(r.code, 3);
  EXPECT_THAT(r.err, HasSubstr("truncated"));

  r = run("analyze --input " + write("garbage.pb", "this is not a protobuf message at all"));
  EXPECT_EQ(r.code, 3);

  r = run("analyze --input " + write("empty.pb", ""));
  EXPECT_EQ(r.code, 3);
  EXPECT_THAT(r.err, HasSubstr("no configuration"));

  r = run("analyze --input " + write("broken.json", "{\"schemaVersion\": 1, \"positions\": [1, 2,"));
  EXPECT_EQ(r.code, 3);
}

TEST(AnalyzerCli, InvalidConfigurationsExitFourNamingTheField) {
  const auto expect_invalid = [](v1::Configuration c, const std::string& name, const std::string& message) {
    const CliRun r = run("analyze --input " + write(name, schema::toJson(c)));
    EXPECT_EQ(r.code, 4) << name;
    EXPECT_THAT(r.err, HasSubstr(message)) << name;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
  };
  v1::Configuration c = example();
  c.add_positions(0.5);
  expect_invalid(c, "length.json", "not a multiple of 3");
  c = example();
  c.set_supports(0, 100000);
  expect_invalid(c, "range.json", "supports[0] (sphere 0) = 100000 is out of range");
  c = example();
  c.set_supports(3, 1);
  expect_invalid(c, "self.json", "cannot support itself");
  c = example();
  c.set_positions(4, std::nan(""));
  expect_invalid(c, "nan.json", "positions[4] = nan is not finite");
  c = example();
  c.set_positions(5, HUGE_VAL);
  expect_invalid(c, "inf.json", "positions[5] = inf is not finite");
  c = example();
  c.clear_positions();
  c.clear_supports();
  c.clear_contacts();
  expect_invalid(c, "empty.json", "empty configuration");
}

TEST(AnalyzerCli, UnwritableOutputExitsFive) {
  EXPECT_EQ(run("analyze --input " + kExample + " --output /nonexistent/dir/out.json").code, 5);
}

}  // namespace
}  // namespace arches::analyzer
