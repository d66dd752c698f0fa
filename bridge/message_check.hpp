// Decoding and checking one printer message on its own (no job state): the first gate of the
// bridge. A message that fails here is rejected with a reason and a one-line detail that says
// which field was wrong and how; the bridge logs it as an event and keeps running.
//
// What depends on the job (layer order, the open pass, which job) is job_tracker.hpp's.
// The valid ranges are the ones written beside each field in msgs/*.lcm.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>

#include <recoat_msgs/lcmt_layer_command.hpp>
#include <recoat_msgs/lcmt_recoater_speed.hpp>
#include <recoat_msgs/lcmt_recoater_vibration.hpp>

namespace recoat::bridge {

// Why a message was rejected. The names (reject_reason_name) are what the log, the status and
// `recoat replay --json` report, so they are part of the interface (docs/cli.md).
enum class RejectReason : std::uint8_t {
  undecodable,         // the bytes do not decode as the channel's type (garbage, truncated)
  unknown_channel,     // a channel the bridge does not take
  not_finite,          // NaN or inf in a number
  out_of_range,        // a value outside its valid range
  bad_job_id,          // empty, longer than 64 characters, or not printable ASCII
  stale_timestamp,     // utime too far from the time the message was received
  wrong_job,           // a set-point or pass end for another job than the one whose pass is open
  wrong_layer,         // a set-point for a layer that is neither the open nor the next one
  duplicate_layer,     // a layer already passed (or its PASS_START repeated)
  out_of_order_layer,  // a layer older than the last one passed
  skipped_layer,       // a layer after a gap (the layers between are missing)
  pass_not_open,       // a PASS_END without its PASS_START
  too_many_setpoints,  // more distinct stretches in one pass than the model takes (kMaxSegments); keep last
};
inline constexpr int kRejectReasonCount = static_cast<int>(RejectReason::too_many_setpoints) + 1;

const char* reject_reason_name(RejectReason reason);

// A job id the bridge takes: 1 to 64 printable ASCII characters, no spaces (it names rows and
// chart files). What a sender (the demo printer) must also keep to.
bool job_id_ok(std::string_view id);

using PrinterMessage = std::variant<recoat_msgs::lcmt_recoater_speed, recoat_msgs::lcmt_recoater_vibration,
                                    recoat_msgs::lcmt_layer_command>;

struct CheckLimits {
  // A message's utime may differ from its receive time by this much (clock offset between
  // controller and bridge plus transport delay). Printer and bridge share a machine network;
  // 5 s is generous for NTP-synchronised clocks and still catches a replayed or frozen stamp.
  double stale_after_s = 5.0;
};

struct CheckedMessage {
  bool ok = false;
  RejectReason reason = RejectReason::undecodable;
  std::string detail;          // when !ok: what was wrong and where
  PrinterMessage message;      // when ok (and for undecodable: default-constructed)
  std::string job_id;          // when decoded (for the event record)
  std::int32_t layer = -1;
  std::int64_t utime = 0;
};

// Decodes `size` bytes received on `channel` at `received_utime` and checks every field.
CheckedMessage decode_and_check(std::string_view channel, const void* data, std::size_t size,
                                std::int64_t received_utime, const CheckLimits& limits = {});

}  // namespace recoat::bridge
