#include "store.hpp"

#include <sqlite3.h>

#include <filesystem>
#include <stdexcept>

namespace handeye::server {
namespace {

using nlohmann::json;

// One prepared statement, finalized on scope exit.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string("store: ") + sqlite3_errmsg(db) + " in: " + sql);
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int i, const std::string& text) {
    sqlite3_bind_text(stmt_, i, text.c_str(), static_cast<int>(text.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& bind(int i, long long value) {
    sqlite3_bind_int64(stmt_, i, value);
    return *this;
  }
  // true while there is a row.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw std::runtime_error(std::string("store: ") + sqlite3_errmsg(db_));
  }
  std::string text(int column) {
    const unsigned char* t = sqlite3_column_text(stmt_, column);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  long long integer(int column) { return sqlite3_column_int64(stmt_, column); }
  json document(int column) {
    const std::string t = text(column);
    return t.empty() ? json() : json::parse(t);
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

// Runs SQL without results; throws std::runtime_error with SQLite's message.
void exec_sql(sqlite3* db, const char* sql) {
  char* error = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &error) != SQLITE_OK) {
    std::string message = error ? error : "unknown";
    sqlite3_free(error);
    throw std::runtime_error("store: " + message);
  }
}

// BEGIN IMMEDIATE ... COMMIT, rolled back when an exception leaves the scope.
class Transaction {
 public:
  explicit Transaction(sqlite3* db) : db_(db) { exec_sql(db_, "BEGIN IMMEDIATE"); }
  ~Transaction() {
    if (!committed_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  void commit() {
    exec_sql(db_, "COMMIT");
    committed_ = true;
  }

 private:
  sqlite3* db_;
  bool committed_ = false;
};

// One touch-point row; INSERT OR REPLACE keeps one point per circle index.
void insert_touch_point(sqlite3* db, const std::string& calibration_id, const json& point,
                        const std::string& source) {
  Statement s(db,
              "INSERT OR REPLACE INTO touch_points(calibration_id, idx, created_at, source, "
              "document) VALUES (?, ?, ?, ?, ?)");
  s.bind(1, calibration_id)
      .bind(2, point.at("index").get<long long>())
      .bind(3, utc_timestamp())
      .bind(4, source)
      .bind(5, point.dump());
  s.step();
}

// Forward migrations; index i takes the schema from version i to i + 1.
const char* const kMigrations[] = {
    // 0 -> 1: the first schema.
    R"sql(
CREATE TABLE calibrations (
  id TEXT PRIMARY KEY,
  created_at TEXT NOT NULL,
  document TEXT NOT NULL);
CREATE TABLE captures (
  calibration_id TEXT NOT NULL REFERENCES calibrations(id) ON DELETE CASCADE,
  id TEXT NOT NULL,
  seq INTEGER NOT NULL,
  created_at TEXT NOT NULL,
  document TEXT NOT NULL,
  detection TEXT NOT NULL,
  frame_dir TEXT NOT NULL,
  PRIMARY KEY (calibration_id, id));
CREATE TABLE touch_points (
  calibration_id TEXT NOT NULL REFERENCES calibrations(id) ON DELETE CASCADE,
  idx INTEGER NOT NULL,
  created_at TEXT NOT NULL,
  source TEXT NOT NULL,
  document TEXT NOT NULL,
  PRIMARY KEY (calibration_id, idx));
CREATE TABLE results (
  calibration_id TEXT NOT NULL REFERENCES calibrations(id) ON DELETE CASCADE,
  id TEXT NOT NULL,
  created_at TEXT NOT NULL,
  method TEXT NOT NULL,
  document TEXT NOT NULL,
  PRIMARY KEY (calibration_id, id));
CREATE TABLE active (
  singleton INTEGER PRIMARY KEY CHECK (singleton = 1),
  calibration_id TEXT NOT NULL,
  result_id TEXT NOT NULL,
  activated_at TEXT NOT NULL);
CREATE TABLE audit (
  seq INTEGER PRIMARY KEY AUTOINCREMENT,
  at TEXT NOT NULL,
  client TEXT NOT NULL,
  request_id TEXT NOT NULL,
  method TEXT NOT NULL,
  path TEXT NOT NULL,
  status INTEGER NOT NULL);
)sql",
    // 1 -> 2: jobs survive restarts (a crash leaves them "interrupted").
    R"sql(
CREATE TABLE jobs (
  id TEXT PRIMARY KEY,
  updated_at TEXT NOT NULL,
  state TEXT NOT NULL,
  document TEXT NOT NULL);
)sql",
};
static_assert(std::size(kMigrations) == Store::kSchemaVersion);

}  // namespace

Store::Store(const std::string& data_dir, const std::string& synchronous) {
  std::error_code ec;
  std::filesystem::create_directories(data_dir, ec);
  if (ec) throw std::runtime_error("data_dir: cannot create '" + data_dir + "': " + ec.message());
  const std::string path = (std::filesystem::path(data_dir) / "handeye.db").string();
  if (sqlite3_open_v2(path.c_str(), &db_,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("data_dir: cannot open '" + path + "': " + message);
  }
  sqlite3_busy_timeout(db_, 5000);
  exec("PRAGMA journal_mode=WAL");
  exec(synchronous == "NORMAL" ? "PRAGMA synchronous=NORMAL" : "PRAGMA synchronous=FULL");
  exec("PRAGMA foreign_keys=ON");
  migrate();
}

Store::~Store() {
  if (db_) sqlite3_close(db_);
}

void Store::exec(const char* sql) {
  exec_sql(db_, sql);
}

void Store::migrate() {
  std::lock_guard lock(mutex_);
  int version = 0;
  {
    Statement s(db_, "PRAGMA user_version");
    if (s.step()) version = static_cast<int>(s.integer(0));
  }
  if (version > kSchemaVersion)
    throw std::runtime_error("data_dir: the database has schema version " +
                             std::to_string(version) + ", newer than this daemon's " +
                             std::to_string(kSchemaVersion));
  for (; version < kSchemaVersion; ++version) {
    Transaction tx(db_);
    exec(kMigrations[version]);
    exec(("PRAGMA user_version=" + std::to_string(version + 1)).c_str());
    tx.commit();
  }
}

int Store::schema_version() {
  std::lock_guard lock(mutex_);
  Statement s(db_, "PRAGMA user_version");
  return s.step() ? static_cast<int>(s.integer(0)) : 0;
}

void Store::insert_calibration(const json& calibration) {
  std::lock_guard lock(mutex_);
  Statement s(db_, "INSERT INTO calibrations(id, created_at, document) VALUES (?, ?, ?)");
  s.bind(1, calibration.at("id").get<std::string>())
      .bind(2, calibration.at("created_at").get<std::string>())
      .bind(3, calibration.dump());
  s.step();
}

std::optional<json> Store::calibration(const std::string& id) {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT document FROM calibrations WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return s.document(0);
}

std::vector<json> Store::calibrations() {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT document FROM calibrations ORDER BY created_at, id");
  std::vector<json> out;
  while (s.step()) out.push_back(s.document(0));
  return out;
}

bool Store::delete_calibration(const std::string& id) {
  std::lock_guard lock(mutex_);
  Transaction tx(db_);
  {
    Statement a(db_, "DELETE FROM active WHERE calibration_id = ?");
    a.bind(1, id);
    a.step();
  }
  Statement s(db_, "DELETE FROM calibrations WHERE id = ?");
  s.bind(1, id);
  s.step();
  const bool deleted = sqlite3_changes(db_) > 0;
  tx.commit();
  return deleted;
}

void Store::insert_capture(const std::string& calibration_id, const json& capture,
                           const json& detection, const std::string& frame_dir) {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "INSERT INTO captures(calibration_id, id, seq, created_at, document, detection, "
              "frame_dir) VALUES (?, ?, (SELECT COALESCE(MAX(seq), 0) + 1 FROM captures WHERE "
              "calibration_id = ?1), ?, ?, ?, ?)");
  s.bind(1, calibration_id)
      .bind(2, capture.at("id").get<std::string>())
      .bind(3, utc_timestamp())
      .bind(4, capture.dump())
      .bind(5, detection.dump())
      .bind(6, frame_dir);
  s.step();
}

std::vector<json> Store::captures(const std::string& calibration_id) {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "SELECT document, detection, frame_dir, created_at FROM captures WHERE "
              "calibration_id = ? ORDER BY seq");
  s.bind(1, calibration_id);
  std::vector<json> out;
  while (s.step())
    out.push_back({{"capture", s.document(0)},
                   {"detection", s.document(1)},
                   {"frame_dir", s.text(2)},
                   {"created_at", s.text(3)}});
  return out;
}

std::optional<json> Store::capture(const std::string& calibration_id, const std::string& id) {
  for (json& c : captures(calibration_id))
    if (c["capture"].value("id", "") == id) return c;
  return std::nullopt;
}

bool Store::delete_capture(const std::string& calibration_id, const std::string& id) {
  std::lock_guard lock(mutex_);
  Statement s(db_, "DELETE FROM captures WHERE calibration_id = ? AND id = ?");
  s.bind(1, calibration_id).bind(2, id);
  s.step();
  return sqlite3_changes(db_) > 0;
}

int Store::capture_count(const std::string& calibration_id) {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT COUNT(*) FROM captures WHERE calibration_id = ?");
  s.bind(1, calibration_id);
  return s.step() ? static_cast<int>(s.integer(0)) : 0;
}

void Store::put_touch_point(const std::string& calibration_id, const json& point,
                            const std::string& source) {
  std::lock_guard lock(mutex_);
  insert_touch_point(db_, calibration_id, point, source);
}

void Store::replace_touch_points(const std::string& calibration_id, const std::vector<json>& points,
                                 const std::string& source) {
  std::lock_guard lock(mutex_);
  Transaction tx(db_);
  {
    Statement d(db_, "DELETE FROM touch_points WHERE calibration_id = ?");
    d.bind(1, calibration_id);
    d.step();
  }
  for (const json& point : points) insert_touch_point(db_, calibration_id, point, source);
  tx.commit();
}

std::vector<json> Store::touch_points(const std::string& calibration_id) {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "SELECT document, source, created_at FROM touch_points WHERE calibration_id = ? "
              "ORDER BY idx");
  s.bind(1, calibration_id);
  std::vector<json> out;
  while (s.step()) {
    json point = s.document(0);
    point["source"] = s.text(1);
    point["created_at"] = s.text(2);
    out.push_back(std::move(point));
  }
  return out;
}

