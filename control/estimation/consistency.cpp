#include "estimation/consistency.hpp"

#include <Eigen/Cholesky>
#include <limits>

#include "common/angles.hpp"

namespace usv::est {

double estimated_states_nees(const EkfVector& estimate, const EkfMatrix& covariance, const EstimatedVector& truth) {
  EstimatedVector e = estimate.head<kEstimatedDim>() - truth;
  e[kPsi] = wrap_angle_rad(e[kPsi]);
  const Eigen::LLT<Eigen::Matrix<double, kEstimatedDim, kEstimatedDim>> llt(
      covariance.topLeftCorner<kEstimatedDim, kEstimatedDim>());
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  return e.dot(llt.solve(e));
}

}  // namespace usv::est
