// Tests of the bridge as a whole, in one process over LCM's memq:// transport: the Asio loop on
// LCM's descriptor (live_loop), the checks and the job (shadow_bridge), the real-time model
// (the window DEM itself, uncalibrated), and the SQLite log. What crosses processes over udpm
// is tests/bridge/udpm_test.sh's.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <mutex>
#include <thread>

#include <recoat_msgs/lcmt_porosity_prediction.hpp>
#include <recoat_msgs/lcmt_recoat_bridge_status.hpp>

#include "bridge/channels.hpp"
#include "bridge/job_log.hpp"
#include "bridge/live_loop.hpp"
#include "bridge/wall_clock.hpp"
#include "bridge/shadow_bridge.hpp"
#include "bridge/shadow_publisher.hpp"
#include "firmware_model/realtime_predictor.hpp"
#include "tests/bridge/printer_messages.hpp"
#include "tests/bridge/temp_dir.hpp"

using namespace recoat;
using namespace recoat::bridge;
using namespace recoat::bridge::test;

namespace {

// One whole layer, handed to the bridge directly (no LCM): its speed set-point, PASS_START at
// t and PASS_END a second later.
void feed_layer(ShadowBridge& bridge, const std::string& job, int layer, std::int64_t t) {
  auto s = encode(speed(job, layer, 160, t));
  bridge.handle(kSpeedChannel, s.data(), s.size(), t);
  auto a = encode(pass_start(job, layer, t));
  bridge.handle(kLayerChannel, a.data(), a.size(), t);
  auto b = encode(pass_end(job, layer, t + 1'000'000));
  bridge.handle(kLayerChannel, b.data(), b.size(), t + 1'000'000);
}

// Counts every message on the LCM instance, by channel (it runs on the loop's thread).
struct Listener {
  std::mutex mutex;
  std::map<std::string, int> per_channel;
  std::vector<recoat_msgs::lcmt_porosity_prediction> predictions;
  recoat_msgs::lcmt_recoat_bridge_status last_status;
  void on_message(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    std::lock_guard lock(mutex);
    ++per_channel[channel];
    if (channel == kPredictionChannel) {
      recoat_msgs::lcmt_porosity_prediction p;
      if (p.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) > 0) predictions.push_back(p);
    } else if (channel == kStatusChannel) {
      last_status.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size));
    }
  }
  int count(std::string_view channel) {
    std::lock_guard lock(mutex);
    return per_channel[std::string(channel)];
  }
};

bool wait_for(const std::function<bool()>& done, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

firmware::RealtimePredictor window_predictor() { return firmware::RealtimePredictor({}, firmware::Calibration{}); }

}  // namespace

