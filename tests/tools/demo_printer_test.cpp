// Tests of the demo printer (tools/demo_printer/): the demo job's content as its recipe documents
// it (layers and their passes in order, the speed, vibration, thickness and sand changes, the
// one bad message), its messages decoding with the generated LCM types, the LCM log written and
// read back with lcm::LogFile, and a real publish over memq:// counted per channel.
#include "tools/demo_printer/demo_job.hpp"
#include "tools/demo_printer/demo_printer.hpp"

#include <catch2/catch.hpp>
#include <lcm/lcm-cpp.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <unistd.h>

using namespace recoat::demo;
using recoat_msgs::lcmt_layer_command;
using recoat_msgs::lcmt_recoater_speed;
using recoat_msgs::lcmt_recoater_vibration;
namespace fs = std::filesystem;

namespace {

constexpr std::int64_t kStartUtime = 1767225600000000;  // 2026-01-01T00:00:00Z, as the build's log
// Copies of lcm-gen's in-class constants: Catch binds what it compares by reference, and the
// generated class has no out-of-line definition to bind to.
constexpr std::int8_t kPassStart = lcmt_layer_command::PASS_START;
constexpr std::int8_t kPassEnd = lcmt_layer_command::PASS_END;

DemoJobOptions job_of(int layers) {
  DemoJobOptions o;
  o.layers = layers;
  o.start_utime = kStartUtime;
  return o;
}

template <class Message>
Message decode_as(const std::vector<std::uint8_t>& bytes) {
  Message m;
  REQUIRE(m.decode(bytes.data(), 0, static_cast<int>(bytes.size())) == static_cast<int>(bytes.size()));
  return m;
}

template <class Message>
const Message& as(const DemoEvent& e) {
  REQUIRE(std::holds_alternative<Message>(e.message));
  return std::get<Message>(e.message);
}

// A file in the temporary directory, removed when the test ends.
struct TempFile {
  fs::path path;
  explicit TempFile(const std::string& name)
      : path(fs::temp_directory_path() / ("recoat_demo_" + std::to_string(::getpid()) + "_" + name)) {}
  ~TempFile() {
    std::error_code ignored;
    fs::remove(path, ignored);
  }
};

std::string file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The layer's set-point that holds at its PASS_START: the last valid RECOATER_SPEED before it.
double speed_at_pass_start(const std::vector<DemoEvent>& events, int layer) {
  double speed = NAN;
  for (const DemoEvent& e : events) {
    if (e.layer != layer) continue;
    if (e.channel == kLayerChannel) return speed;
    if (e.channel == kSpeedChannel && e.bad_reason.empty()) speed = as<lcmt_recoater_speed>(e).speed_mm_s;
  }
  return speed;
}

const DemoEvent& layer_event(const std::vector<DemoEvent>& events, int layer, std::int8_t kind) {
  for (const DemoEvent& e : events)
    if (e.channel == kLayerChannel && e.layer == layer && as<lcmt_layer_command>(e).event == kind) return e;
  FAIL("no layer command " << int(kind) << " for layer " << layer);
  return events.front();
}

// Counts what arrives on each channel; a plain member-function handler (LCM 1.3.1's subscribe
// takes no lambdas, TOOLCHAIN.md).
class ChannelCounter {
 public:
  void on_message(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    ++count[channel];
    const auto* data = static_cast<const std::uint8_t*>(rbuf->data);
    received.push_back({channel, std::vector<std::uint8_t>(data, data + rbuf->data_size)});
  }
  std::map<std::string, int> count;
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> received;
};

}  // namespace

