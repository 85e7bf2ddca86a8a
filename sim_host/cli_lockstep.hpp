#pragma once
#include <cstdint>

namespace usv::sim {
/// usv-sim lockstep: the firmware loops against the plants over the in-memory bus.
int command_lockstep(int argc, char** argv);
/// usv-sim firmware-config: one vessel's usv-fw configuration for a case.
int command_firmware_config(int argc, char** argv);
/// The process's heap allocation count, for `lockstep` to report the loops' allocations after
/// start-up (set by usv-sim's main when it is linked with the counting allocator).
void set_allocation_counter(std::uint64_t (*count)());
}  // namespace usv::sim
