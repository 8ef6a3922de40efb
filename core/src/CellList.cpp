// CellList: periodic column grid with a z extent that grows as spheres are inserted higher.
#include "arches/core/CellList.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace arches {

namespace {
std::string shortNumber(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}
}  // namespace

CellList::CellList(PeriodicBox box, double min_cell) : box_(box) { reset(box, min_cell); }

void CellList::reset(PeriodicBox box, double min_cell) {
  if (!(std::isfinite(min_cell) && min_cell > 0))
    throw InvalidGeometry("cell list: minimum cell side " + std::to_string(min_cell) + " must be positive");
  if (!(box.lx >= min_cell && box.ly >= min_cell))
    throw InvalidGeometry("cell list: box " + std::to_string(box.lx) + " × " + std::to_string(box.ly) +
                          " is smaller than one cell of side " + std::to_string(min_cell));
  // A grid of more than 4096 × 4096 columns is refused before its size overflows anything.
  constexpr double kMaxColumns = 4096;
  if (!(box.lx / min_cell <= kMaxColumns && box.ly / min_cell <= kMaxColumns))
    throw InvalidGeometry("cell list: box " + shortNumber(box.lx) + " × " + shortNumber(box.ly) +
                          " is more than 4096 cells of side " + shortNumber(min_cell) + " wide");
  nx_ = std::max(1, static_cast<int>(std::floor(box.lx / min_cell)));
  ny_ = std::max(1, static_cast<int>(std::floor(box.ly / min_cell)));
  cx_ = box.lx / nx_;
  cy_ = box.ly / ny_;
  cz_ = min_cell;
  box_ = box;
  layers_ = 0;
  count_ = 0;
  capacity_ = kInitialCapacity;
  slots_.clear();
  counts_.clear();
  cell_of_.clear();
  slot_of_.clear();
}

int CellList::layerOf(double z) const {
  if (!(z > 0)) return 0;
  const double k = std::floor(z / cz_);
  // Far above anything stored, the exact index is irrelevant; keep it representable.
  return k > 1e9 ? 1000000000 : static_cast<int>(k);
}

int CellList::columnRange(double x, double r, double width, int n, int* out) {
  const long long lo = static_cast<long long>(std::floor((x - r) / width));
  const long long hi = static_cast<long long>(std::floor((x + r) / width));
  if (hi - lo + 1 >= n) {
    if (n > kMaxSpan)
      throw std::invalid_argument("cell list: search radius " + std::to_string(r) + " spans more than " +
                                  std::to_string(kMaxSpan) + " cells");
    for (int i = 0; i < n; ++i) out[i] = i;
    return n;
  }
  if (hi - lo + 1 > kMaxSpan)
    throw std::invalid_argument("cell list: search radius " + std::to_string(r) + " spans more than " +
                                std::to_string(kMaxSpan) + " cells");
  int m = 0;
  for (long long i = lo; i <= hi; ++i) {
    long long w = i % n;
    if (w < 0) w += n;
    out[m++] = static_cast<int>(w);
  }
  return m;
}

std::size_t CellList::cellOf(const Vec3& p) {
  const int layer = layerOf(p.z());
  if (static_cast<std::size_t>(layer) >= layers_) {
    layers_ = static_cast<std::size_t>(layer) + 1;
    const std::size_t cells = layers_ * static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
    counts_.resize(cells, 0);
    slots_.resize(cells * static_cast<std::size_t>(capacity_), -1);
  }
  auto column = [](double x, double width, int n) {
    long long i = static_cast<long long>(std::floor(x / width)) % n;
    if (i < 0) i += n;
    return static_cast<int>(i);
  };
  return cellIndex(column(p.x(), cx_, nx_), column(p.y(), cy_, ny_), layer);
}

bool CellList::contains(int id) const {
  return id >= 0 && static_cast<std::size_t>(id) < cell_of_.size() && cell_of_[static_cast<std::size_t>(id)] >= 0;
}

void CellList::growCapacity() {
  // Only reached if spheres overlap far beyond any tolerance; kept so that nothing is ever lost.
  const auto old = static_cast<std::size_t>(capacity_), now = 2 * old;
  std::vector<int> grown(counts_.size() * now, -1);
  for (std::size_t c = 0; c < counts_.size(); ++c)
    std::copy_n(slots_.begin() + static_cast<std::ptrdiff_t>(c * old), counts_[c],
                grown.begin() + static_cast<std::ptrdiff_t>(c * now));
  slots_ = std::move(grown);
  capacity_ = static_cast<int>(now);
}

void CellList::insert(int id, const Vec3& p) {
  if (id < 0) throw std::invalid_argument("cell list: negative sphere id " + std::to_string(id));
  if (contains(id)) throw std::invalid_argument("cell list: sphere " + std::to_string(id) + " is already stored");
  if (!p.allFinite()) throw InvalidGeometry("cell list: sphere " + std::to_string(id) + " has a non-finite position");
  const auto uid = static_cast<std::size_t>(id);
  if (uid >= cell_of_.size()) {
    cell_of_.resize(uid + 1, -1);
    slot_of_.resize(uid + 1, -1);
  }
  const std::size_t cell = cellOf(p);
  if (counts_[cell] == capacity_) growCapacity();
  const int slot = counts_[cell]++;
  cell_of_[uid] = static_cast<long long>(cell);
  slot_of_[uid] = slot;
  slots_[cell * static_cast<std::size_t>(capacity_) + static_cast<std::size_t>(slot)] = id;
  ++count_;
}

void CellList::remove(int id) {
  if (!contains(id)) throw std::invalid_argument("cell list: sphere " + std::to_string(id) + " is not stored");
  const auto uid = static_cast<std::size_t>(id);
  const auto cell = static_cast<std::size_t>(cell_of_[uid]);
  int* first = slots_.data() + cell * static_cast<std::size_t>(capacity_);
  const int slot = slot_of_[uid];
  const int last = first[--counts_[cell]];
  first[slot] = last;
  slot_of_[static_cast<std::size_t>(last)] = slot;
  first[counts_[cell]] = -1;
  cell_of_[uid] = -1;
  slot_of_[uid] = -1;
  --count_;
}

void CellList::move(int id, const Vec3& p) {
  if (!contains(id)) throw std::invalid_argument("cell list: sphere " + std::to_string(id) + " is not stored");
  if (!p.allFinite())
    throw InvalidGeometry("cell list: sphere " + std::to_string(id) + " moved to a non-finite position");
  if (static_cast<long long>(cellOf(p)) == cell_of_[static_cast<std::size_t>(id)]) return;
  remove(id);
  insert(id, p);
}

}  // namespace arches