TEST_CASE("demo job: every layer has one PASS_START then one PASS_END, layers in order", "[demo_printer]") {
  const std::vector<DemoEvent> events = make_demo_job(job_of(60));
  int expected_layer = 0;
  bool in_pass = false;
  for (const DemoEvent& e : events) {
    if (e.channel != kLayerChannel) {
      // Set-points belong to the layer being prepared or passed, never to another.
      CHECK(e.layer == expected_layer);
      continue;
    }
    const lcmt_layer_command& c = as<lcmt_layer_command>(e);
    CHECK(c.layer == expected_layer);
    if (!in_pass) {
      CHECK(c.event == kPassStart);
      in_pass = true;
    } else {
      CHECK(c.event == kPassEnd);
      in_pass = false;
      ++expected_layer;
    }
  }
  CHECK_FALSE(in_pass);
  CHECK(expected_layer == 60);
}

TEST_CASE("demo job: offsets increase and each utime is the start plus the offset", "[demo_printer]") {
  const std::vector<DemoEvent> events = make_demo_job(job_of(60));
  REQUIRE(events.size() == 243);  // 4 per layer, 2 mid-pass speed changes, 1 bad message
  CHECK(events.front().offset_us == 0);
  for (std::size_t i = 1; i < events.size(); ++i) CHECK(events[i].offset_us > events[i - 1].offset_us);
  for (const DemoEvent& e : events)
    std::visit([&](const auto& m) { CHECK(m.utime == kStartUtime + e.offset_us); }, e.message);
  // The last event is layer 59's PASS_END: 59 cycles of 6 s, the pass 0.5 s in, 180 mm at 200 mm/s.
  CHECK(job_duration_s(events) == Approx(59 * 6.0 + 0.5 + 0.9).epsilon(1e-12));
}

TEST_CASE("demo job: exactly one bad message, the documented NaN speed in layer 25", "[demo_printer]") {
  const std::vector<DemoEvent> events = make_demo_job(job_of(60));
  std::vector<const DemoEvent*> bad;
  for (const DemoEvent& e : events) {
    if (!e.bad_reason.empty()) {
      bad.push_back(&e);
      continue;
    }
    // Everything else lies inside the ranges of msgs/*.lcm.
    std::visit(
        [](const auto& m) {
          using M = std::decay_t<decltype(m)>;
          if constexpr (std::is_same_v<M, lcmt_recoater_speed>) {
            CHECK(m.speed_mm_s >= 10);
            CHECK(m.speed_mm_s <= 1000);
          } else if constexpr (std::is_same_v<M, lcmt_recoater_vibration>) {
            CHECK(m.frequency_Hz >= 0);
            CHECK(m.frequency_Hz <= 1000);
            CHECK(m.amplitude_mm >= 0);
            CHECK(m.amplitude_mm <= 1);
          } else {
            CHECK(m.thickness_mm >= 0.05);
            CHECK(m.thickness_mm <= 1);
            CHECK(m.silica_mass_fraction >= 0);
            CHECK(m.silica_mass_fraction <= 1);
            CHECK(m.pass_length_mm > 0);
          }
          CHECK(m.job_id == "demo-0001");
        },
        e.message);
  }
  REQUIRE(bad.size() == 1);
  const DemoEvent& b = *bad.front();
  CHECK(b.channel == kSpeedChannel);
  CHECK(b.layer == DemoJobRecipe::bad_message_layer);
  CHECK(b.layer == 25);
  CHECK(std::isnan(as<lcmt_recoater_speed>(b).speed_mm_s));
  CHECK(as<lcmt_recoater_speed>(b).layer == 25);
  // It comes after the layer's valid set-point and before its pass, 0.2 s into the layer's cycle.
  CHECK(b.offset_us == 25 * 6000000LL + 200000);
  CHECK(b.offset_us < layer_event(events, 25, kPassStart).offset_us);
  CHECK(speed_at_pass_start(events, 25) == 120.0);
}

