#pragma once

namespace usv {

/// Settings of the switch between the smoothed and the raw leader heading (Eq. 9 and two
/// softer variants). With both widths zero it is exactly the article's rule.
struct HeadingSwitchSettings {
  double beta_m = 0.1;        ///< Eq. 9 band: the raw heading is taken once the leader is within beta
  /// Hysteresis (>= 0): once within beta, the raw heading is held until the leader is farther than
  /// beta + hysteresis_m. 0: the article's memoryless rule.
  double hysteresis_m = 0.0;
  /// Blend (>= 0): outside the held band, the smoothed heading's weight ramps linearly from 0 at
  /// beta to 1 at beta + blend_m instead of jumping. 0: no ramp.
  double blend_m = 0.0;
};

/// The weight of the smoothed leader heading in a follower's slot, step by step. A leader that
/// hovers about the beta band (as a PID leader does) makes the memoryless rule jump the slot by
/// |L| times the differentiator's lag at every crossing; the hysteresis or the blend removes that.
class HeadingSwitch {
 public:
  explicit HeadingSwitch(const HeadingSwitchSettings& settings) : settings_(settings) {}

  /// Forgets the held state (the leader counts as outside the band).
  void reset() { raw_held_ = false; }

  /// Weight in [0, 1] of the smoothed heading at this step for the leader's distance to its
  /// desired position (m): 1 = smoothed only, 0 = raw only. Updates the held state.
  double step(double leader_distance_to_desired_m) {
    const double d = leader_distance_to_desired_m;
    if (d <= settings_.beta_m) {
      raw_held_ = true;
    } else if (d > settings_.beta_m + settings_.hysteresis_m) {
      raw_held_ = false;
    }
    if (raw_held_) {
      return 0.0;
    }
    if (settings_.blend_m > 0.0) {
      const double w = (d - settings_.beta_m) / settings_.blend_m;
      return w < 1.0 ? (w > 0.0 ? w : 0.0) : 1.0;
    }
    return 1.0;
  }

  /// Whether the raw heading is held (the leader entered beta and has not left beta + hysteresis).
  bool raw_held() const { return raw_held_; }
  const HeadingSwitchSettings& settings() const { return settings_; }

 private:
  HeadingSwitchSettings settings_;
  bool raw_held_ = false;
};

}  // namespace usv
