#pragma once
// The daemon's camera and robot: who holds them (one job or request at a time; a second one gets
// 409 naming the holder), the timeout around every call, and the mapping of DeviceError to HTTP.
#include <chrono>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "api_error.hpp"
#include "handeye/drivers/camera.hpp"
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
  // ApiError 504 instead of a stuck worker. DeviceError becomes device_api_error.
  template <class F>
  auto call(const std::string& device, F call) -> decltype(call()) {
    using R = decltype(call());
    auto task = std::make_shared<std::packaged_task<R()>>(std::move(call));
    std::future<R> future = task->get_future();
    std::thread([task] { (*task)(); }).detach();
    if (future.wait_for(timeout_) != std::future_status::ready)
      throw ApiError(
          504, "device_timeout",
          "the " + device + " did not answer within " + std::to_string(timeout_.count()) + " ms",
          device, "check the device connection, or raise devices.timeout_ms");
    try {
      return future.get();
    } catch (const drivers::DeviceError& e) {
      throw device_api_error(e, device);
    }
  }

  nlohmann::json status();

 private:
  std::shared_ptr<drivers::Camera> camera_;
  std::shared_ptr<drivers::Robot> robot_;
  std::chrono::milliseconds timeout_;
  mutable std::mutex mutex_;
  std::optional<std::pair<std::string, std::string>> holder_;
};

}  // namespace handeye::server