TEST_CASE("demo job: every event decodes with the generated LCM type of its channel", "[demo_printer]") {
  const std::vector<DemoEvent> events = make_demo_job(job_of(60));
  for (const DemoEvent& e : events) {
    const std::int64_t utime = kStartUtime + e.offset_us + 17;  // a utime other than the stored one
    const std::vector<std::uint8_t> bytes = encode_event(e, utime);
    if (e.channel == kSpeedChannel) {
      const auto m = decode_as<lcmt_recoater_speed>(bytes);
      const auto& want = as<lcmt_recoater_speed>(e);
      CHECK(m.utime == utime);
      CHECK(m.layer == e.layer);
      if (e.bad_reason.empty()) CHECK(m.speed_mm_s == want.speed_mm_s);
      else CHECK(std::isnan(m.speed_mm_s));
    } else if (e.channel == kVibrationChannel) {
      const auto m = decode_as<lcmt_recoater_vibration>(bytes);
      const auto& want = as<lcmt_recoater_vibration>(e);
      CHECK(m.utime == utime);
      CHECK(m.layer == e.layer);
      CHECK(m.frequency_Hz == want.frequency_Hz);
      CHECK(m.amplitude_mm == want.amplitude_mm);
    } else {
      REQUIRE(e.channel == kLayerChannel);
      const auto m = decode_as<lcmt_layer_command>(bytes);
      const auto& want = as<lcmt_layer_command>(e);
      CHECK(m.utime == utime);
      CHECK(m.job_id == "demo-0001");
      CHECK(m.layer == e.layer);
      CHECK(m.event == want.event);
      CHECK(m.thickness_mm == want.thickness_mm);
      CHECK(m.sand_lot == want.sand_lot);
      CHECK(m.silica_mass_fraction == want.silica_mass_fraction);
      CHECK(m.pass_length_mm == 180.0);
    }
  }
}

TEST_CASE("demo job: an LCM log written and read back with lcm::LogFile holds the same events", "[demo_printer]") {
  const std::vector<DemoEvent> events = make_demo_job(job_of(60));
  TempFile file("readback.lcmlog");
  write_job_log(file.path.string(), events, kStartUtime);
  lcm::LogFile log(file.path.string(), "r");
  REQUIRE(log.good());
  std::size_t i = 0;
  for (const lcm::LogEvent* read = log.readNextEvent(); read; read = log.readNextEvent(), ++i) {
    REQUIRE(i < events.size());
    const DemoEvent& e = events[i];
    CHECK(read->eventnum == static_cast<std::int64_t>(i));
    CHECK(read->channel == e.channel);
    CHECK(read->timestamp == kStartUtime + e.offset_us);
    const std::vector<std::uint8_t> want = encode_event(e, kStartUtime + e.offset_us);
    const auto* data = static_cast<const std::uint8_t*>(read->data);
    CHECK(std::vector<std::uint8_t>(data, data + read->datalen) == want);
  }
  CHECK(i == events.size());
}

TEST_CASE("demo job: the same job gives the same log file bytes", "[demo_printer]") {
  TempFile a("same_a.lcmlog"), b("same_b.lcmlog");
  write_job_log(a.path.string(), make_demo_job(job_of(60)), kStartUtime);
  write_job_log(b.path.string(), make_demo_job(job_of(60)), kStartUtime);
  const std::string bytes = file_bytes(a.path);
  CHECK(bytes.size() > 10000);
  CHECK(bytes == file_bytes(b.path));
}

TEST_CASE("demo job: an unwritable log path is refused with the path in the reason", "[demo_printer]") {
  const std::string path = "/nonexistent_dir_for_recoat_tests/demo.lcmlog";
  CHECK_THROWS_WITH(write_job_log(path, make_demo_job(job_of(3)), kStartUtime), Catch::Matchers::Contains(path));
}

