#include "hal/realtime.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstring>

namespace usv::hal {
namespace {

constexpr std::size_t kPrefaultChunkBytes = std::size_t{16} * 1024;

RealtimeStepResult skipped(const char* step) {
  RealtimeStepResult result;
  result.step = step;
  return result;
}

RealtimeStepResult outcome(const char* step, bool ok, int error_number) {
  RealtimeStepResult result;
  result.step = step;
  result.attempted = true;
  result.ok = ok;
  result.error_number = ok ? 0 : error_number;
  return result;
}

RealtimeStepResult lock_memory() {
  const bool ok = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  return outcome("mlockall", ok, errno);
}

RealtimeStepResult set_fifo(int priority) {
  const char* step = "sched_setscheduler";
  const int lowest = sched_get_priority_min(SCHED_FIFO);
  const int highest = sched_get_priority_max(SCHED_FIFO);
  if (priority < lowest || priority > highest) return outcome(step, false, EINVAL);
  sched_param param{};
  param.sched_priority = priority;
  const bool ok = sched_setscheduler(0, SCHED_FIFO, &param) == 0;
  return outcome(step, ok, errno);
}

RealtimeStepResult pin_to_cpu(int cpu) {
  const char* step = "sched_setaffinity";
  if (cpu < 0 || cpu >= CPU_SETSIZE) return outcome(step, false, EINVAL);
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<std::size_t>(cpu), &set);
  const bool ok = sched_setaffinity(0, sizeof(set), &set) == 0;
  return outcome(step, ok, errno);
}

// One chunk per frame, recursing for the rest: the depth is bounded by the capped size, and
// the volatile writes make the pages resident (and locked, after mlockall MCL_FUTURE).
[[gnu::noinline]] void touch_stack(std::size_t remaining_bytes, std::size_t page_bytes) {  // NOLINT(misc-no-recursion): depth <= kMaxPrefaultStackBytes / kPrefaultChunkBytes = 512 frames, by design
  std::array<volatile std::uint8_t, kPrefaultChunkBytes> chunk{};  // the volatile page writes below are the touch
  for (std::size_t i = 0; i < kPrefaultChunkBytes; i += page_bytes) chunk[i] = 0;
  if (remaining_bytes > kPrefaultChunkBytes) {
    touch_stack(remaining_bytes - kPrefaultChunkBytes, page_bytes);
  }
  // A write after the call keeps the frame alive across it, so it is not a tail call.
  // cppcheck-suppress unreadVariable ; the element is volatile: the write itself is the point
  chunk[0] = 0;
}

RealtimeStepResult prefault_stack(std::size_t bytes) {
  std::size_t limit_bytes = kMaxPrefaultStackBytes;
  rlimit stack_limit{};
  if (getrlimit(RLIMIT_STACK, &stack_limit) == 0 && stack_limit.rlim_cur != RLIM_INFINITY &&
      stack_limit.rlim_cur / 2 < limit_bytes) {
    limit_bytes = static_cast<std::size_t>(stack_limit.rlim_cur / 2);
  }
  const long page = sysconf(_SC_PAGESIZE);
  const bool page_usable = page > 0 && static_cast<std::size_t>(page) <= kPrefaultChunkBytes;
  const std::size_t page_bytes = page_usable ? static_cast<std::size_t>(page) : 4096;
  touch_stack(bytes < limit_bytes ? bytes : limit_bytes, page_bytes);
  return outcome("stack prefault", true, 0);
}

}  // namespace

RealtimeReport setup_realtime(const RealtimeOptions& options) {
  RealtimeReport report;
  report.steps[0] = options.lock_memory ? lock_memory() : skipped("mlockall");
  report.steps[1] = options.fifo_priority != 0 ? set_fifo(options.fifo_priority)
                                               : skipped("sched_setscheduler");
  report.steps[2] = options.cpu != -1 ? pin_to_cpu(options.cpu) : skipped("sched_setaffinity");
  // Last, so that with MCL_FUTURE the touched pages stay locked.
  report.steps[3] = options.prefault_stack_bytes > 0 ? prefault_stack(options.prefault_stack_bytes)
                                                     : skipped("stack prefault");
  report.count = static_cast<int>(report.steps.size());
  return report;
}

void print_realtime_report(const RealtimeReport& report, std::FILE* stream,
                           const char* program_name) {
  if (stream == nullptr) return;
  const int count = report.count < 0 ? 0
                    : report.count > static_cast<int>(report.steps.size())
                        ? static_cast<int>(report.steps.size())
                        : report.count;
  for (int i = 0; i < count; ++i) {
    const RealtimeStepResult& step = report.steps[static_cast<std::size_t>(i)];
    if (!step.attempted || step.ok) continue;
    const bool denied = step.error_number == EPERM || step.error_number == EACCES;
    // Start-up only, single thread: strerror's static buffer is fine here.
    std::fprintf(stream, "%s: %s %s (%s); continuing without it\n", program_name, step.step,
                 denied ? "not permitted" : "failed", std::strerror(step.error_number));
  }
}

}  // namespace usv::hal
