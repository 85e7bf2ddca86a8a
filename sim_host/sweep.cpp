#include "sweep.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <random>
#include <thread>

#include "common/angles.hpp"
#include "formation_method.hpp"

namespace usv::sim {

double separation_start_m(const Scenario& base) { return 2.0 * safe_distance_m(base); }

SweepVariation sweep_variation(const Scenario& base, std::uint64_t seed, int index) {
  // One generator per run, seeded from (seed, index), so runs do not depend on each other.
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(index)};
  std::mt19937_64 rng(seq);
  std::uniform_real_distribution<double> position(-10.0, 10.0);
  std::uniform_real_distribution<double> heading(-kPi, kPi);
  std::uniform_real_distribution<double> scale(0.0, 1.5);
  std::uniform_int_distribution<int> period(0, 2);
  std::uniform_int_distribution<int> coin(0, 1);
  SweepVariation v;
  const auto draw_start = [&]() { return Eigen::Vector3d(position(rng), position(rng), heading(rng)); };
  // The three-vessel draws first and in their old order, so a seed gives the same runs as before
  // fleets of any size existed; the starts of vessels 3 .. 8 come after.
  for (std::size_t i = 0; i < 3; ++i) v.start_offset[i] = draw_start();
  v.disturbance_scale = scale(rng);
  constexpr std::array<double, 3> kPeriods = {0.05, 0.1, 0.2};
  v.period_s = kPeriods[static_cast<std::size_t>(period(rng))];
  v.mirrored = coin(rng) == 1;
  for (std::size_t i = 3; i < v.start_offset.size(); ++i) v.start_offset[i] = draw_start();
  // Starts too close to an earlier vessel are drawn again (bounded: the +-10 m square around a
  // slot leaves room for nine vessels 5 m apart many times over; the last draw stands).
  const double min_m = separation_start_m(base);
  const auto start_of = [&](int i) {
    return Eigen::Vector2d(base.initial_states[static_cast<std::size_t>(i)][kX] + v.start_offset[static_cast<std::size_t>(i)].x(),
                           base.initial_states[static_cast<std::size_t>(i)][kY] + v.start_offset[static_cast<std::size_t>(i)].y());
  };
  for (int i = 1; i < base.vessel_count(); ++i) {
    for (int attempt = 0; attempt < 1000; ++attempt) {
      bool clear = true;
      for (int j = 0; j < i && clear; ++j) clear = (start_of(i) - start_of(j)).norm() >= min_m;
      if (clear) break;
      const double psi = v.start_offset[static_cast<std::size_t>(i)].z();
      v.start_offset[static_cast<std::size_t>(i)] = Eigen::Vector3d(position(rng), position(rng), psi);
    }
  }
  return v;
}

Scenario apply_variation(Scenario s, const SweepVariation& v) {
  for (int i = 0; i < s.vessel_count(); ++i) {
    s.initial_states[i][kX] += v.start_offset[i].x();
    s.initial_states[i][kY] += v.start_offset[i].y();
    s.initial_states[i][kPsi] += v.start_offset[i].z();
  }
  s.disturbance.scale = v.disturbance_scale;
  s.period_s = v.period_s;
  if (v.mirrored) {
    for (Eigen::Vector2d& offset : s.offsets_body_m) offset.y() = -offset.y();
    if (s.reconfigure) {
      for (Eigen::Vector2d& offset : s.reconfigure->offsets_body_m) offset.y() = -offset.y();
    }
  }
  return s;
}

std::vector<SweepRun> run_sweep(const Scenario& base, const std::string& method, std::uint64_t seed, int runs,
                                int threads, const MethodOptions& options) {
  std::vector<SweepRun> out(static_cast<std::size_t>(std::max(runs, 0)));
  int workers = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  workers = std::min(workers, std::max(runs, 1));
  std::atomic<int> next{0};
  const auto work = [&]() {
    for (int i = next.fetch_add(1); i < runs; i = next.fetch_add(1)) {
      const Scenario s = apply_variation(base, sweep_variation(base, seed, i));
      MethodOptions run_options = options;
      run_options.link_seed = sweep_link_seed(options.link_seed, i);
      // Run i's sensors draw their own sequence, as its link does.
      if (run_options.sensing) run_options.sensing->seed = sweep_link_seed(options.sensing->seed, i);
      std::unique_ptr<FormationMethod> m = make_method(method, run_options);
      const RunResult r = run_simulation(s, *m);
      SweepRun& run = out[static_cast<std::size_t>(i)];
      run.index = i;
      run.diverged = r.diverged;
      run.all_converged = !r.diverged;
      run.vessel_count = s.vessel_count();
      run.min_separation_m = r.separation.min_m.value_or(std::nan(""));
      for (int v = 0; v < run.vessel_count; ++v) {
        run.msse_m[v] = r.metrics[v].msse_m;
        run.all_converged = run.all_converged && r.metrics[v].converged;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  return out;
}

namespace {
double percentile(std::vector<double> x, double q) {
  if (x.empty()) return std::nan("");
  std::sort(x.begin(), x.end());
  const double pos = q * static_cast<double>(x.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, x.size() - 1);
  return x[lo] + (pos - static_cast<double>(lo)) * (x[hi] - x[lo]);
}
std::string num(double x) {
  if (!std::isfinite(x)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}
}  // namespace

std::string sweep_summary_json(int case_id, const std::string& method, std::uint64_t seed, double safe_distance_m,
                               const std::vector<SweepRun>& runs, const std::string& sensors) {
  int converged = 0;
  std::string failures;
  for (const SweepRun& r : runs) {
    if (r.all_converged) {
      ++converged;
    } else {
      failures += (failures.empty() ? "" : ", ") + std::to_string(r.index);
    }
  }
  const double fraction = runs.empty() ? 0.0 : static_cast<double>(converged) / static_cast<double>(runs.size());
  std::string out = "{\"case\": " + std::to_string(case_id) + ", \"method\": \"" + method +
                    "\", \"sensors\": \"" + sensors + "\", \"seed\": " + std::to_string(seed) + ", \"runs\": " + std::to_string(runs.size()) +
                    ", \"converged_runs\": " + std::to_string(converged) + ", \"converged_fraction\": " + num(fraction) +
                    ", \"msse_m\": {";
  const int vessels = runs.empty() ? 0 : runs.front().vessel_count;
  for (int v = 0; v < vessels; ++v) {
    std::vector<double> x;
    for (const SweepRun& r : runs) x.push_back(r.msse_m[v]);
    out += std::string(v == 0 ? "" : ", ") + "\"" + kVesselNames[v] + "\": {\"p50\": " + num(percentile(x, 0.5)) +
           ", \"p90\": " + num(percentile(x, 0.9)) + ", \"p99\": " + num(percentile(x, 0.99)) +
           ", \"max\": " + num(percentile(x, 1.0)) + "}";
  }
  // How close two vessels came, over the campaign (docs/sweep.md).
  std::vector<double> closest;
  int below = 0;
  for (const SweepRun& r : runs) {
    if (!std::isfinite(r.min_separation_m)) continue;
    closest.push_back(r.min_separation_m);
    below += r.min_separation_m < safe_distance_m ? 1 : 0;
  }
  out += "}, \"separation\": {\"safe_distance_m\": " + num(safe_distance_m) +
         ", \"min_m\": " + num(percentile(closest, 0.0)) + ", \"p01_m\": " + num(percentile(closest, 0.01)) +
         ", \"runs_below_safe\": " + std::to_string(below) + "}";
  return out + ", \"failed_runs\": [" + failures + "]}";
}

}  // namespace usv::sim
