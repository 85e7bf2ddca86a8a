#pragma once
// Locating the shared reference QP sequences (shared/data/qp beside the repository).
#include <filesystem>
#include <string>

namespace usv::qp::test {

/// Folder of qpseq_*.bin, set by CMake as ${CMAKE_SOURCE_DIR}/../shared/data/qp.
inline std::string reference_dir() { return USV_QP_DATA_DIR; }

/// Path of one sequence, or "" when the data folder or file is absent.
inline std::string reference_file(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(reference_dir()) / name;
  return std::filesystem::exists(p) ? p.string() : std::string();
}

}  // namespace usv::qp::test
