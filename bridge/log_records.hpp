// What the bridge writes to its SQLite log (job_log.hpp), as plain values.
//
// The bridge's message thread fills these and hands them to the log's writer thread through a
// bounded queue, so they own their strings and carry no pointers into LCM buffers. The tables
// they land in are documented in docs/database.md.
#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "firmware_model/predictor.hpp"

namespace recoat::bridge {

// One accepted printer message (RECOATER_SPEED, RECOATER_VIBRATION or LAYER_COMMAND), kept as
// received: table `commands`.
struct CommandRecord {
  std::int64_t received_utime = 0;  // when the bridge took it (the log's clock in a replay)
  std::int64_t utime = 0;           // the message's own timestamp
  std::string channel;
  std::string job_id;
  std::int32_t layer = -1;
  // The message's fields, by channel (unused ones stay 0 / empty):
  double speed_mm_s = 0;
  double frequency_Hz = 0;
  double amplitude_mm = 0;
  std::int32_t event = 0;           // LAYER_COMMAND: 1 PASS_START, 2 PASS_END
  double thickness_mm = 0;
  double silica_mass_fraction = 0;
  double pass_length_mm = 0;
  std::string sand_lot;
};

// A rejected or dropped message, a resynchronisation, a log failure...: table `events`.
struct EventRecord {
  std::int64_t received_utime = 0;
  std::string channel;              // empty when the event is not about one message
  std::string kind;                 // "rejected", "dropped", "resumed", "resynchronised", "log_error", ...
  std::string reason;               // for "rejected": the reason's name (validation.hpp), else a short tag
  std::string detail;               // one human line: what was wrong and where
  std::string job_id;               // when known
  std::int32_t layer = -1;          // when known
};

// One layer, from its pass to its prediction: tables `jobs` (created on first layer), `layers`
// and `predictions`, written in one transaction so a layer is in the log whole or not at all.
struct LayerRecord {
  std::string job_id;
  std::string sand_lot;
  firmware::LayerCommands commands;   // what was asked of the model (segments, thickness, mix)
  std::int64_t pass_start_utime = 0;
  std::int64_t pass_end_utime = 0;
  std::int64_t received_utime = 0;    // when the PASS_END was taken
  firmware::Prediction prediction;
  std::string model;                  // the predictor's name() and its calibration, e.g. "realtime"
  std::int64_t predicted_utime = 0;   // when the prediction was ready
};

using LogRecord = std::variant<CommandRecord, EventRecord, LayerRecord>;

}  // namespace recoat::bridge
