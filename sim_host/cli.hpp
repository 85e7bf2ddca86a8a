#pragma once

namespace usv::sim {

/// The `usv-sim` command. Returns the process exit status: 0 success, 1 run-time failure
/// (e.g. a plot or a file that could not be written after the run), 2 bad usage.
int usv_sim_main(int argc, char** argv);

}  // namespace usv::sim
