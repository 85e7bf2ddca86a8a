#include "result_files.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <system_error>

#include "article_reference.hpp"

namespace usv::sim {

namespace {

constexpr std::array<const char*, kStateDim> kStateColumns = {"x_m",     "y_m",     "phi_rad",  "psi_rad",
                                                              "u_mps",   "v_mps",   "p_radps",  "r_radps"};
constexpr std::array<const char*, kStateDim> kDesiredColumns = {"xd_m",   "yd_m",   "phid_rad",  "psid_rad",
                                                                "ud_mps", "vd_mps", "pd_radps",  "rd_radps"};
constexpr std::array<const char*, kInputDim> kInputColumns = {"tau_u_n", "tau_p_nm", "tau_r_nm"};
constexpr std::array<const char*, kDisturbanceDim> kDisturbanceColumns = {"d_u_n", "d_v_n", "d_p_nm", "d_r_nm"};
constexpr std::array<const char*, kDisturbanceDim> kEstimateColumns = {"dhat_u_n", "dhat_v_n", "dhat_p_nm",
                                                                       "dhat_r_nm"};

std::string number(double x) {
  if (!std::isfinite(x)) {
    return "nan";
  }
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

std::string json_number(double x) { return std::isfinite(x) ? number(x) : "null"; }

std::string json_optional(const std::optional<double>& x) { return x ? json_number(*x) : "null"; }

std::string fixed(const std::optional<double>& x, int decimals) {
  if (!x || !std::isfinite(*x)) {
    return "-";
  }
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, *x);
  return buf;
}

/// ", \"observer_rms_error\": {vessel: [u, v, p, r]}" over t >= 10 s, or "" without an estimate.
std::string observer_error_json(const RunResult& run) {
  if (!run.has_estimate) {
    return "";
  }
  std::string out = ", \"observer_rms_error\": {";
  for (int i = 0; i < run.scenario.vessel_count(); ++i) {
    Disturbance sum_sq = Disturbance::Zero();
    long n = 0;
    for (const StepRecord& rec : run.records) {
      if (rec.t_s >= 10.0) {
        sum_sq += (rec.estimate[i] - rec.disturbance).cwiseAbs2();
        ++n;
      }
    }
    out += std::string(i == 0 ? "" : ", ") + "\"" + kVesselNames[i] + "\": [";
    for (int c = 0; c < kDisturbanceDim; ++c) {
      out += std::string(c == 0 ? "" : ", ") + json_number(n > 0 ? std::sqrt(sum_sq[c] / static_cast<double>(n)) : std::nan(""));
    }
    out += "]";
  }
  return out + "}";
}

}  // namespace

std::string timeseries_csv(const RunResult& run) {
  const int n = run.scenario.vessel_count();
  std::string out = "t_s";
  for (int i = 0; i < n; ++i) {
    const std::string prefix = std::string(",") + kVesselNames[i] + "_";
    for (const char* c : kStateColumns) out += prefix + c;
    for (const char* c : kDesiredColumns) out += prefix + c;
    for (const char* c : kInputColumns) out += prefix + c;
    for (const char* c : kDisturbanceColumns) out += prefix + c;
    if (run.has_estimate) {
      for (const char* c : kEstimateColumns) out += prefix + c;
    }
    out += prefix + "ref_x_m" + prefix + "ref_y_m" + prefix + "error_m";
  }
  out += '\n';
  for (const StepRecord& rec : run.records) {
    out += number(rec.t_s);
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < kStateDim; ++c) out += ',' + number(rec.state[i][c]);
      for (int c = 0; c < kStateDim; ++c) out += ',' + number(rec.desired[i][c]);
      for (int c = 0; c < kInputDim; ++c) out += ',' + number(rec.tau[i][c]);
      for (int c = 0; c < kDisturbanceDim; ++c) out += ',' + number(rec.disturbance[c]);
      if (run.has_estimate) {
        for (int c = 0; c < kDisturbanceDim; ++c) out += ',' + number(rec.estimate[i][c]);
      }
      out += ',' + number(rec.metric_reference_m[i].x()) + ',' + number(rec.metric_reference_m[i].y()) + ',' +
             number(rec.error_m[i]);
    }
    out += '\n';
  }
  return out;
}

namespace {

/// min_separation_m with its pair and time (null with one vessel), the safe distance, the time below it.
std::string separation_json(const SeparationMetrics& s) {
  std::string out = ", \"min_separation_m\": " + json_optional(s.min_m);
  if (s.min_m) {
    out += std::string(", \"min_separation_pair\": [\"") + kVesselNames[s.vessel_a] + "\", \"" + kVesselNames[s.vessel_b] +
           "\"], \"min_separation_at_s\": " + json_number(s.at_s);
  }
  return out + ", \"separation_safe_m\": " + json_number(s.safe_distance_m) +
         ", \"time_below_separation_s\": " + json_number(s.time_below_s);
}

}  // namespace

