// The bridge's only way out onto LCM. Shadow mode is enforced here, in one place: a publish on
// a printer -> bridge channel (channels.hpp) is refused and counted, never sent, whatever code
// asks for it. LCM's publish is thread-safe (lcm.h), so the prediction thread publishes directly.
#pragma once

#include <atomic>
#include <cstdint>
#include <string_view>

namespace lcm {
class LCM;
}

namespace recoat::bridge {

class ShadowPublisher {
 public:
  explicit ShadowPublisher(lcm::LCM& lcm) : lcm_(lcm) {}

  // Sends the encoded message; false when refused (a printer channel) or when LCM fails.
  bool publish(std::string_view channel, const void* data, std::size_t size);

  std::int64_t refused() const { return refused_.load(); }
  std::int64_t failed() const { return failed_.load(); }

 private:
  lcm::LCM& lcm_;
  std::atomic<std::int64_t> refused_{0};
  std::atomic<std::int64_t> failed_{0};
};

}  // namespace recoat::bridge
