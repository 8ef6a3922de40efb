// Cell list for neighbour search: cells at least σ wide, periodic in x and y, and a column
// grid in z that grows upward on demand (layer k holds 0 <= z - kσ' < σ'; z < 0 goes to layer 0).
//
// Usage: CellList cells(packing.box(), packing.sigma()); cells.insert(id, p) for every sphere;
// cells.move(id, p) after a sphere moves (O(1) when it stays in its cell); cells.remove(id).
// forEachNear(p, r, f) calls f(id) for a superset of the ids within distance r of p (callers
// test the true distance with PeriodicBox::minimumImage); forEachInLayer(k, p, r, f) does the same
// restricted to one z layer, which lets a falling sphere scan downward and stop early.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <vector>

#include "arches/core/PeriodicBox.h"

namespace arches {

class CellList {
 public:
  // min_cell >= σ is the smallest allowed cell side (x, y, z).
  CellList(PeriodicBox box, double min_cell);
  // Empty, for box and min_cell as the constructor takes them, keeping the storage already
  // allocated: a list rebuilt for every configuration of a stream allocates nothing once warm.
  void reset(PeriodicBox box, double min_cell);

  void insert(int id, const Vec3& p);
  void remove(int id);
  void move(int id, const Vec3& p);
  bool contains(int id) const;
  std::size_t size() const { return count_; }

  int layerOf(double z) const;
  int layerCount() const { return static_cast<int>(layers_); }
  double layerHeight() const { return cz_; }

  template <class F>
  void forEachInLayer(int layer, const Vec3& p, double radius, F&& f) const {
    if (layer < 0 || layer >= static_cast<int>(layers_)) return;
    int ix[kMaxSpan], iy[kMaxSpan];
    const int nxs = columnRange(p.x(), radius, cx_, nx_, ix);
    const int nys = columnRange(p.y(), radius, cy_, ny_, iy);
    visitColumns(layer, layer, ix, nxs, iy, nys, f);
  }

  template <class F>
  void forEachNear(const Vec3& p, double radius, F&& f) const {
    if (layers_ == 0) return;
    const int lo = std::max(0, layerOf(p.z() - radius));
    const int hi = std::min(static_cast<int>(layers_) - 1, layerOf(p.z() + radius));
    if (lo > hi) return;
    // The columns are the same in every layer: find them once.
    int ix[kMaxSpan], iy[kMaxSpan];
    const int nxs = columnRange(p.x(), radius, cx_, nx_, ix);
    const int nys = columnRange(p.y(), radius, cy_, ny_, iy);
    visitColumns(lo, hi, ix, nxs, iy, nys, f);
  }

 private:
  static constexpr int kMaxSpan = 64;
  // Slots per cell before the storage doubles: a cell of side σ holds at most 8 centres of
  // non-overlapping spheres (the cube's corners), and the packings' cells (≈ σ) hold 0–3.
  static constexpr int kInitialCapacity = 8;
  // Room for the ids gathered from a block of cells, one cell's slots of overshoot included.
  static constexpr int kGatherRoom = 1024;
  // Calls f(id) for every id in layers lo..hi of the given columns, layer by layer, y, then x,
  // each cell in slot order. A cell holds 0–3 spheres at random, so looping cell by cell made
  // every loop exit a coin toss (the most mispredicted branches of the drop and roll's searches);
  // instead each cell's whole slot block is copied into a buffer and the write position advances
  // by its count, without a branch, and then one loop runs over the gathered ids.
  template <class F>
  void visitColumns(int lo, int hi, const int* ix, int nxs, const int* iy, int nys, F& f) const {
    const long long cells = static_cast<long long>(hi - lo + 1) * nxs * nys;
    if (capacity_ == kInitialCapacity && (cells + 1) * kInitialCapacity <= kGatherRoom) {
      int gathered[kGatherRoom];
      int n = 0;
      for (int k = lo; k <= hi; ++k)
        for (int b = 0; b < nys; ++b)
          for (int a = 0; a < nxs; ++a) {
            const std::size_t c = cellIndex(ix[a], iy[b], k);
            std::memcpy(gathered + n, slots_.data() + c * kInitialCapacity, sizeof(int) * kInitialCapacity);
            n += counts_[c];
          }
      for (int i = 0; i < n; ++i) f(gathered[i]);
      return;
    }
    for (int k = lo; k <= hi; ++k)
      for (int b = 0; b < nys; ++b)
        for (int a = 0; a < nxs; ++a) {
          const std::size_t c = cellIndex(ix[a], iy[b], k);
          const int* first = slots_.data() + c * static_cast<std::size_t>(capacity_);
          for (int i = 0; i < counts_[c]; ++i) f(first[i]);
        }
  }
  // Distinct periodic column indices covering [x - r, x + r]; returns how many.
  static int columnRange(double x, double r, double width, int n, int* out);
  std::size_t cellIndex(int ix, int iy, int layer) const {
    return (static_cast<std::size_t>(layer) * static_cast<std::size_t>(ny_) + static_cast<std::size_t>(iy)) *
               static_cast<std::size_t>(nx_) +
           static_cast<std::size_t>(ix);
  }
  std::size_t cellOf(const Vec3& p);
  void growCapacity();

  PeriodicBox box_;
  int nx_, ny_;
  double cx_, cy_, cz_;
  std::size_t layers_ = 0;
  std::size_t count_ = 0;
  // Cell c's ids are slots_[c·capacity_ .. c·capacity_ + counts_[c]), in insertion order except
  // that a removal moves the cell's last id into the hole.
  int capacity_ = kInitialCapacity;
  std::vector<int> slots_;
  std::vector<int> counts_;
  // Where each id sits: its cell and its slot inside the cell (for O(1) removal).
  std::vector<long long> cell_of_;
  std::vector<int> slot_of_;
};

}  // namespace arches
