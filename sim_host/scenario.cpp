#include "scenario.hpp"

namespace usv::sim {

namespace {

Eigen::Matrix<double, kStateDim, 1> q_weights(double x, double y, double phi, double psi) {
  Eigen::Matrix<double, kStateDim, 1> q;
  q << x, y, phi, psi, 1.0, 1.0, 1.0, 1.0;
  return 100.0 * q;
}

}  // namespace

std::optional<Scenario> paper_case(int case_id) {
  Scenario s;
  s.case_id = case_id;
  switch (case_id) {
    case 1:
      s.title = "straight line";
      // x_d = 0.8 t, y_d = 0.4 x_d + 4
      s.leader_path = LeaderPath::line(Eigen::Vector2d(0.0, 4.0), Eigen::Vector2d(0.8, 0.32));
      s.offsets_body_m[0] = Eigen::Vector2d(-3.0, 6.0);
      s.offsets_body_m[1] = Eigen::Vector2d(-3.0, -6.0);
      s.initial_states[0] = state_at_rest(3.0, 10.0);
      s.initial_states[1] = state_at_rest(4.0, 14.0);
      s.initial_states[2] = state_at_rest(6.0, 3.0);
      s.q_diagonal = q_weights(10.0, 10.0, 10.0, 10.0);
      s.duration_s = 100.0;
      return s;
    case 2:
      s.title = "circle";
      // x_d = 25 (sin(0.04 t) + 1), y_d = 25 (1 - cos(0.04 t))
      s.leader_path = LeaderPath::circle(Eigen::Vector2d(25.0, 25.0), 25.0, 0.04, 0.0);
      s.offsets_body_m[0] = Eigen::Vector2d(-5.0, 5.0);
      s.offsets_body_m[1] = Eigen::Vector2d(-5.0, -5.0);
      s.initial_states[0] = state_at_rest(22.0, 5.0);
      s.initial_states[1] = state_at_rest(10.0, 0.0);
      s.initial_states[2] = state_at_rest(15.0, 18.0);
      s.q_diagonal = q_weights(5.0, 5.0, 100.0, 5.0);
      s.duration_s = 160.0;
      return s;
    case 3:
      s.title = "sine";
      // x_d = 0.75 t, y_d = 10 + 5 sin(0.075 t)
      s.leader_path = LeaderPath::sine(Eigen::Vector2d(0.0, 10.0), 0.75, 5.0, 0.075, 0.0);
      s.offsets_body_m[0] = Eigen::Vector2d(0.0, 5.0);
      s.offsets_body_m[1] = Eigen::Vector2d(0.0, -5.0);
      s.initial_states[0] = state_at_rest(3.0, 10.0);
      s.initial_states[1] = state_at_rest(4.0, 14.0);
      s.initial_states[2] = state_at_rest(6.0, 3.0);
      s.q_diagonal = q_weights(10.0, 10.0, 20.0, 10.0);
      s.duration_s = 100.0;
      return s;
    default:
      return std::nullopt;
  }
}

}  // namespace usv::sim
