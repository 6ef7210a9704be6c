#include "jobs.hpp"

#include <random>

#include "log.hpp"
#include "store.hpp"

namespace handeye::server {

std::string new_id(const std::string& prefix) {
  thread_local std::mt19937_64 engine{std::random_device{}()};
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%012llx",
                static_cast<unsigned long long>(engine() & 0xffffffffffffull));
  return prefix + buffer;
}

Job::Job(std::string id, std::string kind, std::string calibration_id, int total)
    : id_(std::move(id)),
      kind_(std::move(kind)),
      calibration_id_(std::move(calibration_id)),
      total_(total),
      created_at_(utc_timestamp()),
      updated_at_(created_at_) {}

void Job::emit(const std::string& type, const nlohmann::json& data) {
  {
    std::lock_guard lock(mutex_);
    nlohmann::json event = data;
    event["job_id"] = id_;
    event["at"] = utc_timestamp();
    events_.emplace_back(type, std::move(event));
    updated_at_ = utc_timestamp();
  }
  changed_.notify_all();
}

void Job::set_state(const std::string& state, const std::string& error) {
  {
    std::lock_guard lock(mutex_);
    state_ = state;
    error_ = error;
  }
  nlohmann::json data = {{"state", state}};
  if (!error.empty()) data["error"] = error;
  emit("state", data);
}

void Job::set_progress(int done, const nlohmann::json& detail) {
  {
    std::lock_guard lock(mutex_);
    done_ = done;
  }
  nlohmann::json data = detail;
  data["done"] = done;
  data["total"] = total_;
  emit("progress", data);
}

bool Job::finished() const {
  std::lock_guard lock(mutex_);
  return state_ != "queued" && state_ != "running";
}

nlohmann::json Job::snapshot() const {
  std::lock_guard lock(mutex_);
  nlohmann::json job = {{"id", id_},
                        {"kind", kind_},
                        {"calibration_id", calibration_id_},
                        {"state", state_},
                        {"progress", {{"done", done_}, {"total", total_}}},
                        {"cancel_requested", cancel_.cancelled()},
                        {"created_at", created_at_},
                        {"updated_at", updated_at_},
                        {"events", events_.size()}};
  if (!error_.empty()) job["error"] = error_;
  return job;
}

bool Job::poll_events(std::size_t& cursor, std::string& out) const {
  std::lock_guard lock(mutex_);
  for (; cursor < events_.size(); ++cursor) {
    out += "id: " + std::to_string(cursor + 1) + "\nevent: " + events_[cursor].first +
           "\ndata: " + events_[cursor].second.dump() + "\n\n";
  }
  return state_ == "queued" || state_ == "running";
}

bool Job::wait(int ms) const {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, std::chrono::milliseconds(ms),
                           [&] { return state_ != "queued" && state_ != "running"; });
}

JobRegistry::~JobRegistry() {
  cancel_all_and_join();
}

std::shared_ptr<Job> JobRegistry::start(const std::string& id, const std::string& kind,
                                        const std::string& calibration_id, int total,
                                        std::function<void(Job&)> work) {
  auto job = std::make_shared<Job>(id, kind, calibration_id, total);
  persist(*job);
  std::lock_guard lock(mutex_);
  jobs_[job->id()] = job;
  threads_.emplace_back([this, job, work = std::move(work)] {
    try {
      job->set_state("running");
      persist(*job);
      work(*job);
    } catch (const std::exception& e) {
      job->set_state("failed", e.what());
    }
    if (!job->finished()) job->set_state("succeeded");
    try {
      persist(*job);
    } catch (const std::exception& e) {
      log_event(spdlog::level::err, "job state not stored",
                {{"job_id", job->id()}, {"error", e.what()}});
    }
    log_event(spdlog::level::info, "job finished",
              {{"job_id", job->id()}, {"state", job->snapshot()["state"]}});
  });
  return job;
}

std::shared_ptr<Job> JobRegistry::find(const std::string& id) const {
  std::lock_guard lock(mutex_);
  auto it = jobs_.find(id);
  return it == jobs_.end() ? nullptr : it->second;
}

std::vector<nlohmann::json> JobRegistry::list() const {
  std::vector<nlohmann::json> out;
  std::vector<std::string> live;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [id, job] : jobs_) {
      out.push_back(job->snapshot());
      live.push_back(id);
    }
  }
  for (nlohmann::json& stored : store_.jobs())
    if (std::find(live.begin(), live.end(), stored.value("id", "")) == live.end())
      out.push_back(std::move(stored));
  return out;
}

void JobRegistry::cancel_all_and_join() {
  std::vector<std::thread> threads;
  {
    std::lock_guard lock(mutex_);
    for (auto& [id, job] : jobs_)
      if (!job->finished()) job->request_cancel();
    threads.swap(threads_);
  }
  for (auto& t : threads)
    if (t.joinable()) t.join();
}

void JobRegistry::persist(const Job& job) {
  store_.put_job(job.snapshot());
}

}  // namespace handeye::server
