#include <gtest/gtest.h>

#include "scenario_file.hpp"

namespace usv::sim {
namespace {

class ShippedScenario : public ::testing::TestWithParam<int> {};

TEST_P(ShippedScenario, EqualsTheBuiltInCase) {
  const int id = GetParam();
  std::string error;
  const auto loaded = load_scenario_file(std::string(USV_SCENARIO_DIR) + "/case" + std::to_string(id) + ".scn", error);
  ASSERT_TRUE(loaded.has_value()) << error;
  const Scenario expected = *paper_case(id);
  EXPECT_EQ(loaded->case_id, expected.case_id);
  EXPECT_EQ(loaded->title, expected.title);
  EXPECT_DOUBLE_EQ(loaded->duration_s, expected.duration_s);
  EXPECT_DOUBLE_EQ(loaded->period_s, expected.period_s);
  EXPECT_DOUBLE_EQ(loaded->band_m, expected.band_m);
  EXPECT_DOUBLE_EQ(loaded->disturbance.scale, expected.disturbance.scale);
  EXPECT_EQ(loaded->q_diagonal, expected.q_diagonal);
  ASSERT_EQ(loaded->followers, expected.followers);
  for (int j = 0; j < kMaxFollowers; ++j) EXPECT_EQ(loaded->offsets_body_m[j], expected.offsets_body_m[j]);
  for (int i = 0; i < kMaxVessels; ++i) EXPECT_EQ(loaded->initial_states[i], expected.initial_states[i]);
  for (int i = 0; i < kMaxVessels; ++i) EXPECT_EQ(loaded->vessels[i].mass_kg, expected.vessels[i].mass_kg);
  for (double t : {0.0, 13.0, 77.0}) {
    const PathKinematics a = evaluate_path(loaded->leader_path, t);
    const PathKinematics b = evaluate_path(expected.leader_path, t);
    EXPECT_EQ(a.pos_m, b.pos_m);
    EXPECT_EQ(a.vel_mps, b.vel_mps);
    EXPECT_EQ(a.acc_mps2, b.acc_mps2);
  }
}

INSTANTIATE_TEST_SUITE_P(PaperCases, ShippedScenario, ::testing::Values(1, 2, 3));

std::string minimal() {
  return "path = line\npath.origin_m = 0, 0\npath.velocity_mps = 1, 0\noffset1_m = -3, 5\noffset2_m = -3, -5\n"
         "initial.leader = 0, 0, 0\ninitial.follower1 = 0, 5, 0\ninitial.follower2 = 0, -5, 0\n"
         "q_diagonal = 1, 1, 1, 1, 1, 1, 1, 1\nduration_s = 10\n";
}

TEST(ScenarioFile, AcceptsAMinimalFileWithDefaults) {
  std::string error;
  const auto s = parse_scenario(minimal(), "m.scn", error);
  ASSERT_TRUE(s.has_value()) << error;
  EXPECT_DOUBLE_EQ(s->period_s, 0.1);
  EXPECT_DOUBLE_EQ(s->disturbance.scale, 1.0);
}

TEST(ScenarioFile, ErrorsNameTheFileTheLineAndTheKey) {
  std::string error;
  EXPECT_FALSE(parse_scenario(minimal() + "colour = red\n", "m.scn", error));
  EXPECT_EQ(error, "m.scn:11: unknown key 'colour'");
  EXPECT_FALSE(parse_scenario(minimal() + "period_s = fast\n", "m.scn", error));
  EXPECT_EQ(error, "m.scn:11: key 'period_s': expected 1 number, got 'fast'");
  EXPECT_FALSE(parse_scenario(minimal() + "period_s = -0.1\n", "m.scn", error));
  EXPECT_EQ(error, "m.scn:11: key 'period_s': expected a number in [0.01, 1], got '-0.1'");
  EXPECT_FALSE(parse_scenario(minimal() + "duration_s = 5\n", "m.scn", error));
  EXPECT_EQ(error, "m.scn:11: key 'duration_s' given twice (first on line 10)");
  EXPECT_FALSE(parse_scenario(minimal() + "just words\n", "m.scn", error));
  EXPECT_EQ(error, "m.scn:11: expected 'key = value', got 'just words'");
  std::string no_q = minimal();
  no_q.erase(no_q.find("q_diagonal"), std::string("q_diagonal = 1, 1, 1, 1, 1, 1, 1, 1\n").size());
  EXPECT_FALSE(parse_scenario(no_q, "m.scn", error));
  EXPECT_EQ(error, "m.scn: missing key 'q_diagonal'");
  std::string bad_path = minimal();
  bad_path.replace(0, std::string("path = line").size(), "path = spiral");
  EXPECT_FALSE(parse_scenario(bad_path, "m.scn", error));
  EXPECT_EQ(error, "m.scn:1: key 'path': expected line, circle or sine, got 'spiral'");
  EXPECT_FALSE(parse_scenario(minimal() + "initial.leader = 1, 2\n", "m.scn", error));
  EXPECT_NE(error.find("given twice"), std::string::npos);
}

// Every numeric key has the bounds of docs/scenarios.md ("Input bounds"): a value outside them is
// refused with the file, line and key, never clamped, never run.
TEST(ScenarioFile, EveryNumberOutsideItsBoundsIsRefused) {
  const struct {
    const char* line;
    const char* expect;
  } cases[] = {
      {"period_s = 1e-9", "key 'period_s': expected a number in [0.01, 1], got '1e-9'"},
      {"period_s = 1.5", "key 'period_s': expected a number in [0.01, 1]"},
      {"band_m = 1000", "key 'band_m': expected a number in (0, 1000), got '1000'"},
      {"band_m = 0", "key 'band_m': expected a number in (0, 1000)"},
      {"disturbance_scale = -1", "key 'disturbance_scale': expected a number in [0, 10]"},
      {"disturbance_scale = 1e300", "key 'disturbance_scale': expected a number in [0, 10]"},
      {"td_speed_factor_radps = 0", "key 'td_speed_factor_radps': expected a number in [0.001, 100]"},
      {"td_speed_factor_radps = 20", "key 'td_speed_factor_radps': td_speed_factor_radps x period_s = 20 x 0.1 = 2, at most 1"},
      {"td_trigger_m = 101", "key 'td_trigger_m': expected a number in [0, 100]"},
      {"case_id = 4", "key 'case_id': expected an integer in [0, 3], got '4'"},
      {"case_id = 1e300", "key 'case_id': expected an integer in [0, 3], got '1e300'"},
  };
  for (const auto& c : cases) {
    std::string error;
    EXPECT_FALSE(parse_scenario(minimal() + c.line + "\n", "m.scn", error)) << c.line;
    EXPECT_EQ(error.rfind("m.scn:11: ", 0), 0u) << c.line << ": " << error;
    EXPECT_NE(error.find(c.expect), std::string::npos) << c.line << ": " << error;
  }
}

// The same for the keys of minimal(), replaced in place (their line stays).
TEST(ScenarioFile, EveryRequiredNumberOutsideItsBoundsIsRefused) {
  const struct {
    const char* key;
    const char* line;
    const char* expect;
  } cases[] = {
      {"duration_s", "duration_s = 1e300", "key 'duration_s': expected a number in (0, 86400], got '1e300'"},
      {"duration_s", "duration_s = 0.05", "key 'duration_s': duration 0.05 s is shorter than one control period"},
      {"path.origin_m", "path.origin_m = 15000, 15000", "key 'path.origin_m': expected a point within 20000 m"},
      {"path.origin_m", "path.origin_m = 1e300, 0", "key 'path.origin_m': expected 2 comma-separated numbers each in"},
      {"path.velocity_mps", "path.velocity_mps = 8, 8", "key 'path.velocity_mps': the path's speed reaches 11.3137085 m/s, at most 10"},
      {"offset1_m", "offset1_m = -3, 1001", "key 'offset1_m': expected 2 comma-separated numbers each in [-1000, 1000]"},
      {"initial.leader", "initial.leader = 0, 0, 7", "key 'initial.leader': expected the heading in [-6.283185307, 6.283185307]"},
      {"initial.leader", "initial.leader = 0, 1e300, 0", "key 'initial.leader': expected 3 comma-separated numbers each in"},
      {"initial.follower2", "initial.follower2 = 20000, 1, 0", "key 'initial.follower2': expected x, y within 20000 m"},
      {"q_diagonal", "q_diagonal = 1, 1, 1, 1, 1, 1, 1, 1e300", "key 'q_diagonal': expected 8 comma-separated numbers each in [0.001, 1000000]"},
      {"q_diagonal", "q_diagonal = 1, 1, 1, 1, 1, 1, 1, 0", "key 'q_diagonal': expected 8 comma-separated numbers each in"},
  };
  for (const auto& c : cases) {
    std::string text = minimal();
    const std::size_t at = text.find(std::string(c.key) + " = ");
    ASSERT_NE(at, std::string::npos) << c.key;
    text.replace(at, text.find('\n', at) - at, c.line);
    std::string error;
    EXPECT_FALSE(parse_scenario(text, "m.scn", error)) << c.line;
    EXPECT_NE(error.find(c.expect), std::string::npos) << c.line << ": " << error;
  }
}

TEST(ScenarioFile, TooManyControlPeriodsAreRefused) {
  std::string text = minimal();
  text.replace(text.find("duration_s = 10"), std::string("duration_s = 10").size(), "duration_s = 86400");
  std::string error;
  EXPECT_FALSE(parse_scenario(text + "period_s = 0.01\n", "m.scn", error));
  EXPECT_EQ(error, "m.scn:10: key 'duration_s': duration / period = 86400 s / 0.01 s = 8640000 control periods, "
                   "at most 1000000");
  EXPECT_TRUE(parse_scenario(text, "m.scn", error)) << error;  // 864 000 periods of 0.1 s
}

TEST(ScenarioFile, PathKeysHaveTheirBounds) {
  const std::string rest = "offset1_m = -3, 5\noffset2_m = -3, -5\ninitial.leader = 0, 0, 0\n"
                           "initial.follower1 = 0, 5, 0\ninitial.follower2 = 0, -5, 0\n"
                           "q_diagonal = 1, 1, 1, 1, 1, 1, 1, 1\nduration_s = 10\n";
  const struct {
    const char* path;
    const char* expect;
  } cases[] = {
      {"path = circle\npath.centre_m = 0, 0\npath.radius_m = 0\npath.omega_radps = 0.1\n",
       "m.scn:3: key 'path.radius_m': expected a number in (0, 20000]"},
      {"path = circle\npath.centre_m = 0, 0\npath.radius_m = 25\npath.omega_radps = 6\n",
       "m.scn:4: key 'path.omega_radps': expected a number in [-5, 5]"},
      {"path = circle\npath.centre_m = 0, 0\npath.radius_m = 2500\npath.omega_radps = 0.04\n",
       "m.scn:4: key 'path.omega_radps': the path's speed reaches 100 m/s, at most 10 m/s"},
      {"path = circle\npath.centre_m = 0, 0\npath.radius_m = 25\npath.omega_radps = 0.04\npath.phase_rad = 1e300\n",
       "m.scn:5: key 'path.phase_rad': expected a number in [-6.283185307, 6.283185307]"},
      {"path = sine\npath.origin_m = 0, 0\npath.speed_x_mps = 11\npath.amplitude_m = 5\npath.omega_radps = 0.1\n",
       "m.scn:3: key 'path.speed_x_mps': expected a number in [-10, 10]"},
      {"path = sine\npath.origin_m = 0, 0\npath.speed_x_mps = 1\npath.amplitude_m = 50\npath.omega_radps = 1\n",
       "m.scn:5: key 'path.omega_radps': the path's speed reaches 50.009999 m/s"},
  };
  for (const auto& c : cases) {
    std::string error;
    EXPECT_FALSE(parse_scenario(std::string(c.path) + rest, "m.scn", error)) << c.path;
    EXPECT_NE(error.find(c.expect), std::string::npos) << c.path << ": " << error;
  }
}

// Bytes a terminal cannot show are written \xNN, a long value is cut with "...": the message stays
// one readable line whatever the file holds.
TEST(ScenarioFile, MessagesShowOnlyPrintableTextOfBoundedLength) {
  std::string error;
  EXPECT_FALSE(parse_scenario(minimal() + "col\x1b[31mour = red\n", "m.scn", error));
  EXPECT_EQ(error, "m.scn:11: unknown key 'col\\x1B[31mour'");
  EXPECT_FALSE(parse_scenario(minimal() + "band_m = " + std::string(200, '9') + "\n", "m.scn", error));
  EXPECT_EQ(error, "m.scn:11: key 'band_m': expected a number in (0, 1000), got '" + std::string(64, '9') + "...'");
  EXPECT_FALSE(parse_scenario(minimal() + "band_m = \xff\xfe\n", "m.scn", error));
  EXPECT_EQ(error, "m.scn:11: key 'band_m': expected 1 number, got '\\xFF\\xFE'");
}

TEST(ScenarioFile, MissingFileIsAnError) {
  std::string error;
  EXPECT_FALSE(load_scenario_file("/nonexistent/x.scn", error));
  EXPECT_EQ(error, "cannot read scenario file /nonexistent/x.scn");
  // A device or a huge file is not read whole.
  EXPECT_FALSE(load_scenario_file("/dev/zero", error));
  EXPECT_EQ(error, "scenario file /dev/zero is larger than 1048576 bytes");
}

}  // namespace
}  // namespace usv::sim

