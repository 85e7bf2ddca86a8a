#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "allocation.hpp"
#include "can/codec.hpp"
#include "firmware_config.hpp"
#include "firmware_configs.hpp"
#include "scenario.hpp"

namespace usv::fw {
namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string shipped(int case_id, int vessel) {
  return std::string(USV_FIRMWARE_CONFIG_DIR) + "/case" + std::to_string(case_id) + "/vessel" +
         std::to_string(vessel) + ".conf";
}

class ShippedConfig : public ::testing::TestWithParam<int> {};

// The files a user starts from are what the lock-step harness runs (usv-sim firmware-config).
TEST_P(ShippedConfig, MatchesTheSimulatedCaseAndParses) {
  const int case_id = GetParam();
  const sim::Scenario scenario = *sim::paper_case(case_id);
  for (int vessel = 0; vessel < 3; ++vessel) {
    const std::string path = shipped(case_id, vessel);
    EXPECT_EQ(read(path), sim::firmware_config_text(scenario, vessel)) << path << ": regenerate with usv-sim firmware-config";
    std::string error;
    const std::optional<FirmwareConfig> c = load_firmware_config(path, error);
    ASSERT_TRUE(c) << error;
    EXPECT_EQ(c->vessel, vessel);
    EXPECT_EQ(c->can.controller, sim::controller_address(vessel));
    EXPECT_EQ(c->can.sensors, sim::sensor_address(vessel));
    EXPECT_DOUBLE_EQ(c->control.period_s, scenario.period_s);
    EXPECT_EQ(c->control.q_diagonal, scenario.q_diagonal);
    if (vessel > 0) {
      EXPECT_EQ(c->offset_body_m, scenario.offsets_body_m[static_cast<std::size_t>(vessel - 1)]);
      EXPECT_EQ(c->can.leader, sim::controller_address(0));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, ShippedConfig, ::testing::Values(1, 2, 3));

std::string valid_follower() { return sim::firmware_config_text(*sim::paper_case(1), 1); }

std::string with_line_replaced(const std::string& text, const std::string& key, const std::string& line) {
  std::istringstream in(text);
  std::string out, raw;
  while (std::getline(in, raw)) out += (raw.rfind(key + " =", 0) == 0 ? line : raw) + "\n";
  return out;
}

int line_of(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  std::string raw;
  for (int n = 1; std::getline(in, raw); ++n) {
    if (raw.rfind(key + " =", 0) == 0) return n;
  }
  return -1;
}

TEST(FirmwareConfig, BadValuesNameTheFileLineAndKey) {
  const std::string base = valid_follower();
  const struct {
    const char* key;
    const char* line;
    const char* expect;
  } cases[] = {
      {"vessel", "vessel = 3", "key 'vessel': expected an integer in [0, 2]"},
      {"offset_m", "offset_m = -3", "key 'offset_m': expected 2 comma-separated numbers"},
      {"period_s", "period_s = 0", "key 'period_s': expected a number in [0.01, 1]"},
      {"can.sensor_address", "can.sensor_address = 255", "key 'can.sensor_address': expected an integer in [0, 253]"},
      {"can.sensor_address", "can.sensor_address = 17", "must differ from can.controller_address"},
      {"timeout.position_s", "timeout.position_s = nan", "key 'timeout.position_s'"},
      {"variant", "variant = mine", "key 'variant': expected one of article, ours"},
      {"path", "path = spiral", "key 'path': expected line, circle or sine, got 'spiral'"},
      {"q_diagonal", "q_diagonal = 1, 2", "key 'q_diagonal': expected 8 comma-separated numbers"},
  };
  for (const auto& c : cases) {
    const std::string text = with_line_replaced(base, c.key, c.line);
    std::string error;
    EXPECT_FALSE(parse_firmware_config(text, "v1.conf", error)) << c.line;
    const std::string where = "v1.conf:" + std::to_string(line_of(text, c.key)) + ": ";
    EXPECT_NE(error.find(where), std::string::npos) << error;
    EXPECT_NE(error.find(c.expect), std::string::npos) << error;
  }
}

TEST(FirmwareConfig, UnknownRepeatedAndMissingKeysAreErrors) {
  std::string error;
  EXPECT_FALSE(parse_firmware_config(valid_follower() + "speed = 3\n", "f.conf", error));
  EXPECT_NE(error.find("unknown key 'speed'"), std::string::npos) << error;
  EXPECT_FALSE(parse_firmware_config(valid_follower() + "vessel = 1\n", "f.conf", error));
  EXPECT_NE(error.find("key 'vessel' given twice"), std::string::npos) << error;
  EXPECT_FALSE(parse_firmware_config(with_line_replaced(valid_follower(), "can.leader_address", ""), "f.conf", error));
  EXPECT_NE(error.find("f.conf: missing key 'can.leader_address'"), std::string::npos) << error;
  EXPECT_FALSE(parse_firmware_config(valid_follower() + "garbage\n", "f.conf", error));
  EXPECT_NE(error.find("expected 'key = value'"), std::string::npos) << error;
  EXPECT_FALSE(load_firmware_config("/nonexistent/v.conf", error));
  EXPECT_NE(error.find("cannot read /nonexistent/v.conf"), std::string::npos) << error;
}

TEST(FirmwareConfig, TheLeaderHasNoOffsetAndDefaultsAreSane) {
  const std::string leader = sim::firmware_config_text(*sim::paper_case(2), 0);
  std::string error;
  const std::optional<FirmwareConfig> c = parse_firmware_config(leader, "l.conf", error);
  ASSERT_TRUE(c) << error;
  EXPECT_TRUE(c->is_leader());
  EXPECT_EQ(c->allocation.kind, AllocationKind::kNone);
  EXPECT_EQ(c->control.variant, ctl::ControllerVariant::kOurs);
  EXPECT_DOUBLE_EQ(c->observer_gains.lambda1[0], 3.0);  // our gain scale
  EXPECT_FALSE(parse_firmware_config(leader + "offset_m = 1, 2\n", "l.conf", error));
  EXPECT_NE(error.find("the leader (vessel 0) has no formation offset"), std::string::npos) << error;
}

// Issue 16: the 128006 command timeout is 5 ms per bit; a configured timeout is sent exactly or
// refused at start-up, never rounded or clamped on the way to the thruster.
TEST(FirmwareConfig, ThrusterTimeoutIsSentAtFiveMillisecondsPerBit) {
  const std::string base = with_line_replaced(valid_follower(), "allocation", "allocation = rudder_thruster");
  const Input tau(10.0, 0.0, 1.0);
  hal::CanFrame f;
  std::string error;
  const std::optional<FirmwareConfig> plain = parse_firmware_config(base, "v1.conf", error);
  ASSERT_TRUE(plain) << error;
  EXPECT_FALSE(plain->allocation.thruster_timeout_s.has_value());
  ASSERT_EQ(can::encode(allocate(plain->allocation, tau).thruster, {}, f), can::CodecStatus::kOk);
  EXPECT_EQ(f.data[5], 0xFF);  // not configured: not available

  const struct {
    const char* value;
    std::uint8_t raw;
  } good[] = {{"0.5", 100}, {"0.35", 70}, {"1.26", 252}, {"0.105", 21}};
  for (const auto& g : good) {
    const std::optional<FirmwareConfig> c =
        parse_firmware_config(base + "allocation.thruster_timeout_s = " + g.value + "\n", "v1.conf", error);
    ASSERT_TRUE(c) << g.value << ": " << error;
    ASSERT_TRUE(c->allocation.thruster_timeout_s.has_value());
    EXPECT_DOUBLE_EQ(*c->allocation.thruster_timeout_s, std::stod(g.value));
    ASSERT_EQ(can::encode(allocate(c->allocation, tau).thruster, {}, f), can::CodecStatus::kOk) << g.value;
    EXPECT_EQ(f.data[5], g.raw) << g.value;
  }

  const struct {
    const char* value;
    const char* expect;
  } bad[] = {{"0.333", "must be a multiple of 0.005 s (the 128006 command timeout resolution), got '0.333'"},
             {"0.5025", "must be a multiple of 0.005 s"},
             {"1.265", "expected a number in [0.005, 1.26], got '1.265'"},
             {"2", "expected a number in [0.005, 1.26]"},
             {"0", "expected a number in [0.005, 1.26]"},
             {"-0.5", "expected a number in [0.005, 1.26]"},
             {"nan", "key 'allocation.thruster_timeout_s'"},
             {"0.1", "must be longer than period_s"},
             {"0.05", "must be longer than period_s"}};
  for (const auto& b : bad) {
    const std::string text = base + "allocation.thruster_timeout_s = " + b.value + "\n";
    EXPECT_FALSE(parse_firmware_config(text, "v1.conf", error)) << b.value;
    const std::string where = "v1.conf:" + std::to_string(line_of(text, "allocation.thruster_timeout_s")) + ": ";
    EXPECT_NE(error.find(where), std::string::npos) << error;
    EXPECT_NE(error.find(b.expect), std::string::npos) << b.value << ": " << error;
  }
}

}  // namespace
}  // namespace usv::fw
