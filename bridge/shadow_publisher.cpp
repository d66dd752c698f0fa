// Shadow-mode publishing (shadow_publisher.hpp).
#include "bridge/shadow_publisher.hpp"

#include <lcm/lcm-cpp.hpp>
#include <string>

#include "bridge/channels.hpp"

namespace recoat::bridge {

bool ShadowPublisher::publish(std::string_view channel, const void* data, std::size_t size) {
  if (is_printer_channel(channel)) {
    ++refused_;
    return false;
  }
  if (lcm_.publish(std::string(channel), data, static_cast<unsigned>(size)) != 0) {
    ++failed_;
    return false;
  }
  return true;
}

}  // namespace recoat::bridge
