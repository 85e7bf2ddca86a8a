#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "pid_method.hpp"
#include "result_files.hpp"
#include "simulation.hpp"

namespace usv::sim {
namespace {

RunResult short_run() {
  Scenario s = *paper_case(3);
  s.duration_s = 5.0;
  PidMethod method;
  return run_simulation(s, method);
}

TEST(ResultFiles, MetricsJsonHasTheDocumentedKeys) {
  const std::string json = run_metrics_json(short_run());
  for (const char* key : {"\"case\": 3", "\"method\": \"pid\"", "\"period_s\": 0.1", "\"duration_s\": 5",
                          "\"vessels\": [", "\"name\": \"leader\"", "\"name\": \"follower1\"",
                          "\"name\": \"follower2\"", "\"msse_m\": ", "\"rmse_m\": ", "\"convergence_s\": ",
                          "\"converged\": ", "\"overshoot_m\": "}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << " missing in " << json;
  }
  EXPECT_EQ(json.find("nan"), std::string::npos);
  EXPECT_EQ(json.find("inf"), std::string::npos);
}

TEST(ResultFiles, CsvHasAHeaderAndOneRowPerControlInstant) {
  const RunResult run = short_run();
  std::istringstream csv(timeseries_csv(run));
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t_s,leader_x_m,", 0), 0u);
  for (const char* col : {"follower2_tau_r_nm", "leader_d_u_n", "follower1_xd_m", "follower1_error_m"}) {
    EXPECT_NE(header.find(col), std::string::npos) << col;
  }
  const auto columns = std::count(header.begin(), header.end(), ',') + 1;
  std::string line;
  std::size_t rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ',') + 1, columns);
  }
  EXPECT_EQ(rows, run.records.size());
}

TEST(ResultFiles, AtomicWriteLeavesNoPartialFile) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("usv_atomic_write_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::string error;
  ASSERT_TRUE(prepare_output_dir(dir, error)) << error;
  ASSERT_TRUE(write_file_atomically(dir / "a.txt", "hello", error)) << error;
  std::ifstream in(dir / "a.txt");
  std::string text;
  in >> text;
  EXPECT_EQ(text, "hello");
  EXPECT_FALSE(std::filesystem::exists(dir / "a.txt.partial"));
  EXPECT_FALSE(write_file_atomically(dir / "missing" / "b.txt", "x", error));
  std::filesystem::remove_all(dir);
}

TEST(ResultFiles, TablesPutTheArticleBesideOurFigures) {
  const RunResult run = short_run();
  const std::string md = paper_tables_markdown({&run});
  EXPECT_NE(md.find("## Case 3"), std::string::npos);
  EXPECT_NE(md.find("| pid | leader |"), std::string::npos);
  EXPECT_NE(md.find("0.142"), std::string::npos);  // article, case 3, Method 2, leader MSSE
}

}  // namespace
}  // namespace usv::sim
