// Decoding and field checks of one printer message (message_check.hpp).
#include "bridge/message_check.hpp"

#include <cmath>
#include <cstdio>

#include "bridge/channels.hpp"

namespace recoat::bridge {

bool job_id_ok(std::string_view id) {
  if (id.empty() || id.size() > 64) return false;
  for (unsigned char c : id)
    if (c < 0x21 || c > 0x7e) return false;  // printable ASCII, no spaces: it names files and rows
  return true;
}

const char* reject_reason_name(RejectReason reason) {
  switch (reason) {
    case RejectReason::undecodable: return "undecodable";
    case RejectReason::unknown_channel: return "unknown_channel";
    case RejectReason::not_finite: return "not_finite";
    case RejectReason::out_of_range: return "out_of_range";
    case RejectReason::bad_job_id: return "bad_job_id";
    case RejectReason::stale_timestamp: return "stale_timestamp";
    case RejectReason::wrong_job: return "wrong_job";
    case RejectReason::wrong_layer: return "wrong_layer";
    case RejectReason::duplicate_layer: return "duplicate_layer";
    case RejectReason::out_of_order_layer: return "out_of_order_layer";
    case RejectReason::skipped_layer: return "skipped_layer";
    case RejectReason::pass_not_open: return "pass_not_open";
    case RejectReason::too_many_setpoints: return "too_many_setpoints";
  }
  return "undecodable";
}

namespace {

std::string format(const char* fmt, auto... args) {
  char text[256];
  std::snprintf(text, sizeof text, fmt, args...);
  return text;
}

// The first problem with one number, or an empty string: NaN/inf before range, because
// "nan is outside 10 .. 1000" would hide what the controller actually sent.
struct FieldCheck {
  CheckedMessage& out;
  std::string_view channel;
  bool number(const char* name, double value, double lo, double hi) {
    if (!std::isfinite(value)) {
      reject(RejectReason::not_finite, format("%s %s = %g is not finite", std::string(channel).c_str(), name, value));
      return false;
    }
    if (value < lo || value > hi) {
      reject(RejectReason::out_of_range,
             format("%s %s = %g is outside %g .. %g", std::string(channel).c_str(), name, value, lo, hi));
      return false;
    }
    return true;
  }
  void reject(RejectReason reason, std::string detail) {
    out.ok = false;
    out.reason = reason;
    out.detail = std::move(detail);
  }
};

template <typename Message>
bool decode_into(const void* data, std::size_t size, Message& message) {
  if (size > static_cast<std::size_t>(INT32_MAX)) return false;
  // decode() returns the bytes used, or < 0 for a wrong fingerprint or a short buffer. Trailing
  // bytes beyond the message are also refused: they mean the sender wrote something else.
  const int used = message.decode(data, 0, static_cast<int>(size));
  return used >= 0 && static_cast<std::size_t>(used) == size;
}

// Identity and timestamp, shared by the three types.
bool check_common(FieldCheck& check, const std::string& job_id, std::int32_t layer, std::int64_t utime,
                  std::int64_t received_utime, const CheckLimits& limits) {
  const std::string ch(check.channel);
  if (!job_id_ok(job_id)) {
    check.reject(RejectReason::bad_job_id,
                 format("%s job_id of %zu characters is not 1..64 printable ASCII", ch.c_str(), job_id.size()));
    return false;
  }
  if (layer < 0) {
    check.reject(RejectReason::out_of_range, format("%s layer = %d is negative", ch.c_str(), layer));
    return false;
  }
  const double age_s = static_cast<double>(received_utime - utime) * 1e-6;
  if (!(std::fabs(age_s) <= limits.stale_after_s)) {
    check.reject(RejectReason::stale_timestamp,
                 format("%s utime is %.3f s %s its receive time (limit %.1f s)", ch.c_str(), std::fabs(age_s),
                        age_s >= 0 ? "before" : "after", limits.stale_after_s));
    return false;
  }
  return true;
}

}  // namespace

CheckedMessage decode_and_check(std::string_view channel, const void* data, std::size_t size,
                                std::int64_t received_utime, const CheckLimits& limits) {
  CheckedMessage out;
  FieldCheck check{out, channel};
  const std::string ch(channel);
  auto undecodable = [&](const char* type) {
    check.reject(RejectReason::undecodable,
                 format("%s: %zu bytes do not decode as %s (garbage or truncated)", ch.c_str(), size, type));
    return out;
  };

  if (channel == kSpeedChannel) {
    recoat_msgs::lcmt_recoater_speed m;
    if (!decode_into(data, size, m)) return undecodable("lcmt_recoater_speed");
    out.job_id = m.job_id, out.layer = m.layer, out.utime = m.utime;
    if (!check_common(check, m.job_id, m.layer, m.utime, received_utime, limits)) return out;
    // 10 .. 1000 mm/s: msgs/lcmt_recoater_speed.lcm (firmware_model check_commands takes the same).
    if (!check.number("speed_mm_s", m.speed_mm_s, 10, 1000)) return out;
    out.message = std::move(m);
  } else if (channel == kVibrationChannel) {
    recoat_msgs::lcmt_recoater_vibration m;
    if (!decode_into(data, size, m)) return undecodable("lcmt_recoater_vibration");
    out.job_id = m.job_id, out.layer = m.layer, out.utime = m.utime;
    if (!check_common(check, m.job_id, m.layer, m.utime, received_utime, limits)) return out;
    if (!check.number("frequency_Hz", m.frequency_Hz, 0, 1000)) return out;
    if (!check.number("amplitude_mm", m.amplitude_mm, 0, 1)) return out;
    out.message = std::move(m);
  } else if (channel == kLayerChannel) {
    recoat_msgs::lcmt_layer_command m;
    if (!decode_into(data, size, m)) return undecodable("lcmt_layer_command");
    out.job_id = m.job_id, out.layer = m.layer, out.utime = m.utime;
    if (!check_common(check, m.job_id, m.layer, m.utime, received_utime, limits)) return out;
    if (m.event != recoat_msgs::lcmt_layer_command::PASS_START && m.event != recoat_msgs::lcmt_layer_command::PASS_END) {
      check.reject(RejectReason::out_of_range,
                   format("%s event = %d is neither PASS_START (1) nor PASS_END (2)", ch.c_str(), int(m.event)));
      return out;
    }
    if (!check.number("thickness_mm", m.thickness_mm, 0.05, 1)) return out;
    if (!check.number("silica_mass_fraction", m.silica_mass_fraction, 0, 1)) return out;
    // A pass is at most a few metres (the reference machine's is 1.8 m, ARCHITECTURE.md).
    if (!check.number("pass_length_mm", m.pass_length_mm, 1, 10000)) return out;
    if (m.sand_lot.size() > 64) {
      check.reject(RejectReason::out_of_range, format("%s sand_lot of %zu characters is over 64", ch.c_str(), m.sand_lot.size()));
      return out;
    }
    out.message = std::move(m);
  } else {
    check.reject(RejectReason::unknown_channel, format("channel %s is not one the bridge takes", ch.c_str()));
    return out;
  }
  out.ok = true;
  return out;
}

}  // namespace recoat::bridge
