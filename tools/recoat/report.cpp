// `recoat report DB`: one job's per-layer porosity from the bridge's SQLite log (docs/cli.md,
// docs/database.md), as a table or JSON, and a chart of porosity per layer (SVG).
//
// The log is opened through a "file:...?mode=ro" URI, so a report can run beside a live bridge
// (WAL lets it read the committed layers while the bridge writes) and can never change the log.
// A missing, damaged or foreign database is bad input: one line on stderr and exit status 2.
#include "tools/recoat/commands.hpp"

#include "bridge/job_log.hpp"
#include "sim/output/svg_chart.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace recoat::cli {
namespace {

namespace fs = std::filesystem;

// A job id as part of a file name: anything but letters, digits, '.', '-' and '_' becomes '_'
// (a job id is the printer's string, and may hold a '/').
std::string file_name_part(const std::string& job_id) {
  std::string s = job_id;
  for (char& c : s) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                       c == '-' || c == '_';
    if (!plain) c = '_';
  }
  return s.empty() ? "job" : s;
}

// Beside the database: out/demo.db, job demo-0001 -> out/demo_demo-0001.svg.
std::string default_chart_path(const std::string& db, const std::string& job_id) {
  const fs::path p(db);
  return (p.parent_path() / (p.stem().string() + "_" + file_name_part(job_id) + ".svg")).string();
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string joined(const std::set<std::string>& words) {
  std::string s;
  for (const auto& w : words) s += (s.empty() ? "" : ", ") + (w.empty() ? std::string("(unknown)") : w);
  return s;
}

// The event counts as one line, "not_finite 1, note 2", or "none".
std::string events_text(const std::map<std::string, std::int64_t>& events) {
  std::string ev;
  for (const auto& [reason, n] : events) ev += (ev.empty() ? "" : ", ") + reason + " " + std::to_string(n);
  return ev.empty() ? "none" : ev;
}

// The chart: porosity ± sd per layer, joined; layers whose deadline was missed or that got
// only the fitted tier marked apart, so a jump in the line can be told from a model fallback.
// Returns false (nothing written) when no layer has a porosity: there is no range to draw.
bool write_chart(const std::string& path, const std::string& db, const std::string& job_id,
                 const std::vector<bridge::LoggedLayer>& layers, const std::map<std::string, std::int64_t>& events) {
  sim::Chart chart;
  chart.title = "Predicted porosity per layer: job " + job_id;
  chart.x = {"layer"};
  chart.y = {"predicted porosity (mean over the pass), fraction"};
  sim::ChartSeries porosity, missed, fitted;
  porosity.label = "porosity, error bar 1 sd";
  missed.label = "deadline missed";
  missed.line = false;
  missed.marker = sim::MarkerShape::square;
  missed.hollow_marker = true;
  fitted.label = "fitted tier only (no particles)";
  fitted.line = false;
  fitted.marker = sim::MarkerShape::triangle;
  fitted.hollow_marker = true;
  bool any_finite = false, any_gap = false;
  std::set<std::string> models;
  for (const auto& l : layers) {
    const double sd = std::isfinite(l.porosity_sd) ? l.porosity_sd : 0.0;
    // A layer with no answer stays NaN: the chart breaks the line there instead of drawing 0.
    porosity.points.push_back({double(l.layer), l.porosity, sd});
    any_finite = any_finite || std::isfinite(l.porosity);
    any_gap = any_gap || !std::isfinite(l.porosity);
    if (std::isfinite(l.porosity) && !l.deadline_met) missed.points.push_back({double(l.layer), l.porosity, 0});
    if (std::isfinite(l.porosity) && l.fidelity == "fitted") fitted.points.push_back({double(l.layer), l.porosity, 0});
    models.insert(l.model);
  }
  if (!any_finite) return false;
  // Layers are whole numbers: a margin of one layer, not a padding to "nice" negative ticks.
  chart.x.min = layers.front().layer - 1.0;
  chart.x.max = layers.back().layer + 1.0;
  chart.series.push_back(porosity);
  if (!missed.points.empty()) chart.series.push_back(missed);
  if (!fitted.points.empty()) chart.series.push_back(fitted);
  chart.notes.push_back(std::to_string(layers.size()) + " layers from " + db + "; model " + joined(models));
  chart.notes.push_back("events: " + events_text(events));
  if (any_gap) chart.notes.push_back("a gap in the line: a layer without a prediction (see the table)");
  try {
    sim::write_svg_chart(path, chart);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot write the chart " + path + ": " + e.what());
  }
  return true;
}

}  // namespace

