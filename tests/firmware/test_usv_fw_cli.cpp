#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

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

/// A folder with a copy of the shipped configuration kConfig and a fleet key of the given mode
/// beside it (none for mode 0), removed at the end.
class ConfigWithKey {
 public:
  explicit ConfigWithKey(std::filesystem::perms mode) {
    dir_ = std::filesystem::temp_directory_path() / ("usv_fw_key_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir_);
    std::filesystem::copy_file(kConfig, config(), std::filesystem::copy_options::overwrite_existing);
    if (mode != std::filesystem::perms::none) {
      std::ofstream(key(), std::ios::binary) << std::string(64, 'a') << "\n";
      std::filesystem::permissions(key(), mode);
    }
  }
  ~ConfigWithKey() { std::filesystem::remove_all(dir_); }
  ConfigWithKey(const ConfigWithKey&) = delete;
  ConfigWithKey& operator=(const ConfigWithKey&) = delete;
  std::string config() const { return (dir_ / "vessel1.conf").string(); }
  std::string key() const { return (dir_ / "fleet.key").string(); }

 private:
  std::filesystem::path dir_;
};

// The key is checked before any interface is opened: a key file others may read is refused at
// start-up, in one line naming the file, and the key never appears in any output.
TEST(UsvFwCli, AKeyFileReadableByGroupOrOthersIsRefusedInOneLineNamingIt) {
  using std::filesystem::perms;
  for (const perms mode : {perms::owner_read | perms::owner_write | perms::group_read,
                           perms::owner_read | perms::owner_write | perms::others_read}) {
    const ConfigWithKey files(mode);
    const Outcome o = run_fw("--can usvnosuch0 --vessel 1 --config " + files.config());
    EXPECT_EQ(o.status, 2) << o.err;
    EXPECT_EQ(o.err.rfind("usv-fw: " + files.key() + ": ", 0), 0u) << o.err;
    EXPECT_NE(o.err.find("group or others"), std::string::npos) << o.err;
    EXPECT_EQ(o.err.find('\n'), o.err.size() - 1) << "one line: " << o.err;
    EXPECT_EQ((o.out + o.err).find("aaaaaaaa"), std::string::npos) << "the key is never printed";
  }
  const ConfigWithKey missing(perms::none);
  const Outcome o = run_fw("--can usvnosuch0 --vessel 1 --config " + missing.config());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find(missing.key()), std::string::npos) << o.err;
  EXPECT_EQ(o.err.find('\n'), o.err.size() - 1) << "one line: " << o.err;
}

// This machine's kernel has no CAN (the HIL test runs the real thing in a VM): the socket or the
// interface is missing, and usv-fw says which, once, and exits 2 without running.
TEST(UsvFwCli, AMissingInterfaceIsAClearErrorAndExitTwo) {
  const ConfigWithKey files(std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  const Outcome o = run_fw("--can usvnosuch0 --vessel 1 --config " + files.config());
  EXPECT_EQ(o.status, 2);
  const bool no_can = o.err.find("cannot open a CAN socket") != std::string::npos;
  const bool no_iface = o.err.find("no such CAN interface 'usvnosuch0'") != std::string::npos;
  EXPECT_TRUE(no_can || no_iface) << o.err;
  EXPECT_EQ(o.err.find('\n'), o.err.size() - 1) << "one line: " << o.err;
}

}  // namespace