TEST_CASE("Over memq:// each layer is predicted at window_dem fidelity, published and logged; bad messages are "
          "rejected with their reasons; nothing is published on a printer channel",
          "[bridge][shadow_bridge]") {
  TempDir dir("recoat_bridge_memq");
  lcm::LCM lcm("memq://");
  REQUIRE(lcm.good());
  Listener listener;
  lcm.subscribe(".*", &Listener::on_message, &listener);

  auto predictor = window_predictor();
  JobLog log(dir.file("bridge.db"));
  ShadowPublisher publisher(lcm);
  BridgeSettings settings;
  settings.deadline_s = 30;  // fidelity is checked here, not speed: a busy machine must not cut a layer short
  ShadowBridge bridge(predictor, &log, &publisher, settings);
  LiveSettings live;
  live.status_period_s = 0.2;
  live.stop_on_signal = false;
  LiveLoop loop(lcm, bridge, publisher, live);
  std::thread loop_thread([&] { loop.run(); });

  // What the test sends on printer channels, to compare with what is seen there.
  std::map<std::string, int> sent;
  auto put = [&](std::string_view channel, const auto& m) {
    send(lcm, channel, m);
    ++sent[std::string(channel)];
  };
  const std::string job = "memq-job";
  for (int layer = 0; layer < 3; ++layer) {
    std::int64_t t = wall_utime();
    put(kSpeedChannel, speed(job, layer, 160, t));
    put(kVibrationChannel, vibration(job, layer, 100, 0.05, t));
    put(kLayerChannel, pass_start(job, layer, t));
    if (layer == 1) {
      // The bad ones, during layer 1's pass.
      const std::uint8_t garbage[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
      lcm.publish(std::string(kSpeedChannel), garbage, sizeof garbage);
      ++sent[std::string(kSpeedChannel)];
      auto truncated = encode(pass_end(job, layer, t));
      lcm.publish(std::string(kLayerChannel), truncated.data(), static_cast<unsigned>(truncated.size() / 2));
      ++sent[std::string(kLayerChannel)];
      put(kSpeedChannel, speed(job, layer, std::nan(""), t));
      put(kVibrationChannel, vibration(job, layer, 100, 3.0, t));  // 3 mm: out of range
      put(kLayerChannel, pass_start(job, layer, t));               // repeated
    }
    put(kLayerChannel, pass_end(job, layer, t + 1'125'000));
  }
  put(kLayerChannel, pass_start(job, 0, wall_utime()));  // an old layer: out of order

  REQUIRE(wait_for([&] { return bridge.counts().predictions == 3; }, 60));
  bridge.finish();
  REQUIRE(wait_for([&] { return listener.count(kPredictionChannel) == 3 && listener.count(kStatusChannel) >= 2; }, 5));
  // Shadow mode: the publisher refuses a printer channel, and the printer channels carry
  // exactly what this test sent.
  const std::uint8_t byte = 0;
  CHECK_FALSE(publisher.publish(kLayerChannel, &byte, 1));
  CHECK(publisher.refused() == 1);
  loop.stop();
  loop_thread.join();

  for (auto channel : kPrinterChannels) CHECK(listener.count(channel) == sent[std::string(channel)]);

  const BridgeCounts c = bridge.counts();
  CHECK(c.accepted == 3 * 4);
  CHECK(c.rejected_by_reason[int(RejectReason::undecodable)] == 2);
  CHECK(c.rejected_by_reason[int(RejectReason::not_finite)] == 1);
  CHECK(c.rejected_by_reason[int(RejectReason::out_of_range)] == 1);
  CHECK(c.rejected_by_reason[int(RejectReason::duplicate_layer)] == 1);
  CHECK(c.rejected_by_reason[int(RejectReason::out_of_order_layer)] == 1);
  CHECK(c.rejected == 6);
  CHECK(c.dropped_layers == 0);
  CHECK(c.committed_layers == 3);

  {
    std::lock_guard lock(listener.mutex);
    for (const auto& p : listener.predictions) {
      CHECK(p.job_id == job);
      CHECK(p.fidelity == "window_dem");
      CHECK(p.deadline_met);
      CHECK(p.porosity > 0.3);
      CHECK(p.porosity < 1.0);
      CHECK(p.profile_cells == static_cast<int>(p.porosity_profile.size()));
    }
    CHECK(listener.last_status.accepted == c.accepted);
    CHECK(listener.last_status.rejected == c.rejected);
    CHECK(listener.last_status.health == "ok");
  }

  const auto progress = log.progress(job);
  REQUIRE(progress);
  CHECK(progress->last_layer == 2);
  const auto layers = log.layers(job);
  REQUIRE(layers.size() == 3);
  const auto events = log.event_counts(job);
  CHECK(events.at("not_finite") == 1);
  CHECK(events.at("duplicate_layer") == 1);
}

TEST_CASE("A read-only log is reported in the status and the bridge goes on predicting", "[bridge][shadow_bridge]") {
  TempDir dir("recoat_bridge_readonly");
  const std::string path = dir.file("ro.db");
  { JobLog create(path); }
  JobLog log(read_only_uri(path));
  auto predictor = window_predictor();
  ShadowBridge bridge(predictor, &log, nullptr, BridgeSettings{});
  const std::int64_t t = wall_utime();
  for (int layer = 0; layer < 2; ++layer) feed_layer(bridge, "ro", layer, t);
  bridge.finish();
  REQUIRE(wait_for([&] { return !bridge.log_health().empty(); }, 10));
  CHECK(bridge.counts().predictions == 2);
  CHECK(bridge.counts().committed_layers == 0);
  const auto status = bridge.status(wall_utime());
  CHECK(status.health == "degraded");
  CHECK_THAT(status.detail, Catch::Contains("read-only"));
}

TEST_CASE("A full disk is reported, the layers wait, and are written once there is room", "[bridge][shadow_bridge]") {
  TempDir dir("recoat_bridge_full");
  JobLog log(dir.file("full.db"));
  log.set_max_page_count_for_test(1);  // no room for anything new
  auto predictor = window_predictor();
  ShadowBridge bridge(predictor, &log, nullptr, BridgeSettings{});
  const std::int64_t t = wall_utime();
  // More events than the pages the file has free (SQLite fills partly used pages first).
  const std::uint8_t garbage[] = {9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9};
  for (int i = 0; i < 3000; ++i) bridge.handle(kSpeedChannel, garbage, sizeof garbage, t);
  feed_layer(bridge, "full", 0, t);
  REQUIRE(wait_for([&] { return bridge.counts().predictions == 1 && !bridge.log_health().empty(); }, 30));
  CHECK_THAT(bridge.status(wall_utime()).detail, Catch::Contains("full"));
  CHECK(bridge.counts().committed_layers == 0);
  log.set_max_page_count_for_test(1 << 30);  // room again
  REQUIRE(wait_for([&] { return bridge.counts().committed_layers == 1; }, 10));  // the retry, within ~1 s
  CHECK(bridge.log_health().empty());
  CHECK(log.progress("full")->last_layer == 0);
  CHECK(bridge.counts().dropped_records == 0);  // kept while the disk was full, none lost
}

TEST_CASE("A layer the log already holds is refused by the log alone; the rest of its batch is written",
          "[bridge][shadow_bridge]") {
  TempDir dir("recoat_bridge_lasting");
  const std::string path = dir.file("lasting.db");
  auto predictor = window_predictor();
  const std::int64_t t = wall_utime();
  auto feed_layer0 = [&](ShadowBridge& bridge, const std::string& job) {
    feed_layer(bridge, job, 0, t);
    bridge.finish();
  };
  {
    JobLog log(path);
    ShadowBridge bridge(predictor, &log, nullptr, BridgeSettings{});
    feed_layer0(bridge, "job-A");
    feed_layer0(bridge, "job-B");  // the latest job: a restarted bridge resumes job-B
    REQUIRE(bridge.counts().committed_layers == 2);
  }
  JobLog log(path);
  ShadowBridge bridge(predictor, &log, nullptr, BridgeSettings{});
  feed_layer0(bridge, "job-A");  // job-A's layer 0 again: new to the tracker, not to the log
  REQUIRE(wait_for([&] { return bridge.counts().dropped_records == 1; }, 10));
  bridge.finish();
  CHECK(bridge.counts().committed_layers == 0);
  CHECK(bridge.log_health().empty());  // not a lasting degradation: the log takes the rest
  CHECK(log.layers("job-A").size() == 1);
  // The speed set-point and the pass messages of the refused layer's batch are in the log.
  CHECK(log.event_counts("").count("log_refused") == 1);
}
