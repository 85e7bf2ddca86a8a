#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "subprocess.hpp"

namespace {

using usv::test::Outcome;
using usv::test::read_all;

Outcome run_sim(const std::string& args) { return usv::test::run_command(std::string(USV_SIM_BINARY) + " " + args); }

std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

void expect_usage_error(const std::string& args, const std::string& message_part) {
  const Outcome o = run_sim(args);
  EXPECT_EQ(o.status, 2) << args;
  EXPECT_EQ(o.err.rfind("usv-sim: ", 0), 0u) << args << ": " << o.err;
  EXPECT_NE(o.err.find(message_part), std::string::npos) << args << ": " << o.err;
  EXPECT_NE(o.err.find("usage: usv-sim"), std::string::npos) << args;
  EXPECT_TRUE(o.out.empty()) << args << ": " << o.out;
}

/// A bad value: exit 2 and the one line "usv-sim: ..." (no usage), nothing on stdout.
void expect_value_error(const std::string& args, const std::string& message_part) {
  const Outcome o = run_sim(args);
  EXPECT_EQ(o.status, 2) << args;
  EXPECT_EQ(o.err.rfind("usv-sim: ", 0), 0u) << args << ": " << o.err;
  EXPECT_NE(o.err.find(message_part), std::string::npos) << args << ": " << o.err;
  EXPECT_EQ(o.err.find('\n'), o.err.size() - 1) << args << ": one line: " << o.err;
  EXPECT_TRUE(o.out.empty()) << args << ": " << o.out;
}

TEST(UsvSimCli, RejectsAMalformedCommandLineWithOneLineAndUsage) {
  const auto dir = fresh_dir("usv_cli_usage");
  const std::string out = " --out " + dir.string();
  expect_usage_error("", "missing command");
  expect_usage_error("fly", "unknown command 'fly'");
  expect_usage_error("run --case 1" + out, "missing --method");
  expect_usage_error("run --case 1 --method pid --colour red" + out, "unknown option '--colour'");
  expect_usage_error("run --case 1 --method pid --duration" , "--duration needs a value");
  expect_usage_error("run --case 1 --scenario x.scn --method pid" + out, "give --case or --scenario, not both");
  expect_usage_error("run --case 1 --method pid --variant article" + out, "apply to --method nmpc only");
  EXPECT_FALSE(std::filesystem::exists(dir));
}

TEST(UsvSimCli, RejectsABadValueWithOneLine) {
  const auto dir = fresh_dir("usv_cli_bad");
  const std::string out = " --out " + dir.string();
  expect_value_error("run --case 4 --method pid" + out, "unknown case '4'");
  expect_value_error("run --case one --method pid" + out, "unknown case 'one'");
  expect_value_error("run --case 1 --method lqr" + out, "unknown method 'lqr'");
  expect_value_error("run --case 1 --method pid --duration -5" + out,
                     "--duration: expected a number in (0, 86400], got '-5'");
  expect_value_error("run --case 1 --method pid --duration abc" + out, "--duration: expected a number");
  expect_value_error("run --case 1 --method pid --period 0" + out, "--period: expected a number in [0.01, 1], got '0'");
  expect_value_error("run --case 1 --method pid --period 0.1x" + out, "--period: expected a number");
  expect_value_error("run --case 1 --method pid --period nan" + out, "--period: expected a number");
  expect_value_error("paper --period -1" + out, "--period: expected a number in [0.01, 1], got '-1'");
  expect_value_error("run --scenario /nonexistent.scn --method pid" + out, "cannot read scenario file /nonexistent.scn");
  expect_value_error("run --case 1 --method nmpc --variant literal" + out, "unknown variant 'literal'");
  expect_value_error("run --case 1 --method nmpc --observer-gain -2" + out,
                     "--observer-gain: expected a number in [0.001, 100], got '-2'");
  expect_value_error("run --case 1 --method nmpc --disturbance-scale x" + out, "--disturbance-scale: expected a number");
  // Nothing was written for any of them.
  EXPECT_FALSE(std::filesystem::exists(dir));
}

TEST(UsvSimCli, RejectsAnOutputFolderThatCannotBeWritten) {
  const auto blocker = fresh_dir("usv_cli_blocker");
  std::ofstream(blocker.string()) << "a file, not a folder";
  expect_value_error("run --case 1 --method pid --duration 1 --out " + blocker.string(), "not a folder");
  expect_value_error("run --case 1 --method pid --duration 1 --out " + (blocker / "sub").string(), "cannot create");
  std::filesystem::remove(blocker);
}

TEST(UsvSimCli, DumpQpWritesEveryQpOfTheRun) {
  const auto dir = fresh_dir("usv_cli_dump");
  const auto dump = dir.string() + ".qp";
  const Outcome o = run_sim("run --case 1 --method nmpc --duration 1 --quiet --out " + dir.string() + " --dump-qp " + dump);
  EXPECT_EQ(o.status, 0) << o.err;
  const std::string text = read_all(dump);
  std::size_t records = 0;
  // Our variant: Np = Nc = 20, so 60 increments and 60 cumulative rows per QP.
  for (std::size_t at = text.find("\nqp 60 60\n"); at != std::string::npos; at = text.find("\nqp 60 60\n", at + 1)) {
    ++records;
  }
  EXPECT_EQ(records, 3u * 11u);  // three vessels, control instants 0 .. 1 s
  EXPECT_FALSE(std::filesystem::exists(dump + ".partial"));
  // usv-qp reads the dump back and solves every QP to optimality.
  const std::string cmd = std::string(USV_QP_BINARY) + " solve " + dump + " --json > " + dump + ".json";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  const std::string json = read_all(dump + ".json");
  EXPECT_NE(json.find("\"solves\": 33, \"optimal\": 33"), std::string::npos) << json.substr(json.size() > 300 ? json.size() - 300 : 0);
  std::filesystem::remove(dump + ".json");
  std::filesystem::remove_all(dir);
  std::filesystem::remove(dump);
}

TEST(UsvSimCli, SweepEmitsOneReproducibleJobPerRun) {
  const Outcome jobs = run_sim("sweep --case 2 --runs 3 --seed 7 --emit-jobs --out /tmp/sw");
  EXPECT_EQ(jobs.status, 0) << jobs.err;
  EXPECT_EQ(jobs.out,
            "usv-sim run --case 2 --method nmpc --sweep-seed 7 --sweep-index 0 --quiet --out /tmp/sw/run000000\n"
            "usv-sim run --case 2 --method nmpc --sweep-seed 7 --sweep-index 1 --quiet --out /tmp/sw/run000001\n"
            "usv-sim run --case 2 --method nmpc --sweep-seed 7 --sweep-index 2 --quiet --out /tmp/sw/run000002\n");
  expect_value_error("sweep --case 2 --runs 0", "--runs: expected a whole number in [1, 1000000], got '0'");
  expect_usage_error("sweep --runs 5", "missing --case");
  expect_value_error("sweep --case 2 --method lqr", "unknown method 'lqr'");
  expect_usage_error("run --case 2 --method nmpc --sweep-seed 7", "--sweep-seed and --sweep-index go together");
}

TEST(UsvSimCli, SweepJsonHasTheDocumentedKeys) {
  const Outcome o = run_sim("sweep --case 3 --method pid --runs 2 --threads 2 --json");
  EXPECT_EQ(o.status, 0) << o.err;
  for (const char* key : {"\"runs\": 2", "\"converged_fraction\": ", "\"msse_m\": {\"leader\": {\"p50\": ",
                          "\"follower2\": {\"p50\": "}) {
    EXPECT_NE(o.out.find(key), std::string::npos) << key << " in " << o.out;
  }
}

TEST(UsvSimCli, HelpOnEveryCommand) {
  for (const std::string args : {"--help", "help", "run --help", "paper --help", "tune-pid --help", "sweep --help"}) {
    const Outcome o = run_sim(args);
    EXPECT_EQ(o.status, 0) << args;
    EXPECT_NE(o.out.find("usage: usv-sim"), std::string::npos) << args;
    EXPECT_TRUE(o.err.empty()) << args;
  }
}

TEST(UsvSimCli, RunWritesTimeseriesAndMetrics) {
  const auto dir = fresh_dir("usv_cli_run");
  const Outcome o = run_sim("run --case 3 --method pid --duration 5 --period 0.05 --out " + dir.string());
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_NE(o.out.find("follower2"), std::string::npos);
  const std::string json = read_all(dir / "metrics.json");
  EXPECT_NE(json.find("\"period_s\": 0.05"), std::string::npos) << json;
  EXPECT_NE(json.find("\"duration_s\": 5"), std::string::npos) << json;
  EXPECT_TRUE(std::filesystem::exists(dir / "timeseries.csv"));
  std::filesystem::remove_all(dir);
}

}  // namespace
