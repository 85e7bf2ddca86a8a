#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "formation_method.hpp"
#include "scenario.hpp"
#include "simulation.hpp"

namespace usv::sim {

/// One randomized variation of a case (docs/sweep.md): initial positions within +-10 m and
/// headings within +-pi of the nominal, disturbance scale in [0, 1.5], control period from
/// {0.05, 0.1, 0.2} s, and the formation offsets mirrored or not.
struct SweepVariation {
  std::array<Eigen::Vector3d, kMaxVessels> start_offset;  ///< dx (m), dy (m), psi (rad) per vessel
  double disturbance_scale = 1.0;
  double period_s = 0.1;
  bool mirrored = false;
};

/// The variation number `index` of the campaign `seed` on `base`: deterministic, independent of
/// the others (so a job list can recreate any single run). No two vessels start closer than
/// twice the safe distance (separation_start_m): a vessel's start is drawn again, from the same
/// stream, until it is that far from every vessel before it.
SweepVariation sweep_variation(const Scenario& base, std::uint64_t seed, int index);

/// Twice the scenario's safe distance (safe_distance_m: separation_m, 2.5 m when the rows are off).
double separation_start_m(const Scenario& base);

/// `scenario` with the variation applied.
Scenario apply_variation(Scenario scenario, const SweepVariation& variation);

/// Outcome of one run of the campaign.
struct SweepRun {
  int index = 0;
  bool all_converged = false;
  bool diverged = false;
  int vessel_count = 0;                  ///< the scenario's vessels (the same in every run)
  std::array<double, kMaxVessels> msse_m{};
  double min_separation_m = 0.0;         ///< the closest approach of two vessels (metrics.json)
};

/// Runs `runs` variations of `base` with `method` on `threads` threads (0: all cores).
std::vector<SweepRun> run_sweep(const Scenario& base, const std::string& method, std::uint64_t seed, int runs,
                                int threads, const MethodOptions& options = {});

/// The link sequence of run `index` of a sweep with `--link-seed seed`: runs see independent
/// impairments, and `sweep --emit-jobs` prints each run's.
inline std::uint64_t sweep_link_seed(std::uint64_t seed, int index) { return seed + static_cast<std::uint64_t>(index); }

/// The campaign summary as JSON: runs, converged_fraction, msse_m percentiles per vessel, the
/// closest approaches against safe_distance_m (separation), failures.
std::string sweep_summary_json(int case_id, const std::string& method, std::uint64_t seed, double safe_distance_m,
                               const std::vector<SweepRun>& runs, const std::string& sensors = "ideal");

}  // namespace usv::sim
