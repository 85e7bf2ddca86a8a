#pragma once
// Dense linear algebra of the tests' truths, on dynamic-size matrices and compiled once
// (test_linalg.cpp): instantiated per fixed size in every test file, HouseholderQR and EigenSolver
// cost several seconds of compile time each.
#include <Eigen/Dense>

#include <random>

namespace usv::test {

/// Largest modulus of the eigenvalues of the square matrix a.
double spectral_radius(const Eigen::Ref<const Eigen::MatrixXd>& a);

/// Frobenius norm of the DARE residual A'XA - X - A'XB (R + B'XB)^-1 B'XA + Q.
double dare_residual(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b,
                     const Eigen::Ref<const Eigen::MatrixXd>& q, const Eigen::Ref<const Eigen::MatrixXd>& r,
                     const Eigen::Ref<const Eigen::MatrixXd>& x);

/// Frobenius norm of the discrete Lyapunov residual A'PA - P + Q.
double lyapunov_residual(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& q,
                         const Eigen::Ref<const Eigen::MatrixXd>& p);

/// Fills the square h with a random SPD matrix whose eigenvalues spread log-uniformly over
/// [1, condition] (the extremes included when h is larger than 1x1), in a random orthonormal basis.
void random_spd_into(std::mt19937_64& rng, double condition, Eigen::Ref<Eigen::MatrixXd> h);

/// Fills the square h with Q diag(eig) Q' (symmetrized), Q the eigenvectors of a random SPD matrix
/// of condition 10 drawn from rng.
void with_eigenvalues_into(std::mt19937_64& rng, const Eigen::Ref<const Eigen::VectorXd>& eig,
                           Eigen::Ref<Eigen::MatrixXd> h);

}  // namespace usv::test
