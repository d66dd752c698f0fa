// The fitted tier's basis (calibration.hpp).
#include "firmware_model/calibration.hpp"

namespace recoat::firmware {

std::array<double, kFitTerms> fit_basis(const LayerCommands& c) {
  double L = 0, v = 0, gamma = 0;
  for (int i = 0; i < c.segment_count; ++i) {
    const CommandSegment& s = c.segments[i];
    const double w = 2 * 3.14159265358979323846 * s.frequency_Hz;
    L += s.length_mm;
    v += s.length_mm * s.speed_mm_s;
    gamma += s.length_mm * (s.amplitude_mm * 1e-3) * w * w / 9.81;
  }
  if (L > 0) {
    v /= L;
    gamma /= L;
  }
  const double vr = v / 160.0;
  return {1.0, vr, vr * vr, gamma, c.thickness_mm / 0.28, c.silica_mass_fraction};
}

}  // namespace recoat::firmware
