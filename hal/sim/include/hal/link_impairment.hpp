#pragma once
/// What the in-memory fleet link does to a datagram on its way from one vessel to another: delay,
/// jitter, independent and burst (Gilbert-Elliott) loss, duplication, reordering, corruption and
/// blackout windows (docs/link.md, "Transports and impairments").
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace usv::hal {

/// Bounds of the settings (also the bounds of the --link spec): one-way delay and jitter in
/// [0, kMaxLinkDelayS] s, mean burst length in [1, kMaxBurstLength] datagrams.
inline constexpr double kMaxLinkDelayS = 10.0;
inline constexpr double kMaxBurstLength = 1000.0;
/// Blackout windows per directed pair.
inline constexpr std::size_t kMaxBlackouts = 4;
/// Blackout window times are bounded so that they convert to nanoseconds exactly enough.
inline constexpr double kMaxBlackoutTimeS = 1.0e9;

/// Two-state Markov chain of burst loss, stepped once per datagram on a directed pair: first the
/// state moves (good -> bad with p_good_to_bad, bad -> good with p_bad_to_good), then the datagram
/// is lost with the loss probability of the state it is now in. The chain starts good. The
/// default never leaves the good state and loses nothing (and draws no random number).
struct GilbertElliott {
  double p_good_to_bad = 0.0;  ///< per datagram, in [0, 1]
  double p_bad_to_good = 1.0;  ///< per datagram, in [0, 1]
  double loss_good = 0.0;      ///< loss probability in the good state
  double loss_bad = 1.0;       ///< loss probability in the bad state
};

/// Gilbert's chain (loss_good 0, loss_bad 1: every datagram of a bad spell is lost, none other)
/// with a mean loss p and a mean burst length L datagrams:
///   p_bad_to_good = 1 / L            (a burst is a bad spell: geometric, mean 1 / p_bad_to_good)
///   p_good_to_bad = p / (L (1 - p))  (stationary bad share p_gb / (p_gb + p_bg) = p)
/// nullopt when no chain has them: p outside [0, 1), L outside [1, kMaxBurstLength], or
/// p > L / (1 + L), where p_good_to_bad would exceed 1 (bursts of mean L separated by at least
/// one good datagram on average cannot lose more).
std::optional<GilbertElliott> gilbert_elliott_from(double mean_loss, double mean_burst_length);

/// Long-run share of datagrams the chain loses: pi_good loss_good + pi_bad loss_bad, with
/// pi_bad = p_gb / (p_gb + p_bg); a chain that never moves (both 0) stays good.
double gilbert_elliott_mean_loss(const GilbertElliott& chain);

/// Deliveries *sent* in [start_s, end_s) on the network clock are all lost.
struct BlackoutWindow {
  double start_s = 0.0;
  double end_s = 0.0;
};

/// Impairment of one directed pair (sender -> receiver), or of all of them. The default is the
/// ideal link: immediate, lossless, in order.
struct LinkImpairment {
  double delay_s = 0.0;   ///< one-way delay, [0, kMaxLinkDelayS]
  double jitter_s = 0.0;  ///< uniform in [-jitter_s, +jitter_s] added to the delay (never before
                          ///< the send time); order changes accordingly; [0, kMaxLinkDelayS]
  double loss_probability = 0.0;       ///< independent loss per datagram
  GilbertElliott burst;                ///< burst loss, decided before the independent loss
  double duplicate_probability = 0.0;  ///< the datagram arrives twice in a row
  double reorder_probability = 0.0;    ///< held and swapped with the next datagram to the receiver
  double corrupt_probability = 0.0;    ///< one random bit of the payload flipped (non-empty only)
  std::array<BlackoutWindow, kMaxBlackouts> blackouts{};
  std::size_t blackout_count = 0;  ///< windows in use, the first ones of `blackouts`
};

/// Delay and jitter finite in [0, kMaxLinkDelayS], every probability in [0, 1] (NaN refused),
/// blackout_count <= kMaxBlackouts and each window 0 <= start_s < end_s <= kMaxBlackoutTimeS.
bool link_impairment_valid(const LinkImpairment& impairment);

}  // namespace usv::hal
