// The cumulative-row structure of A (control/qp/row_structure.hpp) against a direct recomputation
// from the definition, on seeded random matrices that mix cumulative chains, unit rows, dense
// rows, zero rows, 0/1 rows that extend nothing and duplicated rows; values() against A x; the
// cache follows every bitwise change of A (also -0.0 for 0.0) and rejects non-finite entries.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "qp/row_structure.hpp"

namespace usv::qp {
namespace {

constexpr int kRowsN = 9;
constexpr int kRowsM = 16;
using Rows = RowStructure<kRowsN, kRowsM>;
using MatrixA = Eigen::Matrix<double, kRowsM, kRowsN>;

/// A random A: each row is a unit row, an earlier row plus a unit column (anywhere), a copy of
/// an earlier row, a 0/1 row with two or more ones, a zero row or a dense row.
MatrixA random_rows(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> kind(0, 5);
  std::uniform_int_distribution<int> column(0, kRowsN - 1);
  std::normal_distribution<double> normal(0.0, 1.0);
  MatrixA a = MatrixA::Zero();
  for (int r = 0; r < kRowsM; ++r) {
    const int k = r == 0 ? 0 : kind(rng);
    if (k == 0) {
      a(r, column(rng)) = 1.0;
    } else if (k == 1 || k == 2) {
      std::uniform_int_distribution<int> earlier(0, r - 1);
      a.row(r) = a.row(earlier(rng));
      if (k == 1) a(r, column(rng)) = 1.0;  // may already be 1: then a copy, which is fine
    } else if (k == 3) {
      for (int j = 0; j < kRowsN; ++j) a(r, j) = column(rng) < 3 ? 1.0 : 0.0;
    } else if (k == 4) {
      // stays zero
    } else {
      for (int j = 0; j < kRowsN; ++j) a(r, j) = normal(rng);
    }
  }
  return a;
}

bool is_binary(const Eigen::Matrix<double, 1, kRowsN>& row) {
  for (int j = 0; j < kRowsN; ++j) {
    if (row(j) != 0.0 && row(j) != 1.0) return false;
  }
  return true;
}

/// Checks the structure of a against the definition, row by row.
void check_structure(const Rows& s, const MatrixA& a) {
  int structured = 0;
  for (int r = 0; r < kRowsM; ++r) {
    const Eigen::Matrix<double, 1, kRowsN> row = a.row(r);
    for (int j = 0; j < kRowsN; ++j) ASSERT_EQ(s.row(r)[j], row(j));
    const int nnz = static_cast<int>((row.array() != 0.0).count());
    // Cumulative: 0/1 and a unit row, or an earlier cumulative row plus the unit vector of its
    // last nonzero column (the order in which the MPC's chains grow; a row extended elsewhere is
    // taken as dense: correct, slower).
    int last = -1;
    for (int j = 0; j < kRowsN; ++j) last = row(j) != 0.0 ? j : last;
    bool can_extend = false;
    for (int p = 0; p < r && !can_extend && last >= 0; ++p) {
      if (s.unit(p) < 0) continue;
      can_extend = row - a.row(p) == Eigen::Matrix<double, 1, kRowsN>::Unit(last);
    }
    const bool cumulative = is_binary(row) && nnz > 0 && (nnz == 1 || can_extend);
    EXPECT_EQ(s.unit(r) >= 0, cumulative) << "row " << r << ": " << row;
    if (s.unit(r) < 0) {
      EXPECT_EQ(s.parent(r), -1);
      continue;
    }
    ++structured;
    const int p = s.parent(r);
    Eigen::Matrix<double, 1, kRowsN> rebuilt = Eigen::Matrix<double, 1, kRowsN>::Zero();
    if (p >= 0) {
      ASSERT_LT(p, r);
      ASSERT_GE(s.unit(p), 0) << "the parent must be cumulative itself";
      rebuilt = a.row(p);
      EXPECT_EQ(rebuilt(s.unit(r)), 0.0) << "the unit column is new to the parent";
      EXPECT_EQ(s.unit(r), last);
      EXPECT_EQ(s.source(r), kRowsN + p);
    } else {
      EXPECT_EQ(s.source(r), kRowsN + kRowsM);
    }
    rebuilt(s.unit(r)) += 1.0;
    EXPECT_EQ(rebuilt, row) << "row " << r;
  }
  EXPECT_EQ(s.structured_rows(), structured);
  // The lists: every row once, cumulative ones in increasing order.
  EXPECT_EQ(s.chain_count() + s.dense_count(), kRowsM);
  EXPECT_EQ(s.chain_count(), structured);
  for (int t = 0; t < s.chain_count(); ++t) {
    EXPECT_GE(s.unit(s.chain_row(t)), 0);
    if (t > 0) {
      EXPECT_LT(s.chain_row(t - 1), s.chain_row(t));
    }
  }
  for (int t = 0; t < s.dense_count(); ++t) EXPECT_LT(s.unit(s.dense_row(t)), 0);
}

TEST(RowStructure, CumulativeRowsMatchTheDefinitionAndValuesAreAbarX) {
  std::mt19937_64 rng(501);
  std::normal_distribution<double> normal(0.0, 1.0);
  Rows s;
  int cumulative = 0;
  int dense = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const MatrixA a = random_rows(rng);
    ASSERT_TRUE(s.update(a));
    check_structure(s, a);
    cumulative += s.chain_count();
    dense += s.dense_count();
    Eigen::Matrix<double, kRowsN, 1> x;
    for (int j = 0; j < kRowsN; ++j) x(j) = normal(rng);
    std::array<double, kRowsN + kRowsM> v{};
    s.values(x.data(), v.data());
    const Eigen::Matrix<double, kRowsM, 1> ax = a * x;
    for (int i = 0; i < kRowsN; ++i) EXPECT_EQ(v[static_cast<std::size_t>(i)], x(i));
    for (int r = 0; r < kRowsM; ++r) {
      const double scale = a.row(r).cwiseAbs().dot(x.cwiseAbs());
      EXPECT_NEAR(v[static_cast<std::size_t>(kRowsN + r)], ax(r), 4.0 * kRowsN * std::numeric_limits<double>::epsilon() * scale)
          << "trial " << trial << " row " << r;
    }
  }
  EXPECT_GT(cumulative, 1000);
  EXPECT_GT(dense, 1000);
}

TEST(RowStructure, TheCacheFollowsEveryBitwiseChangeAndRejectsNonFiniteRows) {
  MatrixA a = MatrixA::Zero();
  for (int r = 0; r < kRowsM; ++r) {
    for (int k = 0; k <= r / 3 && 3 * k + r % 3 < kRowsN; ++k) a(r, 3 * k + r % 3) = 1.0;  // MPC-like chains
  }
  Rows s;
  ASSERT_TRUE(s.update(a));
  check_structure(s, a);
  const int chains = s.structured_rows();
  EXPECT_EQ(chains, kRowsM);
  ASSERT_TRUE(s.update(a));  // unchanged: the same structure
  check_structure(s, a);
  // -0.0 for a 0.0 is a change (the test is bitwise) and a 0/1 row still: the same classes.
  MatrixA signed_zero = a;
  signed_zero(kRowsM - 1, 0) = -0.0;
  ASSERT_TRUE(s.update(signed_zero));
  check_structure(s, signed_zero);
  // A scaled row becomes dense.
  MatrixA scaled = a;
  scaled.row(2) *= 2.0;
  ASSERT_TRUE(s.update(scaled));
  check_structure(s, scaled);
  EXPECT_LT(s.structured_rows(), chains);
  // Non-finite: refused, also when retried; a finite A afterwards is taken again.
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    MatrixA broken = a;
    broken(4, 5) = bad;
    EXPECT_FALSE(s.update(broken));
    EXPECT_FALSE(s.update(broken));
  }
  ASSERT_TRUE(s.update(a));
  check_structure(s, a);
  EXPECT_EQ(s.structured_rows(), chains);
}

}  // namespace
}  // namespace usv::qp
