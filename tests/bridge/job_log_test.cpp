// The bridge's SQLite log (bridge/job_log.hpp): every record type comes back as written; a batch
// is one transaction, so a failing record leaves nothing of its batch; an older schema is
// migrated with its rows kept, a newer one and a file that is not a database are refused with
// the path in the message; a read-only URI reads and refuses writes saying "read-only"; a full
// database refuses a batch saying "full" and takes writes again once there is room; progress
// and the latest job come from committed layers; and a writer killed with SIGKILL at random
// moments leaves a database that passes integrity_check and holds every layer it had committed.
//
// The tables are checked with SQLite's own C API as well as through JobLog's readers: the
// schema documented in docs/database.md is what outside tools (the sqlite3 shell) see.
#include "bridge/job_log.hpp"
#include "tests/bridge/temp_dir.hpp"

#include <catch2/catch.hpp>
#include <sqlite3.h>

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;
using namespace recoat;
using bridge::CommandRecord;
using bridge::EventRecord;
using bridge::JobLog;
using bridge::LayerRecord;
using bridge::LogRecord;

namespace {

using bridge::test::TempDir;

// A second connection straight through SQLite, to see the tables as the sqlite3 shell would.
class RawDb {
 public:
  explicit RawDb(const std::string& path) {
    REQUIRE(sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_URI, nullptr) == SQLITE_OK);
  }
  ~RawDb() { sqlite3_close_v2(db_); }
  RawDb(const RawDb&) = delete;
  RawDb& operator=(const RawDb&) = delete;

  void exec(const std::string& sql) {
    char* err = nullptr;
    const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err);
    INFO(sql << ": " << (err ? err : ""));
    sqlite3_free(err);
    REQUIRE(rc == SQLITE_OK);
  }
  // Every row of a query, each column as text ("NULL" for NULL).
  std::vector<std::vector<std::string>> rows(const std::string& sql) {
    sqlite3_stmt* s = nullptr;
    INFO(sql);
    REQUIRE(sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) == SQLITE_OK);
    std::vector<std::vector<std::string>> out;
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
      std::vector<std::string> row;
      for (int i = 0; i < sqlite3_column_count(s); ++i) {
        const unsigned char* t = sqlite3_column_text(s, i);
        row.push_back(t ? reinterpret_cast<const char*>(t) : "NULL");
      }
      out.push_back(row);
    }
    sqlite3_finalize(s);
    REQUIRE(rc == SQLITE_DONE);
    return out;
  }
  std::string value(const std::string& sql) {
    const auto r = rows(sql);
    REQUIRE(!r.empty());
    return r[0][0];
  }
  long long count(const std::string& table) { return std::stoll(value("SELECT COUNT(*) FROM " + table)); }

 private:
  sqlite3* db_ = nullptr;
};

LayerRecord sample_layer(const std::string& job_id, std::uint32_t layer) {
  LayerRecord r;
  r.job_id = job_id;
  r.sand_lot = "lot-7 silica:ceramsite 3:7";
  r.commands.layer = layer;
  r.commands.thickness_mm = 0.28;
  r.commands.silica_mass_fraction = 0.3;
  r.commands.substrate = layer == 0 ? firmware::Substrate::rough_floor : firmware::Substrate::previous_layer;
  r.commands.segment_count = 2;
  r.commands.segments[0] = {100.0, 160.0 + layer, 100.0, 0.05};
  r.commands.segments[1] = {80.0, 120.0, 0.0, 0.0};
  r.pass_start_utime = 1'765'700'000'000'000 + std::int64_t(layer) * 10'000'000;
  r.pass_end_utime = r.pass_start_utime + 1'300'000;
  r.received_utime = r.pass_end_utime + 250;
  r.prediction.porosity = 0.41 + 0.001 * layer;
  r.prediction.porosity_sd = 0.044;
  r.prediction.profile_cells = 3;
  r.prediction.profile[0] = 0.40;
  r.prediction.profile[1] = 0.41;
  r.prediction.profile[2] = 0.4251;
  r.prediction.fidelity = firmware::Fidelity::window_dem;
  r.prediction.compute_s = 0.27;
  r.prediction.deadline_met = true;
  r.prediction.window_runs = 2;
  std::snprintf(r.prediction.message.data(), r.prediction.message.size(), "%s", "");
  r.model = "realtime";
  r.predicted_utime = r.received_utime + 270'000;
  return r;
}

