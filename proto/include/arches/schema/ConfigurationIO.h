// Reading and writing Configuration/Analysis messages as files: length-delimited binary
// streams (one or more messages) and the proto3 JSON mapping (for humans and other tools).
#pragma once

#include <cstddef>
#include <istream>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <google/protobuf/message.h>

#include "arches/v1/analysis.pb.h"
#include "arches/v1/configuration.pb.h"

namespace arches::schema {

// A file or byte buffer that cannot be decoded; the message names the file and the problem.
struct DecodeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Largest single message accepted from a file or a socket (a 10^6-sphere configuration is
// about 60 MB, so this leaves room without letting a corrupt length allocate gigabytes).
inline constexpr std::size_t kMaxMessageBytes = 256u << 20;

enum class FileFormat { Binary, Json };

// Binary if the file does not start (after whitespace) with '{'.
FileFormat detectFormat(const std::string& path);

// Every configuration in a file: a length-delimited binary stream or one JSON object
// (a JSON array of objects, or one object per line, are accepted too).
std::vector<v1::Configuration> readConfigurations(const std::string& path);

// Streams a length-delimited binary file one message at a time.
class DelimitedReader {
 public:
  explicit DelimitedReader(const std::string& path);
  ~DelimitedReader();
  DelimitedReader(const DelimitedReader&) = delete;
  DelimitedReader& operator=(const DelimitedReader&) = delete;
  // False at a clean end of file; throws DecodeError on a truncated or corrupt message.
  bool next(google::protobuf::Message& message);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One length-delimited message (varint length, then the bytes), deterministically serialised as
// below, so every file the project writes is byte-reproducible: the format DelimitedReader reads.
std::string delimitedDeterministic(const google::protobuf::Message& message);
// Appends delimitedDeterministic(message) to `out`; throws std::runtime_error if the stream fails.
void writeDelimited(std::ostream& out, const google::protobuf::Message& message);

// The complete Configuration frames of a length-delimited file that may still be being written:
// counts them up to the first frame that does not complete (a length prefix or message cut off
// at the end of the file, left out) and, with `out`, copies frames first, first + 1, … of them
// byte for byte to it. Throws DecodeError if the file cannot be opened, a complete frame is not a
// Configuration, or a length exceeds kMaxMessageBytes; std::runtime_error if `out` fails.
std::size_t copyCompleteFrames(const std::string& path, std::size_t first, std::ostream* out);

// The message's bytes with deterministic serialisation (map entries in key order): the same
// content always gives the same bytes, which the store compares when an item arrives twice.
std::string serializeDeterministic(const google::protobuf::Message& message);

std::string toJson(const google::protobuf::Message& message, bool pretty = true);
void fromJson(const std::string& json, google::protobuf::Message& message, const std::string& what = "JSON input");

// Parses one message from raw bytes (a socket frame); throws DecodeError with the reason.
void parseBinary(const void* data, std::size_t size, google::protobuf::Message& message,
                 const std::string& what = "message");

std::string versionString();

}  // namespace arches::schema
