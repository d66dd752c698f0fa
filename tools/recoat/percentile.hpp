// One definition of a percentile for every latency the project reports (`recoat bench`'s layer
// latency, `recoat replay`'s message handling, the bridge's flood test), so their p99s are the
// same statistic: the nearest rank, the smallest value with at least a share q of the values
// at or below it (Hyndman & Fan 1996, definition 1).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace recoat::cli {

// `sorted` ascending; 0 when empty.
inline double percentile_of_sorted(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0;
  const std::size_t k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  return sorted[std::min(sorted.size() - 1, k == 0 ? 0 : k - 1)];
}

inline double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return percentile_of_sorted(v, q);
}

}  // namespace recoat::cli
