#pragma once
// First-in first-out ring buffer of fixed capacity: the storage lives inside the object, so
// pushing and popping never allocate; a full queue refuses instead of growing.
#include <array>
#include <cstddef>

namespace usv::hal {

template <class T, std::size_t N>
class FixedQueue {
  static_assert(N > 0, "FixedQueue needs a capacity of at least one element");

 public:
  static constexpr std::size_t capacity() { return N; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == N; }

  // False (and nothing stored) when full.
  bool push(const T& value) {
    if (size_ == N) return false;
    items_[wrap(head_ + size_)] = value;
    ++size_;
    return true;
  }

  // False (and `out` untouched) when empty.
  bool pop(T& out) {
    if (size_ == 0) return false;
    out = items_[head_];
    head_ = wrap(head_ + 1);
    --size_;
    return true;
  }

  // Oldest element, or nullptr when empty (a pointer so that "empty" is a value, not a crash).
  T* front() { return at(0); }
  const T* front() const { return at(0); }
  // Newest element, or nullptr when empty.
  T* back() { return size_ == 0 ? nullptr : at(size_ - 1); }
  const T* back() const { return size_ == 0 ? nullptr : at(size_ - 1); }

  // The element `index` places behind the front, or nullptr past the end.
  T* at(std::size_t index) { return index < size_ ? &items_[wrap(head_ + index)] : nullptr; }
  const T* at(std::size_t index) const {
    return index < size_ ? &items_[wrap(head_ + index)] : nullptr;
  }

  void clear() {
    head_ = 0;
    size_ = 0;
  }

 private:
  // head_ + index < 2N always, so one subtraction wraps it.
  static std::size_t wrap(std::size_t position) { return position >= N ? position - N : position; }

  std::array<T, N> items_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace usv::hal
