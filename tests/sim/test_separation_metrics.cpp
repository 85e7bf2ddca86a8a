// How close the vessels came (sim_host/separation_metrics.hpp, docs/metrics.md "Separation"):
// against a closed form, against the timeseries.csv a run writes, and the sweep's starts.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "nmpc_method.hpp"
#include "result_files.hpp"
#include "separation_metrics.hpp"
#include "simulation.hpp"
#include "sweep.hpp"

namespace usv::sim {
namespace {

StepRecord at(double t_s, std::initializer_list<Eigen::Vector2d> positions) {
  StepRecord r;
  r.t_s = t_s;
  int i = 0;
  for (const Eigen::Vector2d& p : positions) {
    r.state[static_cast<std::size_t>(i)][kX] = p.x();
    r.state[static_cast<std::size_t>(i)][kY] = p.y();
    ++i;
  }
  return r;
}

TEST(SeparationMetrics, APassAtThreeMetresAgainstTheClosedForm) {
  // Vessel 1 passes vessel 0 on the line y = 3 at 1 m/s, closest (3 m) at t = 5 s; vessel 2 is far.
  // Closer than 3.5 m while |t - 5| < sqrt(3.5^2 - 3^2) = 1.803 s: t = 3.2 .. 6.8, 37 periods.
  std::vector<StepRecord> records;
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.1 * k;
    records.push_back(at(t, {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(t - 5.0, 3.0), Eigen::Vector2d(50.0, 50.0)}));
  }
  const SeparationMetrics m = compute_separation(records, 3, 0.1, 3.5);
  ASSERT_TRUE(m.min_m.has_value());
  EXPECT_NEAR(*m.min_m, 3.0, 1e-12);
  EXPECT_EQ(m.vessel_a, 0);
  EXPECT_EQ(m.vessel_b, 1);
  EXPECT_NEAR(m.at_s, 5.0, 1e-12);
  EXPECT_NEAR(m.time_below_s, 3.7, 1e-9);
  EXPECT_EQ(m.safe_distance_m, 3.5);
  // One vessel: nothing to measure.
  EXPECT_FALSE(compute_separation(records, 1, 0.1, 3.5).min_m.has_value());
}

/// Column `name` of a timeseries.csv text.
std::vector<double> column(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::istringstream header(line);
  std::string cell;
  int index = -1;
  for (int c = 0; std::getline(header, cell, ','); ++c) {
    if (cell == name) index = c;
  }
  EXPECT_GE(index, 0) << name;
  std::vector<double> out;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    for (int c = 0; std::getline(row, cell, ','); ++c) {
      if (c == index) out.push_back(std::stod(cell));
    }
  }
  return out;
}

TEST(SeparationMetrics, TheClosestApproachIsTheOneInTimeseriesCsv) {
  Scenario s = *paper_case(3);
  s.duration_s = 20.0;
  NmpcOptions options;
  options.observer_gains = ctl::observer_gains_scaled(kOursObserverGainScale);
  NmpcMethod method(options);
  const RunResult run = run_simulation(s, method);
  ASSERT_TRUE(run.separation.min_m.has_value());
  const std::string csv = timeseries_csv(run);
  double closest = 1e300;
  for (int a = 0; a < s.vessel_count(); ++a) {
    for (int b = a + 1; b < s.vessel_count(); ++b) {
      const std::vector<double> xa = column(csv, std::string(kVesselNames[a]) + "_x_m");
      const std::vector<double> ya = column(csv, std::string(kVesselNames[a]) + "_y_m");
      const std::vector<double> xb = column(csv, std::string(kVesselNames[b]) + "_x_m");
      const std::vector<double> yb = column(csv, std::string(kVesselNames[b]) + "_y_m");
      ASSERT_EQ(xa.size(), run.records.size());
      for (std::size_t k = 0; k < xa.size(); ++k) closest = std::min(closest, std::hypot(xa[k] - xb[k], ya[k] - yb[k]));
    }
  }
  // The file keeps 10 significant digits.
  EXPECT_NEAR(*run.separation.min_m, closest, 1e-8 * (1.0 + closest));
  EXPECT_EQ(run.separation.safe_distance_m, 2.5);
}

TEST(SweepStarts, NoTwoVesselsStartCloserThanTwiceTheSafeDistance) {
  for (int case_id = 1; case_id <= 3; ++case_id) {
    Scenario base = *paper_case(case_id);
    for (int followers : {2, 8}) {
      base.followers = followers;
      for (int j = 2; j < followers; ++j) {  // more vessels: slots further out, starts 10 m apart behind
        base.offsets_body_m[static_cast<std::size_t>(j)] = base.offsets_body_m[static_cast<std::size_t>(j % 2)] * (1 + j / 2);
        base.initial_states[static_cast<std::size_t>(j + 1)] = base.initial_states[static_cast<std::size_t>(j % 2 + 1)];
        base.initial_states[static_cast<std::size_t>(j + 1)][kX] -= 10.0 * (j / 2);
      }
      const double min_m = kMinStartSeparationM;
      EXPECT_EQ(min_m, 5.0);
      for (std::uint64_t seed : {7u, 11u}) {
        for (int index = 0; index < 200; ++index) {
          const SweepVariation v = sweep_variation(base, seed, index);
          const Scenario s = apply_variation(base, v);
          for (int a = 0; a < s.vessel_count(); ++a) {
            for (int b = a + 1; b < s.vessel_count(); ++b) {
              const double d = std::hypot(s.initial_states[static_cast<std::size_t>(a)][kX] - s.initial_states[static_cast<std::size_t>(b)][kX],
                                          s.initial_states[static_cast<std::size_t>(a)][kY] - s.initial_states[static_cast<std::size_t>(b)][kY]);
              EXPECT_GE(d, min_m) << "case " << case_id << " followers " << followers << " seed " << seed << " index "
                                  << index << " vessels " << a << ", " << b;
            }
          }
          // Deterministic: the same draw again.
          const SweepVariation again = sweep_variation(base, seed, index);
          for (int i = 0; i < s.vessel_count(); ++i) EXPECT_EQ(v.start_offset[static_cast<std::size_t>(i)], again.start_offset[static_cast<std::size_t>(i)]);
        }
      }
    }
  }
}

}  // namespace
}  // namespace usv::sim
