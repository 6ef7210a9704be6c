#pragma once
// Per-call scratch arrays sized by the problem, kept on the stack for the usual few dozen entries:
// a solve of the bench problem should not pay a heap allocation for each of them.
#include <array>
#include <cstddef>
#include <vector>

namespace handeye {

// `size` values, in place for up to N, on the heap beyond. Entries are default-initialized: a
// class type with member initializers starts from them, a scalar on the stack is indeterminate.
template <typename T, std::size_t N>
class SmallBuffer {
 public:
  explicit SmallBuffer(std::size_t size) : large_(size > N ? size : 0) {
    data_ = size > N ? large_.data() : small_.data();
  }
  SmallBuffer(const SmallBuffer&) = delete;  // data_ may point into the object
  SmallBuffer& operator=(const SmallBuffer&) = delete;
  T* data() { return data_; }
  const T* data() const { return data_; }

 private:
  std::array<T, N> small_;
  std::vector<T> large_;
  T* data_ = nullptr;
};

}  // namespace handeye
