#pragma once
// Shared helpers of the libFuzzer targets (tests/fuzz): a byte reader over the input and a check
// that reports and aborts (libFuzzer then saves the input as a crash).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

/// Aborts with a message naming the failed property when `cond` is false.
#define FUZZ_CHECK(cond, what)                                                                   \
  do {                                                                                           \
    if (!(cond)) {                                                                               \
      std::fprintf(stderr, "FUZZ_CHECK failed at %s:%d: %s [%s]\n", __FILE__, __LINE__, what, #cond); \
      std::abort();                                                                              \
    }                                                                                            \
  } while (0)

namespace usv::fuzz {

/// Reads the fuzzer's input front to back; past the end every read returns zeros.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  bool empty() const { return pos_ >= size_; }
  std::size_t remaining() const { return size_ - pos_; }

  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }

  /// sizeof(T) bytes copied into a T (zero-filled past the end).
  template <typename T>
  T raw() {
    unsigned char buf[sizeof(T)] = {};
    const std::size_t n = remaining() < sizeof(T) ? remaining() : sizeof(T);
    if (n > 0) std::memcpy(buf, data_ + pos_, n);
    pos_ += n;
    T value;
    std::memcpy(&value, buf, sizeof(T));
    return value;
  }

  /// Up to `n` bytes: returns where they start and sets `got` to how many there are.
  const std::uint8_t* take(std::size_t n, std::size_t& got) {
    got = remaining() < n ? remaining() : n;
    const std::uint8_t* p = data_ + pos_;
    pos_ += got;
    return p;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

}  // namespace usv::fuzz
