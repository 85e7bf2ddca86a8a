// The tests' chi-square quantile (Wilson-Hilferty on Acklam's normal quantile) against published
// values (computed with the regularized incomplete gamma function to 30 digits: mpmath), and the
// default gate against the 1-degree-of-freedom quantile it claims to be.
#include <gtest/gtest.h>

#include "estimation/ekf_settings.hpp"
#include "estimation_sim.hpp"

namespace usv::est::test {
namespace {

TEST(ChiSquareQuantile, NormalQuantileMatchesKnownValues) {
  EXPECT_NEAR(normal_quantile(0.5), 0.0, 1e-12);
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-8);
  EXPECT_NEAR(normal_quantile(0.025), -1.959963984540054, 1e-8);
  EXPECT_NEAR(normal_quantile(0.999), 3.090232306167814, 1e-8);
  EXPECT_NEAR(normal_quantile(0.99995), 3.890591886413094, 1e-8);
  EXPECT_NEAR(normal_quantile(0.01), -2.326347874040841, 1e-8);
}

TEST(ChiSquareQuantile, WilsonHilfertyMatchesKnownValues) {
  struct Known {
    double k, p, value, relative_tolerance;
  };
  // Wilson-Hilferty's error shrinks with k: about 0.7 % at the lower tail of k = 10, below 1e-4
  // from k = 500 on.
  const Known known[] = {
      {10, 0.025, 3.2470, 1e-2},      {10, 0.975, 20.4832, 1e-3},     {50, 0.025, 32.3574, 1e-3},
      {50, 0.975, 71.4202, 1e-3},     {100, 0.025, 74.2219, 5e-4},    {100, 0.975, 129.5612, 5e-4},
      {500, 0.025, 439.9360, 1e-4},   {500, 0.975, 563.8515, 1e-4},   {1000, 0.025, 914.2572, 1e-4},
      {1000, 0.975, 1089.5309, 1e-4}, {10, 0.95, 18.3070, 1e-3},
  };
  for (const Known& c : known) {
    EXPECT_NEAR(chi_square_quantile(c.p, c.k), c.value, c.relative_tolerance * c.value) << c.k << " " << c.p;
  }
}

TEST(ChiSquareQuantile, DefaultGateIsTheOneDegreeOfFreedomQuantileOf9999PerMille) {
  // With one degree of freedom chi2 = z^2, so the p quantile is z_{(1+p)/2}^2 exactly.
  const double z = normal_quantile(0.5 * (1.0 + 0.9999));
  EXPECT_NEAR(SensorSettings{}.gate_nis, z * z, 1e-3);
  EXPECT_NEAR(z * z, 15.1367, 1e-4);  // mpmath
}

}  // namespace
}  // namespace usv::est::test
