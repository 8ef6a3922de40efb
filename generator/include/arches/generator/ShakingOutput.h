// The files a shaking run writes: the sampled configurations (length-delimited protobuf) and the
// per-cycle CSV. On resume both are cut back to the lengths recorded in the checkpoint and must
// hash to the digests recorded with them, so the resumed run's files are byte-identical to an
// uninterrupted run's and a file changed in between is refused, not silently continued.
#pragma once

#include <cstdint>
#include <fstream>
#include <map>
#include <string>

#include "arches/generator/Shaking.h"
#include "arches/v1/configuration.pb.h"

namespace arches::generator {

// FNV-1a, 64 bits, over every byte written: cheap enough to run on the output as it is written,
// and what a checkpoint records to recognise the files it covers (not a cryptographic digest).
class OutputDigest {
 public:
  OutputDigest() = default;
  explicit OutputDigest(std::uint64_t state) : state_(state) {}
  void add(const char* bytes, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) state_ = (state_ ^ static_cast<unsigned char>(bytes[k])) * 0x100000001b3ull;
  }
  std::uint64_t value() const { return state_; }

 private:
  std::uint64_t state_ = 0xcbf29ce484222325ull;
};

class ShakingOutput {
 public:
  // Empty csv_path: no CSV. resume: lengths from the checkpoint ("configurations", "csv");
  // throws OutputError if a file is shorter than recorded (it was not written by this run).
  ShakingOutput(std::string configurations_path, std::string csv_path,
                const std::map<std::string, std::uint64_t>* resume = nullptr);

  void write(const v1::Configuration& config);
  void write(const CycleRecord& record);
  // Flushes both files and returns their lengths and digests (for the checkpoint).
  std::map<std::string, std::uint64_t> flush();

 private:
  std::string configurations_path_, csv_path_;
  std::ofstream configurations_, csv_;
  OutputDigest configurations_digest_, csv_digest_;
};

}  // namespace arches::generator
