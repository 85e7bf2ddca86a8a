#include "test_linalg.hpp"

#include <cmath>

namespace usv::test {

double spectral_radius(const Eigen::Ref<const Eigen::MatrixXd>& a) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(a).eigenvalues().cwiseAbs().maxCoeff();
}

void random_spd_into(std::mt19937_64& rng, double condition, Eigen::Ref<Eigen::MatrixXd> h) {
  const Eigen::Index n = h.rows();
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd q(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) q(i, j) = normal(rng);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(q);
  const Eigen::MatrixXd orth = qr.householderQ();
  Eigen::VectorXd eig(n);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (Eigen::Index i = 0; i < n; ++i) eig(i) = std::pow(condition, n == 1 ? 0.0 : unit(rng));
  eig(0) = 1.0;
  if (n > 1) eig(n - 1) = condition;
  const Eigen::MatrixXd spd = orth * eig.asDiagonal() * orth.transpose();
  h = 0.5 * (spd + spd.transpose());
}

}  // namespace usv::test
