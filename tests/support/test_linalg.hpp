#pragma once
// Dense linear algebra of the tests' truths, on dynamic-size matrices and compiled once
// (test_linalg.cpp): instantiated per fixed size in every test file, HouseholderQR and EigenSolver
// cost several seconds of compile time each.
#include <Eigen/Dense>

#include <random>

namespace usv::test {

/// Largest modulus of the eigenvalues of the square matrix a.
double spectral_radius(const Eigen::Ref<const Eigen::MatrixXd>& a);

/// Fills the square h with a random SPD matrix whose eigenvalues spread log-uniformly over
/// [1, condition] (the extremes included when h is larger than 1x1), in a random orthonormal basis.
void random_spd_into(std::mt19937_64& rng, double condition, Eigen::Ref<Eigen::MatrixXd> h);

}  // namespace usv::test