CommandRecord sample_speed(const std::string& job_id, std::int32_t layer) {
  CommandRecord c;
  c.received_utime = 1'765'700'000'000'100;
  c.utime = 1'765'700'000'000'000;
  c.channel = "RECOATER_SPEED";
  c.job_id = job_id;
  c.layer = layer;
  c.speed_mm_s = 160.0;
  return c;
}

EventRecord sample_rejection(const std::string& job_id, std::int32_t layer, const std::string& reason) {
  EventRecord e;
  e.received_utime = 1'765'700'000'500'000;
  e.channel = "LAYER_COMMAND";
  e.kind = "rejected";
  e.reason = reason;
  e.detail = "LAYER_COMMAND layer " + std::to_string(layer) + ": " + reason;
  e.job_id = job_id;
  e.layer = layer;
  return e;
}

std::string file_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

}  // namespace

TEST_CASE("Every record type comes back from the log as it was written", "[bridge][job_log]") {
  TempDir tmp;
  const std::string path = tmp.file("round_trip.db");

  LayerRecord layer = sample_layer("demo-0001", 0);
  std::snprintf(layer.prediction.message.data(), layer.prediction.message.size(), "%s", "fitted tier: deadline");
  CommandRecord speed = sample_speed("demo-0001", 0);
  CommandRecord vibration;
  vibration.received_utime = 11;
  vibration.utime = 10;
  vibration.channel = "RECOATER_VIBRATION";
  vibration.job_id = "demo-0001";
  vibration.layer = 0;
  vibration.frequency_Hz = 120.5;
  vibration.amplitude_mm = 0.07;
  CommandRecord pass_end;
  pass_end.received_utime = 21;
  pass_end.utime = 20;
  pass_end.channel = "LAYER_COMMAND";
  pass_end.job_id = "demo-0001";
  pass_end.layer = 0;
  pass_end.event = 2;
  pass_end.thickness_mm = 0.28;
  pass_end.silica_mass_fraction = 0.3;
  pass_end.pass_length_mm = 180;
  pass_end.sand_lot = "lot-7";
  EventRecord rejected = sample_rejection("demo-0001", 3, "layer_skipped");
  EventRecord resumed;
  resumed.received_utime = 5;
  resumed.kind = "resumed";
  resumed.detail = "resumed job demo-0001 after layer 0";
  resumed.job_id = "demo-0001";

  {
    JobLog log(path);
    CHECK(log.schema_version() == bridge::kLogSchemaVersion);
    CHECK(log.path() == path);
    CHECK_FALSE(log.read_only());
    REQUIRE(log.write({speed, vibration, pass_end, layer, rejected, resumed}));
    CHECK(log.last_error().empty());
  }

  JobLog log(path);  // reopened: what was committed is in the file
  CHECK(log.job_ids() == std::vector<std::string>{"demo-0001"});
  const auto layers = log.layers("demo-0001");
  REQUIRE(layers.size() == 1);
  const auto& l = layers[0];
  CHECK(l.job_id == "demo-0001");
  CHECK(l.layer == 0);
  CHECK(l.porosity == layer.prediction.porosity);
  CHECK(l.porosity_sd == layer.prediction.porosity_sd);
  CHECK(l.fidelity == "window_dem");
  CHECK(l.deadline_met);
  CHECK(l.compute_s == 0.27);
  CHECK(l.error == "none");
  CHECK(l.message == "fitted tier: deadline");
  CHECK(l.thickness_mm == 0.28);
  CHECK(l.silica_mass_fraction == 0.3);
  CHECK(l.segment_count == 2);
  CHECK(l.speed_mm_s == 160.0);
  CHECK(l.frequency_Hz == 100.0);
  CHECK(l.amplitude_mm == 0.05);
  CHECK(l.model == "realtime");
  CHECK(l.window_runs == 2);
  CHECK(l.pass_end_utime == layer.pass_end_utime);
  CHECK(log.event_counts("demo-0001") == std::map<std::string, std::int64_t>{{"layer_skipped", 1}, {"resumed", 1}});
  CHECK(log.event_counts("another-job").empty());

  // The tables as the sqlite3 shell sees them.
  RawDb raw(path);
  CHECK(raw.rows("SELECT job_id, sand_lot, first_utime, first_received_utime FROM jobs") ==
        std::vector<std::vector<std::string>>{{"demo-0001", layer.sand_lot, std::to_string(layer.pass_start_utime),
                                               std::to_string(layer.received_utime)}});
  CHECK(raw.rows("SELECT layer, pass_start_utime, pass_end_utime, received_utime, thickness_mm, silica_mass_fraction, "
                 "substrate, pass_length_mm, segment_count FROM layers") ==
        std::vector<std::vector<std::string>>{{"0", std::to_string(layer.pass_start_utime),
                                               std::to_string(layer.pass_end_utime),
                                               std::to_string(layer.received_utime), "0.28", "0.3", "rough_floor",
                                               "180.0", "2"}});
  CHECK(raw.rows("SELECT segment, length_mm, speed_mm_s, frequency_Hz, amplitude_mm FROM layer_segments "
                 "ORDER BY segment") ==
        std::vector<std::vector<std::string>>{{"0", "100.0", "160.0", "100.0", "0.05"},
                                              {"1", "80.0", "120.0", "0.0", "0.0"}});
  CHECK(raw.rows("SELECT porosity, porosity_sd, profile, fidelity, compute_s, deadline_met, error, message, model, "
                 "predicted_utime, window_runs FROM predictions") ==
        std::vector<std::vector<std::string>>{{"0.41", "0.044", "[0.4,0.41,0.4251]", "window_dem", "0.27", "1", "none",
                                               "fitted tier: deadline", "realtime",
                                               std::to_string(layer.predicted_utime), "2"}});
  CHECK(raw.value("SELECT json_extract(profile, '$[2]') FROM predictions") == "0.4251");
  CHECK(raw.rows("SELECT received_utime, utime, channel, job_id, layer, speed_mm_s, frequency_Hz, amplitude_mm, event, "
                 "thickness_mm, silica_mass_fraction, pass_length_mm, sand_lot FROM commands ORDER BY id") ==
        std::vector<std::vector<std::string>>{
            {std::to_string(speed.received_utime), std::to_string(speed.utime), "RECOATER_SPEED", "demo-0001", "0",
             "160.0", "0.0", "0.0", "0", "0.0", "0.0", "0.0", ""},
            {"11", "10", "RECOATER_VIBRATION", "demo-0001", "0", "0.0", "120.5", "0.07", "0", "0.0", "0.0", "0.0", ""},
            {"21", "20", "LAYER_COMMAND", "demo-0001", "0", "0.0", "0.0", "0.0", "2", "0.28", "0.3", "180.0",
             "lot-7"}});
  CHECK(raw.rows("SELECT received_utime, channel, kind, reason, detail, job_id, layer FROM events ORDER BY id") ==
        std::vector<std::vector<std::string>>{
            {std::to_string(rejected.received_utime), "LAYER_COMMAND", "rejected", "layer_skipped", rejected.detail,
             "demo-0001", "3"},
            {"5", "", "resumed", "", resumed.detail, "demo-0001", "-1"}});
}