TEST_CASE("demo job: the speed, vibration, thickness and sand changes sit where the recipe documents them",
          "[demo_printer]") {
  const std::vector<DemoEvent> events = make_demo_job(job_of(60));
  for (int k = 0; k < 60; ++k) {
    INFO("layer " << k);
    const double speed = k < 20 ? 160.0 : k < 40 ? 120.0 : 200.0;
    CHECK(speed_at_pass_start(events, k) == speed);
    const lcmt_layer_command& start = as<lcmt_layer_command>(layer_event(events, k, kPassStart));
    const lcmt_layer_command& end = as<lcmt_layer_command>(layer_event(events, k, kPassEnd));
    CHECK(start.thickness_mm == (k < 3 ? 0.34 : 0.28));
    const bool lot_b = k >= 45 && k < 55;
    CHECK(start.sand_lot == (lot_b ? "LOT-B-5:5" : "LOT-A-3:7"));
    CHECK(start.silica_mass_fraction == (lot_b ? 0.5 : 0.3));
    CHECK(end.sand_lot == start.sand_lot);
    CHECK(end.thickness_mm == start.thickness_mm);
    // The pass lasts 180 mm over its speed(s); layers 10 and 50 change speed at 90 mm.
    double pass_s = 180.0 / speed;
    if (k == 10) pass_s = 90.0 / 160 + 90.0 / 120;
    if (k == 50) pass_s = 90.0 / 200 + 90.0 / 160;
    CHECK(end.utime - start.utime == std::llround(pass_s * 1e6));
    for (const DemoEvent& e : events) {
      if (e.layer != k || e.channel != kVibrationChannel) continue;
      const lcmt_recoater_vibration& v = as<lcmt_recoater_vibration>(e);
      CHECK(v.frequency_Hz == (k < 30 ? 100.0 : 150.0));
      CHECK(v.amplitude_mm == (k < 30 ? 0.05 : 0.08));
      CHECK(e.offset_us < start.utime - kStartUtime);
    }
  }
  // The mid-pass changes: a RECOATER_SPEED between PASS_START and PASS_END, at the blade's 90 mm.
  std::map<int, double> mid_pass;
  std::map<int, std::int64_t> mid_pass_after_start_us;
  for (const DemoEvent& e : events) {
    if (e.channel != kSpeedChannel) continue;
    const std::int64_t start = layer_event(events, e.layer, kPassStart).offset_us;
    const std::int64_t end = layer_event(events, e.layer, kPassEnd).offset_us;
    if (e.offset_us > start && e.offset_us < end) {
      mid_pass[e.layer] = as<lcmt_recoater_speed>(e).speed_mm_s;
      mid_pass_after_start_us[e.layer] = e.offset_us - start;
    }
  }
  CHECK(mid_pass == std::map<int, double>{{10, 120.0}, {50, 160.0}});
  // The change goes out when the blade reaches 90 mm at the pass's first speed: 90 / 160 s into
  // layer 10's pass, 90 / 200 s into layer 50's.
  CHECK(mid_pass_after_start_us[10] == std::llround(90.0 / 160 * 1e6));
  CHECK(mid_pass_after_start_us[50] == std::llround(90.0 / 200 * 1e6));
  CHECK(layer_event(events, 10, kPassStart).offset_us == 10 * 6000000LL + 500000);
}

TEST_CASE("demo job: a shorter job keeps the shape, scaled to its layers", "[demo_printer]") {
  const std::vector<LayerPlan> plan = plan_layers(12);
  REQUIRE(plan.size() == 12);
  CHECK(plan[3].speed_mm_s == 160.0);
  CHECK(plan[4].speed_mm_s == 120.0);   // 20 of 60 -> 4 of 12
  CHECK(plan[8].speed_mm_s == 200.0);   // 40 of 60 -> 8 of 12
  CHECK(plan[2].mid_pass_change);       // 10 of 60 -> 2
  CHECK(plan[10].mid_pass_change);      // 50 of 60 -> 10
  CHECK(plan[5].carries_bad_message);   // 25 of 60 -> 5
  CHECK(plan[6].frequency_Hz == 150.0); // 30 of 60 -> 6
  CHECK(plan[9].sand_lot == "LOT-B-5:5");
  CHECK(plan[11].sand_lot == "LOT-A-3:7");
  int bad = 0;
  for (const DemoEvent& e : make_demo_job(job_of(12))) bad += !e.bad_reason.empty();
  CHECK(bad == 1);
}

