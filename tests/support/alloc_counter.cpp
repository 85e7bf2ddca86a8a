#include "alloc_counter.hpp"

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

// GCC defines __SANITIZE_ADDRESS__ under ASan; Clang 14 only answers __has_feature.
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define USV_SANITIZER_OWNS_MALLOC 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(USV_SANITIZER_OWNS_MALLOC)
#define USV_COUNT_MALLOC 0
#else
#define USV_COUNT_MALLOC 1
#endif

namespace {

std::atomic<std::uint64_t> g_allocations{0};
std::atomic<std::uint64_t> g_deallocations{0};

void note_alloc() { g_allocations.fetch_add(1, std::memory_order_relaxed); }
void note_free() { g_deallocations.fetch_add(1, std::memory_order_relaxed); }

}  // namespace

#if USV_COUNT_MALLOC
// glibc exports its allocator under __libc_* names; the definitions below interpose the public
// names for the whole process (the executable's symbols win over libc's).
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* ptr);

void* malloc(std::size_t size) {
  note_alloc();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  note_alloc();
  return __libc_calloc(count, size);
}
void* realloc(void* ptr, std::size_t size) {
  note_alloc();
  return __libc_realloc(ptr, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  note_alloc();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  note_alloc();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  note_alloc();
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return 22;  // EINVAL
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
void free(void* ptr) {
  if (ptr != nullptr) note_free();
  __libc_free(ptr);
}
}
#endif

namespace {

// Raw allocation behind operator new: bypass the counting malloc so one `new` counts once.
void* raw_alloc(std::size_t size) {
#if USV_COUNT_MALLOC
  return __libc_malloc(size == 0 ? 1 : size);
#else
  return std::malloc(size == 0 ? 1 : size);
#endif
}
void* raw_aligned(std::size_t size, std::size_t alignment) {
  if (alignment < sizeof(void*)) alignment = sizeof(void*);
#if USV_COUNT_MALLOC
  return __libc_memalign(alignment, size == 0 ? 1 : size);
#else
  void* p = nullptr;
  return posix_memalign(&p, alignment, size == 0 ? 1 : size) == 0 ? p : nullptr;
#endif
}
void raw_free(void* ptr) {
#if USV_COUNT_MALLOC
  __libc_free(ptr);
#else
  std::free(ptr);
#endif
}

void* counted_new(std::size_t size) {
  note_alloc();
  void* p = raw_alloc(size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* counted_new_aligned(std::size_t size, std::align_val_t alignment) {
  note_alloc();
  void* p = raw_aligned(size, static_cast<std::size_t>(alignment));
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* counted_new_nothrow(std::size_t size) noexcept {
  note_alloc();
  return raw_alloc(size);
}
void* counted_new_aligned_nothrow(std::size_t size, std::align_val_t alignment) noexcept {
  note_alloc();
  return raw_aligned(size, static_cast<std::size_t>(alignment));
}
void counted_delete(void* ptr) noexcept {
  if (ptr == nullptr) return;
  note_free();
  raw_free(ptr);
}

}  // namespace

void* operator new(std::size_t size) { return counted_new(size); }
void* operator new[](std::size_t size) { return counted_new(size); }
void* operator new(std::size_t size, std::align_val_t al) { return counted_new_aligned(size, al); }
void* operator new[](std::size_t size, std::align_val_t al) { return counted_new_aligned(size, al); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return counted_new_nothrow(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return counted_new_nothrow(size); }
void* operator new(std::size_t size, std::align_val_t al, const std::nothrow_t&) noexcept {
  return counted_new_aligned_nothrow(size, al);
}
void* operator new[](std::size_t size, std::align_val_t al, const std::nothrow_t&) noexcept {
  return counted_new_aligned_nothrow(size, al);
}

void operator delete(void* ptr) noexcept { counted_delete(ptr); }
void operator delete[](void* ptr) noexcept { counted_delete(ptr); }
void operator delete(void* ptr, std::size_t) noexcept { counted_delete(ptr); }
void operator delete[](void* ptr, std::size_t) noexcept { counted_delete(ptr); }
void operator delete(void* ptr, std::align_val_t) noexcept { counted_delete(ptr); }
void operator delete[](void* ptr, std::align_val_t) noexcept { counted_delete(ptr); }
void operator delete(void* ptr, std::size_t, std::align_val_t) noexcept { counted_delete(ptr); }
void operator delete[](void* ptr, std::size_t, std::align_val_t) noexcept { counted_delete(ptr); }
void operator delete(void* ptr, const std::nothrow_t&) noexcept { counted_delete(ptr); }
void operator delete[](void* ptr, const std::nothrow_t&) noexcept { counted_delete(ptr); }
void operator delete(void* ptr, std::align_val_t, const std::nothrow_t&) noexcept { counted_delete(ptr); }
void operator delete[](void* ptr, std::align_val_t, const std::nothrow_t&) noexcept { counted_delete(ptr); }

namespace usv::test {

std::uint64_t allocation_count() { return g_allocations.load(std::memory_order_relaxed); }
std::uint64_t deallocation_count() { return g_deallocations.load(std::memory_order_relaxed); }
bool malloc_is_counted() { return USV_COUNT_MALLOC != 0; }

}  // namespace usv::test
