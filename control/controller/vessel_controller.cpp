#include "controller/vessel_controller.hpp"

#include "controller/controller_instances.hpp"

namespace usv::ctl {

namespace {

template <int Np, int Nc>
void emplace_controller(const VesselControllerSettings& s, auto& controller) {
  if (s.leader) {
    controller.template emplace<LeaderController<Np, Nc>>(s.control);
  } else {
    controller.template emplace<FollowerController<Np, Nc>>(s.control, s.offset_body_m, s.offset_change);
  }
}

}  // namespace

VesselController::VesselController(const VesselControllerSettings& settings)
    : settings_(settings),
      horizon_(horizon_for(settings.control.variant, settings.control.period_s)),
      observer_(settings.control.vessel, settings.observer_gains),
      hold_course_(settings.control.vessel) {
  if (settings.estimator) ekf_.emplace(settings.control.vessel, *settings.estimator);
  if (horizon_.prediction_steps == kArticleHorizon) {
    emplace_controller<kArticleHorizon, kArticleHorizon>(settings_, controller_);
  } else if (horizon_.prediction_steps == kFineHorizon) {
    emplace_controller<kFineHorizon, kFineControlHorizon>(settings_, controller_);
  } else {
    emplace_controller<kOursHorizon, kOursHorizon>(settings_, controller_);
  }
}

void VesselController::restart(const State& chi) {
  observer_.reset(chi);
  tau_prev_ = Input::Zero();
  restarted_ = true;
  holding_ = false;
  path_.count = 0;
  std::visit(
      [&chi](auto& c) {
        using C = std::decay_t<decltype(c)>;
        if constexpr (std::is_same_v<C, std::monostate>) {
        } else if constexpr (requires { c.reset(chi); }) {
          c.reset(chi);
        } else {
          c.reset();
        }
      },
      controller_);
}

bool VesselController::start_estimator(double time_s) {
  observer_holding_ = false;
  estimator_dead_reckoning_ = false;
  return ekf_ && ekf_->reset(time_s);
}

est::PushStatus VesselController::push_measurement(const est::Measurement& measurement) {
  return ekf_ ? ekf_->push(measurement) : est::PushStatus::kNotStarted;
}

est::EstimatorHealthReport VesselController::advance_estimator(double dt_s) {
  if (!ekf_) return est::EstimatorHealthReport{};
  // d_hat of the observer as the MPC uses it: the filter's process model takes it as an input.
  const Disturbance d_hat = settings_.use_observer ? observer_.estimate() : Disturbance::Zero();
  ekf_->step(dt_s, tau_prev_, d_hat);
  const est::EstimatorHealthReport health = ekf_->health();
  estimator_dead_reckoning_ = health.dead_reckoning;
  return health;
}

void VesselController::update_observer(const State& chi, double dt_s) {
  const bool dead_reckoning = estimator_dead_reckoning_;
  if (!restarted_) {
    if (dead_reckoning || observer_holding_) {
      observer_.hold(chi);
    } else {
      observer_.update(chi, tau_prev_, dt_s);
    }
  }
  observer_holding_ = dead_reckoning;
  restarted_ = false;
}

const VesselStep& VesselController::step(double t_s, const State& chi, double dt_s, const LeaderBroadcast* leader,
                                         const mpc::NeighbourSet* neighbours) {
  if (!(settings_.control.separation_m > 0.0)) neighbours = nullptr;
  update_observer(chi, dt_s);
  VesselStep& r = last_;
  r.estimate = settings_.use_observer ? observer_.estimate() : Disturbance::Zero();
  r.mpc = mpc::MpcStepReport{};
  std::visit(
      [&](auto& c) {
        using C = std::decay_t<decltype(c)>;
        if constexpr (std::is_same_v<C, std::monostate>) {
        } else if constexpr (requires { c.broadcast(); }) {
          r.mpc = c.step(t_s, chi, tau_prev_, r.estimate, neighbours);
          r.desired = c.desired();
        } else if (leader != nullptr) {
          r.mpc = c.step(t_s, chi, tau_prev_, r.estimate, *leader, neighbours);
          r.desired = c.desired();
        }
      },
      controller_);
  r.tau = r.mpc.tau;
  r.held_course = false;
  holding_ = false;
  finish(r);
  record_path();
  return r;
}

const VesselStep& VesselController::hold(const State& chi, double dt_s) {
  update_observer(chi, dt_s);
  VesselStep& r = last_;
  r.estimate = settings_.use_observer ? observer_.estimate() : Disturbance::Zero();
  r.mpc = mpc::MpcStepReport{};
  if (!holding_) hold_course_.start(chi);
  holding_ = true;
  r.tau = hold_course_.step(chi, tau_prev_);
  r.desired = chi;
  r.desired[kPsi] = hold_course_.heading_rad();
  r.held_course = true;
  path_.count = 0;
  finish(r);
  return r;
}

void VesselController::finish(VesselStep& r) {
  r.non_finite_replaced = !r.tau.allFinite();
  if (r.non_finite_replaced) {
    ++non_finite_commands_;
    r.tau = Input::Zero();
  }
  tau_prev_ = r.tau;
}

void VesselController::record_path() {
  visit_mpc([this](const auto& mpc) {
    // The plan through the vessel model, not the LTV prediction: a neighbour keeps clear of it.
    const auto& x = mpc.predicted_positions_m();
    const int steps = static_cast<int>(x.size()) - 2;  // p(k) .. p(k + Np + 1): Np steps ahead
    const int stride = (steps + kPredictedPathPoints - 1) / kPredictedPathPoints;
    path_.stride_s = stride * settings_.control.period_s;
    path_.count = 0;
    for (int s = stride; s <= steps && path_.count < kPredictedPathPoints; s += stride) {
      path_.points_m[static_cast<std::size_t>(path_.count++)] =
          x[static_cast<std::size_t>(s)];
    }
  });
}

const LeaderBroadcast& VesselController::broadcast() const {
  static const LeaderBroadcast kNone{};
  const LeaderBroadcast* b = &kNone;
  std::visit(
      [&b](const auto& c) {
        if constexpr (requires { c.broadcast(); }) b = &c.broadcast();
      },
      controller_);
  return *b;
}

}  // namespace usv::ctl
