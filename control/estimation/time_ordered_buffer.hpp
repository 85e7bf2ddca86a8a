#pragma once
/// A fixed-capacity buffer kept in ascending order of time: a ring with sorted insertion.
/// Items that arrive nearly in order (the usual case: sensors of different latencies) are
/// inserted at or near the tail, so insertion moves few items; pop_front is O(1). No heap.
#include <array>

#include "common/usv_assert.hpp"

namespace usv::est {

/// T needs a `double time_s` member; Capacity >= 1.
template <class T, int Capacity>
class TimeOrderedBuffer {
  static_assert(Capacity >= 1, "a buffer holds at least one item");

 public:
  /// Inserts item after every item whose time_s is <= its own (equal times keep their arrival
  /// order). At most Capacity - 1 moves. Returns false, and changes nothing, when full.
  bool insert(const T& item) {
    if (count_ == Capacity) {
      return false;
    }
    int position = count_;
    while (position > 0 && at(position - 1).time_s > item.time_s) {
      at(position) = at(position - 1);
      --position;
    }
    at(position) = item;
    ++count_;
    return true;
  }

  /// The oldest item. Not empty.
  const T& front() const {
    USV_ASSERT(count_ > 0);
    return at(0);
  }

  /// Removes the oldest item. Not empty.
  void pop_front() {
    USV_ASSERT(count_ > 0);
    head_ = (head_ + 1) % Capacity;
    --count_;
  }

  /// The i-th oldest item, 0 <= i < size().
  const T& operator[](int i) const {
    USV_ASSERT(i >= 0 && i < count_);
    return at(i);
  }
  /// The same, to change a member that is not time_s (the order must stay).
  T& operator[](int i) {
    USV_ASSERT(i >= 0 && i < count_);
    return at(i);
  }

  int size() const { return count_; }
  bool empty() const { return count_ == 0; }
  bool full() const { return count_ == Capacity; }
  static constexpr int capacity() { return Capacity; }
  void clear() {
    head_ = 0;
    count_ = 0;
  }

 private:
  T& at(int i) { return items_[static_cast<std::size_t>((head_ + i) % Capacity)]; }
  const T& at(int i) const { return items_[static_cast<std::size_t>((head_ + i) % Capacity)]; }

  std::array<T, Capacity> items_{};  ///< ring storage; the items are at head_ .. head_ + count_ - 1
  int head_ = 0;                     ///< storage index of the oldest item
  int count_ = 0;
};

}  // namespace usv::est