TEST_CASE("demo job: options that cannot make a job are refused, naming the option", "[demo_printer]") {
  using Catch::Matchers::Contains;
  DemoJobOptions o = job_of(0);
  CHECK_THROWS_WITH(make_demo_job(o), Contains("--layers"));
  o = job_of(60);
  o.job_id.clear();
  CHECK_THROWS_WITH(make_demo_job(o), Contains("--job"));
  o = job_of(60);
  o.layer_cycle_s = 2.0;  // layer 20's pass alone takes 1.5 s after 0.5 s of set-points
  CHECK_THROWS_WITH(make_demo_job(o), Contains("--cycle-s"));
  o.layer_cycle_s = NAN;
  CHECK_THROWS_WITH(make_demo_job(o), Contains("--cycle-s"));
  // The slowest layer: 0.5 s of set-points, 1.5 s of pass at 120 mm/s, 0.45 s back at 400 mm/s.
  CHECK(minimum_layer_cycle_s(60) == Approx(2.45));
  o.layer_cycle_s = 2.45;
  CHECK_NOTHROW(make_demo_job(o));
  lcm::LCM memq("memq://");
  CHECK_THROWS_WITH(publish_job(memq, make_demo_job(job_of(1)), 0.0), Contains("--pace"));
}

TEST_CASE("demo printer: a 3-layer job published over memq:// at pace 1000 arrives whole", "[demo_printer]") {
  lcm::LCM lcm("memq://");
  REQUIRE(lcm.good());
  ChannelCounter counter;
  lcm.subscribe(kSpeedChannel, &ChannelCounter::on_message, &counter);
  lcm.subscribe(kVibrationChannel, &ChannelCounter::on_message, &counter);
  lcm.subscribe(kLayerChannel, &ChannelCounter::on_message, &counter);
  DemoJobOptions o;
  o.layers = 3;
  const std::vector<DemoEvent> events = make_demo_job(o);
  const std::int64_t before = now_utime();
  const PublishReport report = publish_job(lcm, events, 1000.0);
  const std::int64_t after = now_utime();
  while (lcm.handleTimeout(0) > 0) {
  }
  CHECK(report.published == events.size());
  // At pace 1000 the job's 13.5 s take 13.5 ms, never less: the last event waits for its time.
  CHECK(report.wall_s >= job_duration_s(events) / 1000.0);
  CHECK(report.wall_s < 5.0);
  // 3 layers: speed set-points 3 + the bad one (layer 1) + layer 0's and layer 2's mid-pass
  // changes; vibration 3; layer commands 6.
  CHECK(counter.count[kSpeedChannel] == 6);
  CHECK(counter.count[kVibrationChannel] == 3);
  CHECK(counter.count[kLayerChannel] == 6);
  REQUIRE(counter.received.size() == events.size());
  std::int64_t last_utime = 0;
  int nan_speeds = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    CHECK(counter.received[i].first == events[i].channel);
    // utime is stamped at publish time, so it lies within the publishing and never goes back.
    std::int64_t utime = 0;
    if (events[i].channel == kSpeedChannel) {
      const auto m = decode_as<lcmt_recoater_speed>(counter.received[i].second);
      utime = m.utime;
      nan_speeds += std::isnan(m.speed_mm_s);
    } else if (events[i].channel == kVibrationChannel) {
      utime = decode_as<lcmt_recoater_vibration>(counter.received[i].second).utime;
    } else {
      const auto m = decode_as<lcmt_layer_command>(counter.received[i].second);
      utime = m.utime;
      CHECK(m.layer == events[i].layer);
    }
    CHECK(utime >= before);
    CHECK(utime <= after);
    CHECK(utime >= last_utime);
    last_utime = utime;
  }
  CHECK(nan_speeds == 1);
  CHECK(report.first_utime >= before);
  CHECK(report.last_utime - report.first_utime >= events.back().offset_us / 1000 - 1);
}