TEST_CASE("A prediction without an answer is logged with a NULL porosity, not a porosity of 0", "[bridge][job_log]") {
  TempDir tmp;
  const std::string path = tmp.file("no_answer.db");
  LayerRecord r = sample_layer("demo-0002", 0);
  r.prediction = firmware::Prediction{};
  r.prediction.error = firmware::PredictError::invalid_commands;
  std::snprintf(r.prediction.message.data(), r.prediction.message.size(), "%s", "segment 0: speed_mm_s = nan");
  JobLog log(path);
  REQUIRE(log.write({r}));
  const auto layers = log.layers("demo-0002");
  REQUIRE(layers.size() == 1);
  CHECK(std::isnan(layers[0].porosity));
  CHECK(std::isnan(layers[0].porosity_sd));
  CHECK(layers[0].fidelity == "none");
  CHECK(layers[0].error == "invalid_commands");
  RawDb raw(path);
  CHECK(raw.rows("SELECT porosity, porosity_sd, profile FROM predictions") ==
        std::vector<std::vector<std::string>>{{"NULL", "NULL", "[]"}});
}

TEST_CASE("A batch is one transaction: a failing record leaves nothing of its batch", "[bridge][job_log]") {
  TempDir tmp;
  const std::string path = tmp.file("atomic.db");
  JobLog log(path);
  REQUIRE(log.write({sample_speed("demo-0001", 0), sample_layer("demo-0001", 0)}));

  // Layer 0 again, after good records in the same batch: the bridge prevents this, the log
  // must still refuse it whole.
  const std::vector<LogRecord> batch = {sample_speed("demo-0001", 1), sample_rejection("demo-0001", 1, "stale"),
                                        sample_layer("demo-0001", 1), sample_layer("demo-0001", 0)};
  CHECK_FALSE(log.write(batch));
  const std::string& e = log.last_error();
  INFO(e);
  CHECK(e.find(path) == 0);
  CHECK(e.find("SQLITE_CONSTRAINT_PRIMARYKEY") != std::string::npos);
  CHECK(e.find("UNIQUE constraint failed: layers.job_id, layers.layer") != std::string::npos);
  CHECK(e.find("layer 0 of job demo-0001") != std::string::npos);
  CHECK(e.find("already in the log") != std::string::npos);
  CHECK(e.find("record 4 of 4") != std::string::npos);

  RawDb raw(path);
  CHECK(raw.count("commands") == 1);
  CHECK(raw.count("events") == 0);
  CHECK(raw.count("layers") == 1);
  CHECK(raw.count("layer_segments") == 2);
  CHECK(raw.count("predictions") == 1);
  CHECK(log.progress("demo-0001")->last_layer == 0);

  // The connection is usable after the failure: the same batch without the duplicate commits.
  REQUIRE(log.write({batch[0], batch[1], batch[2]}));
  CHECK(log.last_error().empty());
  CHECK(raw.count("layers") == 2);
  CHECK(log.progress("demo-0001")->last_layer == 1);
}

