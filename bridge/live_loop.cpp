// The Asio loop around LCM (live_loop.hpp).
#include "bridge/live_loop.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <chrono>
#include <csignal>
#include <lcm/lcm-cpp.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "bridge/channels.hpp"
#include "bridge/wall_clock.hpp"
#include "bridge/shadow_bridge.hpp"
#include "bridge/shadow_publisher.hpp"

namespace recoat::bridge {

struct LiveLoop::Impl {
  lcm::LCM& lcm;
  ShadowBridge& bridge;
  ShadowPublisher& publisher;
  LiveSettings settings;
  boost::asio::io_context io;
  boost::asio::posix::stream_descriptor lcm_fd{io};
  boost::asio::steady_timer status_timer{io};
  boost::asio::signal_set signals{io};
  std::vector<lcm::Subscription*> subscriptions;
  long handled = 0;

  Impl(lcm::LCM& l, ShadowBridge& b, ShadowPublisher& p, LiveSettings s)
      : lcm(l), bridge(b), publisher(p), settings(s) {
    if (!lcm.good()) throw std::runtime_error("LCM is not initialised (bad URL or no multicast route?)");
    for (auto channel : kPrinterChannels) {
      // The raw handler: the bridge decodes itself, so undecodable bytes are counted and logged
      // instead of being dropped inside LCM's typed decode.
      lcm::Subscription* sub = lcm.subscribe(std::string(channel), &Impl::on_message, this);
      sub->setQueueCapacity(settings.subscription_queue_capacity);
      subscriptions.push_back(sub);
    }
    lcm_fd.assign(lcm.getFileno());
  }

  ~Impl() {
    lcm_fd.release();  // LCM owns its descriptor
    for (auto* sub : subscriptions) lcm.unsubscribe(sub);
  }

  void on_message(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    ++handled;
    bridge.handle(channel, rbuf->data, rbuf->data_size, wall_utime());
  }

  void wait_for_messages() {
    lcm_fd.async_wait(boost::asio::posix::stream_descriptor::wait_read, [this](const boost::system::error_code& ec) {
      if (ec) return;  // cancelled: the loop is stopping
      // Drain everything that is ready without blocking, then wait again.
      while (lcm.handleTimeout(0) > 0) {
      }
      wait_for_messages();
    });
  }

  void publish_status_every_period() {
    status_timer.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(settings.status_period_s)));
    status_timer.async_wait([this](const boost::system::error_code& ec) {
      if (ec) return;
      publish_status();
      publish_status_every_period();
    });
  }

  void publish_status() {
    auto status = bridge.status(wall_utime());
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(status.getEncodedSize()));
    status.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    publisher.publish(kStatusChannel, bytes.data(), bytes.size());
  }
};

LiveLoop::LiveLoop(lcm::LCM& lcm, ShadowBridge& bridge, ShadowPublisher& publisher, LiveSettings settings)
    : impl_(std::make_unique<Impl>(lcm, bridge, publisher, settings)) {}

LiveLoop::~LiveLoop() = default;

long LiveLoop::run() {
  Impl& m = *impl_;
  if (m.settings.stop_on_signal) {
    m.signals.add(SIGINT);
    m.signals.add(SIGTERM);
    m.signals.async_wait([&m](const boost::system::error_code& ec, int) {
      if (!ec) m.io.stop();
    });
  }
  m.wait_for_messages();
  m.publish_status();  // one at start, so a listener sees the bridge is up
  m.publish_status_every_period();
  m.io.run();
  m.publish_status();  // the final counts
  return m.handled;
}

void LiveLoop::stop() {
  boost::asio::post(impl_->io, [this] { impl_->io.stop(); });
}

}  // namespace recoat::bridge
