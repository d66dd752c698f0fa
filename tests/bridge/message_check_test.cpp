// Tests of bridge/message_check: each bad message is refused with its own reason and a detail
// that names the field; good ones pass whole.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "bridge/message_check.hpp"
#include "tests/bridge/printer_messages.hpp"

using namespace recoat::bridge;
using namespace recoat::bridge::test;

namespace {
template <typename M>
CheckedMessage check(const char* channel, const M& m, std::int64_t received = kT0) {
  auto bytes = encode(m);
  return decode_and_check(channel, bytes.data(), bytes.size(), received);
}
}  // namespace

TEST_CASE("Well-formed printer messages pass the checks whole", "[bridge][message_check]") {
  auto s = check("RECOATER_SPEED", speed("job-1", 3, 160, kT0));
  REQUIRE(s.ok);
  CHECK(std::get<recoat_msgs::lcmt_recoater_speed>(s.message).speed_mm_s == 160);
  CHECK(s.job_id == "job-1");
  CHECK(s.layer == 3);
  CHECK(check("RECOATER_VIBRATION", vibration("job-1", 3, 0, 0, kT0)).ok);  // vibration off is valid
  CHECK(check("LAYER_COMMAND", pass_start("job-1", 0, kT0)).ok);
  CHECK(check("LAYER_COMMAND", pass_end("job-1", 0, kT0)).ok);
}

