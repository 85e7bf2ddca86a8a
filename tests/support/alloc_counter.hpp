#pragma once
/// Process-wide heap allocation counter for tests (library `usv_alloc_counter`).
///
/// Linking `usv_alloc_counter` replaces the global operator new / new[] / delete (every
/// standard variant: plain, nothrow, sized, aligned) with counting versions. Outside the
/// sanitizers it also interposes glibc's malloc, calloc, realloc, aligned_alloc,
/// posix_memalign and memalign, so C-level allocations are counted too. Under AddressSanitizer
/// (`__SANITIZE_ADDRESS__`) the sanitizer owns malloc; there only operator new is counted
/// (malloc_is_counted() reports which mode is active).
///
/// Counting is global (all threads) and always on; read differences, e.g.
///
///     usv::test::AllocationCounter counter;
///     ... code under test ...
///     EXPECT_EQ(counter.allocations(), 0);
#include <cstdint>

namespace usv::test {

/// Allocations (operator new of any kind, plus malloc-family calls when counted) since start.
std::uint64_t allocation_count();
/// Deallocations (operator delete of any kind, plus free when counted) since start.
std::uint64_t deallocation_count();
/// True when malloc/calloc/realloc/... are counted (false under AddressSanitizer).
bool malloc_is_counted();

/// Snapshot of the counters at construction; allocations() tells how many happened since.
class AllocationCounter {
 public:
  /// Starts counting from now.
  AllocationCounter() : start_(allocation_count()), start_free_(deallocation_count()) {}
  /// Allocations since construction (or the last reset()).
  std::uint64_t allocations() const { return allocation_count() - start_; }
  /// Deallocations since construction (or the last reset()).
  std::uint64_t deallocations() const { return deallocation_count() - start_free_; }
  /// Restarts counting from now.
  void reset() {
    start_ = allocation_count();
    start_free_ = deallocation_count();
  }

 private:
  std::uint64_t start_;
  std::uint64_t start_free_;
};

}  // namespace usv::test
