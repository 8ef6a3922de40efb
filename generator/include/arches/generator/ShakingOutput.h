// The files a shaking run writes: the sampled configurations (length-delimited protobuf) and the
// per-cycle CSV. On resume both are cut back to the lengths recorded in the checkpoint, so the
// resumed run's files are byte-identical to an uninterrupted run's.
#pragma once

#include <cstdint>
#include <fstream>
#include <map>
#include <string>

#include "arches/generator/Shaking.h"
#include "arches/v1/configuration.pb.h"

namespace arches::generator {

class ShakingOutput {
 public:
  // Empty csv_path: no CSV. resume: lengths from the checkpoint ("configurations", "csv");
  // throws OutputError if a file is shorter than recorded (it was not written by this run).
  ShakingOutput(std::string configurations_path, std::string csv_path,
                const std::map<std::string, std::uint64_t>* resume = nullptr);

  void write(const v1::Configuration& config);
  void write(const CycleRecord& record);
  // Flushes both files and returns their lengths (for the checkpoint).
  std::map<std::string, std::uint64_t> flush();

 private:
  std::string configurations_path_, csv_path_;
  std::ofstream configurations_, csv_;
};

}  // namespace arches::generator
