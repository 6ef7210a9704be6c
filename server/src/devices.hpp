#pragma once
// The daemon's camera and robot: who holds them (one job or request at a time; a second one gets
// 409 naming the holder), the timeout around every call, and the mapping of DeviceError to HTTP.
#include <chrono>
#include <condition_variable>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "api_error.hpp"
#include "handeye/drivers/camera.hpp"
#include "handeye/drivers/cancellation.hpp"
#include "handeye/drivers/device_error.hpp"
#include "handeye/drivers/robot.hpp"

namespace handeye::server {

// An ApiError for a device failure (503 not ready, 504 timeout, 422 bad pose, 409 cancelled,
// 502 other device faults).
ApiError device_api_error(const drivers::DeviceError& error, const std::string& device);

class Devices {
 public:
  Devices(std::shared_ptr<drivers::Camera> camera, std::shared_ptr<drivers::Robot> robot,
          std::chrono::milliseconds timeout);

  drivers::Camera& camera() { return *camera_; }
  drivers::Robot& robot() { return *robot_; }
  std::chrono::milliseconds timeout() const { return timeout_; }
  bool simulated() const;

  // Exclusive use of both devices for one job or request; released when the lease dies.
  class Lease {
   public:
    Lease() = default;
    Lease(Lease&& other) noexcept : devices_(std::exchange(other.devices_, nullptr)) {}
    Lease& operator=(Lease&& other) noexcept;
    ~Lease();

   private:
    friend class Devices;
    explicit Lease(Devices* devices) : devices_(devices) {}
    Devices* devices_ = nullptr;
  };
  // `kind` is "job" or "request", `id` its id. Throws ApiError 409 naming the current holder.
  Lease acquire(const std::string& kind, const std::string& id);
  // {"kind", "id"} of the holder, or null.
  nlohmann::json holder() const;

  // Runs `call` on its own thread and waits at most timeout(): a device that hangs gives
  // ApiError 504 instead of a stuck worker. DeviceError becomes device_api_error. With `cancel`,
  // a cancellation ends the wait within kCancelPoll (ApiError 409 device_cancelled): a job's
  // cancel does not wait for a render or a slow device to finish; the abandoned call completes
  // on its own thread, and the next call of that device waits for it in the driver.
  template <class F>
  auto call(const std::string& device, F call, const drivers::CancellationToken* cancel = nullptr)
      -> decltype(call()) {
    using R = decltype(call());
    auto task = std::make_shared<std::packaged_task<R()>>(std::move(call));
    std::future<R> future = task->get_future();
    begin_call();
    std::thread([this, task] {
      (*task)();
      end_call();
    }).detach();
    const auto deadline = std::chrono::steady_clock::now() + timeout_;
    while (future.wait_for(cancel ? kCancelPoll : timeout_) != std::future_status::ready) {
      if (cancel && cancel->cancelled())
        throw ApiError(409, "device_cancelled", device + ": the call was cancelled", device,
                       "the operation was stopped; retry");
      if (std::chrono::steady_clock::now() >= deadline)
        throw ApiError(
            504, "device_timeout",
            "the " + device + " did not answer within " + std::to_string(timeout_.count()) + " ms",
            device, "check the device connection, or raise devices.timeout_ms");
    }
    try {
      return future.get();
    } catch (const drivers::DeviceError& e) {
      throw device_api_error(e, device);
    }
  }
  // Waits until no call() thread is running (at shutdown, so none outlives the devices); false
  // when `limit` passed first.
  bool wait_idle(std::chrono::milliseconds limit);

  nlohmann::json status();

 private:
  std::shared_ptr<drivers::Camera> camera_;
  std::shared_ptr<drivers::Robot> robot_;
  static constexpr std::chrono::milliseconds kCancelPoll{20};
  void begin_call();
  void end_call();

  std::chrono::milliseconds timeout_;
  std::mutex calls_mutex_;
  std::condition_variable calls_done_;
  int calls_running_ = 0;
  mutable std::mutex mutex_;
  std::optional<std::pair<std::string, std::string>> holder_;
};

}  // namespace handeye::server
