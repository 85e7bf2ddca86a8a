#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "simulation.hpp"

namespace usv::sim {

/// The CSV of a run: a header row, then one row per control instant (docs/metrics.md lists the columns).
std::string timeseries_csv(const RunResult& run);

/// The metrics.json object of one run (schema in docs/metrics.md).
std::string run_metrics_json(const RunResult& run, int indent = 0);

/// A JSON list of runs.
std::string runs_metrics_json(const std::vector<const RunResult*>& runs);

/// tables.md: our figures beside the article's Tables 3-5, per case, vessel and method.
std::string paper_tables_markdown(const std::vector<const RunResult*>& runs);

/// The per-vessel table printed after a run.
std::string metrics_table_text(const RunResult& run);

/// Writes `content` to `path` through a temporary file in the same folder and a rename, so a
/// reader never sees half a file. Returns false (and sets error) on failure.
bool write_file_atomically(const std::filesystem::path& path, const std::string& content, std::string& error);

/// Creates `dir` (and parents) if needed and checks that a file can be created in it.
bool prepare_output_dir(const std::filesystem::path& dir, std::string& error);

}  // namespace usv::sim
