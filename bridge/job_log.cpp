// The bridge's SQLite log (job_log.hpp): the schema and its migrations, the connection's
// durability settings, and the prepared statements that write a batch of records in one
// transaction and read them back for `recoat report` and for resuming a job.
//
// The schema is documented table by table in docs/database.md; keep the two in step. SQLite's
// C API is used directly, with two small RAII holders (connection, statement) so that every
// path out of a function, exceptions included, finalizes and closes what it opened.
#include "bridge/job_log.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <mutex>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace recoat::bridge {
namespace {

// How long a write waits for another connection's lock (a second bridge on the same file, a
// `sqlite3` shell in a write transaction) before it reports SQLITE_BUSY. Readers never block a
// WAL writer, so this only matters when two writers share a file.
constexpr int kBusyTimeout_ms = 2000;

// The name of an SQLite result code, so an error says "SQLITE_FULL" and not only "database or
// disk is full" (SQLite 3.40 has no API for the name). Extended codes first, then the primary.
const char* sqlite_code_name(int code) {
  switch (code) {
    case SQLITE_CONSTRAINT_PRIMARYKEY: return "SQLITE_CONSTRAINT_PRIMARYKEY";
    case SQLITE_CONSTRAINT_UNIQUE: return "SQLITE_CONSTRAINT_UNIQUE";
    case SQLITE_CONSTRAINT_FOREIGNKEY: return "SQLITE_CONSTRAINT_FOREIGNKEY";
    case SQLITE_CONSTRAINT_NOTNULL: return "SQLITE_CONSTRAINT_NOTNULL";
    case SQLITE_CONSTRAINT_CHECK: return "SQLITE_CONSTRAINT_CHECK";
    case SQLITE_READONLY_DBMOVED: return "SQLITE_READONLY_DBMOVED";
    case SQLITE_READONLY_CANTLOCK: return "SQLITE_READONLY_CANTLOCK";
    case SQLITE_READONLY_RECOVERY: return "SQLITE_READONLY_RECOVERY";
    case SQLITE_READONLY_CANTINIT: return "SQLITE_READONLY_CANTINIT";
    case SQLITE_READONLY_DIRECTORY: return "SQLITE_READONLY_DIRECTORY";
    case SQLITE_IOERR_WRITE: return "SQLITE_IOERR_WRITE";
    case SQLITE_IOERR_FSYNC: return "SQLITE_IOERR_FSYNC";
    case SQLITE_IOERR_SHORT_READ: return "SQLITE_IOERR_SHORT_READ";
    case SQLITE_BUSY_SNAPSHOT: return "SQLITE_BUSY_SNAPSHOT";
    case SQLITE_CANTOPEN_ISDIR: return "SQLITE_CANTOPEN_ISDIR";
    default: break;
  }
  switch (code & 0xff) {
    case SQLITE_OK: return "SQLITE_OK";
    case SQLITE_ERROR: return "SQLITE_ERROR";
    case SQLITE_INTERNAL: return "SQLITE_INTERNAL";
    case SQLITE_PERM: return "SQLITE_PERM";
    case SQLITE_ABORT: return "SQLITE_ABORT";
    case SQLITE_BUSY: return "SQLITE_BUSY";
    case SQLITE_LOCKED: return "SQLITE_LOCKED";
    case SQLITE_NOMEM: return "SQLITE_NOMEM";
    case SQLITE_READONLY: return "SQLITE_READONLY";
    case SQLITE_INTERRUPT: return "SQLITE_INTERRUPT";
    case SQLITE_IOERR: return "SQLITE_IOERR";
    case SQLITE_CORRUPT: return "SQLITE_CORRUPT";
    case SQLITE_NOTFOUND: return "SQLITE_NOTFOUND";
    case SQLITE_FULL: return "SQLITE_FULL";
    case SQLITE_CANTOPEN: return "SQLITE_CANTOPEN";
    case SQLITE_PROTOCOL: return "SQLITE_PROTOCOL";
    case SQLITE_SCHEMA: return "SQLITE_SCHEMA";
    case SQLITE_TOOBIG: return "SQLITE_TOOBIG";
    case SQLITE_CONSTRAINT: return "SQLITE_CONSTRAINT";
    case SQLITE_MISMATCH: return "SQLITE_MISMATCH";
    case SQLITE_MISUSE: return "SQLITE_MISUSE";
    case SQLITE_NOLFS: return "SQLITE_NOLFS";
    case SQLITE_AUTH: return "SQLITE_AUTH";
    case SQLITE_RANGE: return "SQLITE_RANGE";
    case SQLITE_NOTADB: return "SQLITE_NOTADB";
    default: return "SQLITE_UNKNOWN";
  }
}

// "database or disk is full (SQLITE_FULL)", from the connection's last error.
std::string sqlite_reason(sqlite3* db, int rc) {
  std::string reason = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  return reason + " (" + sqlite_code_name(rc) + ")";
}

// What the codes a caller must act on mean, in plain words, to follow the record named: SQLite's
// own text says "readonly" and the bridge's operators read "read-only".
std::string sqlite_hint(int rc) {
  if (rc == SQLITE_CONSTRAINT_PRIMARYKEY) return ": it is already in the log";
  switch (rc & 0xff) {
    case SQLITE_READONLY: return ": the database is read-only";
    case SQLITE_FULL: return ": the disk, or the database's size limit, is full";
    case SQLITE_BUSY: return ": another connection held the write lock for over 2 s";
    default: return "";
  }
}

struct Connection {
  sqlite3* db = nullptr;
  Connection() = default;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;
  ~Connection() {
    if (db) sqlite3_close_v2(db);
  }
};

class Statement {
 public:
  Statement() = default;
  Statement(sqlite3* db, const std::string& path, const char* sql) : db_(db) {
    const int rc = sqlite3_prepare_v3(db, sql, -1, SQLITE_PREPARE_PERSISTENT, &stmt_, nullptr);
    if (rc != SQLITE_OK)
      throw std::runtime_error(path + ": cannot prepare the log's statement \"" + sql + "\": " + sqlite_reason(db, rc));
  }
  Statement(Statement&& o) noexcept : db_(o.db_), stmt_(std::exchange(o.stmt_, nullptr)) {}
  Statement& operator=(Statement&& o) noexcept {
    std::swap(db_, o.db_);
    std::swap(stmt_, o.stmt_);
    return *this;
  }
  ~Statement() { sqlite3_finalize(stmt_); }

