// usv-qp: solve every QP of a file with the project's QP solver, in order, and time it.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "qp/qp_solver.hpp"
#include "qp_io.hpp"

namespace {

using usv::qp::QpProblem;
using usv::qp::QpSettings;
using usv::qp::QpSolver;
using usv::qp::QpStatus;
using usv::qp_io::QpRecord;

constexpr int kGenericN = 60;   // capacity of the padded generic instantiation
constexpr int kGenericM = 120;

const char* const kUsage =
    "usage: usv-qp solve FILE [--warm] [--json] [--format auto|text|qpseq] [--check-reference[=TOL]]\n"
    "                         [--max-iter K] [--repeat R]\n"
    "       usv-qp --help\n";

const char* const kHelp =
    "Solves every QP of FILE in order with the project's dual active-set solver (control/qp)\n"
    "and prints, per QP, status, iterations, objective and solution, then the median, p99 and\n"
    "maximum solve time.\n"
    "\n"
    "  --warm              warm-start each QP from the previous QP's final working set\n"
    "  --json              one JSON object per QP and a final {\"summary\": {...}} line\n"
    "  --format F          text (the usv-qp text format), qpseq (binary QPSEQv1 reference\n"
    "                      sequences) or auto (default: qpseq when the file starts with its magic)\n"
    "  --check-reference[=TOL]\n"
    "                      compare each solution with the file's reference solution (qpseq xsol,\n"
    "                      text x_ref) in the infinity norm, default TOL 1e-6; a QP that is not\n"
    "                      optimal or differs fails; the verdict goes to stderr, exit status 1 on failure\n"
    "  --max-iter K        iteration cap per solve (default 1000)\n"
    "  --repeat R          solve the whole sequence R times (default 1; the warm chain wraps);\n"
    "                      timing covers every pass, printed results are those of the last pass\n"
    "\n"
    "Sizes n = 21 with m = 21 or 35 rows use exact instantiations; other sizes up to n = 60,\n"
    "m = 120 use a padded generic instantiation (correct, slower). Times are wall-clock time\n"
    "of the solve call alone (std::chrono::steady_clock), in microseconds.\n"
    "Exit status: 0 done, 1 reference check failed, 2 bad usage or input.\n";

struct Options {
  std::string file;
  bool warm = false;
  bool json = false;
  std::string format = "auto";
  bool check = false;
  double tol = 1e-6;
  int max_iter = 1000;
  int repeat = 1;
};

int usage_error(const std::string& message) {
  std::fprintf(stderr, "usv-qp: %s\n%s", message.c_str(), kUsage);
  return 2;
}

bool parse_positive_int(const char* s, int& out) {
  char* end = nullptr;
  const long v = std::strtol(s, &end, 10);
  if (end == s || *end != '\0' || v < 0 || v > 1000000) return false;
  out = static_cast<int>(v);
  return true;
}

void print_number(double v) {
  if (std::isfinite(v)) {
    std::printf("%.17g", v);
  } else {
    std::printf("null");
  }
}

struct Outcome {
  QpStatus status = QpStatus::kInvalid;
  int iterations = 0;
  double objective = 0.0;
  std::vector<double> x;
};

double percentile(std::vector<double> sorted_us, double q) {
  if (sorted_us.empty()) return 0.0;
  std::sort(sorted_us.begin(), sorted_us.end());
  if (q == 0.5) {
    const std::size_t n = sorted_us.size();
    return n % 2 == 1 ? sorted_us[n / 2] : 0.5 * (sorted_us[n / 2 - 1] + sorted_us[n / 2]);
  }
  const double rank = std::ceil(q * static_cast<double>(sorted_us.size()));
  std::size_t idx = rank < 1.0 ? 0 : static_cast<std::size_t>(rank) - 1;
  if (idx >= sorted_us.size()) idx = sorted_us.size() - 1;
  return sorted_us[idx];
}

template <int N, int M>
int run(const std::vector<QpRecord>& records, const Options& opt) {
  std::vector<QpProblem<N, M>> problems(records.size());
  for (std::size_t k = 0; k < records.size(); ++k) usv::qp_io::to_problem<N, M>(records[k], problems[k]);
  auto solver = std::make_unique<QpSolver<N, M>>();
  QpSettings settings;
  settings.max_iterations = opt.max_iter;
  std::vector<double> times_us;
  times_us.reserve(records.size() * static_cast<std::size_t>(opt.repeat));
  std::vector<Outcome> outcomes(records.size());
  for (auto& o : outcomes) o.x.resize(static_cast<std::size_t>(records.empty() ? 0 : records[0].n));
  bool first = true;
  for (int pass = 0; pass < opt.repeat; ++pass) {
    for (std::size_t k = 0; k < problems.size(); ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const QpStatus st = (opt.warm && !first) ? solver->solve(problems[k], solver->working_set(), settings)
                                               : solver->solve(problems[k], settings);
      const auto t1 = std::chrono::steady_clock::now();
      first = false;
      times_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      Outcome& o = outcomes[k];
      o.status = st;
      o.iterations = solver->iterations();
      o.objective = solver->objective();
      for (std::size_t i = 0; i < o.x.size(); ++i) o.x[i] = solver->x()(static_cast<Eigen::Index>(i));
    }
  }
  int optimal = 0;
  int checked_ok = 0;
  double worst_diff = 0.0;
  for (std::size_t k = 0; k < outcomes.size(); ++k) {
    const Outcome& o = outcomes[k];
    optimal += o.status == QpStatus::kOptimal ? 1 : 0;
    if (opt.check) {
      double diff = 0.0;
      for (std::size_t i = 0; i < o.x.size(); ++i)
        diff = std::max(diff, std::abs(o.x[i] - records[k].x_ref(static_cast<Eigen::Index>(i))));
      if (o.status == QpStatus::kOptimal && diff <= opt.tol) {
        ++checked_ok;
      } else {
        std::fprintf(stderr, "usv-qp: QP %zu: status %s, |x - x_ref|_inf = %.3g\n", k, usv::qp::to_string(o.status),
                     diff);
      }
      worst_diff = std::max(worst_diff, diff);
    }
    if (opt.json) {
      std::printf("{\"status\": \"%s\", \"iterations\": %d, \"objective\": ", usv::qp::to_string(o.status),
                  o.iterations);
      print_number(o.objective);
      std::printf(", \"x\": [");
      for (std::size_t i = 0; i < o.x.size(); ++i) {
        if (i > 0) std::printf(", ");
        print_number(o.x[i]);
      }
      std::printf("]}\n");
    } else {
      std::printf("qp %zu: %s, iterations %d, objective %.12g, x = [", k, usv::qp::to_string(o.status), o.iterations,
                  o.objective);
      for (std::size_t i = 0; i < o.x.size(); ++i) std::printf(i > 0 ? " %.10g" : "%.10g", o.x[i]);
      std::printf("]\n");
    }
  }
  const double median = percentile(times_us, 0.5);
  const double p99 = percentile(times_us, 0.99);
  const double max = times_us.empty() ? 0.0 : *std::max_element(times_us.begin(), times_us.end());
  if (opt.json) {
    std::printf("{\"summary\": {\"solves\": %zu, \"optimal\": %d, \"median_us\": %.3f, \"p99_us\": %.3f, \"max_us\": %.3f}}\n",
                times_us.size(), optimal * opt.repeat, median, p99, max);
  } else {
    std::printf("solves %zu, optimal %d, median %.3f us, p99 %.3f us, max %.3f us\n", times_us.size(),
                optimal * opt.repeat, median, p99, max);
  }
  std::fflush(stdout);
  if (opt.check) {
    std::fprintf(stderr, "usv-qp: reference check: %d of %zu within %.3g (largest difference %.3g)\n", checked_ok,
                 outcomes.size(), opt.tol, worst_diff);
    if (checked_ok != static_cast<int>(outcomes.size())) return 1;
  }
  return 0;
}

bool starts_with_qpseq_magic(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  return in.read(magic, 8) && std::memcmp(magic, "QPSEQv1\0", 8) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage_error("missing command");
  const std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    std::printf("%s\n%s", kUsage, kHelp);
    return 0;
  }
  if (cmd != "solve") return usage_error("unknown command '" + cmd + "' (expected 'solve')");
  Options opt;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) return nullptr;
      (void)name;
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::printf("%s\n%s", kUsage, kHelp);
      return 0;
    } else if (a == "--warm") {
      opt.warm = true;
    } else if (a == "--json") {
      opt.json = true;
    } else if (a == "--format") {
      const char* v = value("--format");
      if (v == nullptr) return usage_error("--format needs a value: text, qpseq or auto");
      opt.format = v;
      if (opt.format != "text" && opt.format != "qpseq" && opt.format != "auto")
        return usage_error("unknown format '" + opt.format + "' (expected text, qpseq or auto)");
    } else if (a == "--check-reference") {
      opt.check = true;
    } else if (a.rfind("--check-reference=", 0) == 0) {
      opt.check = true;
      char* end = nullptr;
      const std::string v = a.substr(std::strlen("--check-reference="));
      opt.tol = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !(opt.tol >= 0.0)) return usage_error("bad tolerance in '" + a + "'");
    } else if (a == "--max-iter") {
      const char* v = value("--max-iter");
      if (v == nullptr || !parse_positive_int(v, opt.max_iter)) return usage_error("--max-iter needs an integer >= 0");
    } else if (a == "--repeat") {
      const char* v = value("--repeat");
      if (v == nullptr || !parse_positive_int(v, opt.repeat) || opt.repeat < 1)
        return usage_error("--repeat needs an integer >= 1");
    } else if (!a.empty() && a[0] == '-') {
      return usage_error("unknown option '" + a + "'");
    } else if (opt.file.empty()) {
      opt.file = a;
    } else {
      return usage_error("more than one FILE ('" + opt.file + "' and '" + a + "')");
    }
  }
  if (opt.file.empty()) return usage_error("missing FILE");
  {
    std::ifstream probe(opt.file);
    if (!probe) return usage_error("cannot open '" + opt.file + "'");
  }
  std::string format = opt.format;
  if (format == "auto") format = starts_with_qpseq_magic(opt.file) ? "qpseq" : "text";
  std::vector<QpRecord> records;
  std::string error;
  if (format == "qpseq") {
    usv::qp_io::QpSeqHeader header;
    if (!usv::qp_io::read_qpseq(opt.file, header, records, error)) return usage_error(error);
  } else {
    std::ifstream in(opt.file);
    if (!usv::qp_io::read_qp_text(in, records, error)) return usage_error("'" + opt.file + "': " + error);
  }
  if (records.empty()) return usage_error("'" + opt.file + "' holds no QP");
  const int n = records[0].n;
  const int m = records[0].m;
  for (std::size_t k = 0; k < records.size(); ++k) {
    if (records[k].n != n || records[k].m != m) {
      return usage_error("record " + std::to_string(k) + " has n=" + std::to_string(records[k].n) + " m=" +
                         std::to_string(records[k].m) + " but record 0 has n=" + std::to_string(n) +
                         " m=" + std::to_string(m) + " (one size per file)");
    }
    if (opt.check && !records[k].has_reference)
      return usage_error("--check-reference: record " + std::to_string(k) + " has no reference solution (x_ref)");
  }
  if (n == 21 && m == 21) return run<21, 21>(records, opt);
  if (n == 21 && m == 35) return run<21, 35>(records, opt);
  if (n <= kGenericN && m <= kGenericM) return run<kGenericN, kGenericM>(records, opt);
  return usage_error("QP size n=" + std::to_string(n) + " m=" + std::to_string(m) +
                     " is not supported (n <= 60 and m <= 120)");
}
