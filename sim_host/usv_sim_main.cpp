#include "cli.hpp"
#include "cli_lockstep.hpp"

#ifdef USV_COUNT_ALLOCATIONS
// The counting allocator of tests/support: `usv-sim lockstep` then reports whether the firmware's
// loops allocate after start-up (the soak, docs/firmware.md). One atomic add per allocation.
#include "alloc_counter.hpp"
#endif

int main(int argc, char** argv) {
#ifdef USV_COUNT_ALLOCATIONS
  usv::sim::set_allocation_counter(&usv::test::allocation_count);
#endif
  return usv::sim::usv_sim_main(argc, argv);
}
