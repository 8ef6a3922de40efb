// ConfigurationFile: deterministic delimited output and JSON output.
#include <filesystem>
#include "arches/generator/ConfigurationFile.h"

#include <fstream>

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl.h>

#include "arches/schema/ConfigurationIO.h"

namespace arches::generator {

void refuseToReplace(const std::string& path, bool overwrite) {
  if (overwrite || path.empty()) return;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size == 0) return;
  throw OutputError(path + " already exists (" + std::to_string(size) + " bytes); pass --overwrite to replace it" +
                    " (or --resume to continue the run that wrote it)");
}

void writeDeterministic(std::ostream& out, const v1::Configuration& config) {
  {
    google::protobuf::io::OstreamOutputStream raw(&out);
    google::protobuf::io::CodedOutputStream coded(&raw);
    coded.SetSerializationDeterministic(true);
    const std::size_t size = config.ByteSizeLong();
    coded.WriteVarint64(size);
    config.SerializeWithCachedSizes(&coded);
    if (coded.HadError()) throw OutputError("failed to serialise configuration " + config.run_id());
  }
  if (!out) throw OutputError("failed to write configuration " + config.run_id());
}

void writeConfigurationFile(const std::string& path, const v1::Configuration& config) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw OutputError("cannot open output file '" + path + "' for writing");
  writeDeterministic(out, config);
  out.close();
  if (!out) throw OutputError("failed to write output file '" + path + "'");
}

void writeJsonFile(const std::string& path, const v1::Configuration& config) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw OutputError("cannot open JSON file '" + path + "' for writing");
  out << schema::toJson(config) << '\n';
  out.close();
  if (!out) throw OutputError("failed to write JSON file '" + path + "'");
}

}  // namespace arches::generator
