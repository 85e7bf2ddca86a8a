// usv-trace-case3: the first control steps of the article's case 3 with Method 1 (nmpc), every
// logged number in hexadecimal floating point (exact), so that a native and a cross-built run
// can be compared bit for bit (test cross_case3_matches_native, docs/cross.md).
//
//   usv-trace-case3 --write FILE [--steps N]     run and write the trace
//   usv-trace-case3 --compare FILE [--steps N]   run and compare with FILE (written elsewhere);
//                                                exit 0 when every number agrees to 1e-9 relative
//
// Relative means relative to the size of the quantity: a number of column j passes when
// |ours - theirs| <= 1e-9 * max over the run of |column j| (both runs). Quantities that are
// zero up to rounding (the leader's surge force while it sits on its bound, a roll rate near
// 0) differ by 1e-14 absolute between targets, which is 1e-9 of nothing; see docs/cross.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "nmpc_method.hpp"
#include "scenario.hpp"
#include "simulation.hpp"

namespace {

constexpr double kRelativeTolerance = 1e-9;

/// One line per control instant: t, then per vessel state, desired, tau, estimate; then d.
std::vector<std::vector<double>> trace(int steps) {
  usv::sim::Scenario scenario = *usv::sim::paper_case(3);
  scenario.duration_s = steps * scenario.period_s;
  usv::sim::NmpcMethod method;
  const usv::sim::RunResult run = usv::sim::run_simulation(scenario, method);
  std::vector<std::vector<double>> rows;
  for (const usv::sim::StepRecord& rec : run.records) {
    if (static_cast<int>(rows.size()) == steps) break;
    std::vector<double> row{rec.t_s};
    for (int i = 0; i < run.scenario.vessel_count(); ++i) {
      for (int k = 0; k < rec.state[i].size(); ++k) row.push_back(rec.state[i][k]);
      for (int k = 0; k < rec.desired[i].size(); ++k) row.push_back(rec.desired[i][k]);
      for (int k = 0; k < rec.tau[i].size(); ++k) row.push_back(rec.tau[i][k]);
      for (int k = 0; k < rec.estimate[i].size(); ++k) row.push_back(rec.estimate[i][k]);
    }
    for (int k = 0; k < rec.disturbance.size(); ++k) row.push_back(rec.disturbance[k]);
    rows.push_back(row);
  }
  return rows;
}

int usage() {
  std::fputs("usage: usv-trace-case3 {--write FILE | --compare FILE} [--steps N]\n", stderr);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string mode, path;
  int steps = 200;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string arg = argv[i];
    if (arg == "--write" || arg == "--compare") {
      mode = arg;
      path = argv[i + 1];
    } else if (arg == "--steps") {
      steps = std::atoi(argv[i + 1]);
    } else {
      return usage();
    }
  }
  if (mode.empty() || steps <= 0 || argc % 2 == 0) return usage();

  const std::vector<std::vector<double>> rows = trace(steps);
  if (static_cast<int>(rows.size()) != steps) {
    std::fprintf(stderr, "usv-trace-case3: the run logged %zu steps, expected %d\n", rows.size(), steps);
    return 1;
  }
  if (mode == "--write") {
    std::ofstream out(path);
    for (const auto& row : rows) {
      for (std::size_t k = 0; k < row.size(); ++k) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%s%a", k == 0 ? "" : " ", row[k]);
        out << buf;
      }
      out << '\n';
    }
    return out.good() ? 0 : 1;
  }

  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "usv-trace-case3: cannot read %s\n", path.c_str());
    return 1;
  }
  std::vector<std::vector<double>> theirs;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string field;
    std::vector<double> row;
    while (fields >> field) row.push_back(std::strtod(field.c_str(), nullptr));
    if (theirs.size() < rows.size() && row.size() != rows[theirs.size()].size()) {
      std::fprintf(stderr, "usv-trace-case3: line %zu of %s has %zu numbers, expected %zu\n", theirs.size() + 1,
                   path.c_str(), row.size(), rows[theirs.size()].size());
      return 1;
    }
    theirs.push_back(row);
  }
  if (theirs.size() != rows.size()) {
    std::fprintf(stderr, "usv-trace-case3: %s has %zu lines, expected %zu\n", path.c_str(), theirs.size(), rows.size());
    return 1;
  }
  const std::size_t columns = rows.front().size();
  std::vector<double> scale(columns, 0.0);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t k = 0; k < columns; ++k) {
      scale[k] = std::max({scale[k], std::fabs(rows[i][k]), std::fabs(theirs[i][k])});
    }
  }
  std::size_t compared = 0, identical = 0, beyond = 0, first_beyond_row = 0, first_beyond_column = 0;
  double max_relative = 0.0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t k = 0; k < columns; ++k) {
      const double diff = std::fabs(theirs[i][k] - rows[i][k]);
      ++compared;
      if (diff == 0.0) {
        ++identical;
        continue;
      }
      const double rel = diff / scale[k];
      max_relative = std::max(max_relative, rel);
      if (!(rel <= kRelativeTolerance)) {
        if (beyond == 0) {
          first_beyond_row = i;
          first_beyond_column = k;
        }
        ++beyond;
      }
    }
  }
  std::printf("usv-trace-case3: %zu steps, %zu numbers compared, %zu bit-identical, max relative difference %.3g "
              "(of each quantity's largest magnitude), %zu beyond %.0e\n",
              rows.size(), compared, identical, max_relative, beyond, kRelativeTolerance);
  if (beyond != 0) {
    std::fprintf(stderr, "usv-trace-case3: first difference beyond tolerance at step %zu, number %zu: %a here, %a in %s\n",
                 first_beyond_row, first_beyond_column + 1, rows[first_beyond_row][first_beyond_column],
                 theirs[first_beyond_row][first_beyond_column], path.c_str());
    return 1;
  }
  return 0;
}
