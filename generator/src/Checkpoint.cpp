// Checkpoint: a little-endian binary record of a ShakingState, with a magic line and an end marker.
#include "arches/generator/Checkpoint.h"

#include <array>
#include <bit>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace arches::generator {

namespace {

constexpr char kMagic[] = "arches-shaking-checkpoint 1\n";
constexpr std::uint64_t kEndMarker = 0x454e44434b50544eull;  // "NTPKCDNE": the file is complete

class Writer {
 public:
  void u64(std::uint64_t v) {
    for (int k = 0; k < 8; ++k) bytes_.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
  }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  void text(const std::string& s) {
    u64(s.size());
    bytes_ += s;
  }
  void raw(const char* s, std::size_t n) { bytes_.append(s, n); }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class Reader {
 public:
  Reader(std::string bytes, std::string path) : bytes_(std::move(bytes)), path_(std::move(path)) {}
  std::uint64_t u64() {
    need(8);
    std::uint64_t v = 0;
    for (int k = 0; k < 8; ++k)
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes_[at_ + static_cast<std::size_t>(k)])) << (8 * k);
    at_ += 8;
    return v;
  }
  double f64() { return std::bit_cast<double>(u64()); }
  std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
  std::string text() {
    const std::uint64_t n = u64();
    need(n);
    std::string s = bytes_.substr(at_, n);
    at_ += n;
    return s;
  }
  void expect(const char* s, std::size_t n) {
    need(n);
    if (bytes_.compare(at_, n, s, n) != 0)
      throw CheckpointError("checkpoint " + path_ + ": not a shaking checkpoint (bad magic line)");
    at_ += n;
  }
  std::uint64_t count(std::uint64_t limit, const char* what) {
    const std::uint64_t n = u64();
    if (n > limit)
      throw CheckpointError("checkpoint " + path_ + ": " + what + " count " + std::to_string(n) + " is implausible");
    return n;
  }

 private:
  void need(std::uint64_t n) const {
    if (n > bytes_.size() - at_)
      throw CheckpointError("checkpoint " + path_ + ": truncated at byte " + std::to_string(at_));
  }
  std::string bytes_;
  std::string path_;
  std::size_t at_ = 0;
};

void writeMap(Writer& w, const std::map<std::string, std::string>& m) {
  w.u64(m.size());
  for (const auto& [k, v] : m) w.text(k), w.text(v);
}

std::map<std::string, std::string> readMap(Reader& r) {
  std::map<std::string, std::string> m;
  const std::uint64_t n = r.count(1u << 20, "parameter");
  for (std::uint64_t i = 0; i < n; ++i) {
    std::string k = r.text();
    m[k] = r.text();
  }
  return m;
}

// The file's sphere numbering (base first, see Checkpoint.h) from sphere ids and back; the
// negative ids (floor, unstable) are the same in both.
struct FileOrder {
  std::int64_t n_mobile, n_base;
  std::int64_t fileIndex(std::int64_t id) const {
    if (id < 0) return id;
    return id < n_mobile ? id + n_base : id - n_mobile;
  }
  std::int64_t sphereId(std::int64_t index) const {
    if (index < 0) return index;
    return index < n_base ? index + n_mobile : index - n_base;
  }
};

}  // namespace

void saveCheckpoint(const std::string& path, const ShakingState& s) {
  if (s.n_mobile > s.positions.size() || s.supports.size() != s.n_mobile)
    throw CheckpointError("checkpoint " + path + ": " + std::to_string(s.supports.size()) + " support triples for " +
                          std::to_string(s.n_mobile) + " mobile spheres of " + std::to_string(s.positions.size()));
  const auto n_mobile = static_cast<std::int64_t>(s.n_mobile);
  const FileOrder order{n_mobile, static_cast<std::int64_t>(s.positions.size()) - n_mobile};
  Writer w;
  w.raw(kMagic, sizeof kMagic - 1);
  writeMap(w, s.parameters);
  writeMap(w, s.initial_info);
  w.u64(s.outputs.size());
  for (const auto& [k, v] : s.outputs) w.text(k), w.u64(v);
  w.u64(s.cycle);
  w.u64(s.sequence);
  w.f64(s.mc_step);
  w.f64(s.box.lx);
  w.f64(s.box.ly);
  w.f64(s.sigma);
  w.u64(static_cast<std::uint64_t>(order.n_base));
  w.u64(s.positions.size());
  for (std::size_t i = 0; i < s.positions.size(); ++i) {
    const Vec3& p = s.positions[static_cast<std::size_t>(order.sphereId(static_cast<std::int64_t>(i)))];
    w.f64(p.x()), w.f64(p.y()), w.f64(p.z());
  }
  w.u64(s.supports.size());
  for (const SupportIds& t : s.supports)
    for (int id : t) w.i64(order.fileIndex(id));
  w.u64(kEndMarker);

  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw CheckpointError("checkpoint " + temporary + ": cannot open for writing");
    out.write(w.bytes().data(), static_cast<std::streamsize>(w.bytes().size()));
    out.flush();
    if (!out) throw CheckpointError("checkpoint " + temporary + ": write failed");
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) throw CheckpointError("checkpoint " + path + ": cannot replace (" + ec.message() + ")");
}

ShakingState loadCheckpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError("checkpoint " + path + ": cannot open");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  Reader r(buffer.str(), path);
  r.expect(kMagic, sizeof kMagic - 1);
  ShakingState s;
  s.parameters = readMap(r);
  s.initial_info = readMap(r);
  const std::uint64_t n_outputs = r.count(1024, "output");
  for (std::uint64_t i = 0; i < n_outputs; ++i) {
    std::string k = r.text();
    s.outputs[k] = r.u64();
  }
  s.cycle = r.u64();
  s.sequence = r.u64();
  s.mc_step = r.f64();
  s.box.lx = r.f64();
  s.box.ly = r.f64();
  s.sigma = r.f64();
  const std::uint64_t n_base = r.u64();
  const std::uint64_t n = r.count(1ull << 32, "position");
  std::vector<Vec3> in_file(n);
  for (auto& p : in_file) {
    const double x = r.f64(), y = r.f64(), z = r.f64();
    p = Vec3(x, y, z);
  }
  const std::uint64_t m = r.count(1ull << 32, "support");
  std::vector<std::array<std::int64_t, 3>> file_supports(m);
  for (auto& t : file_supports)
    for (auto& index : t) index = r.i64();
  if (r.u64() != kEndMarker) throw CheckpointError("checkpoint " + path + ": missing end marker (damaged file)");
  if (n_base > n || m != n - n_base)
    throw CheckpointError("checkpoint " + path + ": " + std::to_string(m) + " support triples for " +
                          std::to_string(n) + " spheres with " + std::to_string(n_base) + " base spheres");
  s.n_mobile = m;
  const FileOrder order{static_cast<std::int64_t>(m), static_cast<std::int64_t>(n_base)};
  s.positions.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    s.positions[static_cast<std::size_t>(order.sphereId(static_cast<std::int64_t>(i)))] = in_file[i];
  s.supports.resize(m);
  for (std::size_t k = 0; k < m; ++k)
    for (std::size_t slot = 0; slot < 3; ++slot) {
      const std::int64_t index = file_supports[k][slot];
      if (index < kUnstableId || index >= static_cast<std::int64_t>(n))
        throw CheckpointError("checkpoint " + path + ": support " + std::to_string(index) + " of mobile sphere " +
                              std::to_string(k) + " names no sphere");
      s.supports[k][slot] = static_cast<int>(order.sphereId(index));
    }
  return s;
}

}  // namespace arches::generator
