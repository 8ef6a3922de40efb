// File and buffer codecs for the arches.v1 messages.
#include "arches/schema/ConfigurationIO.h"

#include <cctype>
#include <fstream>
#include <sstream>

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl.h>
#include <google/protobuf/util/json_util.h>
// google::protobuf::SetLogHandler, used below to fold protobuf's own parse messages into our
// one-line errors, is declared in this header in the protobuf of Debian 12.
#include <google/protobuf/stubs/logging.h>

namespace arches::schema {

namespace {

// libprotobuf reports some parse failures (invalid UTF-8 in a string field) on stderr itself,
// on a line of its own next to ours. Its messages are kept here instead, per thread, and go into
// the one-line error of the read that caused them.
thread_local std::string last_protobuf_message;

void keepProtobufMessage(google::protobuf::LogLevel, const char*, int, const std::string& message) {
  last_protobuf_message = message;
}

const bool protobuf_log_kept = [] {
  google::protobuf::SetLogHandler(&keepProtobufMessage);
  return true;
}();

// What libprotobuf said about the last failed parse, as ": <message>", or nothing.
std::string protobufSays() {
  std::string said;
  said.swap(last_protobuf_message);
  while (!said.empty() && std::isspace(static_cast<unsigned char>(said.back()))) said.pop_back();
  return said.empty() ? said : ": " + said;
}

// The first line of a status text (the JSON parser appends the offending lines and a caret).
std::string firstLine(const std::string& text) {
  std::string line = text.substr(0, text.find('\n'));
  while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
  return line;
}

std::ifstream openOrThrow(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DecodeError("cannot open '" + path + "' for reading");
  return in;
}

std::string slurp(const std::string& path) {
  std::ifstream in = openOrThrow(path);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// Splits a JSON array of objects or a sequence of top-level objects into object texts by
// tracking brace depth outside strings. Keeps the parser the protobuf one.
std::vector<std::string> splitJsonObjects(const std::string& text, const std::string& path) {
  std::vector<std::string> objects;
  int depth = 0;
  bool in_string = false, escaped = false;
  std::size_t start = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"')
      in_string = true;
    else if (c == '{') {
      if (depth++ == 0) start = i;
    } else if (c == '}') {
      if (--depth < 0) throw DecodeError("'" + path + "': unbalanced '}' at byte " + std::to_string(i));
      if (depth == 0) objects.push_back(text.substr(start, i - start + 1));
    }
  }
  if (depth != 0 || in_string) throw DecodeError("'" + path + "': JSON is truncated");
  return objects;
}

}  // namespace

FileFormat detectFormat(const std::string& path) {
  std::ifstream in = openOrThrow(path);
  char c;
  while (in.get(c)) {
    if (!std::isspace(static_cast<unsigned char>(c)))
      return (c == '{' || c == '[') ? FileFormat::Json : FileFormat::Binary;
  }
  return FileFormat::Binary;
}

struct DelimitedReader::Impl {
  std::ifstream file;
  google::protobuf::io::IstreamInputStream stream{&file};
  std::string path;
  std::size_t index = 0;
  explicit Impl(const std::string& p) : file(openOrThrow(p)), path(p) {}
};

DelimitedReader::DelimitedReader(const std::string& path) : impl_(std::make_unique<Impl>(path)) {}
DelimitedReader::~DelimitedReader() = default;

bool DelimitedReader::next(google::protobuf::Message& message) {
  google::protobuf::io::CodedInputStream coded(&impl_->stream);
  // Read the prefix at its full width: ReadVarint32 keeps only the low 32 bits, so a prefix of
  // 2^32 + n would pass the size check below as n and frame the bytes that follow wrongly.
  std::uint64_t size = 0;
  if (!coded.ReadVarint64(&size)) {
    // Distinguish a clean end of file from a torn length prefix.
    const void* data;
    int n;
    if (coded.GetDirectBufferPointer(&data, &n) && n > 0)
      throw DecodeError("'" + impl_->path + "': corrupt length prefix of message " + std::to_string(impl_->index));
    return false;
  }
  if (size > kMaxMessageBytes)
    throw DecodeError("'" + impl_->path + "': message " + std::to_string(impl_->index) + " claims " +
                      std::to_string(size) + " bytes, more than the limit of " + std::to_string(kMaxMessageBytes));
  const auto limit = coded.PushLimit(static_cast<int>(size));
  message.Clear();
  last_protobuf_message.clear();
  if (!message.ParseFromCodedStream(&coded) || !coded.ConsumedEntireMessage() || coded.BytesUntilLimit() != 0)
    throw DecodeError("'" + impl_->path + "': message " + std::to_string(impl_->index) + " (" + std::to_string(size) +
                      " bytes) is truncated or not a " + message.GetTypeName() + protobufSays());
  coded.PopLimit(limit);
  ++impl_->index;
  return true;
}

std::vector<v1::Configuration> readConfigurations(const std::string& path) {
  std::vector<v1::Configuration> configs;
  if (detectFormat(path) == FileFormat::Json) {
    const std::string text = slurp(path);
    for (const std::string& object : splitJsonObjects(text, path)) {
      v1::Configuration config;
      fromJson(object, config, "'" + path + "' object " + std::to_string(configs.size()));
      configs.push_back(std::move(config));
    }
  } else {
    DelimitedReader reader(path);
    v1::Configuration config;
    while (reader.next(config)) configs.push_back(config);
  }
  if (configs.empty()) throw DecodeError("'" + path + "' holds no configuration");
  return configs;
}

std::string serializeDeterministic(const google::protobuf::Message& message) {
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream raw(&bytes);
    google::protobuf::io::CodedOutputStream coded(&raw);
    coded.SetSerializationDeterministic(true);
    message.SerializeToCodedStream(&coded);
  }
  return bytes;
}

