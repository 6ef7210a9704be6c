#pragma once
// A cancellation flag shared between the thread that runs a long operation (a robot move) and any
// thread that wants it to end. Copies share the same flag.
#include <atomic>
#include <memory>

namespace handeye::drivers {

class CancellationToken {
 public:
  CancellationToken() : flag_(std::make_shared<std::atomic<bool>>(false)) {}
  void request_cancel() const noexcept { flag_->store(true, std::memory_order_release); }
  bool cancelled() const noexcept { return flag_->load(std::memory_order_acquire); }

 private:
  std::shared_ptr<std::atomic<bool>> flag_;
};

}  // namespace handeye::drivers
