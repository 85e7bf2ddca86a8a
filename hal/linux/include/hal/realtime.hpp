#pragma once
// Real-time start-up on Linux: lock memory, SCHED_FIFO, CPU affinity, stack pre-fault. Each
// step is optional and its failure is recorded, not fatal: the program runs, less
// deterministically, where it lacks the privilege (containers, CI, a developer's desktop).
// Call it from the thread that will run the loop, before starting other threads (they inherit
// the scheduling policy and affinity).
#include <array>
#include <cstddef>
#include <cstdio>

namespace usv::hal {

struct RealtimeOptions {
  bool lock_memory = true;  // mlockall(MCL_CURRENT | MCL_FUTURE)
  int fifo_priority = 0;    // SCHED_FIFO priority; 0: skip
  int cpu = -1;             // pin to this CPU; -1: skip
  // Stack touched now so that it never faults later; 0: skip.
  std::size_t prefault_stack_bytes = std::size_t{256} * 1024;
};

struct RealtimeStepResult {
  const char* step = "";  // "mlockall", "sched_setscheduler", "sched_setaffinity", "stack prefault"
  bool attempted = false;  // false: skipped by the options
  bool ok = false;
  int error_number = 0;   // errno of the failure, 0 when ok or skipped
};

struct RealtimeReport {
  std::array<RealtimeStepResult, 4> steps{};
  int count = 0;  // steps filled in, in the order above
};

// Largest stack pre-fault (also capped at half the stack rlimit): keeps a typo from faulting
// the whole address space.
inline constexpr std::size_t kMaxPrefaultStackBytes = std::size_t{8} * 1024 * 1024;

RealtimeReport setup_realtime(const RealtimeOptions& options);

// One line per attempted step that failed, e.g.
//   usv-fw: mlockall not permitted (Operation not permitted); continuing without it
void print_realtime_report(const RealtimeReport& report, std::FILE* stream,
                           const char* program_name = "usv-fw");

}  // namespace usv::hal
