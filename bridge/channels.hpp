// The LCM channel names (ARCHITECTURE.md, "LCM channels"): part of the interface, so they are
// written once, here. Shadow mode rests on is_printer_channel(): the bridge must never publish
// on a channel the printer controller listens to as its own (lcm_publisher.hpp refuses).
#pragma once

#include <array>
#include <string_view>

namespace recoat::bridge {

inline constexpr char kSpeedChannel[] = "RECOATER_SPEED";           // printer -> bridge
inline constexpr char kVibrationChannel[] = "RECOATER_VIBRATION";   // printer -> bridge
inline constexpr char kLayerChannel[] = "LAYER_COMMAND";            // printer -> bridge
inline constexpr char kPredictionChannel[] = "POROSITY_PREDICTION"; // bridge -> anyone
inline constexpr char kStatusChannel[] = "RECOAT_BRIDGE_STATUS";    // bridge -> anyone

// The LCM URL the bridge and the demo printer use unless told otherwise: ttl=0, so nothing
// leaves the machine (TOOLCHAIN.md, network hygiene).
inline constexpr char kDefaultLcmUrl[] = "udpm://239.255.76.67:7667?ttl=0";

inline constexpr std::array<std::string_view, 3> kPrinterChannels = {kSpeedChannel, kVibrationChannel,
                                                                     kLayerChannel};

inline bool is_printer_channel(std::string_view channel) {
  for (auto c : kPrinterChannels)
    if (c == channel) return true;
  return false;
}

}  // namespace recoat::bridge
