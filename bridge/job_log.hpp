// The bridge's SQLite log: jobs, layers, received commands, predictions and events.
//
// One database file per bridge (`--db FILE`); the schema is in docs/database.md. Rules, from
// issue 6 and TOOLCHAIN.md:
//  - WAL journal with synchronous=NORMAL: a committed transaction survives the process being
//    killed (SIGKILL) at any moment; only a power cut can lose the last ones.
//  - A schema version (PRAGMA user_version) with ordered migrations: an older database is
//    brought up to date on open, a newer one is refused with a clear message.
//  - Prepared statements, and one transaction per write() batch: a layer's rows are all in or
//    all out.
//  - Errors are values at this edge: a read-only file, a full disk or a damaged database make
//    write() return false with the reason in last_error(); the caller (the bridge) reports it
//    and keeps predicting. The records of a failed batch are kept by the caller's choice.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bridge/log_records.hpp"

namespace recoat::bridge {

inline constexpr int kLogSchemaVersion = 3;

// One committed layer as `recoat report` shows it: the prediction beside the commands that
// matter most for porosity. Values the log does not hold (no answer) are NaN.
struct LoggedLayer {
  std::string job_id;
  std::int32_t layer = -1;
  double porosity = 0;               // fraction; NaN when the prediction had no answer
  double porosity_sd = 0;            // fraction, one sd; NaN with no answer
  std::string fidelity;              // firmware::fidelity_name()
  bool deadline_met = false;
  double compute_s = 0;              // wall time of the prediction, s
  std::string error;                 // firmware::predict_error_name()
  std::string message;
  double thickness_mm = 0;
  double silica_mass_fraction = 0;
  int segment_count = 0;
  double speed_mm_s = 0;             // first segment's commands (NaN if the layer had none)
  double frequency_Hz = 0;
  double amplitude_mm = 0;
  std::string model;                 // empty for layers logged before schema version 2
  std::int64_t pass_end_utime = 0;
  int window_runs = -1;              // window DEM runs averaged (0: not the window's); -1 before schema version 3
};

// Where a job stands in the log (for resuming after a restart).
struct JobProgress {
  std::string job_id;
  std::int32_t last_layer = -1;      // highest layer with a committed prediction, -1 if none
  std::int64_t last_utime = 0;       // its PASS_END utime
};

class JobLog {
 public:
  // Opens (creating if needed) the database at `path` (a file name or an SQLite "file:" URI),
  // sets WAL and brings the schema up to date. Throws std::runtime_error with the path and
  // SQLite's message when the file cannot be opened, is not a database, or has a newer schema.
  explicit JobLog(const std::string& path);
  ~JobLog();
  JobLog(const JobLog&) = delete;
  JobLog& operator=(const JobLog&) = delete;

  // Writes the batch in one transaction. False (and nothing of the batch written) on any
  // SQLite error; last_error() then says what and where, e.g. "out/demo.db: database or disk
  // is full (SQLITE_FULL) writing layer 12 of job demo-0001".
  bool write(const std::vector<LogRecord>& batch);
  const std::string& last_error() const;
  // After a failed write(): false when the same batch could succeed later (a full disk, a
  // read-only or busy file, an I/O error), true when it never can (a record the schema refuses,
  // such as a layer already in the log). The bridge retries the first kind and, for the second,
  // writes the records one by one, dropping and counting only those refused.
  bool last_error_is_lasting() const;

  // The job's progress, from committed layers; nullopt if the job is not in the log.
  std::optional<JobProgress> progress(const std::string& job_id) const;
  // The job with the most recent committed layer, if any (what a restarted bridge resumes).
  std::optional<JobProgress> latest_job() const;

  int schema_version() const;
  const std::string& path() const;

  // --- Reading the log (recoat report, tests). Added to the fixed interface above. ---

  // Every job with at least one committed layer, in the order their first layer was committed.
  std::vector<std::string> job_ids() const;
  // The job's committed layers with their predictions, by layer index; empty if none.
  std::vector<LoggedLayer> layers(const std::string& job_id) const;
  // The job's events counted by reason (an event without a reason counts under its kind).
  std::map<std::string, std::int64_t> event_counts(const std::string& job_id) const;
  // True when the connection cannot write (a "mode=ro" URI, or a file without write access).
  bool read_only() const;

  // Tests only: caps the database at `pages` pages (PRAGMA max_page_count) on this connection,
  // so a "full disk" can be made on demand; SQLite never sets it below the current size, so 1
  // means "full from now on". Returns the cap in force.
  std::int64_t set_max_page_count_for_test(std::int64_t pages);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Tests only: creates the database at `path` (which must not hold a newer schema) at exactly
// schema version `version` (0 .. kLogSchemaVersion) by running the first `version` migrations,
// as an older bridge would have left it. Throws std::runtime_error like JobLog's constructor.
void create_schema_at_version(const std::string& path, int version);

// The SQLite URI that opens `path` read-only ("file:PATH?mode=ro", with '%', '?' and '#'
// escaped), so a reader such as `recoat report` can never change the log.
std::string read_only_uri(const std::string& path);

}  // namespace recoat::bridge
