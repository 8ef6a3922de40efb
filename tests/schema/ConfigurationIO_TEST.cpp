// Round trips through both file formats, and clear errors for bytes that are not messages.
#include "arches/schema/ConfigurationIO.h"

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <google/protobuf/util/message_differencer.h>

namespace arches::schema {
namespace {

using ::testing::HasSubstr;

v1::Configuration sample(int seq) {
  v1::Configuration c;
  c.set_schema_version(1);
  c.set_run_id("io-test");
  c.set_sequence(seq);
  c.mutable_box()->set_lx(6);
  c.mutable_box()->set_ly(6);
  c.set_diameter(1);
  for (int k = 0; k < 30; ++k) c.add_positions(0.1 * k + seq);
  for (int k = 0; k < 30; ++k) c.add_supports(-2);
  return c;
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("arches_io_" + std::to_string(::getpid()) + "_" + name)).string();
}

TEST(ConfigurationIO, DelimitedRoundTripOfSeveralMessages) {
  const auto path = tempPath("many.pb");
  {
    std::ofstream out(path, std::ios::binary);
    for (int s = 0; s < 3; ++s) writeDelimited(out, sample(s));
  }
  const auto configs = readConfigurations(path);
  ASSERT_EQ(configs.size(), 3u);
  for (int s = 0; s < 3; ++s) EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(configs[s], sample(s)));
  std::filesystem::remove(path);
}

TEST(ConfigurationIO, JsonRoundTripIsExact) {
  const auto path = tempPath("one.json");
  {
    std::ofstream out(path);
    out << toJson(sample(4));
  }
  EXPECT_EQ(detectFormat(path), FileFormat::Json);
  const auto configs = readConfigurations(path);
  ASSERT_EQ(configs.size(), 1u);
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(configs[0], sample(4)));
  std::filesystem::remove(path);
}

TEST(ConfigurationIO, CompleteFramesOfAFileStillBeingWritten) {
  const auto path = tempPath("growing.pb");
  std::string whole;
  for (int s = 0; s < 4; ++s) whole += delimitedDeterministic(sample(s));
  const std::size_t three = whole.size() - delimitedDeterministic(sample(3)).size();
  // Cut inside the last message's body, inside its length prefix, and at a frame boundary.
  for (const std::size_t cut : {whole.size() - 5, three + 1, three}) {
    std::ofstream(path, std::ios::binary) << whole.substr(0, cut);
    EXPECT_EQ(copyCompleteFrames(path, 0, nullptr), 3u) << "cut at " << cut;
    std::ostringstream tail;
    EXPECT_EQ(copyCompleteFrames(path, 1, &tail), 3u);
    EXPECT_EQ(tail.str(),
              whole.substr(delimitedDeterministic(sample(0)).size(), three - delimitedDeterministic(sample(0)).size()))
        << "frames 1 and 2, byte for byte";
  }
  std::ofstream(path, std::ios::binary) << whole;
  std::ostringstream none;
  EXPECT_EQ(copyCompleteFrames(path, 4, &none), 4u);
  EXPECT_EQ(none.str(), "") << "nothing from frame 4 on";
  std::ofstream(path, std::ios::binary) << std::string{'\x03', 'a', 'b', 'c'};
  EXPECT_THROW(copyCompleteFrames(path, 0, nullptr), DecodeError) << "a complete frame that is no Configuration";
  std::filesystem::remove(path);
  EXPECT_THROW(copyCompleteFrames(path, 0, nullptr), DecodeError);
}

TEST(ConfigurationIO, TruncatedBinaryIsAnError) {
  const auto path = tempPath("trunc.pb");
  std::string bytes;
  {
    std::ostringstream out;
    writeDelimited(out, sample(0));
    bytes = out.str();
  }
  {
    std::ofstream out(path, std::ios::binary);
    out << bytes.substr(0, bytes.size() / 2);
  }
  try {
    readConfigurations(path);
    FAIL() << "expected DecodeError";
  } catch (const DecodeError& e) {
    EXPECT_THAT(e.what(), HasSubstr("truncated"));
  }
  std::filesystem::remove(path);
}

// A length prefix of 2^32 + n must be read as what it says, not as n: a 32-bit read would accept
// the file below as one valid message.
TEST(ConfigurationIO, LengthPrefixBeyond32BitsIsRefused) {
  const std::string body = sample(0).SerializeAsString();
  const std::uint64_t claimed = (std::uint64_t{1} << 32) + body.size();
  std::string bytes;
  for (std::uint64_t v = claimed;; v >>= 7) {
    if (v < 0x80) {
      bytes.push_back(static_cast<char>(v));
      break;
    }
    bytes.push_back(static_cast<char>((v & 0x7f) | 0x80));
  }
  bytes += body;
  const auto path = tempPath("wide.pb");
  {
    std::ofstream out(path, std::ios::binary);
    out << bytes;
  }
  try {
    readConfigurations(path);
    FAIL() << "expected DecodeError";
  } catch (const DecodeError& e) {
    EXPECT_THAT(e.what(), HasSubstr("claims " + std::to_string(claimed) + " bytes"));
  }
  std::filesystem::remove(path);
}

TEST(ConfigurationIO, RandomBytesAreRejectedNotCrashed) {
  std::mt19937 rng(7);
  int rejected = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::string bytes(1 + rng() % 300, '\0');
    for (char& b : bytes) b = static_cast<char>(rng());
    v1::Configuration c;
    try {
      parseBinary(bytes.data(), bytes.size(), c);
    } catch (const DecodeError&) {
      ++rejected;
    }
  }
  EXPECT_GT(rejected, 100);  // most random buffers are not protobuf at all
}

TEST(ConfigurationIO, BadJsonNamesTheProblem) {
  v1::Configuration c;
  EXPECT_THROW(fromJson("{\"positions\": \"abc\"}", c), DecodeError);
  EXPECT_THROW(fromJson("{\"no_such_field\": 1}", c), DecodeError);
}

TEST(ConfigurationIO, EmptyFileHoldsNoConfiguration) {
  const auto path = tempPath("empty.pb");
  { std::ofstream out(path); }
  EXPECT_THROW(readConfigurations(path), DecodeError);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace arches::schema
