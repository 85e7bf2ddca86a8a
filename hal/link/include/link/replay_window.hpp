#pragma once
/// A sliding window of recently accepted sequence numbers of one sender (as IPsec's and
/// DTLS's anti-replay windows): the highest accepted number and a 64-bit bitmap of it and the
/// 63 below it. Fixed size, no heap, constant time.
#include <cstdint>

namespace usv::link {

class ReplayWindow {
 public:
  /// Numbers the window remembers: highest() and the kWidth - 1 below it.
  static constexpr std::uint64_t kWidth = 64;

  enum class Verdict : std::uint8_t {
    kFresh = 0,      ///< above highest(), or in the window and not seen yet (reordered)
    kDuplicate = 1,  ///< in the window and already accepted
    kBelow = 2,      ///< at or below the window's bottom (highest() - kWidth): too old to tell
  };

  /// What accepting `sequence` would mean; changes nothing. Empty window: always kFresh.
  Verdict check(std::uint64_t sequence) const {
    if (!any_ || sequence > highest_) return Verdict::kFresh;
    const std::uint64_t back = highest_ - sequence;
    if (back >= kWidth) return Verdict::kBelow;
    return ((bitmap_ >> back) & 1u) != 0 ? Verdict::kDuplicate : Verdict::kFresh;
  }

  /// Records `sequence` as accepted. Call only after check() gave kFresh for it, and only for an
  /// authenticated datagram that passed every other check. A jump of kWidth or more above
  /// highest() empties the bitmap (everything before the jump is then below the window).
  void accept(std::uint64_t sequence) {
    if (!any_) {
      any_ = true;
      highest_ = sequence;
      bitmap_ = 1;
      return;
    }
    if (sequence > highest_) {
      const std::uint64_t shift = sequence - highest_;
      bitmap_ = shift >= kWidth ? 0 : bitmap_ << shift;
      bitmap_ |= 1;
      highest_ = sequence;
      return;
    }
    const std::uint64_t back = highest_ - sequence;
    if (back < kWidth) bitmap_ |= std::uint64_t{1} << back;
  }

  /// Nothing accepted yet.
  bool empty() const { return !any_; }
  /// Highest accepted number (0 when empty()).
  std::uint64_t highest() const { return highest_; }
  /// Bit k: highest() - k was accepted.
  std::uint64_t bitmap() const { return bitmap_; }
  /// Forgets everything (a new key).
  void reset() { *this = ReplayWindow{}; }

 private:
  std::uint64_t highest_ = 0;
  std::uint64_t bitmap_ = 0;
  bool any_ = false;
};

}  // namespace usv::link