  bool prepared() const { return stmt_ != nullptr; }

  // Starts a fresh use: the previous run's state and bindings are gone.
  Statement& reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
    return *this;
  }
  // Binds by position (1-based). A NaN is bound as NULL: SQLite has no NaN and would store
  // NULL anyway; saying so here keeps it visible.
  Statement& bind(int i, double v) {
    if (std::isnan(v)) sqlite3_bind_null(stmt_, i);
    else sqlite3_bind_double(stmt_, i, v);
    return *this;
  }
  Statement& bind(int i, std::int64_t v) {
    sqlite3_bind_int64(stmt_, i, v);
    return *this;
  }
  Statement& bind(int i, int v) { return bind(i, std::int64_t(v)); }
  Statement& bind(int i, const std::string& v) {
    sqlite3_bind_text(stmt_, i, v.data(), int(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& bind(int i, const char* v) { return bind(i, std::string(v)); }

  // One step: SQLITE_ROW, SQLITE_DONE or an error code (the connection's errmsg says more).
  int step() { return sqlite3_step(stmt_); }

  double column_double(int i) const {
    return sqlite3_column_type(stmt_, i) == SQLITE_NULL ? std::nan("") : sqlite3_column_double(stmt_, i);
  }
  std::int64_t column_int(int i) const { return sqlite3_column_int64(stmt_, i); }
  bool column_is_null(int i) const { return sqlite3_column_type(stmt_, i) == SQLITE_NULL; }
  std::string column_text(int i) const {
    const unsigned char* t = sqlite3_column_text(stmt_, i);
    return t ? std::string(reinterpret_cast<const char*>(t), std::size_t(sqlite3_column_bytes(stmt_, i))) : "";
  }

 private:
  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
};

// Runs SQL that returns no rows we need (schema, pragmas), throwing with the path and what it
// was doing.
void exec(sqlite3* db, const std::string& path, const char* sql, const std::string& doing) {
  char* err = nullptr;
  const int rc = sqlite3_exec(db, sql, nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    std::string reason = err ? err : sqlite3_errstr(rc);
    sqlite3_free(err);
    reason += std::string(" (") + sqlite_code_name(sqlite3_extended_errcode(db)) + ")";
    throw std::runtime_error(path + ": " + doing + ": " + reason);
  }
}

// The first column of the first row of a one-row query (a pragma), as text.
std::string query_text(sqlite3* db, const std::string& path, const char* sql, const std::string& doing) {
  Statement s(db, path, sql);
  const int rc = s.step();
  if (rc == SQLITE_ROW) return s.column_text(0);
  if (rc == SQLITE_DONE) return "";
  throw std::runtime_error(path + ": " + doing + ": " + sqlite_reason(db, rc) + sqlite_hint(rc));
}

int user_version(sqlite3* db, const std::string& path) {
  // The first read of the file: a file that is not a database fails here with SQLITE_NOTADB.
  return std::stoi(query_text(db, path, "PRAGMA user_version", "cannot read the log's schema version"));
}

// --- The schema, as an ordered list of migrations. -------------------------------------------
// Migration k brings a database from version k-1 to k. Never edit a step that has shipped: a
// change is a new step (databases in the field are at every version). docs/database.md says
// what each column means.
struct Migration {
  int to_version;
  const char* sql;
};

constexpr Migration kMigrations[] = {
    {1, R"sql(
CREATE TABLE jobs (
  job_id               TEXT PRIMARY KEY NOT NULL,
  sand_lot             TEXT NOT NULL,
  first_utime          INTEGER NOT NULL,
  first_received_utime INTEGER NOT NULL
);
CREATE TABLE layers (
  job_id               TEXT NOT NULL REFERENCES jobs(job_id),
  layer                INTEGER NOT NULL,
  pass_start_utime     INTEGER NOT NULL,
  pass_end_utime       INTEGER NOT NULL,
  received_utime       INTEGER NOT NULL,
  thickness_mm         REAL,
  silica_mass_fraction REAL,
  substrate            TEXT NOT NULL,
  pass_length_mm       REAL,
  segment_count        INTEGER NOT NULL,
  PRIMARY KEY (job_id, layer)
);
CREATE TABLE layer_segments (
  job_id               TEXT NOT NULL,
  layer                INTEGER NOT NULL,
  segment              INTEGER NOT NULL,
  length_mm            REAL,
  speed_mm_s           REAL,
  frequency_Hz         REAL,
  amplitude_mm         REAL,
  PRIMARY KEY (job_id, layer, segment),
  FOREIGN KEY (job_id, layer) REFERENCES layers(job_id, layer)
);
CREATE TABLE predictions (
  job_id               TEXT NOT NULL,
  layer                INTEGER NOT NULL,
  porosity             REAL,
  porosity_sd          REAL,
  profile              TEXT NOT NULL,
  fidelity             TEXT NOT NULL,
  compute_s            REAL,
  deadline_met         INTEGER NOT NULL CHECK (deadline_met IN (0, 1)),
  error                TEXT NOT NULL,
  message              TEXT NOT NULL,
  predicted_utime      INTEGER NOT NULL,
  PRIMARY KEY (job_id, layer),
  FOREIGN KEY (job_id, layer) REFERENCES layers(job_id, layer)
);
CREATE TABLE commands (
  id                   INTEGER PRIMARY KEY,
  received_utime       INTEGER NOT NULL,
  utime                INTEGER NOT NULL,
  channel              TEXT NOT NULL,
  job_id               TEXT NOT NULL,
  layer                INTEGER NOT NULL,
  speed_mm_s           REAL,
  frequency_Hz         REAL,
  amplitude_mm         REAL,
  event                INTEGER NOT NULL,
  thickness_mm         REAL,
  silica_mass_fraction REAL,
  pass_length_mm       REAL,
  sand_lot             TEXT NOT NULL
);
CREATE INDEX commands_by_job_layer ON commands(job_id, layer);
CREATE TABLE events (
  id                   INTEGER PRIMARY KEY,
  received_utime       INTEGER NOT NULL,
  channel              TEXT NOT NULL,
  kind                 TEXT NOT NULL,
  reason               TEXT NOT NULL,
  detail               TEXT NOT NULL,
  job_id               TEXT NOT NULL,
  layer                INTEGER NOT NULL
);
CREATE INDEX events_by_job ON events(job_id);
)sql"},
    // Version 2: which model made each prediction (the bridge may run the real-time core or a
    // fitted tier under another calibration, and a report must not mix them up silently), and
    // the events indexed by (job, reason) for `recoat report`'s counts by reason; the old index
    // on job_id alone is a prefix of the new one.
    {2, R"sql(
ALTER TABLE predictions ADD COLUMN model TEXT NOT NULL DEFAULT '';
DROP INDEX events_by_job;
CREATE INDEX events_by_job_reason ON events(job_id, reason);
)sql"},
    // Version 3: how many window DEM runs (seeds) were averaged into each answer (the bridge's
    // --window-runs; 0 when the answer is not the window's). NULL for layers logged before it:
    // unknown, not 0.
    {3, R"sql(
ALTER TABLE predictions ADD COLUMN window_runs INTEGER;
)sql"},
};
static_assert(std::size(kMigrations) == std::size_t(kLogSchemaVersion),
              "one migration per schema version: add the step that reaches kLogSchemaVersion");

// Brings the database from whatever version it holds to `to`, all steps in one transaction so
// that no half-migrated file can exist. The version is read again inside the transaction: two
// processes opening a new file at once must not both create the tables.
void migrate(sqlite3* db, const std::string& path, int to) {
  exec(db, path, "BEGIN IMMEDIATE", "cannot start the schema migration");
  try {
    const int from = user_version(db, path);
    if (from > to)
      throw std::runtime_error(path + ": the log's schema is at version " + std::to_string(from) +
                               ", newer than version " + std::to_string(to) + " asked for");
    for (const Migration& m : kMigrations) {
      if (m.to_version <= from || m.to_version > to) continue;
      exec(db, path, m.sql, "migrating the log's schema to version " + std::to_string(m.to_version));
    }
    const std::string set_version = "PRAGMA user_version = " + std::to_string(to);
    exec(db, path, set_version.c_str(), "setting the log's schema version");
    exec(db, path, "COMMIT", "committing the schema migration");
  } catch (...) {
    if (!sqlite3_get_autocommit(db)) sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

// Opens the connection: URIs accepted ("file:x.db?mode=ro"), extended result codes on, the
// busy timeout set. SQLite opens lazily, so a file that is not a database is only found at the
// first read (user_version), which the callers do next.
void open_connection(Connection& c, const std::string& path) {
  const int rc = sqlite3_open_v2(path.c_str(), &c.db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_URI,
                                 nullptr);
  if (rc != SQLITE_OK)
    throw std::runtime_error(path + ": cannot open the log: " + sqlite_reason(c.db, rc) + sqlite_hint(rc));
  sqlite3_extended_result_codes(c.db, 1);
  sqlite3_busy_timeout(c.db, kBusyTimeout_ms);
}

// The durability settings of a connection that writes (see job_log.hpp and docs/database.md).
// WAL is a property of the file, kept across connections; synchronous and foreign_keys are per
// connection and set on every open.
void configure_writer(sqlite3* db, const std::string& path) {
  const std::string mode = query_text(db, path, "PRAGMA journal_mode = WAL", "cannot set the WAL journal");
  if (mode != "wal")
    throw std::runtime_error(path + ": the log needs a WAL journal, but SQLite kept journal_mode '" + mode +
                             "' (an in-memory database or a VFS without shared memory?)");
  exec(db, path, "PRAGMA synchronous = NORMAL", "cannot set synchronous = NORMAL");
  exec(db, path, "PRAGMA foreign_keys = ON", "cannot turn on foreign keys");
}

[[noreturn]] void refuse_newer(const std::string& path, int version) {
  throw std::runtime_error(path + ": the log's schema version is " + std::to_string(version) +
                           ", newer than this build's " + std::to_string(kLogSchemaVersion) +
                           "; refusing to open it (a newer recoat wrote it)");
}

// The profile's cells as a JSON array: shortest round-trip decimals, null for a non-finite
// cell (JSON has no NaN).
std::string profile_json(const firmware::Prediction& p) {
  std::string s = "[";
  const int cells = std::clamp(p.profile_cells, 0, firmware::kProfileCells);
  for (int i = 0; i < cells; ++i) {
    if (i) s += ',';
    const double v = p.profile[std::size_t(i)];
    if (!std::isfinite(v)) {
      s += "null";
      continue;
    }
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    s.append(buf, r.ptr);
  }
  return s + "]";
}

const char* substrate_name(firmware::Substrate s) {
  return s == firmware::Substrate::previous_layer ? "previous_layer" : "rough_floor";
}

std::string message_text(const std::array<char, 96>& m) { return std::string(m.data(), strnlen(m.data(), m.size())); }

}  // namespace

struct JobLog::Impl {
  std::string path;
  Connection connection;  // declared before the statements: closed after they are finalized
  bool read_only = false;
  int version = 0;
  std::string last_error;
  // One thread at a time: the statements are shared state. The bridge writes from its log
  // thread while another may ask for progress(), so the log serializes its own calls.
  std::mutex mutex;

  Statement begin, commit;
  Statement insert_job, insert_layer, insert_segment, insert_prediction, insert_command, insert_event;
  Statement select_progress, select_latest_job, select_job_ids, select_layers, select_event_counts;

  sqlite3* db() const { return connection.db; }

  // "database or disk is full (SQLITE_FULL)" with the path in front.
  std::string failure(int rc) const { return path + ": " + sqlite_reason(db(), rc); }

  // The result code of the last failed write statement, for sqlite_hint().
  int failed_rc = SQLITE_OK;

  // Runs a write statement to completion; on failure returns SQLite's reason.
  bool run(Statement& s, std::string& why) {
    const int rc = s.step();
    if (rc == SQLITE_DONE || rc == SQLITE_ROW) return true;
    why = failure(rc);
    failed_rc = rc;
    return false;
  }

  bool write_record(const CommandRecord& r, std::string& why) {
    insert_command.reset()
        .bind(1, r.received_utime)
        .bind(2, r.utime)
        .bind(3, r.channel)
        .bind(4, r.job_id)
        .bind(5, r.layer)
        .bind(6, r.speed_mm_s)
        .bind(7, r.frequency_Hz)
        .bind(8, r.amplitude_mm)
        .bind(9, r.event)
        .bind(10, r.thickness_mm)
        .bind(11, r.silica_mass_fraction)
        .bind(12, r.pass_length_mm)
        .bind(13, r.sand_lot);
    return run(insert_command, why);
  }

  bool write_record(const EventRecord& r, std::string& why) {
    insert_event.reset()
        .bind(1, r.received_utime)
        .bind(2, r.channel)
        .bind(3, r.kind)
        .bind(4, r.reason)
        .bind(5, r.detail)
        .bind(6, r.job_id)
        .bind(7, r.layer);
    return run(insert_event, why);
  }

  bool write_record(const LayerRecord& r, std::string& why) {
    const firmware::LayerCommands& c = r.commands;
    const std::int64_t layer = c.layer;
    insert_job.reset().bind(1, r.job_id).bind(2, r.sand_lot).bind(3, r.pass_start_utime).bind(4, r.received_utime);
    if (!run(insert_job, why)) return false;
    insert_layer.reset()
        .bind(1, r.job_id)
        .bind(2, layer)
        .bind(3, r.pass_start_utime)
        .bind(4, r.pass_end_utime)
        .bind(5, r.received_utime)
        .bind(6, c.thickness_mm)
        .bind(7, c.silica_mass_fraction)
        .bind(8, substrate_name(c.substrate))
        .bind(9, c.pass_length_mm())
        .bind(10, c.segment_count);
    if (!run(insert_layer, why)) return false;
    // segment_count is checked by the bridge (check_commands); clamp so a bad count can never
    // read past the array.
    const int segments = std::clamp(c.segment_count, 0, firmware::kMaxSegments);
    for (int i = 0; i < segments; ++i) {
      const firmware::CommandSegment& s = c.segments[std::size_t(i)];
      insert_segment.reset()
          .bind(1, r.job_id)
          .bind(2, layer)
          .bind(3, i)
          .bind(4, s.length_mm)
          .bind(5, s.speed_mm_s)
          .bind(6, s.frequency_Hz)
          .bind(7, s.amplitude_mm);
      if (!run(insert_segment, why)) return false;
    }
    const firmware::Prediction& p = r.prediction;
    const bool answered = p.fidelity != firmware::Fidelity::none;
    insert_prediction.reset()
        .bind(1, r.job_id)
        .bind(2, layer)
        .bind(3, answered ? p.porosity : std::nan(""))  // no answer: NULL, not a porosity of 0
        .bind(4, answered ? p.porosity_sd : std::nan(""))
        .bind(5, profile_json(p))
        .bind(6, firmware::fidelity_name(p.fidelity))
        .bind(7, p.compute_s)
        .bind(8, p.deadline_met ? 1 : 0)
        .bind(9, firmware::predict_error_name(p.error))
        .bind(10, message_text(p.message))
        .bind(11, r.predicted_utime)
        .bind(12, r.model)
        .bind(13, std::int64_t(p.window_runs));
    return run(insert_prediction, why);
  }

  void rollback() {
    // After SQLITE_FULL or an I/O error SQLite may already have rolled the transaction back.
    if (!sqlite3_get_autocommit(db())) sqlite3_exec(db(), "ROLLBACK", nullptr, nullptr, nullptr);
  }

  [[noreturn]] void read_failed(int rc, const std::string& what) const {
    throw std::runtime_error(failure(rc) + " reading " + what);
  }
};

namespace {

std::string describe(const CommandRecord& r) {
  return "command on " + (r.channel.empty() ? std::string("(no channel)") : r.channel) + " at utime " +
         std::to_string(r.utime);
}
std::string describe(const EventRecord& r) {
  return "event " + r.kind + (r.reason.empty() ? "" : "/" + r.reason) +
         (r.job_id.empty() ? "" : " of job " + r.job_id);
}
std::string describe(const LayerRecord& r) {
  return "layer " + std::to_string(r.commands.layer) + " of job " + r.job_id;
}

}  // namespace

JobLog::JobLog(const std::string& path) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  open_connection(m.connection, path);
  sqlite3* db = m.db();
  int version = user_version(db, path);
  if (version > kLogSchemaVersion) refuse_newer(path, version);
  m.read_only = sqlite3_db_readonly(db, "main") == 1;
  if (!m.read_only) {
    configure_writer(db, path);
    if (version < kLogSchemaVersion) migrate(db, path, kLogSchemaVersion);
    version = user_version(db, path);
    if (version > kLogSchemaVersion) refuse_newer(path, version);  // another process migrated it further
  } else {
    exec(db, path, "PRAGMA foreign_keys = ON", "cannot turn on foreign keys");
    if (version == 0)
      throw std::runtime_error(path + ": not a recoat log (schema version 0, no tables) and opened read-only, "
                                      "so its tables cannot be created");
  }
  m.version = version;

  // Every statement is prepared once, here. A read-only connection to an older schema can
  // read (with what that version holds) but never writes, so its inserts are not prepared.
  if (!m.read_only) {
    m.begin = Statement(db, path, "BEGIN IMMEDIATE");
    m.commit = Statement(db, path, "COMMIT");
    m.insert_job = Statement(db, path,
                             "INSERT OR IGNORE INTO jobs(job_id, sand_lot, first_utime, first_received_utime) "
                             "VALUES(?1, ?2, ?3, ?4)");
    m.insert_layer = Statement(db, path,
                               "INSERT INTO layers(job_id, layer, pass_start_utime, pass_end_utime, received_utime, "
                               "thickness_mm, silica_mass_fraction, substrate, pass_length_mm, segment_count) "
                               "VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)");
    m.insert_segment = Statement(db, path,
                                 "INSERT INTO layer_segments(job_id, layer, segment, length_mm, speed_mm_s, "
                                 "frequency_Hz, amplitude_mm) VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7)");
    m.insert_prediction = Statement(db, path,
                                    "INSERT INTO predictions(job_id, layer, porosity, porosity_sd, profile, fidelity, "
                                    "compute_s, deadline_met, error, message, predicted_utime, model, window_runs) "
                                    "VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13)");
    m.insert_command = Statement(db, path,
                                 "INSERT INTO commands(received_utime, utime, channel, job_id, layer, speed_mm_s, "
                                 "frequency_Hz, amplitude_mm, event, thickness_mm, silica_mass_fraction, "
                                 "pass_length_mm, sand_lot) VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13)");
    m.insert_event = Statement(db, path,
                               "INSERT INTO events(received_utime, channel, kind, reason, detail, job_id, layer) "
                               "VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7)");
  }
  m.select_progress = Statement(db, path,
                                "SELECT p.layer, l.pass_end_utime FROM predictions p JOIN layers l USING (job_id, layer) "
                                "WHERE p.job_id = ?1 ORDER BY p.layer DESC LIMIT 1");
  // Rows are never deleted, so the highest rowid is the last prediction committed.
  m.select_latest_job = Statement(db, path, "SELECT job_id FROM predictions ORDER BY rowid DESC LIMIT 1");
  m.select_job_ids = Statement(db, path, "SELECT job_id FROM jobs ORDER BY rowid");
  const std::string layers_sql = std::string(
                                     "SELECT l.job_id, l.layer, p.porosity, p.porosity_sd, p.fidelity, p.deadline_met, "
                                     "p.compute_s, p.error, p.message, l.thickness_mm, l.silica_mass_fraction, "
                                     "l.segment_count, s.speed_mm_s, s.frequency_Hz, s.amplitude_mm, ") +
                                 (version >= 2 ? "p.model" : "''") + ", l.pass_end_utime, " +
                                 (version >= 3 ? "p.window_runs" : "NULL") +
                                 " FROM layers l "
                                 "LEFT JOIN predictions p USING (job_id, layer) "
                                 "LEFT JOIN layer_segments s ON s.job_id = l.job_id AND s.layer = l.layer "
                                 "AND s.segment = 0 WHERE l.job_id = ?1 ORDER BY l.layer";
  m.select_layers = Statement(db, path, layers_sql.c_str());
  m.select_event_counts = Statement(db, path,
                                    "SELECT COALESCE(NULLIF(reason, ''), kind), COUNT(*) FROM events "
                                    "WHERE job_id = ?1 GROUP BY 1 ORDER BY 1");
}

JobLog::~JobLog() = default;

bool JobLog::write(const std::vector<LogRecord>& batch) {
  Impl& m = *impl_;
  std::lock_guard lock(m.mutex);
  const std::string batch_size = std::to_string(batch.size()) + (batch.size() == 1 ? " record" : " records");
  if (m.read_only) {
    m.last_error = m.path + ": the database is read-only (opened with mode=ro, or the file is not writable); "
                            "nothing of the batch of " + batch_size + " was written";
    return false;
  }
  if (batch.empty()) {
    m.last_error.clear();
    return true;
  }
  // E.g. "out/demo.db: database or disk is full (SQLITE_FULL) writing layer 12 of job demo-0001
  // (record 3 of 5): the disk, or the database's size limit, is full; nothing of the batch was
  // written".
  std::string why;
  const auto fail = [&](const std::string& where) {
    m.last_error = why + where + sqlite_hint(m.failed_rc) + "; nothing of the batch was written";
    m.rollback();
    return false;
  };
  if (!m.run(m.begin.reset(), why)) return fail(" starting the transaction for a batch of " + batch_size);
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const bool ok = std::visit([&](const auto& r) { return m.write_record(r, why); }, batch[i]);
    if (!ok) {
      const std::string what = std::visit([](const auto& r) { return describe(r); }, batch[i]);
      return fail(" writing " + what + " (record " + std::to_string(i + 1) + " of " + std::to_string(batch.size()) + ")");
    }
  }
  if (!m.run(m.commit.reset(), why)) return fail(" committing a batch of " + batch_size);
  m.last_error.clear();
  return true;
}

const std::string& JobLog::last_error() const { return impl_->last_error; }

bool JobLog::last_error_is_lasting() const {
  const Impl& m = *impl_;
  if (m.last_error.empty() || m.read_only) return false;  // read-only: the records wait for a writable log
  switch (m.failed_rc & 0xff) {  // the primary result code
    case SQLITE_CONSTRAINT:
    case SQLITE_MISMATCH:
    case SQLITE_TOOBIG:
    case SQLITE_RANGE:
      return true;
    default:
      return false;
  }
}

std::optional<JobProgress> JobLog::progress(const std::string& job_id) const {
  Impl& m = *impl_;
  std::lock_guard lock(m.mutex);
  Statement& s = m.select_progress.reset().bind(1, job_id);
  const int rc = s.step();
  if (rc == SQLITE_DONE) return std::nullopt;
  if (rc != SQLITE_ROW) m.read_failed(rc, "the progress of job " + job_id);
  JobProgress p;
  p.job_id = job_id;
  p.last_layer = std::int32_t(s.column_int(0));
  p.last_utime = s.column_int(1);
  s.reset();  // ends the read transaction: a held statement would pin the WAL's snapshot
  return p;
}

std::optional<JobProgress> JobLog::latest_job() const {
  std::string job_id;
  {
    Impl& m = *impl_;
    std::lock_guard lock(m.mutex);
    Statement& s = m.select_latest_job.reset();
    const int rc = s.step();
    if (rc == SQLITE_DONE) return std::nullopt;
    if (rc != SQLITE_ROW) m.read_failed(rc, "the latest job");
    job_id = s.column_text(0);
    s.reset();
  }
  return progress(job_id);
}

int JobLog::schema_version() const { return impl_->version; }
const std::string& JobLog::path() const { return impl_->path; }
bool JobLog::read_only() const { return impl_->read_only; }

std::vector<std::string> JobLog::job_ids() const {
  Impl& m = *impl_;
  std::lock_guard lock(m.mutex);
  Statement& s = m.select_job_ids.reset();
  std::vector<std::string> ids;
  int rc;
  while ((rc = s.step()) == SQLITE_ROW) ids.push_back(s.column_text(0));
  if (rc != SQLITE_DONE) m.read_failed(rc, "the job ids");
  s.reset();
  return ids;
}

std::vector<LoggedLayer> JobLog::layers(const std::string& job_id) const {
  Impl& m = *impl_;
  std::lock_guard lock(m.mutex);
  Statement& s = m.select_layers.reset().bind(1, job_id);
  std::vector<LoggedLayer> out;
  int rc;
  while ((rc = s.step()) == SQLITE_ROW) {
    LoggedLayer l;
    l.job_id = s.column_text(0);
    l.layer = std::int32_t(s.column_int(1));
    l.porosity = s.column_double(2);
    l.porosity_sd = s.column_double(3);
    l.fidelity = s.column_text(4);
    l.deadline_met = s.column_int(5) != 0;
    l.compute_s = s.column_double(6);
    l.error = s.column_text(7);
    l.message = s.column_text(8);
    l.thickness_mm = s.column_double(9);
    l.silica_mass_fraction = s.column_double(10);
    l.segment_count = int(s.column_int(11));
    l.speed_mm_s = s.column_double(12);
    l.frequency_Hz = s.column_double(13);
    l.amplitude_mm = s.column_double(14);
    l.model = s.column_text(15);
    l.pass_end_utime = s.column_int(16);
    l.window_runs = s.column_is_null(17) ? -1 : int(s.column_int(17));
    out.push_back(std::move(l));
  }
  if (rc != SQLITE_DONE) m.read_failed(rc, "the layers of job " + job_id);
  s.reset();
  return out;
}

std::map<std::string, std::int64_t> JobLog::event_counts(const std::string& job_id) const {
  Impl& m = *impl_;
  std::lock_guard lock(m.mutex);
  Statement& s = m.select_event_counts.reset().bind(1, job_id);
  std::map<std::string, std::int64_t> counts;
  int rc;
  while ((rc = s.step()) == SQLITE_ROW) counts[s.column_text(0)] = s.column_int(1);
  if (rc != SQLITE_DONE) m.read_failed(rc, "the events of job " + job_id);
  s.reset();
  return counts;
}

std::int64_t JobLog::set_max_page_count_for_test(std::int64_t pages) {
  Impl& m = *impl_;
  std::lock_guard lock(m.mutex);
  const std::string sql = "PRAGMA max_page_count = " + std::to_string(pages);
  return std::stoll(query_text(m.db(), m.path, sql.c_str(), "cannot set max_page_count"));
}

void create_schema_at_version(const std::string& path, int version) {
  if (version < 0 || version > kLogSchemaVersion)
    throw std::runtime_error(path + ": schema version " + std::to_string(version) + " asked for; this build knows 0.." +
                             std::to_string(kLogSchemaVersion));
  Connection c;
  open_connection(c, path);
  const int found = user_version(c.db, path);
  if (found > version)
    throw std::runtime_error(path + ": the log's schema is at version " + std::to_string(found) +
                             ", newer than version " + std::to_string(version) + " asked for");
  configure_writer(c.db, path);
  if (found < version) migrate(c.db, path, version);
}

std::string read_only_uri(const std::string& path) {
  // Absolute, so that a path beginning with "//" cannot read as a URI authority.
  std::string p = std::filesystem::absolute(path).lexically_normal().string();
  while (p.size() > 1 && p[0] == '/' && p[1] == '/') p.erase(0, 1);
  std::string uri = "file:";
  for (const char ch : p) {
    switch (ch) {
      case '%': uri += "%25"; break;
      case '?': uri += "%3f"; break;
      case '#': uri += "%23"; break;
      default: uri += ch;
    }
  }
  return uri + "?mode=ro";
}

}  // namespace recoat::bridge
