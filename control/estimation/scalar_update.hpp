#pragma once
/// One scalar measurement fused into a Gaussian estimate: innovation gate, Kalman gain without
/// a matrix inverse, Joseph-form covariance update. O(N^2), fixed-size, no heap.
///
/// With P the covariance, h the 1 x N Jacobian, R the variance and nu the innovation:
///     S = h P h' + R,   NIS = nu^2 / S,   K = P h' / S,   x <- x + K nu,
///     P <- (I - K h) P (I - K h)' + K R K'                                  (Joseph form)
/// computed as M = (I - K h) P = P - K (P h')' (P symmetric), then P <- M - (M h') K' + R K K':
/// two rank-one updates and one matrix-vector product instead of two N x N x N products. The
/// Joseph form is symmetric and positive semi-definite for any gain and keeps positive
/// definiteness where the short form P - K h P, which subtracts two nearly equal matrices,
/// loses it in rounding; in exact arithmetic with this K both are equal. The result is
/// symmetrized (the rank-one terms are symmetric only up to rounding).
#include <Eigen/Core>
#include <cmath>
#include <cstdint>

namespace usv::est {

/// Outcome of one scalar fusion. Pinned values.
enum class ScalarUpdateStatus : std::uint8_t {
  kFused = 0,            ///< x and P updated
  kRejectedByGate = 1,   ///< NIS above the gate: x and P untouched
  kBadInnovation = 2,    ///< innovation or its variance not finite, or S <= 0: untouched
};

/// What the gate saw.
struct ScalarUpdateReport {
  double innovation = 0.0;           ///< nu = z - h(x), unit of the measurement
  double innovation_variance = 0.0;  ///< S = h P h' + R, unit^2
  double nis = 0.0;                  ///< nu^2 / S (dimensionless; 0 when S is unusable)
};

/// Gates and fuses one scalar: rejected when nu^2 / S > gate_nis (pass +inf to fuse always).
/// P must be symmetric positive semi-definite, variance > 0.
template <int N>
ScalarUpdateStatus fuse_scalar(Eigen::Matrix<double, N, 1>& x, Eigen::Matrix<double, N, N>& p,
                               const Eigen::Matrix<double, 1, N>& h, double innovation, double variance,
                               double gate_nis, ScalarUpdateReport& report) {
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;
  const Vec ph = p * h.transpose();  // P h', N
  const double s = h.dot(ph.transpose()) + variance;
  report.innovation = innovation;
  report.innovation_variance = s;
  report.nis = 0.0;
  if (!std::isfinite(innovation) || !std::isfinite(s) || !(s > 0.0) || !(variance > 0.0)) {
    return ScalarUpdateStatus::kBadInnovation;
  }
  report.nis = innovation * innovation / s;
  if (!(report.nis <= gate_nis)) {
    return ScalarUpdateStatus::kRejectedByGate;
  }
  const Vec k = ph / s;  // Kalman gain, N
  x += k * innovation;
  Mat m = p;
  m.noalias() -= k * ph.transpose();             // (I - K h) P
  const Vec mh = m * h.transpose();              // M h'
  m.noalias() -= mh * k.transpose();             // M (I - K h)'
  m.noalias() += (variance * k) * k.transpose(); // + K R K'
  p = 0.5 * (m + m.transpose());
  return ScalarUpdateStatus::kFused;
}

}  // namespace usv::est
