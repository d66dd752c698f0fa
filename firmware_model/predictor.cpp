// Range and finiteness checks of a layer's commands (predictor.hpp).
#include "firmware_model/predictor.hpp"

#include <cmath>
#include <cstdio>

namespace recoat::firmware {
namespace {

// Writes "<where>value = <v> <why>" into message; always returns false. A message longer than
// the 95 characters the fixed buffer holds is cut, by design (GCC's truncation warning is off here).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-truncation"
bool reject(std::array<char, 96>& message, const char* where, const char* key, double v, const char* why) {
  std::snprintf(message.data(), message.size(), "%s%s = %g %s", where, key, v, why);
  return false;
}
#pragma GCC diagnostic pop

bool in_range(std::array<char, 96>& message, const char* where, const char* key, double v, double lo,
              double hi) {
  if (!std::isfinite(v)) return reject(message, where, key, v, "is not finite");
  if (v < lo || v > hi) {
    char why[48];
    std::snprintf(why, sizeof why, "is outside %g .. %g", lo, hi);
    return reject(message, where, key, v, why);
  }
  return true;
}

}  // namespace

bool check_commands(const LayerCommands& c, std::array<char, 96>& message) {
  message[0] = '\0';
  if (!in_range(message, "", "thickness_mm", c.thickness_mm, 0.05, 1.0)) return false;
  if (!in_range(message, "", "silica_mass_fraction", c.silica_mass_fraction, 0.0, 1.0)) return false;
  if (c.segment_count < 1 || c.segment_count > kMaxSegments) {
    std::snprintf(message.data(), message.size(), "segment_count = %d is outside 1 .. %d", c.segment_count,
                  kMaxSegments);
    return false;
  }
  for (int i = 0; i < c.segment_count; ++i) {
    char where[24];
    std::snprintf(where, sizeof where, "segment %d: ", i);
    const CommandSegment& s = c.segments[i];
    if (!in_range(message, where, "length_mm", s.length_mm, 1e-3, 1e4)) return false;
    if (!in_range(message, where, "speed_mm_s", s.speed_mm_s, 10.0, 1000.0)) return false;
    if (!in_range(message, where, "frequency_Hz", s.frequency_Hz, 0.0, 1000.0)) return false;
    if (!in_range(message, where, "amplitude_mm", s.amplitude_mm, 0.0, 1.0)) return false;
  }
  return true;
}

}  // namespace recoat::firmware
