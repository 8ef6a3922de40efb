// The sequential deposit: N spheres dropped one at a time from just above the packing at random
// (x, y), each falling and rolling (unbounded path) to rest on three supports or the floor.
// No sphere moves once another is dropped, so no mutual stabilisation is possible. The k-th
// sphere dropped is mobile sphere k; the base spheres, built first, are N .. N+B-1.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "arches/generator/Base.h"
#include "arches/generator/DropAndRoll.h"
#include "arches/generator/Packing.h"
#include "arches/v1/configuration.pb.h"

namespace arches::generator {

struct SequentialParameters {
  std::size_t n = 2200;
  PeriodicBox box{6.0, 6.0};
  double sigma = 1.0;
  std::uint64_t seed = 1;
  BaseOptions base;
  DropAndRollOptions drop;
  // Height above the current top sphere centre at which a sphere is released (units of σ).
  // Any positive value is equivalent to "from high above": the fall is vertical until the
  // first contact.
  double release_gap = 1.0;
  std::string run_id;  // empty: derived from the seed and parameters (so output is reproducible)
};

struct DepositResult {
  Packing packing;
  std::vector<SupportIds> supports;  // one per mobile sphere, by id
  BaseReport base;
  std::size_t unstable = 0;    // spheres that hit the segment limit
  std::size_t segments = 0;    // analytic segments over the whole deposit
  std::size_t degenerate = 0;  // segments with a degenerate active set (TurnResult::degenerate)
  double path_length = 0;
};

// progress(done, total) is called every `progress_every` spheres and at the end.
using DepositProgress = std::function<void(std::size_t done, std::size_t total)>;

// Throws InvalidGeometry on bad parameters (the message names the value).
DepositResult runSequentialDeposit(const SequentialParameters& params, const DepositProgress& progress = {},
                                   std::size_t progress_every = 0);

// Every parameter of the run as "name" -> "value" (GenerationInfo.parameters).
std::map<std::string, std::string> describe(const SequentialParameters& params);
std::string defaultRunId(const SequentialParameters& params);

v1::Configuration toConfiguration(const SequentialParameters& params, const DepositResult& result);

// Runs a deposit and hands the finished configuration to `sink` (a file, later a socket).
using ConfigurationSink = std::function<void(const v1::Configuration&)>;
DepositResult runSequential(const SequentialParameters& params, const ConfigurationSink& sink,
                            const DepositProgress& progress = {}, std::size_t progress_every = 0);

}  // namespace arches::generator
