// Publishing a demo job over LCM at pace, and writing it into an LCM log file (demo_printer.hpp).
#include "tools/demo_printer/demo_printer.hpp"

#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <thread>

namespace recoat::demo {

std::int64_t now_utime() {
  using namespace std::chrono;
  return duration_cast<microseconds>(system_clock::now().time_since_epoch()).count();
}

PublishReport publish_job(lcm::LCM& lcm, const std::vector<DemoEvent>& events, double pace) {
  if (!std::isfinite(pace) || !(pace > 0) || pace > 1e6)
    throw std::invalid_argument("--pace " + std::to_string(pace) + ": expected a number in (0, 1e6]");
  using clock = std::chrono::steady_clock;
  PublishReport report;
  const clock::time_point start = clock::now();
  for (std::size_t i = 0; i < events.size(); ++i) {
    const DemoEvent& e = events[i];
    // Targets are measured from the job's start, not from the previous event, so an event
    // published late does not push the rest of the job later.
    const auto due = start + std::chrono::duration_cast<clock::duration>(
                                 std::chrono::duration<double, std::micro>(static_cast<double>(e.offset_us) / pace));
    std::this_thread::sleep_until(due);
    const std::int64_t utime = now_utime();
    const std::vector<std::uint8_t> bytes = encode_event(e, utime);
    if (lcm.publish(e.channel, bytes.data(), static_cast<unsigned int>(bytes.size())) != 0)
      throw std::runtime_error("LCM refused to publish event " + std::to_string(i) + " (layer " +
                               std::to_string(e.layer) + ") on " + e.channel);
    if (i == 0) report.first_utime = utime;
    report.last_utime = utime;
    ++report.published;
  }
  report.wall_s = std::chrono::duration<double>(clock::now() - start).count();
  return report;
}

void write_job_log(const std::string& path, const std::vector<DemoEvent>& events, std::int64_t start_utime) {
  lcm::LogFile log(path, "w");
  if (!log.good()) throw std::runtime_error("cannot open " + path + " for writing");
  for (std::size_t i = 0; i < events.size(); ++i) {
    const DemoEvent& e = events[i];
    const std::int64_t utime = start_utime + e.offset_us;
    std::vector<std::uint8_t> bytes = encode_event(e, utime);
    lcm::LogEvent entry{};
    entry.timestamp = utime;
    entry.channel = e.channel;
    entry.datalen = static_cast<std::int32_t>(bytes.size());
    entry.data = bytes.data();
    if (log.writeEvent(&entry) != 0)
      throw std::runtime_error("writing event " + std::to_string(i) + " to " + path + " failed");
  }
  // LogFile closes (and flushes) in its destructor without reporting; flush here to see errors.
  if (std::fflush(log.getFilePtr()) != 0) throw std::runtime_error("writing " + path + " failed (flush)");
}

}  // namespace recoat::demo
