#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "subprocess.hpp"

namespace {

using usv::test::Outcome;

Outcome run_fw(const std::string& args) { return usv::test::run_command(std::string(USV_FW_BINARY) + " " + args); }

const std::string kConfig = std::string(USV_FIRMWARE_CONFIG_DIR) + "/case1/vessel1.conf";

TEST(UsvFwCli, HelpExitsZero) {
  const Outcome o = run_fw("--help");
  EXPECT_EQ(o.status, 0);
  EXPECT_NE(o.out.find("usage: usv-fw --can IFACE --vessel {0..8} --config FILE"), std::string::npos);
}

TEST(UsvFwCli, AMalformedCommandLineGivesOneLineUsageAndExitTwo) {
  const struct {
    const char* args;
    const char* message;
  } cases[] = {
      {"", "missing --can IFACE"},
      {"--can vcan0 --config x", "missing --vessel N"},
      {"--can vcan0 --vessel 1", "missing --config FILE"},
      {"--can vcan0 --vessel 1 --config x --speed 3", "unknown argument '--speed'"},
      {"--can", "option --can needs a value"},
  };
  for (const auto& c : cases) {
    const Outcome o = run_fw(c.args);
    EXPECT_EQ(o.status, 2) << c.args;
    EXPECT_EQ(o.err.rfind(std::string("usv-fw: ") + c.message, 0), 0u) << c.args << ": " << o.err;
    EXPECT_NE(o.err.find("usage: usv-fw"), std::string::npos) << c.args;
  }
}

TEST(UsvFwCli, ABadValueGivesOneLineAndExitTwo) {
  const struct {
    const char* args;
    const char* message;
  } cases[] = {
      {"--can vcan0 --vessel 9 --config x", "--vessel: expected 0 (the leader) to 8, got '9'"},
      {"--can vcan0 --vessel 1 --config x --cycles 0", "--cycles: expected a whole number in [1, 1000000000], got '0'"},
      {"--bench-loop --period 1e-4", "--period: expected a number in [0.01, 1], got '1e-4'"},
      {"--bench-loop --seconds 1e300", "--seconds: expected a number in (0, 86400], got '1e300'"},
      // Each cycle's timings are kept: 8.64 million cycles would be refused memory, not run.
      {"--bench-loop --period 0.01 --seconds 86400", "--seconds / --period = 86400 s / 0.01 s: expected 1 to 1000000 cycles"},
  };
  for (const auto& c : cases) {
    const Outcome o = run_fw(c.args);
    EXPECT_EQ(o.status, 2) << c.args;
    EXPECT_EQ(o.err, std::string("usv-fw: ") + c.message + "\n") << c.args;
    EXPECT_TRUE(o.out.empty()) << c.args;
  }
}

TEST(UsvFwCli, BadConfigurationNamesFileLineAndKey) {
  const auto path = std::filesystem::temp_directory_path() / ("usv_fw_bad_" + std::to_string(getpid()) + ".conf");
  std::ofstream(path) << "vessel = 1\noffset_m = 1, x\n";
  const Outcome o = run_fw("--can vcan0 --vessel 1 --config " + path.string());
  std::filesystem::remove(path);
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.err, "usv-fw: " + path.string() + ":2: key 'offset_m': expected 2 comma-separated numbers, got '1, x'\n");
}

TEST(UsvFwCli, AConfigurationForAnotherVesselIsRefused) {
  const Outcome o = run_fw("--can vcan0 --vessel 2 --config " + kConfig);
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("key 'vessel' is 1 but --vessel is 2"), std::string::npos) << o.err;
}

// This machine's kernel has no CAN (the HIL test runs the real thing in a VM): the socket or the
// interface is missing, and usv-fw says which, once, and exits 2 without running.
TEST(UsvFwCli, AMissingInterfaceIsAClearErrorAndExitTwo) {
  const Outcome o = run_fw("--can usvnosuch0 --vessel 1 --config " + kConfig);
  EXPECT_EQ(o.status, 2);
  const bool no_can = o.err.find("cannot open a CAN socket") != std::string::npos;
  const bool no_iface = o.err.find("no such CAN interface 'usvnosuch0'") != std::string::npos;
  EXPECT_TRUE(no_can || no_iface) << o.err;
  EXPECT_EQ(o.err.find('\n'), o.err.size() - 1) << "one line: " << o.err;
}

}  // namespace