bool Store::delete_touch_point(const std::string& calibration_id, int index) {
  std::lock_guard lock(mutex_);
  Statement s(db_, "DELETE FROM touch_points WHERE calibration_id = ? AND idx = ?");
  s.bind(1, calibration_id).bind(2, static_cast<long long>(index));
  s.step();
  return sqlite3_changes(db_) > 0;
}

void Store::insert_result(const std::string& calibration_id, const std::string& id,
                          const std::string& method, const json& document) {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "INSERT INTO results(calibration_id, id, created_at, method, document) VALUES (?, "
              "?, ?, ?, ?)");
  s.bind(1, calibration_id)
      .bind(2, id)
      .bind(3, utc_timestamp())
      .bind(4, method)
      .bind(5, document.dump());
  s.step();
}

std::vector<json> Store::results(const std::string& calibration_id) {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "SELECT id, created_at, method, document FROM results WHERE calibration_id = ? "
              "ORDER BY created_at, id");
  s.bind(1, calibration_id);
  std::vector<json> out;
  while (s.step()) {
    const json document = s.document(3);
    out.push_back({{"id", s.text(0)},
                   {"created_at", s.text(1)},
                   {"method", s.text(2)},
                   {"success", document.value("success", false)},
                   {"mean_abs_error",
                    document.contains("mean_abs_error") ? document["mean_abs_error"] : json()}});
  }
  return out;
}

