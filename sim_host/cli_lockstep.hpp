#pragma once
namespace usv::sim {
/// usv-sim lockstep: the firmware loops against the plants over the in-memory bus.
int command_lockstep(int argc, char** argv);
/// usv-sim firmware-config: one vessel's usv-fw configuration for a case.
int command_firmware_config(int argc, char** argv);
}  // namespace usv::sim
