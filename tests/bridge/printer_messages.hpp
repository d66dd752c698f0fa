// Test support: printer messages as the controller would encode them, for the bridge's tests.
#pragma once

#include <cstdint>
#include <lcm/lcm-cpp.hpp>
#include <string>
#include <string_view>
#include <vector>

#include <recoat_msgs/lcmt_layer_command.hpp>
#include <recoat_msgs/lcmt_recoater_speed.hpp>
#include <recoat_msgs/lcmt_recoater_vibration.hpp>

namespace recoat::bridge::test {

inline constexpr std::int64_t kT0 = 1765000000000000;  // a fixed epoch, µs

template <typename Message>
std::vector<std::uint8_t> encode(const Message& m) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

// Publishes an encoded message on `channel`, as a controller would.
template <typename Message>
void send(lcm::LCM& lcm, std::string_view channel, const Message& m) {
  auto bytes = encode(m);
  lcm.publish(std::string(channel), bytes.data(), static_cast<unsigned>(bytes.size()));
}

inline recoat_msgs::lcmt_recoater_speed speed(const std::string& job, int layer, double speed_mm_s, std::int64_t utime) {
  recoat_msgs::lcmt_recoater_speed m;
  m.utime = utime, m.job_id = job, m.layer = layer, m.speed_mm_s = speed_mm_s;
  return m;
}

inline recoat_msgs::lcmt_recoater_vibration vibration(const std::string& job, int layer, double f_Hz, double a_mm,
                                                      std::int64_t utime) {
  recoat_msgs::lcmt_recoater_vibration m;
  m.utime = utime, m.job_id = job, m.layer = layer, m.frequency_Hz = f_Hz, m.amplitude_mm = a_mm;
  return m;
}

inline recoat_msgs::lcmt_layer_command pass(const std::string& job, int layer, int event, std::int64_t utime,
                                            double thickness_mm = 0.28, double silica = 0.3,
                                            double pass_length_mm = 180) {
  recoat_msgs::lcmt_layer_command m;
  m.utime = utime, m.job_id = job, m.layer = layer, m.event = static_cast<std::int8_t>(event);
  m.thickness_mm = thickness_mm, m.sand_lot = "lot-A", m.silica_mass_fraction = silica;
  m.pass_length_mm = pass_length_mm;
  return m;
}

inline recoat_msgs::lcmt_layer_command pass_start(const std::string& job, int layer, std::int64_t utime) {
  return pass(job, layer, recoat_msgs::lcmt_layer_command::PASS_START, utime);
}
inline recoat_msgs::lcmt_layer_command pass_end(const std::string& job, int layer, std::int64_t utime) {
  return pass(job, layer, recoat_msgs::lcmt_layer_command::PASS_END, utime);
}

}  // namespace recoat::bridge::test
