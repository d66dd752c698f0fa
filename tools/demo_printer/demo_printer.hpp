// The demo printer's two outputs of a demo job (demo_job.hpp): published over LCM at the
// printer's own pace, as a controller would (`recoat demo-printer`), or written straight into an
// LCM log file with the timestamps real pace would have given, the file lcm-logger would have
// recorded (`recoat demo-printer --write-log`, and the build's build/demo/demo_job.lcmlog).
#pragma once

#include "tools/demo_printer/demo_job.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace lcm {
class LCM;
}

namespace recoat::demo {

// The default LCM URL: the LCM default group and port, ttl=0 so that nothing leaves the machine
// (TOOLCHAIN.md, "Network hygiene").
using bridge::kDefaultLcmUrl;  // bridge/channels.hpp

// Microseconds since the Unix epoch, now (the system clock).
std::int64_t now_utime();

struct PublishReport {
  std::size_t published = 0;
  double wall_s = 0;                 // steady-clock time from the first event to the last
  std::int64_t first_utime = 0;      // utime stamped on the first and the last message
  std::int64_t last_utime = 0;
};

// Publishes the events in order, `pace` times faster than real (1 = real pace): event i goes
// out when the steady clock reaches start + offset_us / pace, so sleeping never accumulates
// drift. Each message's utime is stamped at its publish time (system clock). Throws
// std::invalid_argument for a pace that is not finite or not in (0, 1e6], std::runtime_error
// naming the event when LCM refuses a publish.
PublishReport publish_job(lcm::LCM& lcm, const std::vector<DemoEvent>& events, double pace);

// Writes the events into an LCM log file (lcm::LogFile, mode "w", replacing the file): each
// event's log timestamp and its message's utime are start_utime + offset_us. Nothing waits;
// the same events give the same bytes. Throws std::runtime_error naming the file when it
// cannot be opened or written.
void write_job_log(const std::string& path, const std::vector<DemoEvent>& events, std::int64_t start_utime);

}  // namespace recoat::demo