TEST_CASE("A version-1 log is migrated to the current version on open with its rows kept", "[bridge][job_log]") {
  TempDir tmp;
  const std::string path = tmp.file("v1.db");
  bridge::create_schema_at_version(path, 1);
  {
    RawDb raw(path);
    CHECK(raw.value("PRAGMA user_version") == "1");
    CHECK(raw.value("PRAGMA journal_mode") == "wal");
    CHECK(raw.count("pragma_table_info('predictions') WHERE name = 'model'") == 0);
    // Rows as a version-1 bridge wrote them.
    raw.exec("INSERT INTO jobs VALUES('old-job', 'lot-1', 100, 101)");
    raw.exec("INSERT INTO layers VALUES('old-job', 0, 100, 200, 201, 0.3, 0.25, 'rough_floor', 180, 1)");
    raw.exec("INSERT INTO layer_segments VALUES('old-job', 0, 0, 180, 150, 90, 0.04)");
    raw.exec("INSERT INTO predictions VALUES('old-job', 0, 0.43, 0.05, '[0.43]', 'window_dem', 0.3, 1, 'none', '', 300)");
    raw.exec("INSERT INTO events(received_utime, channel, kind, reason, detail, job_id, layer) "
             "VALUES(150, 'LAYER_COMMAND', 'rejected', 'out_of_range', 'thickness_mm = 7', 'old-job', 1)");
  }

  {
    JobLog log(path);
    CHECK(log.schema_version() == 3);
    const auto layers = log.layers("old-job");
    REQUIRE(layers.size() == 1);
    CHECK(layers[0].porosity == 0.43);
    CHECK(layers[0].speed_mm_s == 150);
    CHECK(layers[0].model.empty());        // unknown for layers logged before version 2
    CHECK(layers[0].window_runs == -1);    // and the runs before version 3
    CHECK(log.event_counts("old-job") == std::map<std::string, std::int64_t>{{"out_of_range", 1}});
    REQUIRE(log.write({sample_layer("old-job", 1)}));
    CHECK(log.progress("old-job")->last_layer == 1);
  }

  RawDb raw(path);
  CHECK(raw.value("PRAGMA user_version") == "3");
  CHECK(raw.count("pragma_table_info('predictions') WHERE name = 'model'") == 1);
  CHECK(raw.count("pragma_table_info('predictions') WHERE name = 'window_runs'") == 1);
  CHECK(raw.count("sqlite_master WHERE type = 'index' AND name = 'events_by_job_reason'") == 1);
  CHECK(raw.count("sqlite_master WHERE type = 'index' AND name = 'events_by_job'") == 0);
  CHECK(raw.rows("SELECT layer, porosity, model, quote(window_runs) FROM predictions ORDER BY layer") ==
        std::vector<std::vector<std::string>>{{"0", "0.43", "", "NULL"}, {"1", "0.411", "realtime", "2"}});
  CHECK(raw.count("events") == 1);
  CHECK(raw.value("PRAGMA integrity_check") == "ok");
}

