// Replay of a logged print job: an LCM log file, as lcm-logger writes it, read with
// lcm::LogFile and handed event by event to the same ShadowBridge logic as live traffic, with
// each event's recorded timestamp as its receive time (so stale-timestamp checks judge the
// message against when the logger got it, not against today).
//
// As fast as possible (pace 0) or at the recorded pace times a factor. Events on channels
// that are not printer -> bridge (the bridge's own predictions and status, recorded beside
// them) are skipped and counted. A truncated or damaged log replays every whole event before
// the damage and then says where it stopped.
#pragma once

#include <cstdint>
#include <map>
#include <string>

namespace recoat::bridge {

class ShadowBridge;

struct ReplaySettings {
  double pace = 0;  // 0: as fast as possible; 1: recorded pace; 10: ten times faster
};

struct ReplayResult {
  std::int64_t events = 0;          // events read
  std::int64_t printer_events = 0;  // of them, handed to the bridge
  std::int64_t other_events = 0;    // on other channels, skipped
  double recorded_s = 0;            // first to last event, by the log's timestamps
  double wall_s = 0;                // the replay's own wall time, until every layer is predicted and logged
  std::map<std::string, std::int64_t> per_channel;  // events read, by channel
  std::string damage;               // empty, or where a damaged/truncated log stopped
};

// Throws std::runtime_error when the file cannot be opened as an LCM log.
ReplayResult replay_log(const std::string& path, ShadowBridge& bridge, const ReplaySettings& settings = {});

}  // namespace recoat::bridge
