#pragma once
// Long-running work (the "start calibration" capture run) as jobs: an id at once, progress and
// a history of events (streamed as server-sent events), cancellation. Each job runs on its own
// thread; the registry joins them at shutdown.
#include <atomic>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "handeye/drivers/cancellation.hpp"
#include "router.hpp"

namespace handeye::server {

class Store;

class Job {
 public:
  Job(std::string id, std::string kind, std::string calibration_id, int total);

  const std::string& id() const { return id_; }
  const drivers::CancellationToken& cancel_token() const { return cancel_; }
  bool cancel_requested() const { return cancel_.cancelled(); }
  void request_cancel() { cancel_.request_cancel(); }

  // Records an event (and updates the snapshot): "state", "progress", "capture", "error", ...
  void emit(const std::string& type, const nlohmann::json& data);
  void set_state(const std::string& state, const std::string& error = {});
  void set_progress(int done, const nlohmann::json& detail);
  bool finished() const;
  nlohmann::json snapshot() const;

  // SSE text of events after `cursor`; false once the job is over and everything was read.
  bool poll_events(std::size_t& cursor, std::string& out) const;
  // Blocks until the job is over or `ms` passed.
  bool wait(int ms) const;

 private:
  std::string id_, kind_, calibration_id_;
  int total_ = 0;
  drivers::CancellationToken cancel_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::string state_ = "queued";
  std::string error_;
  int done_ = 0;
  std::string created_at_, updated_at_;
  std::vector<std::pair<std::string, nlohmann::json>> events_;
};

class JobRegistry {
 public:
  explicit JobRegistry(Store& store) : store_(store) {}
  ~JobRegistry();

  // Creates the job and runs `work` on a new thread; work sets the final state.
  std::shared_ptr<Job> start(const std::string& id, const std::string& kind,
                             const std::string& calibration_id, int total,
                             std::function<void(Job&)> work);
  std::shared_ptr<Job> find(const std::string& id) const;
  std::vector<nlohmann::json> list() const;  // live jobs, then ones from earlier runs

  // Shutdown: cancel every running job and join their threads.
  void cancel_all_and_join();
  // Persists the job's snapshot (state changes).
  void persist(const Job& job);

 private:
  Store& store_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Job>> jobs_;
  std::vector<std::thread> threads_;
};

// The SSE stream of one job.
class JobEventStream : public EventStream {
 public:
  explicit JobEventStream(std::shared_ptr<Job> job) : job_(std::move(job)) {}
  bool poll(std::size_t& cursor, std::string& out) override {
    return job_->poll_events(cursor, out);
  }

 private:
  std::shared_ptr<Job> job_;
};

std::string new_id(const std::string& prefix);

}  // namespace handeye::server
