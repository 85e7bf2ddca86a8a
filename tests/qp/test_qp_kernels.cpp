// The QP solver's two-lane kernels (control/qp/qp_kernels.hpp) against plain element loops, for
// every length 0..13 (both parities, every tail), on seeded random data: the axpys must equal the
// element loop exactly (same operations per element), dot must be within rounding of a long
// double sum, and no kernel may touch an element past its length.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>

#include "qp/qp_kernels.hpp"

namespace usv::qp::detail {
namespace {

constexpr int kMaxLength = 13;
constexpr double kGuard = 12345.0;  // written past the end; must survive every call
using Buffer = std::array<double, kMaxLength + 1>;

Buffer random_buffer(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Buffer b{};
  for (double& v : b) v = normal(rng);
  return b;
}

TEST(QpKernels, DotIsWithinRoundingOfALongDoubleSum) {
  std::mt19937_64 rng(301);
  for (int trial = 0; trial < 50; ++trial) {
    for (int n = 0; n <= kMaxLength; ++n) {
      const Buffer a = random_buffer(rng);
      const Buffer b = random_buffer(rng);
      long double exact = 0.0L;
      long double magnitude = 0.0L;
      for (int i = 0; i < n; ++i) {
        exact += static_cast<long double>(a[i]) * static_cast<long double>(b[i]);
        magnitude += std::fabs(static_cast<long double>(a[i]) * static_cast<long double>(b[i]));
      }
      const double tol = 2.0 * (n + 1) * std::numeric_limits<double>::epsilon() * static_cast<double>(magnitude);
      EXPECT_NEAR(dot(a.data(), b.data(), n), static_cast<double>(exact), tol) << "n " << n;
    }
  }
}

TEST(QpKernels, AxpysEqualTheElementLoopAndStopAtTheirLength) {
  std::mt19937_64 rng(302);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    for (int n = 0; n <= kMaxLength; ++n) {
      const Buffer xa = random_buffer(rng);
      const Buffer xb = random_buffer(rng);
      const double a0 = normal(rng);
      const double a1 = normal(rng);
      const double b0 = normal(rng);
      const double b1 = normal(rng);
      Buffer y0 = random_buffer(rng);
      Buffer y1 = random_buffer(rng);
      y0[n] = kGuard;
      y1[n] = kGuard;
      const Buffer y0_start = y0;
      const Buffer y1_start = y1;

      axpy(y0.data(), a0, xa.data(), n);
      for (int i = 0; i < n; ++i) EXPECT_EQ(y0[i], y0_start[i] + a0 * xa[i]) << "axpy n " << n << " i " << i;
      EXPECT_EQ(y0[n], kGuard);

      y0 = y0_start;
      axpy2(y0.data(), a0, y1.data(), a1, xa.data(), n);
      for (int i = 0; i < n; ++i) {
        EXPECT_EQ(y0[i], y0_start[i] + a0 * xa[i]) << "axpy2 n " << n << " i " << i;
        EXPECT_EQ(y1[i], y1_start[i] + a1 * xa[i]) << "axpy2 n " << n << " i " << i;
      }
      EXPECT_EQ(y0[n], kGuard);
      EXPECT_EQ(y1[n], kGuard);

      y0 = y0_start;
      y1 = y1_start;
      axpy2x2(y0.data(), y1.data(), xa.data(), a0, a1, xb.data(), b0, b1, n);
      for (int i = 0; i < n; ++i) {
        EXPECT_EQ(y0[i], y0_start[i] + (a0 * xa[i] + b0 * xb[i])) << "axpy2x2 n " << n << " i " << i;
        EXPECT_EQ(y1[i], y1_start[i] + (a1 * xa[i] + b1 * xb[i])) << "axpy2x2 n " << n << " i " << i;
      }
      EXPECT_EQ(y0[n], kGuard);
      EXPECT_EQ(y1[n], kGuard);
    }
  }
}

TEST(QpKernels, AllFiniteFindsANonFiniteEntryAtEveryPositionAndIgnoresThePastTheEnd) {
  std::mt19937_64 rng(303);
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (int n = 0; n <= kMaxLength; ++n) {
    Buffer p = random_buffer(rng);
    p[n] = bad[n % 3];  // past the end: never read
    EXPECT_TRUE(all_finite(p.data(), n)) << "n " << n;
    for (int i = 0; i < n; ++i) {
      for (const double b : bad) {
        Buffer q = p;
        q[i] = b;
        EXPECT_FALSE(all_finite(q.data(), n)) << "n " << n << " i " << i;
      }
    }
  }
  // Huge finite values stay finite (0 x 1e308 is 0).
  Buffer big{};
  big.fill(std::numeric_limits<double>::max());
  EXPECT_TRUE(all_finite(big.data(), kMaxLength));
}

}  // namespace
}  // namespace usv::qp::detail
