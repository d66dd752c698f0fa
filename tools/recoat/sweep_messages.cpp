#include "tools/recoat/sweep_messages.hpp"
#include "tools/recoat/json_fields.hpp"

#include <nlohmann/json.hpp>

#include <stdexcept>

namespace recoat::cli {
namespace {

constexpr int kMessageVersion = 1;

nlohmann::json parse_message(const std::string& text, const std::string& where) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(where + ": not JSON (" + e.what() + ")");
  }
  if (!j.is_object()) throw std::invalid_argument(where + ": not a JSON object");
  return j;
}

void check_version(const nlohmann::json& j, const std::string& where) {
  const int version = get_at<int>(j, "message_version", where);
  if (version != kMessageVersion)
    throw std::invalid_argument(where + ": message version " + std::to_string(version) + ", this recoat speaks " +
                                std::to_string(kMessageVersion) + " (every rank must run the same build)");
}

// Text that may hold bytes that are not UTF-8 (a path in an exception's message) is sent with
// those bytes replaced rather than refused.
std::string dump(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace

std::string setup_message(const WorkerSetup& s) {
  return dump({{"message_version", kMessageVersion},
               {"scene_origin", s.scene_origin},
               {"scene_text", s.scene_text},
               {"base_directory", s.base_directory},
               {"threads_per_run", s.threads_per_run},
               {"paraview", s.paraview},
               {"out_dir", s.out_dir}});
}

WorkerSetup setup_from_message(const std::string& text) {
  const std::string where = "sweep setup from rank 0";
  const nlohmann::json j = parse_message(text, where);
  check_version(j, where);
  WorkerSetup s;
  s.scene_origin = get_at<std::string>(j, "scene_origin", where);
  s.scene_text = get_at<std::string>(j, "scene_text", where);
  s.base_directory = get_at<std::string>(j, "base_directory", where);
  s.threads_per_run = get_at<int>(j, "threads_per_run", where);
  s.paraview = get_at<bool>(j, "paraview", where);
  s.out_dir = get_at<std::string>(j, "out_dir", where);
  return s;
}

std::string task_message(const SweepRun& run) {
  return dump({{"message_version", kMessageVersion},
               {"run", run.index},
               {"point", run.point},
               {"repeat", run.repeat},
               {"seed", run.seed},
               {"id", run.id},
               {"overrides", run.overrides}});
}

SweepRun task_from_message(const std::string& text) {
  const std::string where = "sweep task from rank 0";
  const nlohmann::json j = parse_message(text, where);
  check_version(j, where);
  SweepRun run;
  run.index = get_at<std::size_t>(j, "run", where);
  run.point = get_at<std::size_t>(j, "point", where);
  run.repeat = get_at<int>(j, "repeat", where);
  run.seed = get_at<std::uint64_t>(j, "seed", where);
  run.id = get_at<std::string>(j, "id", where);
  run.overrides = get_at<std::vector<std::string>>(j, "overrides", where);
  return run;
}

std::string reply_message(const RunReply& r) {
  nlohmann::json j = {{"message_version", kMessageVersion},
                      {"ok", r.ok},
                      {"error", r.error},
                      {"log", r.log},
                      {"wall_s", r.wall_s},
                      {"host", r.host}};
  j["record"] = r.record ? run_record_json(*r.record) : nlohmann::json();
  return dump(j);
}

RunReply reply_from_message(const std::string& text, const std::string& where) {
  const nlohmann::json j = parse_message(text, where);
  check_version(j, where);
  RunReply r;
  r.ok = get_at<bool>(j, "ok", where);
  r.error = get_at<std::string>(j, "error", where);
  r.log = get_at<std::vector<std::string>>(j, "log", where);
  r.wall_s = get_at<double>(j, "wall_s", where);
  r.host = get_at<std::string>(j, "host", where);
  const nlohmann::json record = get_at<nlohmann::json>(j, "record", where);
  if (r.ok) {
    if (record.is_null()) throw std::invalid_argument(where + ": 'ok' but no 'record'");
    r.record = run_record_from_json(record, where + ": record");
  }
  return r;
}

}  // namespace recoat::cli