TEST_CASE("A version-2 log gains window_runs (NULL for its old rows) on open", "[bridge][job_log]") {
  TempDir tmp;
  const std::string path = tmp.file("v2.db");
  bridge::create_schema_at_version(path, 2);
  {
    RawDb raw(path);
    CHECK(raw.count("pragma_table_info('predictions') WHERE name = 'window_runs'") == 0);
    raw.exec("INSERT INTO jobs VALUES('old-job', 'lot-1', 100, 101)");
    raw.exec("INSERT INTO layers VALUES('old-job', 0, 100, 200, 201, 0.3, 0.25, 'rough_floor', 180, 1)");
    raw.exec("INSERT INTO predictions VALUES('old-job', 0, 0.43, 0.05, '[0.43]', 'window_dem', 0.3, 1, 'none', '', "
             "300, 'realtime')");
  }
  {
    JobLog log(path);
    CHECK(log.schema_version() == 3);
    CHECK(log.layers("old-job")[0].model == "realtime");
    CHECK(log.layers("old-job")[0].window_runs == -1);
    auto fitted = sample_layer("old-job", 1);
    fitted.prediction.fidelity = firmware::Fidelity::fitted;
    fitted.prediction.window_runs = 0;  // the fitted tier's answer: no window run
    REQUIRE(log.write({fitted}));
    CHECK(log.layers("old-job")[1].window_runs == 0);
  }
  RawDb raw(path);
  CHECK(raw.value("PRAGMA user_version") == "3");
  CHECK(raw.rows("SELECT layer, quote(window_runs) FROM predictions ORDER BY layer") ==
        std::vector<std::vector<std::string>>{{"0", "NULL"}, {"1", "0"}});
  CHECK(raw.value("PRAGMA integrity_check") == "ok");
}

TEST_CASE("A version-1 log opened read-only is read as it is, without migrating it", "[bridge][job_log]") {
  TempDir tmp;
  const std::string path = tmp.file("v1_ro.db");
  bridge::create_schema_at_version(path, 1);
  {
    RawDb raw(path);
    raw.exec("INSERT INTO jobs VALUES('old-job', 'lot-1', 100, 101)");
    raw.exec("INSERT INTO layers VALUES('old-job', 0, 100, 200, 201, 0.3, 0.25, 'rough_floor', 180, 1)");
    raw.exec("INSERT INTO predictions VALUES('old-job', 0, 0.43, 0.05, '[0.43]', 'window_dem', 0.3, 1, 'none', '', 300)");
  }
  JobLog log(bridge::read_only_uri(path));
  CHECK(log.read_only());
  CHECK(log.schema_version() == 1);
  REQUIRE(log.layers("old-job").size() == 1);
  CHECK(log.layers("old-job")[0].model.empty());
  CHECK(log.layers("old-job")[0].window_runs == -1);
  CHECK(std::isnan(log.layers("old-job")[0].speed_mm_s));  // no segment row was written
  CHECK_FALSE(log.write({sample_layer("old-job", 1)}));
  RawDb raw(path);
  CHECK(raw.value("PRAGMA user_version") == "1");
}

