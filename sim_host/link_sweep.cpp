#include "link_sweep.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "cli_common.hpp"
#include "formation_method.hpp"
#include "plotting.hpp"
#include "result_files.hpp"
#include "simulation.hpp"

namespace usv::sim {

namespace {

constexpr const char* kLinkSweepUsage =
    "usage: usv-sim link-sweep {--case {1|2|3} | --scenario FILE} [--json] [--out DIR] [--threads T] [--no-plots]\n"
    "\n"
    "  The link-quality curve (docs/link.md): one offline nmpc run per link quality, one-way delay\n"
    "  0, 0.05, 0.1, 0.2, 0.5 and 1 s against loss 0, 10, 30 and 50 %, independent and in bursts\n"
    "  (mean burst length 5 datagrams); every datagram through the authenticated fleet link, the\n"
    "  followers extrapolating the last trajectory they have, holding course past 1 s and in\n"
    "  failsafe past 5 s. Writes link_sweep.json and link_sweep.png to DIR (default\n"
    "  results/link_sweep) and prints a table, or the JSON with --json.\n"
    "  --threads T    worker threads (default: all cores)\n"
    "  --no-plots     write the data only\n";

constexpr double kDelaysS[] = {0.0, 0.05, 0.1, 0.2, 0.5, 1.0};
constexpr double kLosses[] = {0.0, 0.1, 0.3, 0.5};

LinkSweepPoint run_point(const Scenario& scenario, LinkSweepPoint p) {
  MethodOptions options;
  hal::LinkImpairment link;
  link.delay_s = p.delay_s;
  if (p.burst) {
    link.burst = *hal::gilbert_elliott_from(p.loss, kLinkSweepBurstLength);
  } else {
    link.loss_probability = p.loss;
  }
  options.link = link;
  options.link_spec = "sweep";
  std::unique_ptr<FormationMethod> method = make_method("nmpc", options);
  const RunResult run = run_simulation(scenario, *method);
  p.diverged = run.diverged;
  p.converged = !run.diverged;
  for (int j = 1; j < scenario.vessel_count(); ++j) {
    const VesselMetrics& m = run.metrics[static_cast<std::size_t>(j)];
    p.followers_msse_m.push_back(m.msse_m);
    p.followers_convergence_s.push_back(m.converged && m.convergence_s ? *m.convergence_s : -1.0);
    p.converged = p.converged && m.converged;
  }
  return p;
}

std::string number_list(const std::vector<double>& v, const char* format) {
  std::string s = "[";
  char buf[32];
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::snprintf(buf, sizeof buf, format, v[i]);
    s += (i == 0 ? "" : ", ") + std::string(buf);
  }
  return s + "]";
}

}  // namespace

std::vector<LinkSweepPoint> link_sweep_grid() {
  std::vector<LinkSweepPoint> grid;
  for (const double delay : kDelaysS) {
    for (const double loss : kLosses) {
      for (const bool burst : {false, true}) {
        if (loss == 0.0 && burst) continue;
        LinkSweepPoint p;
        p.delay_s = delay;
        p.loss = loss;
        p.burst = burst;
        grid.push_back(p);
      }
    }
  }
  return grid;
}

std::vector<LinkSweepPoint> run_link_sweep(const Scenario& scenario, int threads) {
  std::vector<LinkSweepPoint> points = link_sweep_grid();
  const int workers =
      std::max(1, threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> pool;
  for (int w = 0; w < workers; ++w) {
    pool.emplace_back([&] {
      for (std::size_t i = next++; i < points.size(); i = next++) points[i] = run_point(scenario, points[i]);
    });
  }
  for (std::thread& t : pool) t.join();
  return points;
}

std::string link_sweep_json(int case_number, const std::vector<LinkSweepPoint>& points) {
  std::string s = "{\"case\": " + std::to_string(case_number) + ", \"burst_length\": 5, \"points\": [";
  char buf[160];
  for (std::size_t i = 0; i < points.size(); ++i) {
    const LinkSweepPoint& p = points[i];
    std::snprintf(buf, sizeof buf, "%s{\"delay_s\": %.6g, \"loss\": %.6g, \"burst\": %s, \"converged\": %s, ",
                  i == 0 ? "" : ", ", p.delay_s, p.loss, p.burst ? "true" : "false", p.converged ? "true" : "false");
    s += buf;
    s += "\"followers_msse_m\": " + number_list(p.followers_msse_m, "%.6g") +
         ", \"followers_convergence_s\": " + number_list(p.followers_convergence_s, "%.6g") + "}";
  }
  return s + "]}\n";
}

int command_link_sweep(int argc, char** argv) {
  Options opts;
  if (auto err = parse_options(argc, argv, 2, {"--case", "--scenario", "--out", "--threads"},
                               {"--help", "-h", "--json", "--no-plots"}, opts)) {
    return usage_error(*err, kLinkSweepUsage);
  }
  if (opts.has("--help") || opts.has("-h")) {
    std::fputs(kLinkSweepUsage, stdout);
    return 0;
  }
  Scenario scenario;
  if (const int rc = scenario_from_options(opts, scenario, kLinkSweepUsage)) return rc;
  long threads = 0;
  if (opts.has("--threads")) {
    if (auto err = parse_count("--threads", opts.values.at("--threads"), bounds::kThreads, threads)) {
      return value_error(*err);
    }
  }
  const std::filesystem::path out_dir = opts.has("--out") ? opts.values.at("--out") : "results/link_sweep";
  std::string error;
  if (!prepare_output_dir(out_dir, error)) return value_error(error);
  const std::vector<LinkSweepPoint> points = run_link_sweep(scenario, static_cast<int>(threads));
  const std::string json = link_sweep_json(scenario.case_id, points);
  {
    std::ofstream f(out_dir / "link_sweep.json", std::ios::binary);
    f << json;
    if (!f) {
      std::fprintf(stderr, "usv-sim: cannot write %s\n", (out_dir / "link_sweep.json").c_str());
      return 1;
    }
  }
  if (opts.has("--json")) {
    std::fputs(json.c_str(), stdout);
  } else {
    std::printf("case %d: delay_s loss burst converged followers' MSSE (m)\n", scenario.case_id);
    for (const LinkSweepPoint& p : points) {
      std::printf("  %5.2f %4.0f%% %-5s %-3s %s\n", p.delay_s, 100.0 * p.loss, p.burst ? "burst" : "indep",
                  p.converged ? "yes" : "NO", number_list(p.followers_msse_m, "%.4f").c_str());
    }
  }
  if (!opts.has("--no-plots")) {
    std::string message;
    if (!plot_paper_results(out_dir, message)) std::fprintf(stderr, "usv-sim: %s\n", message.c_str());
  }
  return 0;
}

}  // namespace usv::sim
