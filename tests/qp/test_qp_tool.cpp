// The usv-qp command, black box: help, usage errors (exit 2), text and qpseq files, JSON lines,
// and the reference check on the shared sequences.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "qp_io.hpp"
#include "qp_reference_data.hpp"
#include "qp_test_support.hpp"

namespace usv::qp::test {
namespace {

struct ToolRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

ToolRun run_tool(const std::string& args) {
  // Unique per process: CTest runs these cases in parallel.
  const std::string err_path = ::testing::TempDir() + "/usv_qp_stderr_" + std::to_string(::getpid()) + ".txt";
  const std::string cmd = std::string(USV_QP_TOOL) + " " + args + " 2>" + err_path;
  ToolRun r;
  std::FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  std::size_t got = 0;
  while ((got = std::fread(buf, 1, sizeof(buf), p)) > 0) r.out.append(buf, got);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = slurp(err_path);
  return r;
}

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}

// Numbers of the JSON array after `"key": [`.
std::vector<double> json_array(const std::string& line, const std::string& key) {
  std::vector<double> v;
  const std::size_t at = line.find("\"" + key + "\": [");
  if (at == std::string::npos) return v;
  const char* p = line.c_str() + at + key.size() + 5;
  while (*p != ']' && *p != '\0') {
    char* end = nullptr;
    v.push_back(std::strtod(p, &end));
    if (end == p) break;
    p = end;
    while (*p == ',' || *p == ' ') ++p;
  }
  return v;
}

double json_number(const std::string& line, const std::string& key) {
  const std::size_t at = line.find("\"" + key + "\": ");
  if (at == std::string::npos) return std::nan("");
  return std::strtod(line.c_str() + at + key.size() + 4, nullptr);
}

TEST(QpTool, HelpExitsZeroAndShowsUsage) {
  const ToolRun r = run_tool("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("usage: usv-qp solve FILE"), std::string::npos);
  EXPECT_NE(r.out.find("--warm"), std::string::npos);
}

TEST(QpTool, BadUsageExitsTwoWithOneLineErrorAndUsage) {
  const std::string missing = ::testing::TempDir() + "/no_such_file.qp";
  const struct {
    std::string args;
    std::string expect;
  } cases[] = {
      {"", "missing command"},
      {"frobnicate", "unknown command 'frobnicate'"},
      {"solve", "missing FILE"},
      {"solve " + missing, "cannot open"},
      {"solve x.qp --bogus", "unknown option '--bogus'"},
      {"solve x.qp --format xml", "unknown format 'xml'"},
      {"solve x.qp --max-iter -3", "--max-iter needs an integer"},
  };
  for (const auto& c : cases) {
    const ToolRun r = run_tool(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    const std::vector<std::string> err = lines(r.err);
    ASSERT_GE(err.size(), 2U) << c.args;
    EXPECT_EQ(err[0].rfind("usv-qp: ", 0), 0U) << err[0];
    EXPECT_NE(err[0].find(c.expect), std::string::npos) << err[0];
    EXPECT_EQ(err[1].rfind("usage: ", 0), 0U) << err[1];
    EXPECT_TRUE(r.out.empty()) << c.args;
  }
}

TEST(QpTool, MalformedTextFileExitsTwoNamingTheLine) {
  const std::string path = ::testing::TempDir() + "/usv_qp_bad.qp";
  std::ofstream(path) << "qp 2 0\nH\n1 0\n0 1\ng 1 oops\n";
  const ToolRun r = run_tool("solve " + path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("line 5: 'oops' is not a number"), std::string::npos) << r.err;
}

template <int N, int M>
void text_file_round_trip(const RandomOptions& opt, std::uint64_t seed, const std::string& extra_args) {
  std::mt19937_64 rng(seed);
  const std::string path = ::testing::TempDir() + "/usv_qp_tool_" + std::to_string(N) + "_" + std::to_string(M) + ".qp";
  std::vector<Eigen::Matrix<double, N, 1>> expect;
  std::vector<std::string> status;
  {
    std::ofstream out(path);
    qp_io::write_qp_text_header(out);
    QpSolver<N, M> s;
    for (int k = 0; k < 30; ++k) {
      QpProblem<N, M> qp;
      random_qp<N, M>(rng, opt, qp);
      if (k == 7) qp.lb(0) = qp.ub(0) + 1.0;  // one invalid record
      s.solve(qp);
      expect.push_back(s.x());
      status.emplace_back(to_string(s.status()));
      qp_io::QpRecord r = qp_io::to_record(qp);
      qp_io::write_qp_text(out, r);
    }
  }
  const ToolRun r = run_tool("solve " + path + " --json " + extra_args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> out = lines(r.out);
  ASSERT_EQ(out.size(), 31U);
  for (std::size_t k = 0; k < 30; ++k) {
    const std::string& l = out[k];
    EXPECT_EQ(l.rfind("{\"status\": \"" + status[k] + "\", \"iterations\": ", 0), 0U) << l;
    EXPECT_NE(l.find("\"objective\": "), std::string::npos);
    const std::vector<double> x = json_array(l, "x");
    ASSERT_EQ(x.size(), static_cast<std::size_t>(N)) << l;
    for (int i = 0; i < N; ++i) EXPECT_NEAR(x[static_cast<std::size_t>(i)], expect[k](i), 1e-9) << l;
  }
  EXPECT_NE(out[7].find("\"objective\": null"), std::string::npos) << out[7];
  const std::string& summary = out[30];
  EXPECT_EQ(summary.rfind("{\"summary\": {\"solves\": 30, \"optimal\": 29, \"median_us\": ", 0), 0U) << summary;
  EXPECT_NE(summary.find("\"p99_us\": "), std::string::npos);
  EXPECT_NE(summary.find("\"max_us\": "), std::string::npos);
  EXPECT_GE(json_number(summary, "max_us"), json_number(summary, "p99_us"));
  EXPECT_GE(json_number(summary, "p99_us"), json_number(summary, "median_us"));
}

TEST(QpTool, TextFileOfMpcShapeSolvesLikeTheLibrary) {
  RandomOptions opt;
  opt.rows = RowKind::kCumulative;
  opt.box_on_all = true;
  opt.equality_share = 0.0;
  text_file_round_trip<21, 21>(opt, 51, "");
  text_file_round_trip<21, 21>(opt, 52, "--warm");
}

TEST(QpTool, TextFileOfOtherSizeUsesTheGenericInstantiation) {
  RandomOptions opt;
  text_file_round_trip<7, 9>(opt, 53, "--warm --format text");
}

TEST(QpTool, ReferenceCheckPassesOnTheSharedSequences) {
  for (const char* name : {"qpseq_base_ltv.bin", "qpseq_fast_ltv.bin", "qpseq_state14_ltv.bin"}) {
    const std::string path = reference_file(name);
    if (path.empty()) GTEST_SKIP() << "reference data " << reference_dir() << "/" << name << " is absent";
    for (const char* warm : {"", " --warm"}) {
      const ToolRun r = run_tool("solve " + path + " --format qpseq --json --check-reference" + warm);
      EXPECT_EQ(r.exit_code, 0) << name << warm << ": " << r.err;
      const std::vector<std::string> out = lines(r.out);
      ASSERT_EQ(out.size(), 1001U);
      EXPECT_EQ(out[1000].rfind("{\"summary\": {\"solves\": 1000, \"optimal\": 1000, ", 0), 0U) << out[1000];
      EXPECT_NE(r.err.find("reference check: 1000 of 1000 within 1e-06"), std::string::npos) << r.err;
    }
  }
}

TEST(QpTool, ReferenceCheckFailsWhenTheReferenceIsWrong) {
  const std::string path = ::testing::TempDir() + "/usv_qp_wrong_ref.qp";
  {
    std::ofstream out(path);
    QpProblem<2, 1> qp;
    qp.H << 2, 0, 0, 2;
    qp.g << -2, -5;
    qp.lb << 0, 0;
    qp.ub << kInf, 1.5;
    qp.A << 1, 1;
    qp.ubA << 2;
    qp_io::QpRecord r = qp_io::to_record(qp);
    r.has_reference = true;
    r.x_ref = Eigen::Vector2d(0.5, 1.5);
    qp_io::write_qp_text(out, r);
    r.x_ref = Eigen::Vector2d(0.5, 1.5 + 1e-5);
    qp_io::write_qp_text(out, r);
  }
  const ToolRun r = run_tool("solve " + path + " --check-reference");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("QP 1: status optimal"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("reference check: 1 of 2"), std::string::npos) << r.err;
  const ToolRun loose = run_tool("solve " + path + " --check-reference=1e-4");
  EXPECT_EQ(loose.exit_code, 0) << loose.err;
}

}  // namespace
}  // namespace usv::qp::test