TEST_CASE("A log with a newer schema is refused, naming the path and both versions", "[bridge][job_log]") {
  TempDir tmp;
  const std::string path = tmp.file("future.db");
  { JobLog log(path); }
  { RawDb(path).exec("PRAGMA user_version = 99"); }
  try {
    JobLog log(path);
    FAIL("a version-99 log was opened");
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    INFO(m);
    CHECK(m.find(path) != std::string::npos);
    CHECK(m.find("99") != std::string::npos);
    CHECK(m.find("this build's 3") != std::string::npos);
  }
  CHECK(RawDb(path).value("PRAGMA user_version") == "99");  // left as found
  CHECK_THROWS_WITH(bridge::create_schema_at_version(path, 1), Catch::Contains(path) && Catch::Contains("99"));
  CHECK_THROWS_WITH(bridge::create_schema_at_version(tmp.file("x.db"), 4), Catch::Contains("0..3"));
}

TEST_CASE("A file that is not a database is refused with its path", "[bridge][job_log]") {
  TempDir tmp;
  const std::string path = tmp.file("garbage.db");
  {
    std::mt19937 random(20240615);
    std::ofstream f(path, std::ios::binary);
    for (int i = 0; i < 8192; ++i) f.put(char(random() & 0xff));
  }
  const std::string before = file_bytes(path);
  try {
    JobLog log(path);
    FAIL("random bytes were opened as a log");
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    INFO(m);
    CHECK(m.find(path) == 0);
    CHECK(m.find("not a database") != std::string::npos);
    CHECK(m.find("SQLITE_NOTADB") != std::string::npos);
  }
  CHECK(file_bytes(path) == before);  // never overwritten
}

TEST_CASE("A missing file opened read-only is refused with its path", "[bridge][job_log]") {
  TempDir tmp;
  const std::string path = tmp.file("missing.db");
  CHECK_THROWS_WITH(JobLog(bridge::read_only_uri(path)), Catch::Contains(path) && Catch::Contains("SQLITE_CANTOPEN"));
  CHECK_FALSE(fs::exists(path));
}

TEST_CASE("A read-only URI reads the log and refuses writes, saying read-only", "[bridge][job_log]") {
  TempDir tmp;
  const std::string path = tmp.file("ro.db");
  {
    JobLog log(path);
    REQUIRE(log.write({sample_layer("demo-0001", 0), sample_layer("demo-0001", 1)}));
  }
  const std::string before = file_bytes(path);

  for (const std::string& uri : {"file:" + path + "?mode=ro", bridge::read_only_uri(path)}) {
    INFO(uri);
    JobLog log(uri);
    CHECK(log.read_only());
    CHECK(log.path() == uri);
    CHECK(log.schema_version() == 3);
    CHECK(log.layers("demo-0001").size() == 2);
    CHECK(log.latest_job()->last_layer == 1);
    CHECK_FALSE(log.write({sample_layer("demo-0001", 2)}));
    INFO(log.last_error());
    CHECK(log.last_error().find("read-only") != std::string::npos);
    CHECK(log.last_error().find(uri) == 0);
  }
  CHECK(file_bytes(path) == before);
}

TEST_CASE("A reader sees the layers a writer commits while both are open", "[bridge][job_log]") {
  TempDir tmp;
  const std::string path = tmp.file("live.db");
  JobLog writer(path);
  REQUIRE(writer.write({sample_layer("demo-0001", 0)}));
  JobLog reader(bridge::read_only_uri(path));
  CHECK(reader.layers("demo-0001").size() == 1);
  REQUIRE(writer.write({sample_layer("demo-0001", 1)}));
  CHECK(reader.layers("demo-0001").size() == 2);
  CHECK(reader.progress("demo-0001")->last_layer == 1);
}

TEST_CASE("read_only_uri escapes the characters SQLite's URI parser would read", "[bridge][job_log]") {
  TempDir tmp;
  const std::string path = tmp.file("odd?name#with%25.db");
  {
    JobLog log(path);  // a plain file name: taken as it is
    REQUIRE(log.write({sample_layer("demo-0001", 0)}));
  }
  CHECK(fs::exists(path));
  const std::string uri = bridge::read_only_uri(path);
  CHECK(uri.rfind("file:/", 0) == 0);
  CHECK(uri.find("odd%3fname%23with%2525.db?mode=ro") != std::string::npos);
  JobLog log(uri);
  CHECK(log.layers("demo-0001").size() == 1);
}

