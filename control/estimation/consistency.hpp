#pragma once
/// The normalized estimation error squared (NEES): how far an estimate is from the truth in units
/// of its own covariance. The simulator reports it against the true state (metrics.json), and the
/// tests check that it averages to its chi-square bounds (docs/estimation.md).
#include "estimation/ekf_state.hpp"

namespace usv::est {

/// The 10 estimated states [chi; b_p; b_r] (the consider states are never estimated).
using EstimatedVector = Eigen::Matrix<double, kEstimatedDim, 1>;

/// (s - truth)' P^-1 (s - truth) over the estimated states of s, psi wrapped; NaN when their
/// covariance is not positive definite.
double estimated_states_nees(const EkfVector& estimate, const EkfMatrix& covariance, const EstimatedVector& truth);

}  // namespace usv::est
