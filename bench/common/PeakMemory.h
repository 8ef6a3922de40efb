// Peak resident memory of the benchmark process, reported as a counter by every benchmark.
#pragma once

#include <sys/resource.h>

namespace arches::bench {

inline double peakRssMegabytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux reports kilobytes
}

}  // namespace arches::bench