TEST_CASE("A full database refuses the batch saying full, and takes writes again once there is room",
          "[bridge][job_log]") {
  TempDir tmp;
  const std::string path = tmp.file("full.db");
  JobLog log(path);
  REQUIRE(log.write({sample_layer("demo-0001", 0)}));
  const std::int64_t cap = log.set_max_page_count_for_test(1);  // SQLite keeps it at the current size
  CHECK(cap >= 1);

  std::vector<LogRecord> batch;
  for (int i = 0; i < 200; ++i) {
    EventRecord e = sample_rejection("demo-0001", 1, "out_of_range");
    e.detail += std::string(200, 'x');  // about 50 kB: more pages than the cap leaves
    batch.push_back(e);
  }
  batch.push_back(sample_layer("demo-0001", 1));
  CHECK_FALSE(log.write(batch));
  INFO(log.last_error());
  CHECK(log.last_error().find("full") != std::string::npos);
  CHECK(log.last_error().find("SQLITE_FULL") != std::string::npos);
  CHECK(log.last_error().find(path) == 0);
  CHECK(log.progress("demo-0001")->last_layer == 0);
  {
    RawDb raw(path);
    CHECK(raw.count("events") == 0);
    CHECK(raw.count("layers") == 1);
  }

  CHECK(log.set_max_page_count_for_test(1 << 30) == 1 << 30);
  REQUIRE(log.write(batch));
  CHECK(log.progress("demo-0001")->last_layer == 1);
  RawDb raw(path);
  CHECK(raw.count("events") == 200);
  CHECK(raw.value("PRAGMA integrity_check") == "ok");
}

TEST_CASE("Progress and the latest job come from committed layers", "[bridge][job_log]") {
  TempDir tmp;
  const std::string path = tmp.file("progress.db");
  {
    JobLog log(path);
    CHECK_FALSE(log.latest_job());
    CHECK_FALSE(log.progress("job-a"));
    CHECK(log.job_ids().empty());

    REQUIRE(log.write({sample_layer("job-a", 0), sample_layer("job-a", 1), sample_layer("job-a", 2)}));
    REQUIRE(log.write({sample_layer("job-b", 0)}));
    CHECK(log.latest_job()->job_id == "job-b");
    REQUIRE(log.write({sample_layer("job-a", 3)}));
    const auto a = log.progress("job-a");
    REQUIRE(a);
    CHECK(a->job_id == "job-a");
    CHECK(a->last_layer == 3);
    CHECK(a->last_utime == sample_layer("job-a", 3).pass_end_utime);
    CHECK(log.latest_job()->job_id == "job-a");
    CHECK(log.latest_job()->last_layer == 3);
    // A refused batch changes nothing.
    CHECK_FALSE(log.write({sample_layer("job-b", 1), sample_layer("job-a", 3)}));
    CHECK(log.latest_job()->job_id == "job-a");
    CHECK(log.progress("job-b")->last_layer == 0);
    // Commands and events alone are not progress.
    REQUIRE(log.write({sample_speed("job-c", 0), sample_rejection("job-c", 0, "stale")}));
    CHECK_FALSE(log.progress("job-c"));
    CHECK(log.job_ids() == std::vector<std::string>{"job-a", "job-b"});
  }
  JobLog reopened(path);  // what a restarted bridge resumes
  CHECK(reopened.latest_job()->job_id == "job-a");
  CHECK(reopened.latest_job()->last_layer == 3);
  CHECK(reopened.progress("job-b")->last_layer == 0);
}

