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
  for (int j = 0; j < kFollowerCount; ++j) EXPECT_EQ(loaded->offsets_body_m[j], expected.offsets_body_m[j]);
  for (int i = 0; i < kVesselCount; ++i) EXPECT_EQ(loaded->initial_states[i], expected.initial_states[i]);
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
  EXPECT_EQ(error, "m.scn:11: key 'period_s': expected positive values, got '-0.1'");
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

TEST(ScenarioFile, MissingFileIsAnError) {
  std::string error;
  EXPECT_FALSE(load_scenario_file("/nonexistent/x.scn", error));
  EXPECT_EQ(error, "cannot read scenario file /nonexistent/x.scn");
}

}  // namespace
}  // namespace usv::sim