std::string run_metrics_json(const RunResult& run, int indent) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  std::string out = pad + "{\"case\": " + std::to_string(run.scenario.case_id) + ", \"method\": \"" + run.method +
                    "\", \"period_s\": " + json_number(run.scenario.period_s) +
                    ", \"duration_s\": " + json_number(run.scenario.duration_s) +
                    ", \"band_m\": " + json_number(run.scenario.band_m) +
                    ", \"substeps_per_period\": " + std::to_string(run.substeps_per_period) +
                    ", \"diverged\": " + (run.diverged ? "true" : "false") +
                    ", \"diverged_at_s\": " + json_optional(run.diverged_at_s) + run.method_metrics_json +
                    observer_error_json(run) + separation_json(run.separation) +
                    ", \"followers\": " + std::to_string(run.scenario.followers) +
                    ", \"vessels\": [";
  for (int i = 0; i < run.scenario.vessel_count(); ++i) {
    const VesselMetrics& m = run.metrics[i];
    out += std::string(i == 0 ? "" : ", ") + "\n" + pad + "  {\"name\": \"" + kVesselNames[i] +
           "\", \"msse_m\": " + json_number(m.msse_m) + ", \"rmse_m\": " + json_number(m.rmse_m) +
           ", \"convergence_s\": " + json_optional(m.convergence_s) +
           ", \"converged\": " + (m.converged ? "true" : "false") + ", \"overshoot_m\": " +
           json_optional(m.overshoot_m) + ", \"max_error_m\": " + json_number(m.max_error_m) +
           ", \"final_error_m\": " + json_number(m.final_error_m) + "}";
  }
  out += "\n" + pad + "]}";
  return out;
}

std::string runs_metrics_json(const std::vector<const RunResult*>& runs) {
  std::string out = "[\n";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    out += run_metrics_json(*runs[k], 2) + (k + 1 < runs.size() ? ",\n" : "\n");
  }
  out += "]\n";
  return out;
}

std::string paper_tables_markdown(const std::vector<const RunResult*>& runs) {
  std::string out =
      "# Our figures beside the article's Tables 3-5\n\n"
      "Metrics as defined in docs/metrics.md (band eps in the header of each table). \"ours\" is this run, "
      "\"art.\" the article. Method 1 = nmpc (QIH-MPC), Method 2 = pid. \"(nc)\": never converged; its MSSE is "
      "the mean error over the last 25 % of the run.\n";
  int last_case = -1;
  for (const RunResult* run : runs) {
    if (run->scenario.case_id != last_case) {
      last_case = run->scenario.case_id;
      char head[256];
      std::snprintf(head, sizeof head, "\n## Case %d (%s), %.0f s, h = %g s, eps = %g m\n\n", last_case,
                    run->scenario.title.c_str(), run->scenario.duration_s, run->scenario.period_s,
                    run->scenario.band_m);
      out += head;
      out += "| method | vessel | MSSE ours (m) | MSSE art. | RMSE ours (m) | RMSE art. | convergence ours (s) | "
             "conv. art. | overshoot ours (m) | overshoot art. |\n";
      out += "|---|---|---|---|---|---|---|---|---|---|\n";
    }
    for (int i = 0; i < run->scenario.vessel_count(); ++i) {
      const VesselMetrics& m = run->metrics[i];
      const auto art = article_figures(run->scenario.case_id, run->method, i);
      const auto a = [&art](double ArticleFigures::*field) -> std::optional<double> {
        return art ? std::optional<double>((*art).*field) : std::nullopt;
      };
      out += "| " + run->method + " | " + kVesselNames[i] + " | " + fixed(m.msse_m, 3) + (m.converged ? "" : " (nc)") +
             " | " + fixed(a(&ArticleFigures::msse_m), 3) + " | " + fixed(m.rmse_m, 3) + " | " +
             fixed(a(&ArticleFigures::rmse_m), 3) + " | " + fixed(m.convergence_s, 1) + " | " +
             fixed(a(&ArticleFigures::convergence_s), 1) + " | " + fixed(m.overshoot_m, 3) + " | " +
             fixed(a(&ArticleFigures::overshoot_m), 3) + " |\n";
    }
  }
  return out;
}

std::string metrics_table_text(const RunResult& run) {
  char line[256];
  std::snprintf(line, sizeof line, "case %d (%s), method %s, %.1f s, h = %g s, band %g m%s\n", run.scenario.case_id,
                run.scenario.title.c_str(), run.method.c_str(), run.scenario.duration_s, run.scenario.period_s,
                run.scenario.band_m, run.diverged ? "  DIVERGED" : "");
  std::string out = line;
  std::snprintf(line, sizeof line, "%-10s %9s %9s %12s %10s %10s\n", "vessel", "MSSE(m)", "RMSE(m)", "converge(s)",
                "overshoot", "max(m)");
  out += line;
  for (int i = 0; i < run.scenario.vessel_count(); ++i) {
    const VesselMetrics& m = run.metrics[i];
    const std::string conv = m.converged ? fixed(m.convergence_s, 1) : std::string("never");
    std::snprintf(line, sizeof line, "%-10s %9.4f %9.4f %12s %10s %10.3f\n", kVesselNames[i], m.msse_m, m.rmse_m,
                  conv.c_str(), fixed(m.overshoot_m, 4).c_str(), m.max_error_m);
    out += line;
  }
  return out;
}

bool write_file_atomically(const std::filesystem::path& path, const std::string& content, std::string& error) {
  const std::filesystem::path tmp = path.string() + ".partial";
  {
    std::ofstream file(tmp, std::ios::binary | std::ios::trunc);
    if (!file) {
      error = "cannot create " + tmp.string();
      return false;
    }
    file << content;
    file.flush();
    if (!file) {
      error = "cannot write " + tmp.string();
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    error = "cannot rename " + tmp.string() + " to " + path.string() + ": " + ec.message();
    std::filesystem::remove(tmp, ec);
    return false;
  }
  return true;
}

bool prepare_output_dir(const std::filesystem::path& dir, std::string& error) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec)) {
    error = "output path " + dir.string() + " exists and is not a folder";
    return false;
  }
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    error = "cannot create output folder " + dir.string() + ": " + ec.message();
    return false;
  }
  const std::filesystem::path probe = dir / ".usv-sim-write-probe";
  {
    std::ofstream file(probe);
    if (!file) {
      error = "output folder " + dir.string() + " is not writable";
      return false;
    }
  }
  std::filesystem::remove(probe, ec);
  return true;
}

}  // namespace usv::sim