TEST_CASE("The log passes integrity_check after many batches and keeps its WAL settings", "[bridge][job_log]") {
  TempDir tmp;
  const std::string path = tmp.file("integrity.db");
  {
    JobLog log(path);
    for (std::uint32_t layer = 0; layer < 60; ++layer) {
      std::vector<LogRecord> batch = {sample_speed("demo-0001", std::int32_t(layer)), sample_layer("demo-0001", layer)};
      if (layer % 7 == 3) batch.push_back(sample_rejection("demo-0001", std::int32_t(layer), "duplicate_layer"));
      REQUIRE(log.write(batch));
    }
    RawDb raw(path);  // while the writer is open: the WAL holds the recent pages
    CHECK(raw.value("PRAGMA integrity_check") == "ok");
  }
  RawDb raw(path);
  CHECK(raw.value("PRAGMA integrity_check") == "ok");
  CHECK(raw.rows("PRAGMA foreign_key_check").empty());
  CHECK(raw.value("PRAGMA journal_mode") == "wal");
  CHECK(raw.count("layers") == 60);
  CHECK(raw.count("predictions") == 60);
  CHECK(raw.count("layer_segments") == 120);
  CHECK(raw.count("events") == 9);
}

// The durability rule for the log alone: a writer killed with SIGKILL at a random moment
// (mid-transaction as often as not) leaves a database that passes integrity_check and holds
// every layer it reported committed; the next writer resumes from progress() and goes on. The
// bridge's own SIGKILL test (through LCM) builds on this one.
TEST_CASE("A writer killed with SIGKILL at random moments loses no committed layer", "[bridge][job_log]") {
  TempDir tmp;
  const std::string path = tmp.file("sigkill.db");
  std::mt19937 random(6);
  std::set<std::uint32_t> committed;  // layers a child said write() returned true for
  for (int run = 0; run < 20; ++run) {
    int pipe_fds[2];
    REQUIRE(::pipe(pipe_fds) == 0);
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      // The child: its own connection (a connection must not cross a fork), resumes the job and
      // writes layers until killed, telling the parent each one it committed.
      ::close(pipe_fds[0]);
      try {
        JobLog log(path);
        const auto p = log.progress("demo-kill");
        std::uint32_t layer = p ? std::uint32_t(p->last_layer + 1) : 0;
        for (;; ++layer) {
          std::vector<LogRecord> batch = {sample_speed("demo-kill", std::int32_t(layer)),
                                          sample_layer("demo-kill", layer)};
          if (!log.write(batch)) ::_exit(3);
          if (::write(pipe_fds[1], &layer, sizeof layer) != sizeof layer) ::_exit(4);
        }
      } catch (...) {
        ::_exit(5);
      }
    }
    ::close(pipe_fds[1]);
    std::this_thread::sleep_for(std::chrono::microseconds(2000 + random() % 30000));
    ::kill(child, SIGKILL);
    int status = 0;
    REQUIRE(::waitpid(child, &status, 0) == child);
    INFO("run " << run << ": child status " << status);
    REQUIRE(WIFSIGNALED(status));  // it was still writing, not failed
    std::uint32_t layer;
    while (::read(pipe_fds[0], &layer, sizeof layer) == sizeof layer) committed.insert(layer);
    ::close(pipe_fds[0]);

    if (!fs::exists(path)) {  // killed before it even opened the file
      CHECK(committed.empty());
      continue;
    }
    RawDb raw(path);
    REQUIRE(raw.value("PRAGMA integrity_check") == "ok");
    std::set<std::uint32_t> logged;
    const bool has_schema = raw.count("sqlite_master WHERE name = 'predictions'") == 1;  // an early kill: not yet
    if (has_schema)
      for (const auto& row : raw.rows("SELECT p.layer FROM predictions p JOIN layers l USING (job_id, layer) "
                                      "WHERE p.job_id = 'demo-kill'"))
        logged.insert(std::uint32_t(std::stoul(row[0])));
    for (std::uint32_t c : committed) {
      INFO("layer " << c);
      CHECK(logged.count(c) == 1);
    }
    // Layers 0..n with no gap: each run resumed right after the last committed layer. (An
    // early kill may come before the first layer.)
    if (!logged.empty()) CHECK(*logged.rbegin() == logged.size() - 1);
  }
  CHECK(committed.size() > 20);
  INFO(committed.size() << " layers committed over 20 runs");
  CHECK(JobLog(path).progress("demo-kill")->last_layer >= std::int32_t(*committed.rbegin()));
}
