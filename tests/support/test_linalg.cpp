#include "test_linalg.hpp"

#include <cmath>

namespace usv::test {

double spectral_radius(const Eigen::Ref<const Eigen::MatrixXd>& a) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(a).eigenvalues().cwiseAbs().maxCoeff();
}

double dare_residual(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b,
                     const Eigen::Ref<const Eigen::MatrixXd>& q, const Eigen::Ref<const Eigen::MatrixXd>& r,
                     const Eigen::Ref<const Eigen::MatrixXd>& x) {
  const Eigen::MatrixXd gain = (r + b.transpose() * x * b).inverse() * b.transpose() * x * a;
  return (a.transpose() * x * a - x - a.transpose() * x * b * gain + q).norm();
}

double lyapunov_residual(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& q,
                         const Eigen::Ref<const Eigen::MatrixXd>& p) {
  return (a.transpose() * p * a - p + q).norm();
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

void with_eigenvalues_into(std::mt19937_64& rng, const Eigen::Ref<const Eigen::VectorXd>& eig,
                           Eigen::Ref<Eigen::MatrixXd> h) {
  Eigen::MatrixXd spd(h.rows(), h.cols());
  random_spd_into(rng, 10.0, spd);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(spd);
  const Eigen::MatrixXd q = es.eigenvectors();
  const Eigen::MatrixXd full = q * eig.asDiagonal() * q.transpose();
  h = 0.5 * (full + full.transpose());
}

}  // namespace usv::test
