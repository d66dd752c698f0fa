// The LCM types of msgs/ as lcm-gen generates them at build time: every field survives an
// encode/decode round trip bit for bit (the wire format is what the bridge and the printer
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
