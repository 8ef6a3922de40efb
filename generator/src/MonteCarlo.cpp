// MonteCarlo: Metropolis trial moves of single spheres under gravity and non-overlap.
#include "arches/generator/MonteCarlo.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace arches::generator {

bool metropolisAccepts(double u, double x) {
  // Taylor bounds 1 − x + x²/2 − x³/6 <= exp(−x) <= 1 − x + x²/2 (x >= 0) decide whenever u is
  // clear of them by far more than the rounding of either side, so the answer is the one
  // u < std::exp(−x) gives, bit for bit; exp is paid only in the band between, which at the
  // compression's steps (x < 1) holds about one uphill trial in 80.
  constexpr double kMargin = 1e-12;
  const double upper = 1 - x + 0.5 * x * x;
  if (u >= upper + kMargin) return false;
  const double lower = upper - x * x * x / 6;
  if (u < lower - kMargin) return true;
  return u < std::exp(-x);
}

void validate(const MonteCarloOptions& o) {
  if (o.sweeps < 0) throw InvalidGeometry("Monte Carlo sweeps " + std::to_string(o.sweeps) + " must not be negative");
  if (!(o.temperature > 0))
    throw InvalidGeometry("Monte Carlo temperature " + std::to_string(o.temperature) + " must be positive");
  if (!(o.target_acceptance > 0 && o.target_acceptance < 1))
    throw InvalidGeometry("Monte Carlo target acceptance " + std::to_string(o.target_acceptance) +
                          " must lie in (0, 1)");
  if (!(o.min_step > 0 && o.min_step <= o.max_step && o.max_step <= 1))
    throw InvalidGeometry("Monte Carlo step bounds [" + std::to_string(o.min_step) + ", " + std::to_string(o.max_step) +
                          "] σ must satisfy 0 < min <= max <= 1");
  if (o.slabs != 0 && (o.slabs < 2 || o.slabs % 2 != 0 || o.slabs > kMaxSlabs))
    throw InvalidGeometry("Monte Carlo slab count " + std::to_string(o.slabs) +
                          " must be 0 (the whole box) or even, in [2, " + std::to_string(kMaxSlabs) + "]");
  if (o.threads < 1 || o.threads > WorkerTeam::kMaxThreads)
    throw InvalidGeometry("Monte Carlo thread count " + std::to_string(o.threads) + " must lie in [1, " +
                          std::to_string(WorkerTeam::kMaxThreads) + "]");
  if (!(o.initial_step >= o.min_step && o.initial_step <= o.max_step))
    throw InvalidGeometry("Monte Carlo initial step " + std::to_string(o.initial_step) +
                          " σ lies outside the step bounds");
}

MonteCarlo::MonteCarlo(Packing& packing, CellList& cells)
    : packing_(packing), cells_(cells), sigma_(packing.sigma()), sigma2_(packing.sigma() * packing.sigma()) {}

bool MonteCarlo::overlaps(int self, const Vec3& p) const {
  if (cells_stale_) throw std::logic_error("MonteCarlo::overlaps called while the cell list is being updated");
  bool hit = false;
  cells_.forEachNear(p, sigma_, [&](int id) {
    if (hit || id == self) return;
    hit = packing_.box().minimumImage(packing_.position(id) - p).squaredNorm() < sigma2_;
  });
  return hit;
}

void MonteCarlo::syncCells() {
  if (!cells_stale_) return;
  const std::size_t n_mobile = packing_.mobileCount();
  for (std::size_t i = 0; i < n_mobile; ++i) cells_.move(static_cast<int>(i), packing_.position(static_cast<int>(i)));
  cells_stale_ = false;
}

