// The text QP format: exact round trip, infinities, optional x_ref, and one-line errors.
#include <gtest/gtest.h>

#include <sstream>

#include "qp_io.hpp"
#include "qp_test_support.hpp"

namespace usv::qp::test {
namespace {

TEST(QpTextFormat, RoundTripIsBitExactIncludingInfinities) {
  std::mt19937_64 rng(3);
  RandomOptions opt;
  opt.infinite_share = 0.4;
  std::ostringstream out;
  qp_io::write_qp_text_header(out);
  std::vector<qp_io::QpRecord> written;
  for (int k = 0; k < 20; ++k) {
    QpProblem<5, 7> qp;
    random_qp<5, 7>(rng, opt, qp);
    qp_io::QpRecord r = qp_io::to_record(qp);
    if (k % 2 == 0) {
      r.has_reference = true;
      r.x_ref = Eigen::VectorXd::LinSpaced(5, -1.0 / 3.0, 1e-300);
    }
    qp_io::write_qp_text(out, r);
    written.push_back(r);
  }
  QpProblem<3, 0> no_rows;
  qp_io::write_qp_text(out, qp_io::to_record(no_rows));
  std::istringstream in(out.str());
  std::vector<qp_io::QpRecord> read;
  std::string error;
  ASSERT_TRUE(qp_io::read_qp_text(in, read, error)) << error;
  ASSERT_EQ(read.size(), 21U);
  for (std::size_t k = 0; k < written.size(); ++k) {
    const qp_io::QpRecord& a = written[k];
    const qp_io::QpRecord& b = read[k];
    ASSERT_EQ(b.n, 5);
    ASSERT_EQ(b.m, 7);
    EXPECT_TRUE(a.H == b.H);
    EXPECT_TRUE(a.g == b.g);
    EXPECT_TRUE(a.lb == b.lb);
    EXPECT_TRUE(a.ub == b.ub);
    EXPECT_TRUE(a.A == b.A);
    EXPECT_TRUE(a.lbA == b.lbA);
    EXPECT_TRUE(a.ubA == b.ubA);
    EXPECT_EQ(a.has_reference, b.has_reference);
    if (a.has_reference) {
      EXPECT_TRUE(a.x_ref == b.x_ref);
    }
  }
  EXPECT_EQ(read[20].n, 3);
  EXPECT_EQ(read[20].m, 0);
}

TEST(QpTextFormat, ReaderAcceptsTheDocumentedExample) {
  const char* text =
      "# two variables, one row\n"
      "qp 2 1\n"
      "H\n"
      "2 0\n"
      "0 2\n"
      "g -2 -5\n"
      "lb 0 0\n"
      "ub inf 1.5\n"
      "A\n"
      "1 1\n"
      "lbA -inf\n"
      "ubA 2\n"
      "end\n";
  std::istringstream in(text);
  std::vector<qp_io::QpRecord> read;
  std::string error;
  ASSERT_TRUE(qp_io::read_qp_text(in, read, error)) << error;
  ASSERT_EQ(read.size(), 1U);
  EXPECT_EQ(read[0].ub(0), kInf);
  EXPECT_EQ(read[0].lbA(0), -kInf);
  QpProblem<2, 1> qp;
  qp_io::to_problem<2, 1>(read[0], qp);
  QpSolver<2, 1> s;
  ASSERT_EQ(s.solve(qp), QpStatus::kOptimal);
  // min (x0 - 1)^2 + (x1 - 2.5)^2 - const, x0 + x1 <= 2, x1 <= 1.5 -> x = (0.5, 1.5),
  // multipliers 1 (row) and 1 (upper bound of x1).
  EXPECT_NEAR(s.x()(0), 0.5, 1e-12);
  EXPECT_NEAR(s.x()(1), 1.5, 1e-12);
  EXPECT_NEAR(s.row_multipliers()(0), 1.0, 1e-12);
  EXPECT_NEAR(s.bound_multipliers()(1), 1.0, 1e-12);
}

TEST(QpTextFormat, ErrorsNameTheProblemAndLine) {
  struct Case {
    const char* text;
    const char* expect;
  };
  const Case cases[] = {
      {"qp 2 0\nH\n1 0\n0 1\ng 1 x\n", "line 5: 'x' is not a number"},
      {"qp 2 0\nH\n1 0\n0 1\nh 1 1\n", "line 5: expected 'g', found 'h'"},
      {"QP 2 0\n", "line 1: expected 'qp'"},
      {"qp -1 0\n", "variable count"},
      {"qp 1 0\nH 1\ng 0\nlb 0\nub 1\nA\nlbA\nubA\n", "unexpected end of file"},
      {"qp 1 0\nH 1\ng 0\nlb 0\nub 1\nA\nlbA\nubA\nfin\n", "expected 'end', found 'fin'"},
      {"# nothing\n", "no QP record"},
  };
  for (const Case& c : cases) {
    std::istringstream in(c.text);
    std::vector<qp_io::QpRecord> read;
    std::string error;
    EXPECT_FALSE(qp_io::read_qp_text(in, read, error)) << c.text;
    EXPECT_NE(error.find(c.expect), std::string::npos) << "got: " << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }
}

TEST(QpSeqFormat, BadFilesAreRejectedWithOneLine) {
  const std::string dir = ::testing::TempDir();
  const std::string bad = dir + "/usv_qp_bad.bin";
  {
    std::FILE* f = std::fopen(bad.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fputs("NOTQPSEQ and some more bytes to pass the header length ......................................", f);
    std::fclose(f);
  }
  std::vector<qp_io::QpRecord> read;
  qp_io::QpSeqHeader header;
  std::string error;
  EXPECT_FALSE(qp_io::read_qpseq(bad, header, read, error));
  EXPECT_NE(error.find("bad magic"), std::string::npos) << error;
  EXPECT_FALSE(qp_io::read_qpseq(dir + "/does_not_exist.bin", header, read, error));
  EXPECT_NE(error.find("cannot open"), std::string::npos) << error;
}

}  // namespace
}  // namespace usv::qp::test
