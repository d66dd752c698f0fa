// The LCM types of msgs/ as lcm-gen generates them at build time: every field of all five types
// survives an encode/decode round trip bit for bit (and the decoded message encodes to the same
// bytes) (the wire format is what the bridge and the printer
// share), a truncated buffer is refused by decode (it returns < 0, which the bridge will count
// as an undecodable message), and the five types have distinct fingerprints, so a message on the
// wrong channel cannot decode as another type.
#include "recoat_msgs/lcmt_layer_command.hpp"
#include "recoat_msgs/lcmt_porosity_prediction.hpp"
#include "recoat_msgs/lcmt_recoat_bridge_status.hpp"
#include "recoat_msgs/lcmt_recoater_speed.hpp"
#include "recoat_msgs/lcmt_recoater_vibration.hpp"

#include <catch2/catch.hpp>

#include <set>
#include <vector>

namespace {
template <class T>
std::vector<char> encoded(const T& m) {
  std::vector<char> buf(std::size_t(m.getEncodedSize()));
  REQUIRE(m.encode(buf.data(), 0, int(buf.size())) == int(buf.size()));
  return buf;
}
}  // namespace

TEST_CASE("A porosity prediction survives the wire bit for bit", "[msgs]") {
  recoat_msgs::lcmt_porosity_prediction p;
  p.utime = 1765700000123456;
  p.layer_utime = 1765699999000000;
  p.job_id = "job-42";
  p.layer = 17;
  p.porosity = 0.8311234;
  p.porosity_sd = 0.044;
  p.profile_cells = 3;
  p.porosity_profile = {0.81, 0.83, 0.85};
  p.fidelity = "window_dem";
  p.compute_s = 0.27;
  p.deadline_met = true;
  p.message = "";
  const auto buf = encoded(p);
  recoat_msgs::lcmt_porosity_prediction q;
  REQUIRE(q.decode(buf.data(), 0, int(buf.size())) == int(buf.size()));
  REQUIRE(q.utime == p.utime);
  REQUIRE(q.layer_utime == p.layer_utime);
  REQUIRE(q.job_id == p.job_id);
  REQUIRE(q.layer == p.layer);
  REQUIRE(q.porosity == p.porosity);
  REQUIRE(q.porosity_profile == p.porosity_profile);
  REQUIRE(q.fidelity == p.fidelity);
  REQUIRE(q.deadline_met);
  REQUIRE(q.porosity_sd == p.porosity_sd);
  REQUIRE(q.profile_cells == p.profile_cells);
  REQUIRE(q.compute_s == p.compute_s);
  REQUIRE(q.message == p.message);
}

// Decodes the bytes of m into a fresh T, and checks that the whole buffer was read and that the
// decoded message encodes to the same bytes: a field decode dropped or changed would differ.
template <class T>
T round_trip(const T& m) {
  const auto buf = encoded(m);
  T back;
  REQUIRE(back.decode(buf.data(), 0, int(buf.size())) == int(buf.size()));
  REQUIRE(encoded(back) == buf);
  return back;
}

