// The working-set factor (control/qp/working_set_factor.hpp) against refactoring from scratch:
// on fixed-seed random Gram matrices G = B B' (C constraints of rank N, so dependent candidates
// occur), random sequences of additions and removals; after every change the updated L D L' must
// reproduce the oriented G_WW and equal the factor of a fresh object that appends the same
// entries in the same order, and its solves must leave small residuals.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "qp/working_set_factor.hpp"

namespace usv::qp {
namespace {

constexpr int kEntriesN = 8;
constexpr int kEntriesC = 20;
using Factor = WorkingSetFactor<kEntriesN, kEntriesC>;
using Gram = Eigen::Matrix<double, kEntriesC, kEntriesC, Eigen::RowMajor>;  // row i contiguous: the solver's layout

/// Oriented G_WW of the current entries.
Eigen::MatrixXd oriented(const Factor& f, const Gram& g) {
  const int k = f.size();
  Eigen::MatrixXd out(k, k);
  for (int q = 0; q < k; ++q) {
    for (int r = 0; r < k; ++r) out(q, r) = f.sign(q) * f.sign(r) * g(f.index(q), f.index(r));
  }
  return out;
}

/// L D L' of the factor as a dense matrix.
Eigen::MatrixXd reconstructed(const Factor& f) {
  const int k = f.size();
  Eigen::MatrixXd l = Eigen::MatrixXd::Identity(k, k);
  Eigen::VectorXd d(k);
  for (int q = 0; q < k; ++q) {
    d(q) = f.d(q);
    for (int j = 0; j < q; ++j) l(q, j) = f.l(q, j);
  }
  return l * d.asDiagonal() * l.transpose();
}

/// Appends constraint p with orientation sign when independent (pivot above 1e-9 G_pp).
bool try_add(Factor& f, const Gram& g, int p, double sign, double lambda) {
  const double pivot = f.candidate(p, sign, g.row(p).data());
  if (!(pivot > 1e-9 * g(p, p))) return false;
  f.commit(p, sign, pivot, false, lambda);
  return true;
}

TEST(WorkingSetFactor, UpdatesAndDowndatesEqualRefactoringFromScratch) {
  std::mt19937_64 rng(601);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_int_distribution<int> constraint(0, kEntriesC - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int additions = 0;
  int removals = 0;
  int dependent = 0;
  for (int trial = 0; trial < 60; ++trial) {
    Eigen::Matrix<double, kEntriesC, kEntriesN> b;
    for (int i = 0; i < kEntriesC; ++i) {
      for (int j = 0; j < kEntriesN; ++j) b(i, j) = normal(rng);
    }
    b.row(kEntriesC - 1) = b.row(0) - 2.0 * b.row(1);  // one constraint dependent on two others
    const Gram g = b * b.transpose();
    Factor f;
    f.clear();
    for (int step = 0; step < 80; ++step) {
      const bool remove = f.size() > 0 && (f.size() == kEntriesN || unit(rng) < 0.4);
      if (remove) {
        std::uniform_int_distribution<int> entry(0, f.size() - 1);
        const int q = entry(rng);
        const int gone = f.index(q);
        f.remove(q);
        EXPECT_EQ(f.position(gone), -1);
        ++removals;
      } else {
        const int p = constraint(rng);
        if (f.position(p) >= 0) continue;
        if (try_add(f, g, p, unit(rng) < 0.5 ? 1.0 : -1.0, unit(rng))) {
          ++additions;
        } else {
          ++dependent;
        }
      }
      const int k = f.size();
      for (int q = 0; q < k; ++q) ASSERT_EQ(f.position(f.index(q)), q);
      if (k == 0) continue;
      const Eigen::MatrixXd gww = oriented(f, g);
      const double scale = gww.cwiseAbs().maxCoeff();
      EXPECT_LE((reconstructed(f) - gww).cwiseAbs().maxCoeff(), 1e-10 * scale) << "trial " << trial << " step " << step;
      // Refactoring from scratch: the same entries appended in order to a fresh factor.
      Factor fresh;
      fresh.clear();
      for (int q = 0; q < k; ++q) {
        const int p = f.index(q);
        const double pivot = fresh.candidate(p, f.sign(q), g.row(p).data());
        fresh.commit(p, f.sign(q), pivot, false, f.lambda(q));
      }
      for (int q = 0; q < k; ++q) {
        EXPECT_NEAR(f.d(q), fresh.d(q), 1e-9 * (1.0 + std::fabs(fresh.d(q)))) << "trial " << trial << " step " << step;
        EXPECT_EQ(f.lambda(q), fresh.lambda(q));
        for (int j = 0; j < q; ++j) EXPECT_NEAR(f.l(q, j), fresh.l(q, j), 1e-8 * (1.0 + std::fabs(fresh.l(q, j))));
      }
      // Solves against the dense oriented matrix.
      Eigen::VectorXd rhs(k);
      for (int q = 0; q < k; ++q) rhs(q) = normal(rng);
      std::array<double, kEntriesN> x{};
      for (int q = 0; q < k; ++q) x[static_cast<std::size_t>(q)] = rhs(q);
      f.solve(x.data());
      const Eigen::VectorXd xv = Eigen::Map<const Eigen::VectorXd>(x.data(), k);
      EXPECT_LE((gww * xv - rhs).lpNorm<Eigen::Infinity>(), 1e-9 * scale * (1.0 + xv.lpNorm<Eigen::Infinity>()));
    }
  }
  EXPECT_GT(additions, 1000);
  EXPECT_GT(removals, 1000);
  EXPECT_GT(dependent, 5);
}

TEST(WorkingSetFactor, ADependentCandidateHasAZeroPivotAndItsRowSolvesForTheCombination) {
  // c2 = c0 - 2 c1 in constraint space: with c0 and c1 in W, the candidate pivot of c2 vanishes
  // and L^-T of its row gives the oriented coefficients of the combination (the dual ray).
  Eigen::Matrix<double, 3, kEntriesN> b = Eigen::Matrix<double, 3, kEntriesN>::Zero();
  b.row(0) << 1, 2, 0, 1, 0, 0, 3, 1;
  b.row(1) << 0, 1, 1, 0, 2, 0, 0, 1;
  b.row(2) = b.row(0) - 2.0 * b.row(1);
  Gram g = Gram::Identity();
  g.topLeftCorner<3, 3>() = b * b.transpose();
  Factor f;
  f.clear();
  ASSERT_TRUE(try_add(f, g, 0, 1.0, 0.0));
  ASSERT_TRUE(try_add(f, g, 1, -1.0, 0.0));  // oriented: -c1
  const double pivot = f.candidate(2, 1.0, g.row(2).data());
  EXPECT_LE(std::fabs(pivot), 1e-12 * g(2, 2));
  std::array<double, kEntriesN> r{};
  for (int q = 0; q < f.size(); ++q) r[static_cast<std::size_t>(q)] = f.candidate_row()[q];
  f.back(r.data());
  // c2 = 1 (+c0) + 2 (-c1).
  EXPECT_NEAR(r[0], 1.0, 1e-12);
  EXPECT_NEAR(r[1], 2.0, 1e-12);
}

}  // namespace
}  // namespace usv::qp
