#include "hal/link_impairment.hpp"

namespace usv::hal {
namespace {

// Written so that NaN fails too.
bool is_probability(double p) { return p >= 0.0 && p <= 1.0; }
bool in_delay_range(double t_s) { return t_s >= 0.0 && t_s <= kMaxLinkDelayS; }

}  // namespace

std::optional<GilbertElliott> gilbert_elliott_from(double mean_loss, double mean_burst_length) {
  if (!(mean_loss >= 0.0 && mean_loss < 1.0)) return std::nullopt;
  if (!(mean_burst_length >= 1.0 && mean_burst_length <= kMaxBurstLength)) return std::nullopt;
  if (mean_loss > mean_burst_length / (1.0 + mean_burst_length)) return std::nullopt;
  GilbertElliott chain;
  chain.p_bad_to_good = 1.0 / mean_burst_length;
  chain.p_good_to_bad = mean_loss / (mean_burst_length * (1.0 - mean_loss));
  if (chain.p_good_to_bad > 1.0) chain.p_good_to_bad = 1.0;  // rounding at the bound only
  chain.loss_good = 0.0;
  chain.loss_bad = 1.0;
  return chain;
}

double gilbert_elliott_mean_loss(const GilbertElliott& chain) {
  const double moves = chain.p_good_to_bad + chain.p_bad_to_good;
  if (!(moves > 0.0)) return chain.loss_good;
  const double bad_share = chain.p_good_to_bad / moves;
  return (1.0 - bad_share) * chain.loss_good + bad_share * chain.loss_bad;
}

bool link_impairment_valid(const LinkImpairment& impairment) {
  const LinkImpairment& s = impairment;
  if (!in_delay_range(s.delay_s) || !in_delay_range(s.jitter_s)) return false;
  if (!is_probability(s.loss_probability) || !is_probability(s.duplicate_probability) ||
      !is_probability(s.reorder_probability) || !is_probability(s.corrupt_probability)) {
    return false;
  }
  const GilbertElliott& b = s.burst;
  if (!is_probability(b.p_good_to_bad) || !is_probability(b.p_bad_to_good) ||
      !is_probability(b.loss_good) || !is_probability(b.loss_bad)) {
    return false;
  }
  if (s.blackout_count > kMaxBlackouts) return false;
  for (std::size_t i = 0; i < s.blackout_count; ++i) {
    const BlackoutWindow& w = s.blackouts[i];
    if (!(w.start_s >= 0.0 && w.start_s < w.end_s && w.end_s <= kMaxBlackoutTimeS)) return false;
  }
  return true;
}

}  // namespace usv::hal
