// The real arches-generator executable: output, determinism across processes, exit codes.
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/wait.h>

#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include "arches/schema/ConfigurationIO.h"
#include "arches/schema/ConfigurationValidator.h"

namespace {

int run(const std::string& args) {
  const std::string command = std::string(ARCHES_GENERATOR_EXE) + " " + args + " >/dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string temp(const std::string& name) {
  return ::testing::TempDir() + "arches_cli_" + name;
}

}  // namespace

TEST(GeneratorCli, WritesAValidReproducibleDeposit) {
  const std::string a = temp("a.pb"), b = temp("b.pb"), json = temp("a.json");
  ASSERT_EQ(run("sequential --n 120 --lx 4 --ly 4.5 --seed 9 --output " + a + " --json " + json), 0);
  ASSERT_EQ(run("sequential --n 120 --lx 4 --ly 4.5 --seed 9 --output " + b), 0);
  EXPECT_EQ(slurp(a), slurp(b));
  const auto configs = arches::schema::readConfigurations(a);
  ASSERT_EQ(configs.size(), 1u);
  EXPECT_NO_THROW(arches::schema::validate(configs[0]));
  EXPECT_EQ(configs[0].positions_size(), 360);
  EXPECT_DOUBLE_EQ(configs[0].box().ly(), 4.5);
  EXPECT_EQ(configs[0].generation().parameters().at("base"), "rsa");
  // The JSON file holds the same message (doubles round-trip exactly).
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(arches::schema::readConfigurations(json).at(0), configs[0]));
}

TEST(GeneratorCli, ExitCodes) {
  EXPECT_EQ(run("--help"), 0);
  EXPECT_EQ(run("sequential --help"), 0);
  EXPECT_EQ(run(""), 2);                                                   // no subcommand
  EXPECT_EQ(run("sequential --n -3 --output " + temp("x.pb")), 2);         // CLI11 range check
  EXPECT_EQ(run("sequential --base granite --output " + temp("x.pb")), 2);
  EXPECT_EQ(run("sequential --lx 1 --output " + temp("x.pb")), 2);         // box narrower than 2σ
  EXPECT_EQ(run("sequential --n 5 --output /nonexistent-dir/x.pb"), 3);    // unwritable output
}
