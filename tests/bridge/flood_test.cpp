// A flood of 10,000 printer messages per second for 10 s over memq:// (issue 6): memory stays
// bounded, every valid layer gets its prediction, and the status reports drops, if any, as the
// counts say. The flood is what a misbehaving controller or a network storm sends: garbage
// bytes, NaN speeds, set-points for the wrong layer and the same valid set-point repeated,
// around a job that goes on at one layer a second.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <thread>

#include "bridge/channels.hpp"
#include "bridge/job_log.hpp"
#include "bridge/live_loop.hpp"
#include "bridge/wall_clock.hpp"
#include "bridge/shadow_bridge.hpp"
#include "bridge/shadow_publisher.hpp"
#include "firmware_model/realtime_predictor.hpp"
#include "tests/bridge/printer_messages.hpp"
#include "tests/bridge/temp_dir.hpp"
#include "tools/recoat/percentile.hpp"

using namespace recoat;
using namespace recoat::bridge;
using namespace recoat::bridge::test;

namespace {

long rss_kib() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmRSS:") {
      long kib = 0;
      status >> kib;
      return kib;
    }
    std::getline(status, key);
  }
  return 0;
}

}  // namespace

TEST_CASE("A flood of 10,000 messages a second for 10 s: bounded memory, every valid layer predicted",
          "[bridge][flood]") {
  TempDir dir("recoat_bridge_flood");

  lcm::LCM lcm("memq://");
  REQUIRE(lcm.good());
  firmware::RealtimePredictor predictor({}, firmware::Calibration{});
  JobLog log(dir.file("flood.db"));
  ShadowPublisher publisher(lcm);
  ShadowBridge bridge(predictor, &log, &publisher, BridgeSettings{});
  LiveSettings live;
  live.stop_on_signal = false;
  LiveLoop loop(lcm, bridge, publisher, live);
  std::thread loop_thread([&] { loop.run(); });

  const long rss_before_kib = rss_kib();
  const std::string job = "flood-job";
  constexpr int kSeconds = 10;
  constexpr int kPerSecond = 10000;
  constexpr int kPerTick = 100;  // published every 10 ms
  const std::uint8_t garbage[] = {0xff, 0xfe, 0xfd, 0xfc, 0xfb, 0xfa, 0xf9, 0xf8, 0xf7, 0xf6, 0xf5, 0xf4};
  long sent = 0;
  int layers_sent = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int tick = 0; tick < kSeconds * 100; ++tick) {
    std::this_thread::sleep_until(start + std::chrono::milliseconds(10 * tick));
    const std::int64_t t = wall_utime();
    const int layer = tick / 100;  // one layer a second
    const int in_second = tick % 100;
    int published = 0;
    // The job: set-points at 0 ms, PASS_START at 100 ms, PASS_END at 600 ms (80 mm at 160 mm/s).
    if (in_second == 0) {
      send(lcm, kSpeedChannel, speed(job, layer, 160, t));
      send(lcm, kVibrationChannel, vibration(job, layer, 100, 0.05, t));
      published += 2;
    } else if (in_second == 10) {
      send(lcm, kLayerChannel, pass(job, layer, 1, t, 0.28, 0.3, 80));
      ++published;
    } else if (in_second == 60) {
      send(lcm, kLayerChannel, pass(job, layer, 2, t, 0.28, 0.3, 80));
      ++published;
      ++layers_sent;
    }
    for (; published < kPerTick; ++published) {
      switch (published % 4) {
        case 0: lcm.publish(std::string(kSpeedChannel), garbage, sizeof garbage); break;
        case 1: send(lcm, kSpeedChannel, speed(job, layer, std::nan(""), t)); break;
        case 2: send(lcm, kVibrationChannel, vibration(job, layer + 5, 100, 0.05, t)); break;  // wrong layer
        case 3: send(lcm, kSpeedChannel, speed(job, layer, 160, t)); break;  // valid, the same value
      }
    }
    sent += kPerTick;
  }
  const double publish_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Every message is handled (the loop may still be draining memq's queue) and every valid
  // layer gets its prediction.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  auto done = [&] {
    const BridgeCounts now = bridge.counts();
    return now.accepted + now.rejected >= sent && now.predictions >= layers_sent;
  };
  while (!done() && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  bridge.finish();
  const long rss_after_kib = rss_kib();
  loop.stop();
  loop_thread.join();

  const BridgeCounts c = bridge.counts();
  const auto status = bridge.status(wall_utime());
  const auto handling = bridge.handling_times_s();
  const double p99_s = recoat::cli::percentile(handling, 0.99);
  std::printf("flood: %ld messages in %.2f s; accepted %lld, rejected %lld, predictions %lld of %d layers, "
              "dropped %lld; RSS %ld -> %ld KiB; handling p99 %.1f us over %zu messages\n",
              sent, publish_s, (long long)c.accepted, (long long)c.rejected, (long long)c.predictions, layers_sent,
              (long long)(c.dropped_layers + c.dropped_records), rss_before_kib, rss_after_kib, p99_s * 1e6,
              handling.size());

  CHECK(sent == kSeconds * kPerSecond);
  CHECK(c.accepted + c.rejected == sent);  // every message was handled: none lost inside LCM
  CHECK(c.predictions == layers_sent);
  CHECK(c.committed_layers == layers_sent);
  CHECK(log.progress(job)->last_layer == layers_sent - 1);
  // Drops, if any, are what the status says.
  CHECK(status.dropped == c.dropped_layers + c.dropped_records);
  if (status.dropped > 0) CHECK(status.health == "degraded");
  // Bounded memory: the queues are bounded and the log keeps up; 64 MiB is far above what
  // 100,000 handled messages need (the log queue at its capacity would be ~40 MiB).
  CHECK(rss_after_kib - rss_before_kib < 64 * 1024);
}
