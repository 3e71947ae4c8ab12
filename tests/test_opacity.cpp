// core::opacity_of, the sample opacity alpha = 1 - exp(-a*Delta) of SPEC §5: a Taylor series
// for small |x| on the host, expf otherwise. Checked against the value in double precision on
// both sides of the switch, for negative x (allowed negative absorption) and up to large x.
#include <gtest/gtest.h>

#include <cmath>

#include "core/integrator.hpp"

namespace {

double exact(double x) { return -std::expm1(-x); }

TEST(Opacity, MatchesOneMinusExpWithinFloatRounding) {
  for (double x = -0.2; x <= 0.2; x += 1.0 / 4096.0) {
    const double want = exact(static_cast<float>(x));
    const double got = volren::core::opacity_of(static_cast<float>(x));
    // The series (|x| < 1/16) to a relative 3e-7; 1 - expf(-x) to float rounding of 1 and exp.
    const double tolerance = std::fabs(x) < 0.0625 ? 3e-7 * std::fabs(want) + 1e-12 : 2.5e-7;
    EXPECT_NEAR(got, want, tolerance) << "x = " << x;
  }
  for (float x : {0.0624f, 0.0625f, 0.0626f, 0.5f, 1.0f, 5.0f, 30.0f, 100.0f}) {
    EXPECT_NEAR(volren::core::opacity_of(x), exact(x), 2.5e-7) << "x = " << x;
  }
  EXPECT_EQ(volren::core::opacity_of(0.0f), 0.0f);  // transparent samples stay exactly 0
}

// Near x = 0 the series keeps the digits 1 - expf(-x) loses to cancellation.
TEST(Opacity, SmallOpacitiesKeepTheirRelativePrecision) {
  for (float x : {1e-7f, 1e-5f, 1e-3f, 0.01f}) {
    EXPECT_NEAR(volren::core::opacity_of(x) / exact(x), 1.0, 1e-6) << "x = " << x;
  }
}

}  // namespace
