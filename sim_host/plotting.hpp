#pragma once
#include <filesystem>
#include <string>

namespace usv::sim {

/// Runs sim_host/plot_results.py on a `usv-sim paper` output folder with Debian's Python
/// (override with USV_PYTHON). Returns true when the figures were written; otherwise false with a
/// one-line reason in `message` (missing interpreter or matplotlib, or the script failed).
bool plot_paper_results(const std::filesystem::path& out_dir, std::string& message);

}  // namespace usv::sim