std::string delimitedDeterministic(const google::protobuf::Message& message) {
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream raw(&bytes);
    google::protobuf::io::CodedOutputStream coded(&raw);
    coded.SetSerializationDeterministic(true);
    coded.WriteVarint64(message.ByteSizeLong());
    message.SerializeWithCachedSizes(&coded);
    if (coded.HadError()) throw std::runtime_error("failed to serialise a " + message.GetTypeName() + " message");
  }
  return bytes;
}

void writeDelimited(std::ostream& out, const google::protobuf::Message& message) {
  const std::string bytes = delimitedDeterministic(message);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("failed to write a " + message.GetTypeName() + " message");
}

std::size_t copyCompleteFrames(const std::string& path, std::size_t first, std::ostream* out) {
  std::ifstream file = openOrThrow(path);
  google::protobuf::io::IstreamInputStream stream(&file);
  v1::Configuration message;
  std::string body;
  std::size_t count = 0;
  for (;; ++count) {
    // One CodedInputStream per frame, as in DelimitedReader: its byte limit never binds, and it
    // hands the bytes it buffered but did not use back to the stream when it goes.
    google::protobuf::io::CodedInputStream coded(&stream);
    std::uint64_t size = 0;
    if (!coded.ReadVarint64(&size)) break;  // the end, or a length prefix still being written
    if (size > kMaxMessageBytes)
      throw DecodeError("'" + path + "': message " + std::to_string(count) + " claims " + std::to_string(size) +
                        " bytes, more than the limit of " + std::to_string(kMaxMessageBytes));
    if (!coded.ReadString(&body, static_cast<int>(size))) break;  // a message still being written
    last_protobuf_message.clear();
    if (!message.ParseFromString(body))
      throw DecodeError("'" + path + "': message " + std::to_string(count) + " (" + std::to_string(size) +
                        " bytes) is complete but not a " + message.GetTypeName() + protobufSays());
    if (out == nullptr || count < first) continue;
    {
      google::protobuf::io::OstreamOutputStream raw(out);
      google::protobuf::io::CodedOutputStream copy(&raw);
      copy.WriteVarint64(size);
      copy.WriteRaw(body.data(), static_cast<int>(body.size()));
    }
    if (!*out) throw std::runtime_error("failed to copy message " + std::to_string(count) + " of '" + path + "'");
  }
  return count;
}

std::string toJson(const google::protobuf::Message& message, bool pretty) {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = pretty;
  options.preserve_proto_field_names = true;
  options.always_print_primitive_fields = true;
  std::string json;
  const auto status = google::protobuf::util::MessageToJsonString(message, &json, options);
  if (!status.ok())
    throw std::runtime_error("cannot print " + message.GetTypeName() + " as JSON: " + status.ToString());
  return json;
}

void fromJson(const std::string& json, google::protobuf::Message& message, const std::string& what) {
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  message.Clear();
  const auto status = google::protobuf::util::JsonStringToMessage(json, &message, options);
  if (!status.ok())
    throw DecodeError(what + " is not a valid " + message.GetTypeName() + ": " + firstLine(status.ToString()));
}

void parseBinary(const void* data, std::size_t size, google::protobuf::Message& message, const std::string& what) {
  if (size > kMaxMessageBytes)
    throw DecodeError(what + " is " + std::to_string(size) + " bytes, more than the limit of " +
                      std::to_string(kMaxMessageBytes));
  message.Clear();
  last_protobuf_message.clear();
  if (!message.ParseFromArray(data, static_cast<int>(size)))
    throw DecodeError(what + " (" + std::to_string(size) + " bytes) is truncated or not a " + message.GetTypeName() +
                      protobufSays());
}

std::string versionString() { return ARCHES_VERSION; }

}  // namespace arches::schema