TEST_CASE("Every field of the four other types survives the wire", "[msgs]") {
  SECTION("speed") {
    recoat_msgs::lcmt_recoater_speed m;
    m.utime = 1765700000000001;
    m.job_id = "job-7";
    m.layer = 12;
    m.speed_mm_s = 163.25;
    const auto b = round_trip(m);
    CHECK(b.utime == m.utime);
    CHECK(b.job_id == m.job_id);
    CHECK(b.layer == m.layer);
    CHECK(b.speed_mm_s == m.speed_mm_s);
  }
  SECTION("vibration") {
    recoat_msgs::lcmt_recoater_vibration m;
    m.utime = 1765700000000002;
    m.job_id = "job-8";
    m.layer = 13;
    m.frequency_Hz = 97.5;
    m.amplitude_mm = 0.0625;
    const auto b = round_trip(m);
    CHECK(b.utime == m.utime);
    CHECK(b.job_id == m.job_id);
    CHECK(b.layer == m.layer);
    CHECK(b.frequency_Hz == m.frequency_Hz);
    CHECK(b.amplitude_mm == m.amplitude_mm);
  }
  SECTION("layer command") {
    recoat_msgs::lcmt_layer_command m;
    m.utime = 1765700000000003;
    m.job_id = "job-9";
    m.layer = 14;
    m.event = recoat_msgs::lcmt_layer_command::PASS_END;
    m.thickness_mm = 0.31;
    m.sand_lot = "lot B-2";
    m.silica_mass_fraction = 0.45;
    m.pass_length_mm = 1800;
    const auto b = round_trip(m);
    CHECK(b.utime == m.utime);
    CHECK(b.job_id == m.job_id);
    CHECK(b.layer == m.layer);
    CHECK(b.event == m.event);
    CHECK(b.thickness_mm == m.thickness_mm);
    CHECK(b.sand_lot == m.sand_lot);
    CHECK(b.silica_mass_fraction == m.silica_mass_fraction);
    CHECK(b.pass_length_mm == m.pass_length_mm);
  }
  SECTION("bridge status") {
    recoat_msgs::lcmt_recoat_bridge_status m;
    m.utime = 1765700000000004;
    m.health = "degraded";
    m.job_id = "job-10";
    m.last_layer = 15;
    m.lag_s = 0.125;
    m.accepted = 1001;
    m.rejected = 7;
    m.predictions = 16;
    m.dropped = 2;
    m.detail = "log: database or disk is full";
    const auto b = round_trip(m);
    CHECK(b.utime == m.utime);
    CHECK(b.health == m.health);
    CHECK(b.job_id == m.job_id);
    CHECK(b.last_layer == m.last_layer);
    CHECK(b.lag_s == m.lag_s);
    CHECK(b.accepted == m.accepted);
    CHECK(b.rejected == m.rejected);
    CHECK(b.predictions == m.predictions);
    CHECK(b.dropped == m.dropped);
    CHECK(b.detail == m.detail);
  }
}

TEST_CASE("A truncated layer command is refused by decode", "[msgs]") {
  recoat_msgs::lcmt_layer_command c;
  c.utime = 1;
  c.job_id = "job-42";
  c.layer = 3;
  c.event = recoat_msgs::lcmt_layer_command::PASS_START;
  c.thickness_mm = 0.28;
  c.sand_lot = "lot A";
  c.silica_mass_fraction = 0.3;
  c.pass_length_mm = 180;
  const auto buf = encoded(c);
  recoat_msgs::lcmt_layer_command d;
  for (int cut : {0, 4, 8, int(buf.size()) / 2, int(buf.size()) - 1}) {
    INFO("bytes given: " << cut << " of " << buf.size());
    REQUIRE(d.decode(buf.data(), 0, cut) < 0);
  }
}

TEST_CASE("The five message types have distinct fingerprints", "[msgs]") {
  const std::set<int64_t> hashes = {
      recoat_msgs::lcmt_recoater_speed::getHash(), recoat_msgs::lcmt_recoater_vibration::getHash(),
      recoat_msgs::lcmt_layer_command::getHash(), recoat_msgs::lcmt_porosity_prediction::getHash(),
      recoat_msgs::lcmt_recoat_bridge_status::getHash()};
  REQUIRE(hashes.size() == 5);
  // A speed message's bytes do not decode as a vibration message (the fingerprint is checked).
  recoat_msgs::lcmt_recoater_speed s;
  s.utime = 5;
  s.job_id = "j";
  s.layer = 0;
  s.speed_mm_s = 160;
  const auto buf = encoded(s);
  recoat_msgs::lcmt_recoater_vibration v;
  REQUIRE(v.decode(buf.data(), 0, int(buf.size())) < 0);
}
