#pragma once
// The daemon's SQLite store in the data directory: calibrations, captures, touch points, solve
// results, the active calibration, jobs and an audit trail. Documents are stored as the JSON of
// the one document format (problem-document captures and touch points, result documents).
//
// Durability: WAL journal with synchronous=FULL by default, so a COMMIT is on disk before the
// API acknowledges it (every write method commits before returning). NORMAL is allowed by
// config: it may lose the last transactions on power loss, never on a process crash (kill -9),
// because WAL frames written by a committed transaction are in the OS page cache; the daemon
// checkpoints at shutdown. Schema versioned with PRAGMA user_version and forward migrations.
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "utc_time.hpp"

struct sqlite3;

namespace handeye::server {

class Store {
 public:
  static constexpr int kSchemaVersion = 2;

  // Opens (creating) data_dir/handeye.db and migrates it. Throws std::runtime_error.
  Store(const std::string& data_dir, const std::string& synchronous);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  int schema_version();

  // Calibrations: the JSON the API created them with, plus id and created_at.
  void insert_calibration(const nlohmann::json& calibration);
  std::optional<nlohmann::json> calibration(const std::string& id);
  std::vector<nlohmann::json> calibrations();
  bool delete_calibration(const std::string& id);  // with its captures, points, results

  // Captures: `capture` is the problem document's capture element ({id, pose, points});
  // `detection` the detection summary; `frame_dir` where its frame files are.
  void insert_capture(const std::string& calibration_id, const nlohmann::json& capture,
                      const nlohmann::json& detection, const std::string& frame_dir);
  std::vector<nlohmann::json> captures(const std::string& calibration_id);  // in capture order
  std::optional<nlohmann::json> capture(const std::string& calibration_id, const std::string& id);
  bool delete_capture(const std::string& calibration_id, const std::string& id);
  int capture_count(const std::string& calibration_id);

  // Touch points: the problem document's touch-point element ({index, base}) plus its source.
  void put_touch_point(const std::string& calibration_id, const nlohmann::json& point,
                       const std::string& source);
  void replace_touch_points(const std::string& calibration_id,
                            const std::vector<nlohmann::json>& points, const std::string& source);
  std::vector<nlohmann::json> touch_points(const std::string& calibration_id);
  bool delete_touch_point(const std::string& calibration_id, int index);

  // Results: the result document of one solve.
  void insert_result(const std::string& calibration_id, const std::string& id,
                     const std::string& method, const nlohmann::json& document);
  std::vector<nlohmann::json> results(const std::string& calibration_id);  // summaries
  std::optional<nlohmann::json> result(const std::string& calibration_id, const std::string& id);

  // The hand-eye localization uses.
  void set_active(const std::string& calibration_id, const std::string& result_id);
  std::optional<nlohmann::json> active();

  // Jobs, so a restart can report the ones a crash interrupted.
  void put_job(const nlohmann::json& job);
  std::vector<nlohmann::json> jobs();
  int mark_running_jobs_interrupted();

  void audit(const std::string& client, const std::string& request_id, const std::string& method,
             const std::string& path, int status);
  std::vector<nlohmann::json> audit_trail(int limit);

  // Writes the WAL back into the database file (at shutdown).
  void checkpoint();

 private:
  void exec(const char* sql);
  void migrate();

  std::mutex mutex_;
  sqlite3* db_ = nullptr;
};

}  // namespace handeye::server