void add_report_command(CLI::App& app) {
  struct Options {
    std::string db;
    std::string job;
    std::string chart;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("report", "a job's per-layer porosity from the bridge's SQLite log: table and chart");
  cmd->add_option("DB", opt->db, "the SQLite log written by recoat bridge or recoat replay (--db)")->required();
  cmd->add_option("--job", opt->job, "the job to report (default: the job with the latest committed layer)");
  cmd->add_option("--chart", opt->chart, "where to write the SVG chart (default: beside DB, <DB stem>_<job>.svg)");
  cmd->add_flag("--json", opt->json, "print one JSON object");
  cmd->callback([opt] {
    // Reading the log: anything wrong here is the database given, so bad input (status 2).
    std::string job_id;
    std::vector<bridge::LoggedLayer> layers;
    std::map<std::string, std::int64_t> events;
    try {
      std::error_code ec;
      if (!fs::exists(opt->db, ec)) throw std::invalid_argument(opt->db + ": no such file");
      if (fs::is_directory(opt->db, ec)) throw std::invalid_argument(opt->db + ": is a directory, not a database");
      const bridge::JobLog log(bridge::read_only_uri(opt->db));
      if (opt->job.empty()) {
        const auto latest = log.latest_job();
        if (!latest) throw std::invalid_argument(opt->db + ": the log holds no committed layer yet: nothing to report");
        job_id = latest->job_id;
      } else {
        const auto ids = log.job_ids();
        if (std::find(ids.begin(), ids.end(), opt->job) == ids.end()) {
          std::string known;
          for (const auto& id : ids) known += (known.empty() ? "" : ", ") + id;
          throw std::invalid_argument(opt->db + ": no job '" + opt->job + "' in the log (jobs: " +
                                      (known.empty() ? std::string("none") : known) + ")");
        }
        job_id = opt->job;
      }
      layers = log.layers(job_id);
      events = log.event_counts(job_id);
    } catch (const std::exception& e) {
      report_error("report", e.what());
      set_exit_code(2);
      return;
    }

    try {
      const std::string chart_path = opt->chart.empty() ? default_chart_path(opt->db, job_id) : opt->chart;
      const bool charted = write_chart(chart_path, opt->db, job_id, layers, events);
      if (opt->json) {
        nlohmann::json j;
        j["db"] = opt->db;
        j["job_id"] = job_id;
        j["layers"] = nlohmann::json::array();
        for (const auto& l : layers)
          j["layers"].push_back({{"layer", l.layer},
                                 {"porosity", number_or_null(l.porosity)},
                                 {"porosity_sd", number_or_null(l.porosity_sd)},
                                 {"fidelity", l.fidelity},
                                 {"deadline_met", l.deadline_met},
                                 {"compute_s", number_or_null(l.compute_s)},
                                 {"thickness_mm", number_or_null(l.thickness_mm)},
                                 {"speed_mm_s", number_or_null(l.speed_mm_s)},
                                 {"window_runs", l.window_runs < 0 ? nlohmann::json(nullptr)
                                                                   : nlohmann::json(l.window_runs)}});
        j["events"] = nlohmann::json::object();
        for (const auto& [reason, n] : events) j["events"][reason] = n;
        j["chart"] = charted ? nlohmann::json(chart_path) : nlohmann::json(nullptr);
        std::cout << j.dump(2) << "\n";
        return;
      }
      std::set<std::string> models;
      for (const auto& l : layers) models.insert(l.model);
      std::printf("job %s in %s: %zu layers, model %s\n", job_id.c_str(), opt->db.c_str(), layers.size(),
                  joined(models).c_str());
      std::printf("%6s %9s %7s %-12s %-8s %10s %12s %10s\n", "layer", "porosity", "sd", "fidelity", "deadline",
                  "compute_ms", "thickness_mm", "speed_mm_s");
      for (const auto& l : layers) {
        char porosity[16] = "-", sd[16] = "-";
        if (std::isfinite(l.porosity)) std::snprintf(porosity, sizeof porosity, "%.4f", l.porosity);
        if (std::isfinite(l.porosity_sd)) std::snprintf(sd, sizeof sd, "%.4f", l.porosity_sd);
        std::printf("%6d %9s %7s %-12s %-8s %10.1f %12.3f %10.1f%s%s\n", l.layer, porosity, sd, l.fidelity.c_str(),
                    l.deadline_met ? "met" : "MISSED", 1e3 * l.compute_s, l.thickness_mm, l.speed_mm_s,
                    l.message.empty() ? "" : "  -- ", l.message.c_str());
      }
      std::printf("events: %s\n", events_text(events).c_str());
      if (charted) std::printf("chart: %s\n", chart_path.c_str());
      else std::printf("chart: not written (no layer has a porosity)\n");
    } catch (const std::exception& e) {  // the chart could not be written
      report_error("report", e.what());
      set_exit_code(1);
    }
  });
}

}  // namespace recoat::cli
