#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <random>
#include <sstream>

#include "allocation.hpp"
#include "can/codec.hpp"
#include "firmware_config.hpp"
#include "firmware_configs.hpp"
#include "key_value_file.hpp"
#include "scenario.hpp"
#include "scenario_file.hpp"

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

/// `line` in place of the key's line, or appended when the text has none.
std::string with_key(const std::string& text, const std::string& key, const std::string& line) {
  return line_of(text, key) > 0 ? with_line_replaced(text, key, line) : text + line + "\n";
}

TEST(FirmwareConfig, BadValuesNameTheFileLineAndKey) {
  const std::string base = valid_follower();
  const struct {
    const char* key;
    const char* line;
    const char* expect;
  } cases[] = {
      {"vessel", "vessel = 9", "key 'vessel': expected an integer in [0, 8]"},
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

// docs/firmware.md: every number has its bound; outside it the file is refused, never clamped.
TEST(FirmwareConfig, EveryNumberOutsideItsBoundsIsRefused) {
  const std::string base = valid_follower();
  const struct {
    const char* key;
    const char* line;
    const char* expect;
  } cases[] = {
      {"period_s", "period_s = 1e-9", "key 'period_s': expected a number in [0.01, 1], got '1e-9'"},
      {"timeout.position_s", "timeout.position_s = 1e300", "key 'timeout.position_s': expected a number in (0, 60]"},
      {"timeout.position_s", "timeout.position_s = 0", "key 'timeout.position_s': expected a number in (0, 60]"},
      {"link.degraded_after_s", "link.degraded_after_s = -1", "key 'link.degraded_after_s': expected a number in (0, 60]"},
      {"failsafe.hold_s", "failsafe.hold_s = 61", "key 'failsafe.hold_s': expected a number in [0, 60]"},
      {"offset_m", "offset_m = 1e300, 0", "key 'offset_m': expected 2 comma-separated numbers each in [-1000, 1000]"},
      {"path.origin_m", "path.origin_m = 0, 25000", "key 'path.origin_m': expected 2 comma-separated numbers each in"},
      {"path.velocity_mps", "path.velocity_mps = 0, 1e300", "key 'path.velocity_mps': expected 2 comma-separated numbers"},
      {"q_diagonal", "q_diagonal = 1, 1, 1, 1, 1, 1, 1, 1e7", "key 'q_diagonal': expected 8 comma-separated numbers each in"},
      {"td_speed_factor_radps", "td_speed_factor_radps = 50", "td_speed_factor_radps x period_s = 50 x 0.1 = 5, at most 1"},
      {"origin.latitude_deg", "origin.latitude_deg = 90", "key 'origin.latitude_deg': expected a number in [-89, 89]"},
  };
  for (const auto& c : cases) {
    const std::string text = with_line_replaced(base, c.key, c.line);
    std::string error;
    EXPECT_FALSE(parse_firmware_config(text, "v1.conf", error)) << c.line;
    EXPECT_EQ(error.rfind("v1.conf:" + std::to_string(line_of(text, c.key)) + ": ", 0), 0u) << error;
    EXPECT_NE(error.find(c.expect), std::string::npos) << c.line << ": " << error;
  }
}

// One set of bounds: a scenario file and a firmware configuration refuse a bad value of a key
// they share with the same words, so a scenario that loads always gives configurations that load
// (usv-sim lockstep and firmware-config write them from it).
TEST(FirmwareConfig, SharesTheBoundsOfScenarioFiles) {
  const std::string config = valid_follower();
  const std::string scenario_file = std::string(USV_SCENARIO_DIR) + "/case1.scn";
  const std::string scenario = read(scenario_file);
  ASSERT_FALSE(scenario.empty()) << scenario_file;
  for (const char* line : {"period_s = 0.005", "period_s = 2", "q_diagonal = 1, 1, 1, 1, 1, 1, 1, 0",
                           "td_speed_factor_radps = 11", "td_trigger_m = -1", "path.origin_m = 0, 1e300",
                           "path.velocity_mps = 10, 1"}) {
    const std::string text = line;
    const std::string key = text.substr(0, text.find(" ="));
    std::string config_error;
    std::string scenario_error;
    EXPECT_FALSE(parse_firmware_config(with_key(config, key, line), "f", config_error)) << line;
    EXPECT_FALSE(sim::parse_scenario(with_key(scenario, key, line), "f", scenario_error)) << line;
    const std::string what = ": key '" + key + "': ";
    ASSERT_NE(config_error.find(what), std::string::npos) << config_error;
    ASSERT_NE(scenario_error.find(what), std::string::npos) << scenario_error;
    EXPECT_EQ(config_error.substr(config_error.find(what)), scenario_error.substr(scenario_error.find(what))) << line;
  }
}

TEST(FirmwareConfig, NumbersAreReadWholeAndFinite) {
  double x = 0.0;
  for (const char* good : {"1", "+2", "-0.5", ".5", "1e-3", "1E3"}) EXPECT_TRUE(cfg::parse_number(good, x)) << good;
  for (const char* bad : {"", " 1", "1 ", "0x10", "nan", "inf", "-inf", "1e999", "1,5", "1.5.2", "++1", "+-1", "e3"}) {
    EXPECT_FALSE(cfg::parse_number(bad, x)) << bad;
  }
  long n = 0;
  EXPECT_TRUE(cfg::parse_integer("+42", n));
  EXPECT_EQ(n, 42);
  for (const char* bad : {"", "1.0", "99999999999999999999999", "0x10", " 7"}) {
    EXPECT_FALSE(cfg::parse_integer(bad, n)) << bad;
  }
}

TEST(FirmwareConfig, ARandomOrHugeFileIsRefusedWithOnePrintableLine) {
  std::mt19937 rng(16);  // fixed seed: issue 16
  std::string noise(4096, '\0');
  for (char& ch : noise) ch = static_cast<char>(rng() & 0xFF);
  std::string error;
  EXPECT_FALSE(parse_firmware_config(noise, "noise.conf", error));
  EXPECT_EQ(error.rfind("noise.conf:", 0), 0u) << error;
  EXPECT_TRUE(std::all_of(error.begin(), error.end(), [](char ch) { return ch >= 0x20 && ch < 0x7F; })) << error;
  // The key is cut after kMaxShownBytes bytes, each shown as at most four characters.
  EXPECT_EQ(error.substr(error.size() - 4), "...'") << error;
  EXPECT_LE(error.size(), 4 * cfg::kMaxShownBytes + 40) << error;
  EXPECT_FALSE(load_firmware_config("/dev/zero", error));
  EXPECT_EQ(error, "/dev/zero is larger than 1048576 bytes");
}

// Found by fuzz_config_parser: a repeated key was printed raw, so its bytes reached the terminal.
TEST(FirmwareConfig, ARepeatedKeyWithRawBytesIsNamedInPrintableText) {
  const std::string key = "vesse\xff\x1b[2J";
  std::string error;
  EXPECT_FALSE(cfg::KeyValueFile::parse(key + " = 1\n" + key + " = 2\n", "r.conf", {key}, error));
  EXPECT_EQ(error, "r.conf:2: key 'vesse\\xFF\\x1B[2J' given twice (first on line 1)");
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

namespace usv::fw {
namespace {

TEST(FirmwareConfigFleet, AVesselsOwnModelAndAFormationChangeTravelInItsConfiguration) {
  sim::Scenario s = *sim::paper_case(1);
  s.followers = 4;
  s.offsets_body_m[2] = Eigen::Vector2d(-6.0, 8.0);
  s.offsets_body_m[3] = Eigen::Vector2d(-6.0, -8.0);
  s.vessels[4].mass_kg = 45.72;
  s.vessels[4].n_rr_kgm2 = 14.1;
  sim::Reconfiguration change;
  change.at_s = 40.0;
  change.offsets_body_m[3] = Eigen::Vector2d(-20.0, 0.0);
  s.reconfigure = change;
  std::string error;
  const auto c4 = parse_firmware_config(sim::firmware_config_text(s, 4), "v4.conf", error);
  ASSERT_TRUE(c4) << error;
  EXPECT_EQ(c4->vessel, 4);
  EXPECT_EQ(c4->control.vessel.mass_kg, 45.72);
  EXPECT_EQ(c4->control.vessel.n_rr_kgm2, 14.1);
  EXPECT_EQ(c4->control.vessel.x_u_kgps, VesselParams{}.x_u_kgps);
  ASSERT_TRUE(c4->offset_change.has_value());
  EXPECT_EQ(c4->offset_change->at_s, 40.0);
  EXPECT_EQ(c4->offset_change->offset_body_m, Eigen::Vector2d(-20.0, 0.0));
  EXPECT_EQ(c4->max_frames_per_cycle, 64 * 5);  // one bus shared by five vessels
  const auto c1 = parse_firmware_config(sim::firmware_config_text(s, 1), "v1.conf", error);
  ASSERT_TRUE(c1) << error;
  EXPECT_EQ(c1->control.vessel.mass_kg, VesselParams{}.mass_kg);
  // The same settings reach the controller as the simulator gives it.
  const ctl::VesselControllerSettings fw = vessel_controller_settings(*c4);
  EXPECT_EQ(fw.control.vessel.mass_kg, 45.72);
  EXPECT_EQ(fw.offset_change->offset_body_m, Eigen::Vector2d(-20.0, 0.0));
}

TEST(FirmwareConfigFleet, ModelAndReconfigurationKeysAreChecked) {
  const std::string base = sim::firmware_config_text(*sim::paper_case(1), 1);
  const struct {
    const char* line;
    const char* expect;
  } cases[] = {
      {"model.m_kg = 0", "key 'model.m_kg': expected a number in (0, 10000], got '0'"},
      {"model.colour = 1", "unknown key 'model.colour'"},
      {"reconfigure.offset_m = 1, 1", "key 'reconfigure.offset_m': a new offset needs reconfigure.at_s"},
      {"reconfigure.at_s = 40", "missing key 'reconfigure.offset_m'"},
  };
  for (const auto& c : cases) {
    std::string error;
    EXPECT_FALSE(parse_firmware_config(base + c.line + "\n", "v1.conf", error)) << c.line;
    EXPECT_NE(error.find(c.expect), std::string::npos) << c.line << ": " << error;
  }
  std::string error;
  const std::string leader = sim::firmware_config_text(*sim::paper_case(1), 0);
  EXPECT_FALSE(parse_firmware_config(leader + "reconfigure.at_s = 4\n", "v0.conf", error));
  EXPECT_NE(error.find("the leader (vessel 0) has no formation offset"), std::string::npos) << error;
}

}  // namespace
}  // namespace usv::fw

namespace usv::fw::estimator_config_test {
namespace {

// Issue 20: `estimator = on` and its declarations; the text the simulator writes reads back.
TEST(FirmwareConfigEstimator, DeclarationsRoundTripAndNeedTheEstimator) {
  std::string error;
  const std::optional<FirmwareConfig> off = parse_firmware_config(valid_follower(), "f.conf", error);
  ASSERT_TRUE(off) << error;
  EXPECT_FALSE(off->estimator);
  EXPECT_FALSE(vessel_controller_settings(*off).estimator.has_value());
  EXPECT_EQ(off->observer_gains.lambda1, ctl::observer_gains_scaled(ctl::kOursObserverGainScale).lambda1);

  SensorDeclarations d;
  d.gnss_latency_s = 0.07;
  d.position_sigma_by_method_m[4] = 0.0085;
  d.gnss_wander_sigma_m = 0.006;
  d.gnss_wander_time_s = 45.0;
  d.heading_sensor = false;
  d.position_sigma_limit_m = 0.8;
  const std::optional<FirmwareConfig> on =
      parse_firmware_config(valid_follower() + estimator_config_text(d), "f.conf", error);
  ASSERT_TRUE(on) << error;
  EXPECT_TRUE(on->estimator);
  EXPECT_EQ(on->sensors.gnss_latency_s, 0.07);
  EXPECT_EQ(on->sensors.position_sigma_by_method_m, d.position_sigma_by_method_m);
  EXPECT_FALSE(on->sensors.heading_sensor);
  const ctl::VesselControllerSettings s = vessel_controller_settings(*on);
  ASSERT_TRUE(s.estimator.has_value());
  EXPECT_EQ(s.estimator->position_sigma_limit_m, 0.8);
  // The wander reaches the estimator's consider states.
  EXPECT_EQ(s.estimator->process_noise.gnss_wander_sigma_m, 0.006);
  EXPECT_EQ(s.estimator->process_noise.gnss_wander_time_s, 45.0);
  // Without a heading sensor the AHRS yaw is the required heading.
  EXPECT_FALSE(s.estimator->sensor(est::MeasurementKind::kHeading).required);
  EXPECT_TRUE(s.estimator->sensor(est::MeasurementKind::kAttitudeYaw).required);
  // On estimated velocities the observer's default gain is the estimated one.
  EXPECT_EQ(on->observer_gains.lambda1, ctl::observer_gains_scaled(ctl::kOursObserverGainScaleEstimated).lambda1);

  EXPECT_FALSE(parse_firmware_config(valid_follower() + "estimator.gnss_latency_s = 0.05\n", "f.conf", error));
  EXPECT_NE(error.find("estimator.gnss_latency_s"), std::string::npos) << error;
  EXPECT_NE(error.find("needs estimator = on"), std::string::npos) << error;
  EXPECT_FALSE(parse_firmware_config(valid_follower() + "estimator = on\nestimator.gnss_latency_s = 0.9\n", "f.conf", error));
  EXPECT_NE(error.find("f.conf:"), std::string::npos) << error;
  EXPECT_FALSE(parse_firmware_config(
      valid_follower() + "estimator = on\nestimator.heading = off\nestimator.attitude = off\n", "f.conf", error));
  EXPECT_NE(error.find("needs a heading"), std::string::npos) << error;
}

}  // namespace
}  // namespace usv::fw::estimator_config_test
