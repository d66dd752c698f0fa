// The LCM channel names (ARCHITECTURE.md, "LCM channels"): part of the interface, so they are
// written once, here. Shadow mode rests on is_printer_channel(): the bridge must never publish
// on a channel the printer controller listens to as its own (lcm_publisher.hpp refuses).
#pragma once

#include <array>
#include <string_view>

namespace recoat::bridge {

inline constexpr std::string_view kSpeedChannel = "RECOATER_SPEED";           // printer -> bridge
inline constexpr std::string_view kVibrationChannel = "RECOATER_VIBRATION";   // printer -> bridge
inline constexpr std::string_view kLayerChannel = "LAYER_COMMAND";            // printer -> bridge
inline constexpr std::string_view kPredictionChannel = "POROSITY_PREDICTION"; // bridge -> anyone
inline constexpr std::string_view kStatusChannel = "RECOAT_BRIDGE_STATUS";    // bridge -> anyone

inline constexpr std::array<std::string_view, 3> kPrinterChannels = {kSpeedChannel, kVibrationChannel,
                                                                     kLayerChannel};

inline bool is_printer_channel(std::string_view channel) {
  for (auto c : kPrinterChannels)
    if (c == channel) return true;
  return false;
}

}  // namespace recoat::bridge
