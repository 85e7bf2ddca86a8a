#pragma once
/// `usv-sim link-sweep` (docs/link.md, "The link-quality curve"): the article's future work
/// measured. One offline run of a case per link quality: one-way delay 0, 0.05, 0.1, 0.2, 0.5,
/// 1 s against loss 0, 10, 30, 50 %, independent and in bursts (mean burst length 5 datagrams),
/// every datagram through the authenticated link and the followers' degraded behaviour.
#include <string>
#include <vector>

#include "scenario.hpp"

namespace usv::sim {

struct LinkSweepPoint {
  double delay_s = 0.0;
  double loss = 0.0;
  bool burst = false;
  bool converged = false;  ///< every follower converged
  std::vector<double> followers_msse_m;
  std::vector<double> followers_convergence_s;  ///< -1: never converged
  bool diverged = false;
};

inline constexpr double kLinkSweepBurstLength = 5.0;

/// The sweep's link qualities, in output order (loss 0 once: it has no bursts).
std::vector<LinkSweepPoint> link_sweep_grid();
/// Runs every point of the grid on `scenario` with `threads` workers (0: all cores).
std::vector<LinkSweepPoint> run_link_sweep(const Scenario& scenario, int threads);
/// {"case": N, "points": [...]} with the ideal link's MSSE for reference.
std::string link_sweep_json(int case_number, const std::vector<LinkSweepPoint>& points);

/// usv-sim link-sweep (registered in cli.cpp).
int command_link_sweep(int argc, char** argv);

}  // namespace usv::sim
