// The in-memory fleet link's send and receive never touch the heap, with every impairment on.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>

#include "alloc_counter.hpp"
#include "hal/loop_timer.hpp"
#include "hal/memory_fleet_link.hpp"
#include "hal/simulated_clock.hpp"
#include "link_test_support.hpp"

namespace usv::hal::memory_fleet_link_alloc_test {
namespace {

TEST(MemoryLinkNetworkAlloc, SendAndReceiveDoNotAllocate) {
  SimulatedClock clock;
  // Construction may allocate (here through make_unique); the hot path may not.
  auto network = std::make_unique<MemoryLinkNetwork>(clock, 4, 11);
  LinkImpairment s;
  s.delay_s = 0.03;
  s.jitter_s = 0.01;
  s.loss_probability = 0.05;
  s.burst = *gilbert_elliott_from(0.1, 5.0);
  s.duplicate_probability = 0.05;
  s.reorder_probability = 0.05;
  s.corrupt_probability = 0.05;
  s.blackouts[0] = {20.0, 21.0};
  s.blackout_count = 1;
  ASSERT_TRUE(network->set_impairment_all(s));
  LoopTimer timer(clock, 1'000'000);
  const test::NumberedDatagram payload = test::numbered_datagram(1, 211);

  usv::test::AllocationCounter counter;
  std::uint64_t received = 0;
  ReceivedDatagram d;
  for (std::uint32_t n = 0; n < 100'000; ++n) {
    LoopWake wake;
    timer.wait_next(wake);
    network->endpoint(n % 4).send(payload.data.data(), payload.length);
    for (std::size_t e = 0; e < 4; ++e) {
      while (network->endpoint(e).receive(d) == LinkStatus::kOk) ++received;
    }
  }
  EXPECT_EQ(counter.allocations(), 0U);
  EXPECT_EQ(counter.deallocations(), 0U);
  const LinkNetworkCounters t = network->totals();
  EXPECT_GT(received, 200'000U);
  EXPECT_GT(t.lost_burst, 0U);
  EXPECT_GT(t.lost_blackout, 0U);
  EXPECT_GT(t.reordered, 0U);
  EXPECT_GT(t.duplicated, 0U);
  EXPECT_EQ(t.overflowed, 0U);
}

}  // namespace
}  // namespace usv::hal::memory_fleet_link_alloc_test