namespace {

// The low 21 bits of v moved to every third bit (bit k to bit 3k), so that interleaving three
// cell coordinates gives the cell's position along a Z-order (Morton) curve.
std::uint64_t spreadBy3(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

}  // namespace

void MonteCarlo::orderVisits() {
  // Cells of one diameter, taken along the curve: consecutive visits stay in one neighbourhood,
  // whose positions and lists the caches then hold. Ties (one cell) go by id.
  const std::size_t n_mobile = packing_.mobileCount();
  std::vector<std::pair<std::uint64_t, std::uint32_t>> by_code(n_mobile);
  const auto cell = [&](double x) {
    return static_cast<std::uint64_t>(std::clamp(std::floor(x / sigma_), 0.0, double{0x1fffff}));
  };
  for (std::size_t m = 0; m < n_mobile; ++m) {
    const Vec3& p = packing_.position(static_cast<int>(m));
    by_code[m] = {spreadBy3(cell(p.x())) | spreadBy3(cell(p.y())) << 1 | spreadBy3(cell(p.z())) << 2,
                  static_cast<std::uint32_t>(m)};
  }
  std::sort(by_code.begin(), by_code.end());
  visit_order_.resize(n_mobile);
  for (std::size_t k = 0; k < n_mobile; ++k) visit_order_[k] = by_code[k].second;
}

void MonteCarlo::buildNeighbours(double step) {
  syncCells();
  const std::size_t n_mobile = packing_.mobileCount();
  // The skin keeps rebuilds to one every one or two hundred sweeps at the adapted steps. The
  // scan stops at the contact shell plus twice the largest displacement, so a wider skin costs
  // little per trial; 0.45σ beat 0.3σ and 0.6σ on the dense presets (docs/shaking.md, "Cost").
  skin_ = 0.45 * sigma_ + 4 * std::sqrt(3.0) * step * sigma_;
  const double reach = sigma_ + skin_, reach2 = reach * reach, reach2_margin = reach2 * (1 + 1e-6);
  const PeriodicXY period(packing_.box());
  reference_.resize(n_mobile);
  // With a team (slabs), each thread lists a range of spheres; the ranges are joined in order,
  // so the lists are the same however many build them.
  const std::size_t n_chunks = team_ && n_mobile > 0 ? static_cast<std::size_t>(team_->size()) : 1;
  build_chunks_.resize(n_chunks);
  // The first range is built in the lists' own storage and the others appended to it, so the
  // lists are held about once, not twice.
  neighbours_.swap(build_chunks_[0].neighbours);
  // Curve sweeps visit the spheres along the curve, so their lists are laid out in that order:
  // consecutive visits then read consecutive memory. A list is found by first_[id] and ends at
  // its sentinel, so the layout changes nothing else.
  const bool along_curve = curve_sweeps_ && visit_order_.size() == n_mobile;
  const auto sphereAt = [&](std::size_t k) { return along_curve ? visit_order_[k] : k; };
  const auto buildChunk = [&](std::size_t c) {
    BuildChunk& chunk = build_chunks_[c];
    chunk.neighbours.clear();
    chunk.first.clear();
    for (std::size_t k = n_mobile * c / n_chunks; k < n_mobile * (c + 1) / n_chunks; ++k) {
      const std::size_t m = sphereAt(k);
      const int id = static_cast<int>(m);
      const Vec3& p = packing_.position(id);
      reference_[m] = p;
      chunk.first.push_back(static_cast<std::uint32_t>(chunk.neighbours.size()));
      chunk.by_distance.clear();
      cells_.forEachNear(p, reach, [&](int j) {
        if (j == id) return;
        // Most candidates of the cells lie beyond reach: reject those branch-free first, with a
        // margin far above rounding; the survivors get the exact distance the list keeps.
        if (squaredSeparationNear(packing_.position(j), p, period) > reach2_margin) return;
        const double d2 = packing_.box().minimumImage(packing_.position(j) - p).squaredNorm();
        if (d2 <= reach2) chunk.by_distance.emplace_back(d2, j);
      });
      // Nearest first: most rejected trials hit one of the closest spheres, so the overlap test
      // stops after a check or two instead of half the list. Ties by id keep the order exact.
      std::sort(chunk.by_distance.begin(), chunk.by_distance.end());
      for (const auto& [d2, j] : chunk.by_distance) {
        // Rounded down to a float, so the stored distance never exceeds the true one.
        float lower = static_cast<float>(d2);
        if (static_cast<double>(lower) > d2) lower = std::nextafter(lower, 0.0f);
        chunk.neighbours.push_back({j, lower});
      }
      chunk.neighbours.push_back({-1, std::numeric_limits<float>::infinity()});  // ends every scan
    }
  };
  if (n_chunks > 1)
    team_->run(n_chunks, buildChunk);
  else
    buildChunk(0);
  std::size_t total = 0;
  for (const BuildChunk& chunk : build_chunks_) total += chunk.neighbours.size();
  if (total > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("Monte Carlo: " + std::to_string(total) + " neighbour entries exceed 32-bit offsets");
  neighbours_.swap(build_chunks_[0].neighbours);
  first_.resize(n_mobile + 1);
  std::size_t k = 0;
  for (std::size_t c = 0; c < n_chunks; ++c) {
    BuildChunk& chunk = build_chunks_[c];
    const auto shift = static_cast<std::uint32_t>(c == 0 ? 0 : neighbours_.size());
    for (const std::uint32_t f : chunk.first) first_[sphereAt(k++)] = f + shift;
    if (c > 0) {
      neighbours_.insert(neighbours_.end(), chunk.neighbours.begin(), chunk.neighbours.end());
      chunk.neighbours = {};
      chunk.first = {};
    }
  }
  first_[n_mobile] = static_cast<std::uint32_t>(neighbours_.size());
  max_displacement_ = 0;
  max_displacement2_ = 0;
  built_ = true;
}

template <bool kOwnCopy>
inline bool MonteCarlo::overlapsNeighbour(std::size_t m, const Vec3& p, float cut2) const {
  // Stored positions are wrapped into the box and p is within a step of one, so every
  // separation lies within (−1.5 L, 1.5 L), as squaredSeparationNear needs.
  const PeriodicXY period(packing_.box());
  // The list ends in a sentinel whose reference distance is infinite, so the reach test alone
  // ends the scan: the list is sorted by reference distance, and from there on nothing can be
  // reached.
  for (const Neighbour* k = neighbours_.data() + first_[m]; k->reference_distance2 < cut2; ++k) {
    const Vec3& q = kOwnCopy ? own_positions_[static_cast<std::size_t>(k->id)].p : packing_.position(k->id);
    if (squaredSeparationNear(q, p, period) < sigma2_) return true;
  }
  return false;
}

SweepCount MonteCarlo::sweep(Random& random, double step, double temperature) {
  // A lone sweep (the cycle's randomisation, at a step several times the compression's) is
  // cheaper on the cell list than building Verlet lists with a skin for that step, which the
  // compression would then carry for hundreds of sweeps; the decisions are the same.
  syncCells();
  const SweepCount count = runSweep(random, step, temperature, NeighbourSource::Cells);
  if (count.accepted > 0) built_ = false;  // the lists no longer know where the spheres are
  return count;
}

SweepCount MonteCarlo::runSweep(Random& random, double step, double temperature, NeighbourSource source) {
  TrialStream stream(random);
  stream.n_visits = packing_.mobileCount();
  stream.trials = stream.n_visits;
  const bool lists = source == NeighbourSource::VerletLists;
  if (lists && curve_sweeps_) {
    stream.visits = visit_order_.data();
    stream.in_order = true;
  }
  stream.max_displacement = max_displacement_;
  stream.max_displacement2 = max_displacement2_;
  if (lists)
    runTrials<true, false, false>(stream, step, temperature);
  else
    runTrials<false, false, false>(stream, step, temperature);
  max_displacement_ = stream.max_displacement;
  max_displacement2_ = stream.max_displacement2;
  random = stream.random;
  return stream.count;
}

bool MonteCarlo::listsStale(double max_displacement, double step) const {
  return !built_ || 2 * max_displacement + std::sqrt(3.0) * step * sigma_ >= skin_;
}

int MonteCarlo::Slab::of(double coordinate) const {
  double u = coordinate - offset;  // both in [0, length)
  if (u < 0) u += length;
  return std::min(static_cast<int>(u * per_length), count - 1);
}

template <bool kLists, bool kSlab, bool kOwnCopy>
bool MonteCarlo::runTrials(TrialStream& stream, double step, double temperature) {
  // A local copy keeps the generator's state in registers across the loop (written back below).
  // So are the counts: a stream's fields may share a cache line with another thread's stream.
  Random random = stream.random;
  SweepCount count = stream.count;
  const std::size_t n_trials = stream.trials;
  if (stream.done >= n_trials || stream.n_visits == 0) {
    stream.done = n_trials;
    return true;
  }
  const auto n_visits_real = static_cast<double>(stream.n_visits);
  const std::uint32_t* const visits = stream.visits;
  const bool in_order = stream.in_order;
  const Slab slab = stream.slab;
  const double floor_z = sigma_ / 2;
  const double width = 2 * step * sigma_;
  const bool thermal = std::isfinite(temperature);
  const double reach = std::sqrt(3.0) * step * sigma_;  // farthest a trial can land
  const double lx = packing_.box().lx, ly = packing_.box().ly;
  const double hx = lx / 2, hy = ly / 2;
  double max_displacement = stream.max_displacement, max_displacement2 = stream.max_displacement2;
  // A trial centre is within max d + reach of its sphere's reference position and a neighbour
  // within max d of its own, so a neighbour whose reference distance is at least
  // σ + 2·max d + reach cannot overlap it (triangle inequality; the factor covers rounding).
  // Right after a rebuild that is the contact shell only, instead of the whole skin.
  // The scan compares it with the float reference distances, so it is kept as the smallest float
  // not below it: for a float r, r < that ⟺ r < the double, so the scan stops where it did.
  const auto cutFor = [&](double max_d) {
    const double cut = sigma_ + 2 * max_d + reach;
    const double cut2_exact = cut * cut * (1 + 1e-9);
    float cut2_float = static_cast<float>(cut2_exact);
    if (static_cast<double>(cut2_float) < cut2_exact)
      cut2_float = std::nextafter(cut2_float, std::numeric_limits<float>::infinity());
    return cut2_float;
  };
  float cut2 = cutFor(max_displacement);
  // The lists are rebuilt when the largest displacement since the build could let a trial reach
  // past the skin; that only changes when a move sets a new largest displacement.
  const auto stale = [&] { return !built_ || 2 * max_displacement + reach >= skin_; };
  bool rebuild_due = kLists && stale();
  // 53-bit uniform × n keeps the choice unbiased to far below anything measurable.
  // The product is non-negative, so truncation is the floor (and cheaper without SSE4.1).
  const auto visitAt = [&](std::size_t k) -> std::size_t { return visits ? visits[k] : k; };
  const auto positionOf = [&](int id) -> const Vec3& {
    if constexpr (kOwnCopy)
      return own_positions_[static_cast<std::size_t>(id)].p;
    else
      return packing_.position(id);
  };
  const auto draw = [&] { return visitAt(static_cast<std::size_t>(random.uniform() * n_visits_real)); };
  std::size_t mobile = 0;
  if (in_order)
    mobile = visitAt(stream.done);
  else
    mobile = stream.next_drawn ? stream.next : draw();
  bool completed = true;
  for (std::size_t trial = stream.done; trial < n_trials; ++trial) {
    if (rebuild_due) {
      if constexpr (kSlab) {
        // Another slab may be running: the caller rebuilds once every slab has stopped.
        stream.done = trial;
        stream.next = mobile;
        stream.next_drawn = true;
        completed = false;
        break;
      } else {
        buildNeighbours(step);
        max_displacement = max_displacement2 = 0;
        cut2 = cutFor(max_displacement);
        rebuild_due = stale();
      }
    }
    const std::size_t self_mobile = mobile;
    const int self = static_cast<int>(self_mobile);
    const Vec3& old = positionOf(self);
    // Drawn z, y, x: the order GCC gave the constructor's arguments when this was one expression
    // (an order C++ leaves unspecified), kept so that every earlier run's trajectory stays the same
    // and the stream no longer depends on the compiler.
    const double dz = (random.uniform() - 0.5) * width;
    const double dy = (random.uniform() - 0.5) * width;
    const double dx = (random.uniform() - 0.5) * width;
    const Vec3 d(dx, dy, dz);
    ++count.trials;
    Vec3 p = old + d;
    bool allowed = p.z() >= floor_z;
    if constexpr (kSlab) {
      // A move out of the slab is refused (the reverse move would be refused too).
      const double c =
          slab.axis == 0 ? PeriodicBox::wrapCoordinateNear(p.x(), lx) : PeriodicBox::wrapCoordinateNear(p.y(), ly);
      allowed = allowed && slab.of(c) == slab.index;
    }
    // The Metropolis test is cheaper than the overlap test, so it goes first; it draws a
    // number only for uphill moves, which keeps the stream a function of the state alone.
    if (allowed && thermal && d.z() > 0) allowed = metropolisAccepts(random.uniform(), d.z() / (temperature * sigma_));
    // This trial's numbers are all drawn, so the next trial's sphere is known: start loading
    // its list and position now, while this overlap test runs (random picks miss the cache).
    if (trial + 1 < n_trials) {
      mobile = in_order ? visitAt(trial + 1) : draw();
      __builtin_prefetch(&positionOf(static_cast<int>(mobile)));
      if (kLists) __builtin_prefetch(neighbours_.data() + first_[mobile]);
    }
    if (!allowed) continue;
    if (kLists ? overlapsNeighbour<kOwnCopy>(self_mobile, p, cut2) : overlaps(self, p)) continue;
    p.x() = PeriodicBox::wrapCoordinateNear(p.x(), lx);
    p.y() = PeriodicBox::wrapCoordinateNear(p.y(), ly);
    if constexpr (kOwnCopy)
      own_positions_[self_mobile].p = p;
    else
      packing_.setWrappedPosition(self, p);
    ++count.accepted;
    if constexpr (!kLists) {
      cells_.move(self, p);
      continue;
    } else {
      if constexpr (!kSlab) cells_stale_ = true;  // the cell list is brought up to date before anything reads it
      const Vec3& reference = reference_[self_mobile];
      const double mx = oneBoxImage(p.x() - reference.x(), lx, hx), my = oneBoxImage(p.y() - reference.y(), ly, hy);
      const double mz = p.z() - reference.z();
      const double moved2 = mx * mx + my * my + mz * mz;
      if (moved2 > max_displacement2) {
        max_displacement2 = moved2;
        max_displacement = std::sqrt(moved2);
        cut2 = cutFor(max_displacement);
        rebuild_due = stale();
      }
    }
  }
  if (completed) stream.done = n_trials;
  stream.max_displacement = max_displacement;
  stream.max_displacement2 = max_displacement2;
  stream.random = random;
  stream.count = count;
  return completed;
}

void MonteCarlo::copyOwnPositionsToPacking() {
  if (!team_) return;  // one thread moves the packing's own positions
  const std::size_t n_mobile = packing_.mobileCount();
  for (std::size_t m = 0; m < n_mobile; ++m) packing_.setWrappedPosition(static_cast<int>(m), own_positions_[m].p);
}

void MonteCarlo::runPhase(std::vector<TrialStream>& streams, double step, double temperature, double slab_width,
                          CompressionReport& report) {
  for (;;) {
    if (listsStale(max_displacement_, step)) {
      copyOwnPositionsToPacking();
      buildNeighbours(step);
    }
    cells_stale_ = true;  // set here: the streams may run at once
    for (TrialStream& s : streams) {
      s.max_displacement = max_displacement_;
      s.max_displacement2 = max_displacement2_;
    }
    // A list holds spheres within σ + skin at the build, and two spheres each move less than half
    // the skin before a rebuild, so a sphere more than σ + 2·skin away (a whole slab) is in no
    // list of it: concurrent slabs then read only what no other one writes.
    const bool concurrent = team_ && slab_width > sigma_ + 2 * skin_;
    std::vector<char> completed(streams.size(), 0);
    const auto runOne = [&](std::size_t i) {
      completed[i] = team_ ? runTrials<true, true, true>(streams[i], step, temperature)
                           : runTrials<true, true, false>(streams[i], step, temperature);
    };
    if (concurrent) {
      team_->run(streams.size(), runOne);
      ++report.concurrent_phases;
    } else {
      for (std::size_t i = 0; i < streams.size(); ++i) runOne(i);
      ++report.serial_phases;
    }
    bool all = true;
    for (std::size_t i = 0; i < streams.size(); ++i) {
      all = all && completed[i];
      if (streams[i].max_displacement2 > max_displacement2_) {
        max_displacement2_ = streams[i].max_displacement2;
        max_displacement_ = streams[i].max_displacement;
      }
    }
    if (all) return;
    copyOwnPositionsToPacking();
    buildNeighbours(step);
  }
}

CompressionReport MonteCarlo::compressInSlabs(Random& random, const MonteCarloOptions& options, double step) {
  CompressionReport report;
  const std::size_t n_mobile = packing_.mobileCount();
  const int k_slabs = options.slabs;
  if (options.threads > 1 && !team_) team_ = std::make_unique<WorkerTeam>(options.threads);
  slab_members_.resize(n_mobile);
  slab_start_.assign(static_cast<std::size_t>(k_slabs) + 1, 0);
  std::vector<std::uint16_t> slab_of_visit(n_mobile);
  const std::size_t n_chunks = team_ ? static_cast<std::size_t>(team_->size()) : 1;
  std::vector<std::size_t> chunk_counts(n_chunks * static_cast<std::size_t>(k_slabs));
  std::vector<TrialStream> streams;
  if (team_) {
    own_positions_.resize(packing_.size());
    for (std::size_t i = 0; i < packing_.size(); ++i) own_positions_[i].p = packing_.position(static_cast<int>(i));
  }
  for (int s = 0; s < options.sweeps; ++s) {
    // The sweep's cut: its axis alternates, its offset and the slabs' streams come from the
    // compression's stream, so the moves do not depend on how many threads run them.
    const std::uint64_t sweep_seed = random.bits();
    Slab slab;
    slab.axis = s % 2;
    slab.count = k_slabs;
    slab.length = slab.axis == 0 ? packing_.box().lx : packing_.box().ly;
    slab.per_length = k_slabs / slab.length;
    slab.offset = std::min(random.uniform() * slab.length, std::nextafter(slab.length, 0.0));
    // Each slab's spheres, in id order or along the curve: a stable counting sort, in chunks of
    // the visiting order that the team sorts at once (the result does not depend on the chunks).
    const auto visitAt = [&](std::size_t k) {
      return options.curve_sweeps ? visit_order_[k] : static_cast<std::uint32_t>(k);
    };
    const auto chunkBegin = [&](std::size_t c) { return n_mobile * c / n_chunks; };
    std::fill(chunk_counts.begin(), chunk_counts.end(), 0);
    const auto countChunk = [&](std::size_t c) {
      std::size_t* counts = chunk_counts.data() + c * static_cast<std::size_t>(k_slabs);
      for (std::size_t k = chunkBegin(c); k < chunkBegin(c + 1); ++k) {
        const Vec3& p = team_ ? own_positions_[visitAt(k)].p : packing_.position(static_cast<int>(visitAt(k)));
        const int slab_k = slab.of(slab.axis == 0 ? p.x() : p.y());
        slab_of_visit[k] = static_cast<std::uint16_t>(slab_k);
        ++counts[slab_k];
      }
    };
    const auto forEachChunk = [&](const auto& f) {
      if (team_)
        team_->run(n_chunks, f);
      else
        for (std::size_t c = 0; c < n_chunks; ++c) f(c);
    };
    forEachChunk(countChunk);
    std::size_t total = 0;  // chunk_counts becomes each chunk's first slot in each slab
    for (std::size_t k = 0; k < static_cast<std::size_t>(k_slabs); ++k) {
      slab_start_[k] = total;
      for (std::size_t c = 0; c < n_chunks; ++c) {
        const std::size_t n = chunk_counts[c * static_cast<std::size_t>(k_slabs) + k];
        chunk_counts[c * static_cast<std::size_t>(k_slabs) + k] = total;
        total += n;
      }
    }
    slab_start_[static_cast<std::size_t>(k_slabs)] = total;
    forEachChunk([&](std::size_t c) {
      std::size_t* next = chunk_counts.data() + c * static_cast<std::size_t>(k_slabs);
      for (std::size_t k = chunkBegin(c); k < chunkBegin(c + 1); ++k)
        slab_members_[next[slab_of_visit[k]]++] = visitAt(k);
    });
    SweepCount sweep;
    for (int colour = 0; colour < 2; ++colour) {
      streams.clear();
      for (int k = colour; k < k_slabs; k += 2) {
        TrialStream& t = streams.emplace_back(Random(deriveSeed(sweep_seed, static_cast<std::uint64_t>(k))));
        const std::size_t first = slab_start_[static_cast<std::size_t>(k)];
        t.visits = slab_members_.data() + first;
        t.n_visits = slab_start_[static_cast<std::size_t>(k) + 1] - first;
        t.trials = t.n_visits;
        t.in_order = options.curve_sweeps;
        t.slab = slab;
        t.slab.index = k;
      }
      runPhase(streams, step, options.temperature, slab.length / k_slabs, report);
      for (const TrialStream& t : streams) {
        sweep.trials += t.count.trials;
        sweep.accepted += t.count.accepted;
      }
    }
    report.moves.trials += sweep.trials;
    report.moves.accepted += sweep.accepted;
    report.last_acceptance = sweep.acceptance();
    if (options.adapt_step) {
      const double ratio = std::clamp(sweep.acceptance() / options.target_acceptance, 0.5, 1.5);
      step = std::clamp(step * ratio, options.min_step, options.max_step);
    }
  }
  copyOwnPositionsToPacking();
  syncCells();
  report.final_step = step;
  return report;
}

CompressionReport MonteCarlo::compress(Random& random, const MonteCarloOptions& options, double step) {
  CompressionReport report;
  step = std::clamp(step, options.min_step, options.max_step);
  curve_sweeps_ = options.curve_sweeps;
  if (curve_sweeps_) orderVisits();
  if (options.slabs > 0) return compressInSlabs(random, options, step);
  for (int s = 0; s < options.sweeps; ++s) {
    const SweepCount c = runSweep(random, step, options.temperature, NeighbourSource::VerletLists);
    report.moves.trials += c.trials;
    report.moves.accepted += c.accepted;
    report.last_acceptance = c.acceptance();
    if (options.adapt_step) {
      // Ratio rule: acceptance falls roughly in proportion to the step at these densities.
      const double ratio = std::clamp(c.acceptance() / options.target_acceptance, 0.5, 1.5);
      step = std::clamp(step * ratio, options.min_step, options.max_step);
    }
  }
  syncCells();
  report.final_step = step;
  return report;
}

}  // namespace arches::generator
