// Issue 16, "inputs that abort instead of being refused": every way a value comes in (usv-sim's
// options, scenario files, usv-fw's options and configuration files) has the bounds of
// control/common/input_bounds.hpp (docs/scenarios.md, "Input bounds"). A value outside them, or a
// file of noise, is refused: exit 2, exactly one line on stderr that names the value (and the
// file, line and key for files), only printable bytes in it, and no output folder created.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "subprocess.hpp"

namespace {

using usv::test::Outcome;
using usv::test::read_all;

const std::filesystem::path kWork =
    std::filesystem::temp_directory_path() / ("usv_refusals_" + std::to_string(getpid()));

/// The output folder each command is given; it must never appear.
std::filesystem::path out_dir() { return kWork / "out"; }

class InputRefusals : public ::testing::Test {
 protected:
  void SetUp() override {
    std::filesystem::remove_all(kWork);
    std::filesystem::create_directories(kWork);
  }
  void TearDown() override { std::filesystem::remove_all(kWork); }
};

Outcome run_sim(const std::string& args) {
  return usv::test::run_command(std::string(USV_SIM_BINARY) + " " + args + " --out " + out_dir().string());
}
Outcome run_sim_without_out(const std::string& args) {
  return usv::test::run_command(std::string(USV_SIM_BINARY) + " " + args);
}
Outcome run_fw(const std::string& args) { return usv::test::run_command(std::string(USV_FW_BINARY) + " " + args); }

/// Exit 2; stderr is the one line "<program>: ..." holding every part; only printable ASCII in it;
/// nothing on stdout; no output folder.
void expect_refused(const Outcome& o, const std::string& program, const std::vector<std::string>& parts,
                    const std::string& what) {
  EXPECT_EQ(o.status, 2) << what << ": " << o.err;
  EXPECT_EQ(o.err.rfind(program + ": ", 0), 0u) << what << ": " << o.err;
  ASSERT_FALSE(o.err.empty()) << what;
  EXPECT_EQ(o.err.find('\n'), o.err.size() - 1) << what << ": exactly one line: " << o.err;
  EXPECT_TRUE(std::all_of(o.err.begin(), o.err.end() - 1, [](char ch) { return ch >= 0x20 && ch < 0x7F; }))
      << what << ": raw bytes on stderr: " << o.err;
  for (const std::string& part : parts) EXPECT_NE(o.err.find(part), std::string::npos) << what << ": " << o.err;
  EXPECT_TRUE(o.out.empty()) << what << ": " << o.out;
  EXPECT_FALSE(std::filesystem::exists(out_dir())) << what << ": the output folder was created";
}

int line_of(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  std::string raw;
  for (int n = 1; std::getline(in, raw); ++n) {
    if (raw.rfind(key + " =", 0) == 0) return n;
  }
  return -1;
}

/// `base` with the line of `key` replaced by "key = value"; written to kWork/name.
std::filesystem::path with_value(const std::string& base, const std::string& key, const std::string& value,
                                 const std::string& name) {
  std::istringstream in(base);
  std::string text, raw;
  while (std::getline(in, raw)) text += (raw.rfind(key + " =", 0) == 0 ? key + " = " + value : raw) + "\n";
  const std::filesystem::path path = kWork / name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

/// "<path>:<line>: key '<key>'" of the key's line in the file at path.
std::string where(const std::filesystem::path& path, const std::string& key) {
  return path.string() + ":" + std::to_string(line_of(read_all(path), key)) + ": key '" + key + "'";
}

/// Fixed-seed noise (seed 16, the issue): the same bytes on every run.
std::string noise(std::size_t n) {
  std::mt19937 rng(16);
  std::string bytes(n, '\0');
  for (char& ch : bytes) ch = static_cast<char>(rng() & 0xFF);
  return bytes;
}

/// A file whose only line has a key of noise (no '=', '#' or newline in it): "unknown key".
std::string noise_key_line() {
  std::string key = noise(40);
  key.erase(std::remove_if(key.begin(), key.end(), [](char ch) { return ch == '=' || ch == '#' || ch == '\n'; }),
            key.end());
  return "\x01" + key + "\x7f = 1\n";
}

std::filesystem::path write(const std::string& name, const std::string& content) {
  const std::filesystem::path path = kWork / name;
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

const std::string kScenario = read_all(std::string(USV_SCENARIO_DIR) + "/case2.scn");
const std::string kConfig = read_all(std::string(USV_FIRMWARE_CONFIG_DIR) + "/case1/vessel1.conf");

// ---- the rows of the issue ----

TEST_F(InputRefusals, RunPeriodBelowTheBound) {
  expect_refused(run_sim("run --case 1 --method nmpc --period 1e-7"), "usv-sim",
                 {"--period: expected a number in [0.01, 1], got '1e-7'"}, "--period 1e-7");
}

TEST_F(InputRefusals, ScenarioPeriodBelowTheBound) {
  const auto file = with_value(kScenario, "period_s", "1e-9", "period.scn");
  expect_refused(run_sim("run --scenario " + file.string() + " --method nmpc"), "usv-sim",
                 {where(file, "period_s") + ": expected a number in [0.01, 1], got '1e-9'"}, "period_s = 1e-9");
}

TEST_F(InputRefusals, ScenarioDurationAboveTheBound) {
  const auto file = with_value(kScenario, "duration_s", "1e300", "duration.scn");
  expect_refused(run_sim("run --scenario " + file.string() + " --method nmpc"), "usv-sim",
                 {where(file, "duration_s") + ": expected a number in (0, 86400], got '1e300'"}, "duration_s = 1e300");
}

TEST_F(InputRefusals, SweepRunsOutsideOneToAMillion) {
  for (const char* runs : {"0", "1000000000", "-3", "2.5"}) {
    expect_refused(run_sim_without_out(std::string("sweep --case 1 --runs ") + runs), "usv-sim",
                   {std::string("--runs: expected a whole number in [1, 1000000], got '") + runs + "'"}, runs);
  }
}

TEST_F(InputRefusals, ScenarioOfRandomBytes) {
  const auto file = write("noise.scn", noise(4096));
  // Its first line is a key of 64+ bytes of noise: shown escaped and cut.
  expect_refused(run_sim("run --scenario " + file.string() + " --method nmpc"), "usv-sim",
                 {file.string() + ":1: unknown key '\\xA9\\xEEyEA{", "...'"}, "noise");
  const auto key = write("noise_key.scn", noise_key_line());
  const Outcome o = run_sim("run --scenario " + key.string() + " --method nmpc");
  expect_refused(o, "usv-sim", {key.string() + ":1: unknown key '\\x01"}, "noise key");
  EXPECT_NE(o.err.find("\\x7F'"), std::string::npos) << o.err;
}

// ---- the same bounds where else values come in ----

TEST_F(InputRefusals, RunLengthOfTooManyPeriods) {
  expect_refused(run_sim("run --case 1 --method pid --duration 86400 --period 0.01"), "usv-sim",
                 {"--duration, --period: duration / period = 86400 s / 0.01 s = 8640000 control periods, at most 1000000"},
                 "8.64 million periods");
  expect_refused(run_sim("run --case 1 --method pid --duration 1e300"), "usv-sim",
                 {"--duration: expected a number in (0, 86400], got '1e300'"}, "--duration 1e300");
}

TEST_F(InputRefusals, EveryCommandThatWritesAFolderChecksFirst) {
  expect_refused(run_sim("paper --period 1e-7 --no-plots"), "usv-sim", {"--period: expected a number in [0.01, 1]"},
                 "paper");
  expect_refused(run_sim("lockstep --case 1 --duration 1e300"), "usv-sim", {"--duration: expected a number"},
                 "lockstep --duration");
  expect_refused(run_sim("lockstep --case 1 --fault drop:5:1e300:1"), "usv-sim", {"--fault 'drop:5:1e300:1': START"},
                 "lockstep --fault");
  expect_refused(run_sim("lockstep --case 1 --random-faults 1 --fault-every 1e300"), "usv-sim",
                 {"--fault-every: expected a number in [50, 86400], got '1e300'"}, "lockstep --fault-every");
  expect_refused(run_sim("hil --can vcan0 --case 1 --duration 1e300"), "usv-sim", {"--duration: expected a number"},
                 "hil --duration");
  expect_refused(run_sim("hil --can vcan0 --case 1 --wait-leader 1e300"), "usv-sim",
                 {"--wait-leader: expected a number in (0, 3600], got '1e300'"}, "hil --wait-leader");
  // The interface is an input too: this machine has no CAN, and no folder is left behind.
  expect_refused(run_sim("hil --can usvnosuch0 --case 1"), "usv-sim", {}, "hil without the interface");
  expect_refused(run_sim("run --case 1 --method nmpc --dump-qp " + (kWork / "no" / "such.qp").string()), "usv-sim",
                 {"--dump-qp: '" + (kWork / "no").string() + "' is not a folder"}, "--dump-qp");
  expect_refused(run_sim_without_out("tune-pid --period 1e-9"), "usv-sim", {"--period: expected a number in [0.01, 1]"},
                 "tune-pid");
  expect_refused(run_sim_without_out("tune-pid --search everything"), "usv-sim",
                 {"--search: expected all, leader or followers, got 'everything'"}, "tune-pid --search");
  expect_refused(run_sim_without_out("tune-pid --threads 3"), "usv-sim", {"--threads: expected a whole number in [1, 2]"},
                 "tune-pid --threads");
  expect_refused(run_sim_without_out("tune-pid --set follower.nosuch_gain=1"), "usv-sim",
                 {"--set: unknown gain 'follower.nosuch_gain'"}, "tune-pid --set name");
  expect_refused(run_sim_without_out("tune-pid --set heading_switch_blend_m=-1"), "usv-sim",
                 {"--set heading_switch_blend_m: expected a number in [0, 1000000]"}, "tune-pid --set value");
  expect_refused(run_sim_without_out("tune-pid --set leader.surge_kp_ps"), "usv-sim", {"--set: expected NAME=VALUE"},
                 "tune-pid --set form");
  expect_refused(run_sim("run --case 1 --method nmpc --sweep-seed 1 --sweep-index 1e3"), "usv-sim",
                 {"--sweep-index: expected a whole number in [0, 100000000], got '1e3'"}, "--sweep-index");
}

// lockstep builds each vessel's configuration from the scenario: a scenario period the firmware
// refuses used to reach that parse and abort ("internal error"); the scenario refuses it now.
TEST_F(InputRefusals, LockstepScenarioOutsideTheFirmwareBounds) {
  const auto file = with_value(kScenario, "period_s", "0.005", "fine.scn");
  expect_refused(run_sim("lockstep --scenario " + file.string()), "usv-sim",
                 {where(file, "period_s") + ": expected a number in [0.01, 1], got '0.005'"}, "lockstep period 0.005");
}

// Issue 20: a bad sensor profile is refused with its file, line and key; an unknown name too.
TEST_F(InputRefusals, SensorProfilesUnknownOrOutOfBounds) {
  expect_refused(run_sim("run --case 1 --method nmpc --sensors rtx"), "usv-sim",
                 {"--sensors: unknown profile 'rtx'", "ideal, rtk, sbas"}, "unknown profile");
  const std::string profile = read_all(std::string(USV_SENSORS_DIR) + "/rtk-float-paddle.sensors");
  const std::filesystem::path bad_rate = with_value(profile, "gnss_position.rate_hz", "0", "rate.sensors");
  expect_refused(run_sim("run --case 1 --method nmpc --sensors " + bad_rate.string()), "usv-sim",
                 {where(bad_rate, "gnss_position.rate_hz")}, "rate 0");
  const std::filesystem::path bad_dropout = with_value(profile, "gnss_position.dropout", "1", "dropout.sensors");
  expect_refused(run_sim_without_out("sweep --case 1 --runs 2 --sensors " + bad_dropout.string()), "usv-sim",
                 {where(bad_dropout, "gnss_position.dropout")}, "dropout 1");
  const std::filesystem::path bad_method = with_value(profile, "gnss_position.method", "rtk", "method.sensors");
  expect_refused(run_sim("run --case 1 --method nmpc --sensors " + bad_method.string()), "usv-sim",
                 {where(bad_method, "gnss_position.method")}, "method");
  const std::filesystem::path no_gnss = write("nognss.sensors", "gnss_position.enabled = false\n");
  expect_refused(run_sim("run --case 1 --method nmpc --sensors " + no_gnss.string()), "usv-sim",
                 {where(no_gnss, "gnss_position.enabled")}, "no GNSS");
  const std::filesystem::path unknown = write("unknown.sensors", "gnss.rate_hz = 10\n");
  expect_refused(run_sim("run --case 1 --method nmpc --sensors " + unknown.string()), "usv-sim",
                 {unknown.string() + ":1", "gnss.rate_hz"}, "unknown key");
  expect_refused(run_sim("run --case 1 --method nmpc --sensors " + (kWork / "absent.sensors").string()), "usv-sim",
                 {"absent.sensors"}, "missing file");
  expect_refused(run_sim("run --case 1 --method nmpc --sensors rtk --gnss-outage 10"), "usv-sim",
                 {"--gnss-outage", "'10'"}, "outage without duration");
  expect_refused(run_sim("run --case 1 --method nmpc --gnss-outage 10,5"), "usv-sim", {"--gnss-outage", "ideal"},
                 "outage without sensors");
}

TEST_F(InputRefusals, UnprintableAndLongValuesAreEscapedAndCut) {
  const Outcome o = run_sim("run --case 1 --method pid --period \"$(printf '\\033[31m\\001')\"");
  expect_refused(o, "usv-sim", {"--period: expected a number in [0.01, 1], got '\\x1B[31m\\x01'"}, "escape bytes");
  const std::string long_value(300, '7');
  const Outcome cut = run_sim("run --case 1 --method pid --band " + long_value);
  expect_refused(cut, "usv-sim", {"--band: expected a number in (0, 1000), got '" + std::string(64, '7') + "...'"},
                 "long value");
  const auto file = with_value(kScenario, "band_m", "\x1b]0;owned\x07" + std::string(100, 'x'), "title.scn");
  expect_refused(run_sim("run --scenario " + file.string() + " --method pid"), "usv-sim",
                 {where(file, "band_m") + ": expected 1 number, got '\\x1B]0;owned\\x07xxx", "x...'"}, "scenario bytes");
}

TEST_F(InputRefusals, AFileTooLargeToBeAScenarioIsNotRead) {
  expect_refused(run_sim("run --scenario /dev/zero --method pid"), "usv-sim",
                 {"scenario file /dev/zero is larger than 1048576 bytes"}, "/dev/zero");
}

// ---- the firmware configuration ----

TEST_F(InputRefusals, FirmwarePeriodBelowTheBound) {
  const auto file = with_value(kConfig, "period_s", "1e-9", "period.conf");
  expect_refused(run_fw("--can vcan0 --vessel 1 --config " + file.string()), "usv-fw",
                 {where(file, "period_s") + ": expected a number in [0.01, 1], got '1e-9'"}, "period_s = 1e-9");
}

TEST_F(InputRefusals, FirmwareTimeoutsOutsideTheirBounds) {
  const struct {
    const char* key;
    const char* value;
    const char* range;
  } cases[] = {{"timeout.position_s", "1e300", "(0, 60]"},
               {"timeout.attitude_s", "0", "(0, 60]"},
               {"link.degraded_after_s", "-1", "(0, 60]"},
               {"timeout.speed_s", "nan", "(0, 60]"},
               {"failsafe.hold_s", "1e9", "[0, 60]"}};
  for (const auto& c : cases) {
    const auto file = with_value(kConfig, c.key, c.value, "timeout.conf");
    const std::string expect = c.value == std::string("nan") ? ": expected 1 number, got 'nan'"
                                                              : std::string(": expected a number in ") + c.range +
                                                                    ", got '" + c.value + "'";
    expect_refused(run_fw("--can vcan0 --vessel 1 --config " + file.string()), "usv-fw", {where(file, c.key) + expect},
                   c.key);
  }
}

TEST_F(InputRefusals, FirmwareConfigurationOfRandomBytes) {
  const auto file = write("noise.conf", noise(4096));
  expect_refused(run_fw("--can vcan0 --vessel 1 --config " + file.string()), "usv-fw",
                 {file.string() + ":1: unknown key '\\xA9\\xEEyEA{", "...'"}, "noise");
  const auto key = write("noise_key.conf", noise_key_line());
  expect_refused(run_fw("--can vcan0 --vessel 1 --config " + key.string()), "usv-fw",
                 {key.string() + ":1: unknown key '\\x01"}, "noise key");
  expect_refused(run_fw("--can vcan0 --vessel 1 --config /dev/zero"), "usv-fw",
                 {"/dev/zero is larger than 1048576 bytes"}, "/dev/zero");
}

}  // namespace