std::optional<json> Store::result(const std::string& calibration_id, const std::string& id) {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT document FROM results WHERE calibration_id = ? AND id = ?");
  s.bind(1, calibration_id).bind(2, id);
  if (!s.step()) return std::nullopt;
  return s.document(0);
}

void Store::set_active(const std::string& calibration_id, const std::string& result_id) {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "INSERT OR REPLACE INTO active(singleton, calibration_id, result_id, activated_at) "
              "VALUES (1, ?, ?, ?)");
  s.bind(1, calibration_id).bind(2, result_id).bind(3, utc_timestamp());
  s.step();
}

std::optional<json> Store::active() {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "SELECT calibration_id, result_id, activated_at FROM active WHERE singleton = 1");
  if (!s.step()) return std::nullopt;
  return json{{"calibration_id", s.text(0)}, {"result_id", s.text(1)}, {"activated_at", s.text(2)}};
}

void Store::put_job(const json& job) {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "INSERT OR REPLACE INTO jobs(id, updated_at, state, document) VALUES (?, ?, ?, ?)");
  s.bind(1, job.at("id").get<std::string>())
      .bind(2, utc_timestamp())
      .bind(3, job.at("state").get<std::string>())
      .bind(4, job.dump());
  s.step();
}

std::vector<json> Store::jobs() {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT document FROM jobs ORDER BY updated_at");
  std::vector<json> out;
  while (s.step()) out.push_back(s.document(0));
  return out;
}

int Store::mark_running_jobs_interrupted() {
  std::vector<json> stale;
  {
    std::lock_guard lock(mutex_);
    Statement s(db_, "SELECT document FROM jobs WHERE state IN ('queued', 'running')");
    while (s.step()) stale.push_back(s.document(0));
  }
  for (json& job : stale) {
    job["state"] = "interrupted";
    job["error"] = "the daemon stopped while the job ran; captures acknowledged before are kept";
    put_job(job);
  }
  return static_cast<int>(stale.size());
}

void Store::audit(const std::string& client, const std::string& request_id,
                  const std::string& method, const std::string& path, int status) {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "INSERT INTO audit(at, client, request_id, method, path, status) VALUES (?, ?, ?, "
              "?, ?, ?)");
  s.bind(1, utc_timestamp())
      .bind(2, client)
      .bind(3, request_id)
      .bind(4, method)
      .bind(5, path)
      .bind(6, static_cast<long long>(status));
  s.step();
}

std::vector<json> Store::audit_trail(int limit) {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "SELECT seq, at, client, request_id, method, path, status FROM audit ORDER BY seq "
              "DESC LIMIT ?");
  s.bind(1, static_cast<long long>(limit));
  std::vector<json> out;
  while (s.step())
    out.push_back({{"seq", s.integer(0)},
                   {"at", s.text(1)},
                   {"client", s.text(2)},
                   {"request_id", s.text(3)},
                   {"method", s.text(4)},
                   {"path", s.text(5)},
                   {"status", s.integer(6)}});
  return out;
}

void Store::checkpoint() {
  std::lock_guard lock(mutex_);
  sqlite3_wal_checkpoint_v2(db_, nullptr, SQLITE_CHECKPOINT_TRUNCATE, nullptr, nullptr);
}

}  // namespace handeye::server