TEST_CASE("Garbage, truncated and over-long bytes are undecodable", "[bridge][message_check]") {
  const std::vector<std::uint8_t> garbage = {0xde, 0xad, 0xbe, 0xef, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  auto g = decode_and_check("RECOATER_SPEED", garbage.data(), garbage.size(), kT0);
  CHECK_FALSE(g.ok);
  CHECK(g.reason == RejectReason::undecodable);
  CHECK_THAT(g.detail, Catch::Contains("RECOATER_SPEED") && Catch::Contains("13 bytes"));

  auto bytes = encode(pass_start("job-1", 0, kT0));
  for (std::size_t cut : {std::size_t{0}, std::size_t{7}, bytes.size() / 2, bytes.size() - 1}) {
    auto r = decode_and_check("LAYER_COMMAND", bytes.data(), cut, kT0);
    CHECK_FALSE(r.ok);
    CHECK(r.reason == RejectReason::undecodable);
  }
  bytes.push_back(0);  // a byte beyond the message: the sender wrote something else
  CHECK(decode_and_check("LAYER_COMMAND", bytes.data(), bytes.size(), kT0).reason == RejectReason::undecodable);

  // A speed message on the layer channel has the wrong fingerprint.
  auto wrong = encode(speed("job-1", 0, 160, kT0));
  CHECK(decode_and_check("LAYER_COMMAND", wrong.data(), wrong.size(), kT0).reason == RejectReason::undecodable);
}

TEST_CASE("NaN and inf are not finite, and say which field", "[bridge][message_check]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto s = check("RECOATER_SPEED", speed("job-1", 0, nan, kT0));
  CHECK(s.reason == RejectReason::not_finite);
  CHECK_THAT(s.detail, Catch::Contains("speed_mm_s") && Catch::Contains("nan"));
  auto v = check("RECOATER_VIBRATION", vibration("job-1", 0, 100, inf, kT0));
  CHECK(v.reason == RejectReason::not_finite);
  CHECK_THAT(v.detail, Catch::Contains("amplitude_mm"));
  auto l = pass_start("job-1", 0, kT0);
  l.silica_mass_fraction = -inf;
  CHECK(check("LAYER_COMMAND", l).reason == RejectReason::not_finite);
}

TEST_CASE("Values outside their ranges are out of range, with the range in the detail", "[bridge][message_check]") {
  // Ranges from msgs/*.lcm.
  CHECK(check("RECOATER_SPEED", speed("j", 0, 5, kT0)).reason == RejectReason::out_of_range);
  CHECK(check("RECOATER_SPEED", speed("j", 0, 1001, kT0)).reason == RejectReason::out_of_range);
  CHECK(check("RECOATER_SPEED", speed("j", -1, 160, kT0)).reason == RejectReason::out_of_range);
  CHECK(check("RECOATER_VIBRATION", vibration("j", 0, -1, 0.05, kT0)).reason == RejectReason::out_of_range);
  CHECK(check("RECOATER_VIBRATION", vibration("j", 0, 100, 1.5, kT0)).reason == RejectReason::out_of_range);
  auto thin = pass_start("j", 0, kT0);
  thin.thickness_mm = 0.01;
  auto r = check("LAYER_COMMAND", thin);
  CHECK(r.reason == RejectReason::out_of_range);
  CHECK_THAT(r.detail, Catch::Contains("thickness_mm") && Catch::Contains("0.05 .. 1"));
  auto mix = pass_start("j", 0, kT0);
  mix.silica_mass_fraction = 1.2;
  CHECK(check("LAYER_COMMAND", mix).reason == RejectReason::out_of_range);
  auto event = pass_start("j", 0, kT0);
  event.event = 7;
  CHECK(check("LAYER_COMMAND", event).reason == RejectReason::out_of_range);
  auto length = pass_start("j", 0, kT0);
  length.pass_length_mm = 0;
  CHECK(check("LAYER_COMMAND", length).reason == RejectReason::out_of_range);
}

TEST_CASE("Job ids must be 1 to 64 printable characters", "[bridge][message_check]") {
  CHECK(check("RECOATER_SPEED", speed("", 0, 160, kT0)).reason == RejectReason::bad_job_id);
  CHECK(check("RECOATER_SPEED", speed(std::string(65, 'a'), 0, 160, kT0)).reason == RejectReason::bad_job_id);
  CHECK(check("RECOATER_SPEED", speed("job 1", 0, 160, kT0)).reason == RejectReason::bad_job_id);
  CHECK(check("RECOATER_SPEED", speed("job\x01", 0, 160, kT0)).reason == RejectReason::bad_job_id);
  // An embedded NUL does not survive LCM's string encoding: such bytes do not decode at all.
  CHECK_FALSE(check("RECOATER_SPEED", speed(std::string("jo\0b", 4), 0, 160, kT0)).ok);
  CHECK(check("RECOATER_SPEED", speed(std::string(64, 'a'), 0, 160, kT0)).ok);
}

TEST_CASE("A timestamp too far from the receive time is stale, in either direction", "[bridge][message_check]") {
  // The default limit is 5 s (CheckLimits).
  CHECK(check("RECOATER_SPEED", speed("j", 0, 160, kT0 - 4'900'000)).ok);
  auto old = check("RECOATER_SPEED", speed("j", 0, 160, kT0 - 6'000'000));
  CHECK(old.reason == RejectReason::stale_timestamp);
  CHECK_THAT(old.detail, Catch::Contains("6.000 s before"));
  auto future = check("RECOATER_SPEED", speed("j", 0, 160, kT0 + 6'000'000));
  CHECK(future.reason == RejectReason::stale_timestamp);
  CHECK_THAT(future.detail, Catch::Contains("after"));
  auto zero = check("LAYER_COMMAND", pass_start("j", 0, 0));
  CHECK(zero.reason == RejectReason::stale_timestamp);
}

TEST_CASE("A channel the bridge does not take is refused by name", "[bridge][message_check]") {
  auto bytes = encode(speed("j", 0, 160, kT0));
  auto r = decode_and_check("POROSITY_PREDICTION", bytes.data(), bytes.size(), kT0);
  CHECK(r.reason == RejectReason::unknown_channel);
  CHECK_THAT(r.detail, Catch::Contains("POROSITY_PREDICTION"));
}

TEST_CASE("Every reject reason has a distinct name", "[bridge][message_check]") {
  std::set<std::string> names;
  for (int i = 0; i < kRejectReasonCount; ++i) names.insert(reject_reason_name(static_cast<RejectReason>(i)));
  CHECK(names.size() == static_cast<std::size_t>(kRejectReasonCount));
}
