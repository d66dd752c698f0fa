// The live bridge's event loop: one Boost.Asio io_context that waits on LCM's file descriptor,
// hands every printer message to the ShadowBridge, and publishes RECOAT_BRIDGE_STATUS once a
// period. Predictions run on the bridge's own thread (shadow_bridge.hpp), so this loop only
// ever decodes, checks and queues.
//
// LCM rules (TOOLCHAIN.md): wait for readability, then handleTimeout(0) until it returns 0
// (never the blocking handle(), which would block on an empty memq:// queue); the descriptor
// stays LCM's (released, never closed, by Asio); the subscriptions' queues are raised so a burst
// is not dropped inside LCM, where nobody could count it.
//
// Asio stays out of this header (it is heavy to compile): the loop is behind a pimpl.
#pragma once

#include <memory>

namespace lcm {
class LCM;
}

namespace recoat::bridge {

class ShadowBridge;
class ShadowPublisher;

struct LiveSettings {
  double status_period_s = 1.0;
  int subscription_queue_capacity = 100000;  // messages LCM may hold per channel before we take them
  bool stop_on_signal = true;                // SIGINT / SIGTERM end run()
};

class LiveLoop {
 public:
  LiveLoop(lcm::LCM& lcm, ShadowBridge& bridge, ShadowPublisher& publisher, LiveSettings settings = {});
  ~LiveLoop();

  // Runs until stop() (from any thread) or a signal. Returns the number of messages handled.
  long run();
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace recoat::bridge
