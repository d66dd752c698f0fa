// The wall clock the bridge stamps messages with: microseconds since the Unix epoch, the unit
// of every LCM message's `utime` (msgs/README.md). One definition for the bridge and its tests.
#pragma once

#include <chrono>
#include <cstdint>

namespace recoat::bridge {

inline std::int64_t wall_utime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace recoat::bridge
