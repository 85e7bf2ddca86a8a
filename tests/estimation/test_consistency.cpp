// estimated_states_nees against closed forms: with P = A A' and e = A z the NEES is z'z (A small
// enough that the heading error stays inside +-pi, where wrapping leaves it alone).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "estimation/consistency.hpp"

namespace usv::est {
namespace nees_closed_form {

TEST(EstimatedStatesNees, EqualsTheWhitenedErrorSquared) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::Matrix<double, kEstimatedDim, kEstimatedDim> a;
    for (int i = 0; i < kEstimatedDim; ++i)
      for (int j = 0; j < kEstimatedDim; ++j) a(i, j) = (j <= i ? 0.1 * n(rng) : 0.0) + (i == j ? 0.3 : 0.0);
    EstimatedVector z;
    for (int i = 0; i < kEstimatedDim; ++i) z[i] = n(rng);
    EkfMatrix p = EkfMatrix::Identity() * 7.0;  // the consider block must not enter
    p.topLeftCorner<kEstimatedDim, kEstimatedDim>() = a * a.transpose();
    p(kForceErrorU, kX) = p(kX, kForceErrorU) = 0.5;
    EstimatedVector truth;
    for (int i = 0; i < kEstimatedDim; ++i) truth[i] = n(rng);
    truth[kPsi] = 0.3;
    EkfVector estimate = EkfVector::Zero();
    estimate.head<kEstimatedDim>() = truth + a * z;
    estimate[kForceErrorU] = 100.0;
    const double expected = z.squaredNorm();
    EXPECT_NEAR(estimated_states_nees(estimate, p, truth), expected, 1e-9 * (1.0 + expected));
  }
}

TEST(EstimatedStatesNees, WrapsTheHeadingError) {
  EkfMatrix p = EkfMatrix::Identity() * 0.01;
  EstimatedVector truth = EstimatedVector::Zero();
  truth[kPsi] = 3.1;
  EkfVector estimate = EkfVector::Zero();
  estimate[kPsi] = -3.1;  // 0.0832 rad past pi, not 6.2 rad
  const double e = 2.0 * M_PI - 6.2;
  EXPECT_NEAR(estimated_states_nees(estimate, p, truth), e * e / 0.01, 1e-9);
}

TEST(EstimatedStatesNees, NotPositiveDefiniteIsNan) {
  EkfMatrix p = EkfMatrix::Identity();
  p(kU, kU) = -1.0;
  EXPECT_TRUE(std::isnan(estimated_states_nees(EkfVector::Zero(), p, EstimatedVector::Zero())));
}

}  // namespace nees_closed_form
}  // namespace usv::est
