// ShakingOutput: append-only run files that can be cut back to a checkpoint.
#include "arches/generator/ShakingOutput.h"

#include <filesystem>

#include "arches/generator/ConfigurationFile.h"

namespace arches::generator {

namespace {

void cutTo(const std::string& path, std::uint64_t length) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw OutputError("resume: cannot read the size of " + path + " (" + ec.message() + ")");
  if (size < length)
    throw OutputError("resume: " + path + " holds " + std::to_string(size) + " bytes, fewer than the " + std::to_string(length) +
                      " the checkpoint recorded");
  std::filesystem::resize_file(path, length, ec);
  if (ec) throw OutputError("resume: cannot truncate " + path + " (" + ec.message() + ")");
}

std::ofstream openFile(const std::string& path, bool append) {
  std::ofstream out(path, std::ios::binary | (append ? std::ios::app : std::ios::trunc));
  if (!out) throw OutputError("cannot open " + path + " for writing");
  return out;
}

std::uint64_t lengthOf(const std::map<std::string, std::uint64_t>& m, const std::string& key) {
  const auto it = m.find(key);
  if (it == m.end()) throw OutputError("resume: the checkpoint records no length for the " + key + " file");
  return it->second;
}

}  // namespace

ShakingOutput::ShakingOutput(std::string configurations_path, std::string csv_path,
                             const std::map<std::string, std::uint64_t>* resume)
    : configurations_path_(std::move(configurations_path)), csv_path_(std::move(csv_path)) {
  if (resume) {
    cutTo(configurations_path_, lengthOf(*resume, "configurations"));
    if (!csv_path_.empty()) cutTo(csv_path_, lengthOf(*resume, "csv"));
  }
  configurations_ = openFile(configurations_path_, resume != nullptr);
  if (!csv_path_.empty()) {
    csv_ = openFile(csv_path_, resume != nullptr);
    if (!resume) csv_ << csvHeader();
  }
}

void ShakingOutput::write(const v1::Configuration& config) { writeDeterministic(configurations_, config); }

void ShakingOutput::write(const CycleRecord& record) {
  if (csv_path_.empty()) return;
  // Flushed every cycle so the series can be watched (and plotted) while the run goes on.
  csv_ << csvRow(record) << std::flush;
  if (!csv_) throw OutputError("cannot write to " + csv_path_);
}

std::map<std::string, std::uint64_t> ShakingOutput::flush() {
  configurations_.flush();
  if (!configurations_) throw OutputError("cannot write to " + configurations_path_);
  // The file size after a flush, not tellp(): in append mode the stream position is not the length.
  std::map<std::string, std::uint64_t> lengths{{"configurations", std::filesystem::file_size(configurations_path_)}};
  if (!csv_path_.empty()) {
    csv_.flush();
    if (!csv_) throw OutputError("cannot write to " + csv_path_);
    lengths["csv"] = std::filesystem::file_size(csv_path_);
  }
  return lengths;
}

}  // namespace arches::generator
