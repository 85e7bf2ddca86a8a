// The network's send and receive never touch the heap, with every fault kind active.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>

#include "alloc_counter.hpp"
#include "can_test_support.hpp"
#include "hal/loop_timer.hpp"
#include "hal/memory_can_network.hpp"
#include "hal/simulated_clock.hpp"

namespace usv::hal {
namespace {

TEST(AllocCounter, SeesOperatorNew) {
  usv::test::AllocationCounter counter;
  int* volatile p = new int(3);
  delete p;
  EXPECT_GE(counter.allocations(), 1U);
}

TEST(MemoryCanNetworkAlloc, SendAndReceiveDoNotAllocate) {
  SimulatedClock clock;
  // Construction may allocate (here through make_unique); the hot path may not.
  auto network = std::make_unique<MemoryCanNetwork>(clock, 3, 7);
  FaultRule rule;
  rule.settings.drop_probability = 0.1;
  rule.settings.duplicate_probability = 0.1;
  rule.settings.corrupt_probability = 0.1;
  rule.settings.reorder_probability = 0.1;
  ASSERT_GE(network->add_fault_rule(rule), 0);
  FaultRule delay;
  delay.settings.delay_ns = 3'000'000;
  delay.filter.pgn = test::kHeadingPgn;
  ASSERT_GE(network->add_fault_rule(delay), 0);
  LoopTimer timer(clock, 1'000'000);

  usv::test::AllocationCounter counter;
  std::uint64_t received_frames = 0;
  for (std::uint32_t n = 0; n < 100'000; ++n) {
    LoopWake wake;
    timer.wait_next(wake);
    const std::uint32_t id = n % 3 == 0 ? test::kHeadingId : test::kPositionId;
    network->endpoint(n % 3).send(test::numbered_frame(id, n));
    for (std::size_t e = 0; e < 3; ++e) {
      ReceivedFrame r;
      while (network->endpoint(e).receive(r) == CanStatus::kOk) ++received_frames;
    }
  }
  EXPECT_EQ(counter.allocations(), 0U);
  EXPECT_EQ(counter.deallocations(), 0U);
  EXPECT_GT(received_frames, 100'000U);
  EXPECT_GT(network->totals().delayed, 0U);
  EXPECT_GT(network->totals().reordered, 0U);
}

}  // namespace
}  // namespace usv::hal