namespace usv::sim {
namespace {

/// minimal() with the two followers' keys taken out: the fleet keys of a test are added to it.
std::string without_followers() {
  std::string text = minimal();
  for (const char* key : {"offset1_m = ", "offset2_m = ", "initial.follower1 = ", "initial.follower2 = "}) {
    const std::size_t at = text.find(key);
    text.erase(at, text.find('\n', at) + 1 - at);
  }
  return text;
}

std::string fleet_text(int followers) {
  std::string text = without_followers() + "followers = " + std::to_string(followers) + "\n";
  for (int j = 1; j <= followers; ++j) {
    text += "offset" + std::to_string(j) + "_m = -3, " + std::to_string(2 * j) + "\n";
    text += "initial.follower" + std::to_string(j) + " = -3, " + std::to_string(3 * j) + ", 0\n";
  }
  return text;
}

TEST(ScenarioFleet, ReadsAnyNumberOfFollowersFromOneToEight) {
  for (int n = 1; n <= kMaxFollowers; ++n) {
    std::string error;
    const auto s = parse_scenario(fleet_text(n), "f.scn", error);
    ASSERT_TRUE(s.has_value()) << n << ": " << error;
    EXPECT_EQ(s->followers, n);
    EXPECT_EQ(s->vessel_count(), n + 1);
    for (int j = 0; j < n; ++j) {
      EXPECT_EQ(s->offsets_body_m[j], Eigen::Vector2d(-3.0, 2.0 * (j + 1)));
      EXPECT_EQ(s->initial_states[j + 1][kY], 3.0 * (j + 1));
    }
  }
}

TEST(ScenarioFleet, BadFleetInputNamesTheFileLineAndKey) {
  const struct {
    std::string text;
    const char* expect;
  } cases[] = {
      {fleet_text(2) + "followers = 0\n", "key 'followers'"},  // repeated key
      {without_followers() + "followers = 0\n", "key 'followers': expected an integer in [1, 8], got '0'"},
      {without_followers() + "followers = 9\n", "key 'followers': expected an integer in [1, 8], got '9'"},
      {without_followers() + "followers = 2\noffset1_m = 1, 1\ninitial.follower1 = 1, 1, 0\ninitial.follower2 = 2, 2, 0\n",
       "missing key 'offset2_m'"},
      {without_followers() + "followers = 1\noffset1_m = 1, 1\n", "missing key 'initial.follower1'"},
      {fleet_text(2) + "follower1.colour_kg = 3\n", "unknown key 'follower1.colour_kg'"},
      {fleet_text(4) + "follower5.m_kg = 30\n", "key 'follower5.m_kg': there is no follower5: followers = 4"},
      {fleet_text(2) + "offset3_m = 1, 1\n", "key 'offset3_m': there is no follower3: followers = 2"},
      {fleet_text(2) + "follower2.m_kg = 0\n", "key 'follower2.m_kg': expected a number in (0, 10000], got '0'"},
      {fleet_text(2) + "leader.m_kg = -30\n", "key 'leader.m_kg': expected a number in (0, 10000], got '-30'"},
      {fleet_text(2) + "follower1.x_u_kgps = -1\n", "key 'follower1.x_u_kgps': expected a number in [0, 100000]"},
      {fleet_text(2) + "follower1.m_kg = 1\nfollower1.x_udot_kg = 5\n",
       "must be positive"},  // m - X_udot <= 0: no mass left in surge
      {fleet_text(2) + "reconfigure.offset1_m = 1, 1\n", "key 'reconfigure.offset1_m': a new offset needs reconfigure.at_s"},
      {fleet_text(2) + "reconfigure.at_s = 10\nreconfigure.offset1_m = 1, 1\n", "missing key 'reconfigure.offset2_m'"},
  };
  for (const auto& c : cases) {
    std::string error;
    EXPECT_FALSE(parse_scenario(c.text, "f.scn", error)) << c.expect;
    EXPECT_EQ(error.rfind("f.scn", 0), 0u) << error;
    EXPECT_NE(error.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in: " << error;
  }
}

TEST(ScenarioFleet, ModelOverridesAndAFormationChangeAreRead) {
  std::string error;
  const auto s = parse_scenario(fleet_text(3) + "follower2.m_kg = 45.72\nfollower2.n_rr_kgm2 = 14.1\n"
                                "reconfigure.at_s = 40\nreconfigure.offset1_m = -5, 0\nreconfigure.offset2_m = -10, 0\n"
                                "reconfigure.offset3_m = -15, 0\n",
                                "f.scn", error);
  ASSERT_TRUE(s.has_value()) << error;
  const VesselParams table1;
  EXPECT_EQ(s->vessels[2].mass_kg, 45.72);
  EXPECT_EQ(s->vessels[2].n_rr_kgm2, 14.1);
  EXPECT_EQ(s->vessels[2].x_u_kgps, table1.x_u_kgps);
  for (int i : {0, 1, 3}) EXPECT_EQ(s->vessels[i].mass_kg, table1.mass_kg) << i;
  ASSERT_TRUE(s->reconfigure.has_value());
  EXPECT_EQ(s->reconfigure->at_s, 40.0);
  EXPECT_EQ(s->offset_at(0, 39.9), Eigen::Vector2d(-3.0, 2.0));
  EXPECT_EQ(s->offset_at(0, 40.0), Eigen::Vector2d(-5.0, 0.0));
  EXPECT_EQ(s->offset_at(2, 50.0), Eigen::Vector2d(-15.0, 0.0));
}

class ShippedFleetScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedFleetScenario, Loads) {
  std::string error;
  const auto s = load_scenario_file(std::string(USV_SCENARIO_DIR) + "/" + GetParam(), error);
  ASSERT_TRUE(s.has_value()) << error;
}

INSTANTIATE_TEST_SUITE_P(Fleets, ShippedFleetScenario,
                         ::testing::Values("wedge5.scn", "heavy_follower.scn", "reconfigure.scn", "swap_sides.scn",
                                           "abreast_to_column_crossed.scn"));

}  // namespace
}  // namespace usv::sim
