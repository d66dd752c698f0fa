// Replay of an LCM log through the bridge (replay.hpp).
#include "bridge/replay.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <lcm/lcm-cpp.hpp>
#include <stdexcept>
#include <thread>

#include "bridge/channels.hpp"
#include "bridge/shadow_bridge.hpp"

namespace recoat::bridge {

ReplayResult replay_log(const std::string& path, ShadowBridge& bridge, const ReplaySettings& settings) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error("log " + path + ": no such file");
  const auto file_bytes = std::filesystem::file_size(path, ec);
  lcm::LogFile log(path, "r");
  if (!log.good()) throw std::runtime_error("log " + path + ": cannot be opened as an LCM log");

  ReplayResult result;
  const auto wall_start = std::chrono::steady_clock::now();
  std::int64_t first_ts = 0, last_ts = 0;
  long last_good_offset = 0;
  while (const lcm::LogEvent* event = log.readNextEvent()) {
    if (result.events == 0) first_ts = event->timestamp;
    last_ts = event->timestamp;
    ++result.events;
    last_good_offset = std::ftell(log.getFilePtr());
    ++result.per_channel[event->channel];
    if (settings.pace > 0) {
      const double offset_s = (event->timestamp - first_ts) * 1e-6 / settings.pace;
      std::this_thread::sleep_until(wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                     std::chrono::duration<double>(offset_s)));
    }
    if (!is_printer_channel(event->channel)) {
      ++result.other_events;
      continue;
    }
    ++result.printer_events;
    bridge.handle(event->channel, event->data, static_cast<std::size_t>(event->datalen), event->timestamp);
  }
  // readNextEvent() returns null at the end and at damage alike: tell them apart by where the
  // reading stopped.
  if (!ec && static_cast<std::uintmax_t>(last_good_offset) < file_bytes) {
    char text[200];
    std::snprintf(text, sizeof text, "log %s: damaged or truncated after event %lld (byte %ld of %ju); the %lld events before were replayed",
                  path.c_str(), static_cast<long long>(result.events), last_good_offset, file_bytes,
                  static_cast<long long>(result.events));
    result.damage = text;
    bridge.note(last_ts, "log_damaged", result.damage);
  }
  bridge.finish();
  result.recorded_s = (last_ts - first_ts) * 1e-6;
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace recoat::bridge
