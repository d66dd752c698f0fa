// `recoat demo-printer`: a printer controller's side of a demo print job (docs/cli.md). Publishes
// the job of tools/demo_printer/demo_job.hpp over LCM at real pace (or --pace times faster), or
// with --write-log writes it into an LCM log file with the timestamps real pace would have given,
// without waiting: the build writes build/demo/demo_job.lcmlog this way for the README's replay.
#include "tools/recoat/commands.hpp"
#include "tools/recoat/read_number.hpp"

#include "tools/demo_printer/demo_job.hpp"
#include "tools/demo_printer/demo_printer.hpp"

#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>

namespace recoat::cli {
namespace {

// Numbers are taken as text and read with the one reading of read_number.hpp, so that a
// malformed one exits with status 2 and a reason naming the option, like every other bad input.
long long integer_option(const std::string& option, const std::string& text) {
  const std::optional<long long> v = parse_integer(text);
  if (!v) throw std::invalid_argument(option + " " + text + ": expected an integer");
  return *v;
}

double number_option(const std::string& option, const std::string& text) {
  const std::optional<double> v = parse_number(text);
  if (!v || !std::isfinite(*v)) throw std::invalid_argument(option + " " + text + ": expected a finite number");
  return *v;
}

nlohmann::json bad_messages_json(const std::vector<demo::DemoEvent>& events) {
  nlohmann::json bad = nlohmann::json::array();
  for (const demo::DemoEvent& e : events)
    if (!e.bad_reason.empty())
      bad.push_back({{"layer", e.layer}, {"channel", e.channel}, {"offset_s", e.offset_us * 1e-6},
                     {"reason", e.bad_reason}});
  return bad;
}

std::string bad_messages_text(const std::vector<demo::DemoEvent>& events) {
  std::string text;
  for (const demo::DemoEvent& e : events)
    if (!e.bad_reason.empty())
      text += (text.empty() ? "" : "; ") + std::string("layer ") + std::to_string(e.layer) + " " + e.channel + " " +
              e.bad_reason.substr(0, e.bad_reason.find(" ("));
  return text.empty() ? "none" : text;
}

}  // namespace

void add_demo_printer_command(CLI::App& app) {
  struct Options {
    std::string lcm_url = demo::kDefaultLcmUrl;
    std::string layers = "60";
    std::string job_id = "demo-0001";
    std::string cycle_s = "6";
    std::string pace = "1";
    std::string write_log;
    std::string start_utime;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "demo-printer", "publish a demo print job over LCM at real pace, as a printer controller would, or write it to an LCM log");
  CLI::Option* lcm_opt = cmd->add_option(
      "--lcm", opt->lcm_url, std::string("LCM URL to publish on (default ") + demo::kDefaultLcmUrl + ")")
      ->type_name("URL");
  cmd->add_option("--layers", opt->layers, "layers of the job (default 60)")->type_name("N");
  cmd->add_option("--job", opt->job_id, "job id (default demo-0001)")->type_name("ID");
  cmd->add_option("--cycle-s", opt->cycle_s, "seconds per layer: set-points, pass, return and printing (default 6)")
      ->type_name("S");
  CLI::Option* pace_opt = cmd->add_option("--pace", opt->pace, "publish X times faster than real pace (default 1)")
                                ->type_name("X");
  cmd->add_option("--write-log", opt->write_log,
                  "write the job into this LCM log file at real pace's timestamps, without waiting, and publish nothing")
      ->type_name("FILE");
  CLI::Option* start_opt = cmd->add_option(
      "--start-utime", opt->start_utime, "with --write-log: the job's start, microseconds since the Unix epoch (default now)")
      ->type_name("UTIME");
  cmd->add_flag("--json", opt->json, "print one JSON object instead of the summary line");
  // Unknown arguments reach the callback, which refuses them with status 2 (CLI11's own parse
  // errors have other exit codes).
  cmd->allow_extras();
  cmd->callback([opt, cmd, lcm_opt, pace_opt, start_opt] {
    const bool to_log = !opt->write_log.empty();
    demo::DemoJobOptions job;
    double pace = 1;
    std::vector<demo::DemoEvent> events;
    try {
      if (!cmd->remaining().empty()) throw std::invalid_argument("unexpected argument " + cmd->remaining().front());
      if (to_log && lcm_opt->count() > 0) throw std::invalid_argument("--lcm: --write-log publishes nothing");
      if (to_log && pace_opt->count() > 0)
        throw std::invalid_argument("--pace: --write-log writes real pace's timestamps without waiting");
      if (!to_log && start_opt->count() > 0)
        throw std::invalid_argument("--start-utime needs --write-log (published messages carry their publish time)");
      const long long layers = integer_option("--layers", opt->layers);
      if (layers < 1 || layers > 100000) throw std::invalid_argument("--layers " + opt->layers + ": expected 1 .. 100000");
      job.layers = static_cast<int>(layers);
      job.job_id = opt->job_id;
      job.layer_cycle_s = number_option("--cycle-s", opt->cycle_s);
      pace = number_option("--pace", opt->pace);
      if (!(pace > 0) || pace > 1e6) throw std::invalid_argument("--pace " + opt->pace + ": expected (0, 1e6]");
      job.start_utime = start_opt->count() > 0 ? integer_option("--start-utime", opt->start_utime) : demo::now_utime();
      events = demo::make_demo_job(job);
    } catch (const std::exception& e) {
      report_error("demo-printer", e.what());
      set_exit_code(2);
      return;
    }
    const double duration_s = demo::job_duration_s(events);
    try {
      nlohmann::json j{{"job_id", job.job_id},
                       {"events", events.size()},
                       {"layers", job.layers},
                       {"layer_cycle_s", job.layer_cycle_s},
                       {"duration_s", duration_s},
                       {"bad_messages", bad_messages_json(events)}};
      if (to_log) {
        demo::write_job_log(opt->write_log, events, job.start_utime);
        j.update({{"log", opt->write_log}, {"start_utime", job.start_utime}, {"lcm_url", nullptr}});
        if (!opt->json)
          std::printf("demo-printer: wrote %zu events, %d layers, %.3f s of job %s to %s (start utime %lld); bad: %s\n",
                      events.size(), job.layers, duration_s, job.job_id.c_str(), opt->write_log.c_str(),
                      static_cast<long long>(job.start_utime), bad_messages_text(events).c_str());
      } else {
        lcm::LCM lcm(opt->lcm_url);
        if (!lcm.good())
          throw std::runtime_error("cannot open LCM at " + opt->lcm_url +
                                   " (udpm needs a multicast route: TOOLCHAIN.md, \"Network hygiene\")");
        std::fprintf(stderr, "recoat demo-printer: publishing %zu events of job %s over %.1f s on %s\n", events.size(),
                     job.job_id.c_str(), duration_s / pace, opt->lcm_url.c_str());
        const demo::PublishReport r = demo::publish_job(lcm, events, pace);
        j.update({{"log", nullptr}, {"lcm_url", opt->lcm_url}, {"pace", pace}, {"wall_s", r.wall_s},
                  {"start_utime", r.first_utime}});
        if (!opt->json)
          std::printf("demo-printer: published %zu events, %d layers, %.3f s of job %s in %.3f s (pace %g) on %s; "
                      "bad: %s\n",
                      r.published, job.layers, duration_s, job.job_id.c_str(), r.wall_s, pace,
                      opt->lcm_url.c_str(), bad_messages_text(events).c_str());
      }
      if (opt->json) std::cout << j.dump(2) << "\n";
    } catch (const std::exception& e) {
      report_error("demo-printer", e.what());
      set_exit_code(1);
    }
  });
}

}  // namespace recoat::cli
