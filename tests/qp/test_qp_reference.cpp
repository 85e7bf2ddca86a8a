// The three reference sequences of shared/data/qp: every QP optimal and within 1e-6 (inf norm)
// of the stored reference solution, cold and warm-started alike.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "qp/qp_solver.hpp"
#include "qp_io.hpp"
#include "qp_reference_data.hpp"

namespace usv::qp::test {
namespace {

struct SequenceResult {
  int solves = 0;
  int optimal = 0;
  int within = 0;
  double worst_diff = 0.0;
  double worst_objective = 0.0;
  long iterations = 0;
};

template <int N, int M>
SequenceResult run_sequence(const std::vector<qp_io::QpRecord>& records, bool warm) {
  std::vector<QpProblem<N, M>> problems(records.size());
  for (std::size_t k = 0; k < records.size(); ++k) qp_io::to_problem<N, M>(records[k], problems[k]);
  auto solver = std::make_unique<QpSolver<N, M>>();
  SequenceResult res;
  for (std::size_t k = 0; k < problems.size(); ++k) {
    const QpStatus st = (warm && k > 0) ? solver->solve(problems[k], solver->working_set()) : solver->solve(problems[k]);
    ++res.solves;
    res.iterations += solver->iterations();
    if (st != QpStatus::kOptimal) continue;
    ++res.optimal;
    const double diff = (solver->x() - records[k].x_ref).template lpNorm<Eigen::Infinity>();
    res.worst_diff = std::max(res.worst_diff, diff);
    res.within += diff <= 1e-6 ? 1 : 0;
    const double fref = records[k].objective_ref;
    res.worst_objective = std::max(res.worst_objective, std::abs(solver->objective() - fref) / (1.0 + std::abs(fref)));
  }
  return res;
}

void check_sequence(const std::string& name, int expected_rows) {
  const std::string path = reference_file(name);
  if (path.empty()) GTEST_SKIP() << "reference data " << reference_dir() << "/" << name << " is absent";
  std::vector<qp_io::QpRecord> records;
  qp_io::QpSeqHeader header;
  std::string error;
  ASSERT_TRUE(qp_io::read_qpseq(path, header, records, error)) << error;
  ASSERT_EQ(header.n, 21);
  ASSERT_EQ(header.ms, 21);
  ASSERT_EQ(header.m - header.ms, expected_rows);
  ASSERT_EQ(records.size(), 1000U);
  for (const bool warm : {false, true}) {
    const SequenceResult r = expected_rows == 21 ? run_sequence<21, 21>(records, warm) : run_sequence<21, 35>(records, warm);
    EXPECT_EQ(r.optimal, 1000) << name << (warm ? " warm" : " cold");
    EXPECT_EQ(r.within, 1000) << name << (warm ? " warm" : " cold") << " worst |x - x_ref| " << r.worst_diff;
    EXPECT_LE(r.worst_objective, 1e-6) << name;
    // Warm starts must actually save work on these slowly varying sequences.
    if (warm) {
      EXPECT_LT(r.iterations, 5 * 1000) << name;
    }
  }
}

TEST(QpReference, BaseSequenceMatchesReferenceColdAndWarm) { check_sequence("qpseq_base_ltv.bin", 21); }
TEST(QpReference, FastSequenceMatchesReferenceColdAndWarm) { check_sequence("qpseq_fast_ltv.bin", 21); }
TEST(QpReference, State14SequenceMatchesReferenceColdAndWarm) { check_sequence("qpseq_state14_ltv.bin", 35); }

TEST(QpReference, CumulativeRowsAreRecognised) {
  const std::string path = reference_file("qpseq_base_ltv.bin");
  if (path.empty()) GTEST_SKIP() << "reference data " << reference_dir() << " is absent";
  std::vector<qp_io::QpRecord> records;
  qp_io::QpSeqHeader header;
  std::string error;
  ASSERT_TRUE(qp_io::read_qpseq(path, header, records, error)) << error;
  QpProblem<21, 21> qp;
  qp_io::to_problem<21, 21>(records[0], qp);
  QpSolver<21, 21> s;
  ASSERT_EQ(s.solve(qp), QpStatus::kOptimal);
  EXPECT_EQ(s.structured_rows(), 21);
}

}  // namespace
}  // namespace usv::qp::test
