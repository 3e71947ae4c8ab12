// Illumination tables (SPEC §7): both generators checked texel by texel against
// Eq. 5 evaluated here in double, plus layout, symmetry, argument errors and
// the physical table's normalization over the sphere.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "volren/error.hpp"
#include "volren/illumination.hpp"

namespace {

constexpr double kPi = std::numbers::pi;

// Eq. 5, written out independently of the library's henyey_greenstein_phase.
double hg_eq5(double cos_theta, double g) {
  return (1.0 / (4.0 * kPi)) * (1.0 - g * g) / std::pow(1.0 + g * g - 2.0 * g * cos_theta, 1.5);
}

// Reference layout: lo = (sin a, 0, cos a), li = (sin b, 0, cos b), lo' = Rx(gamma) lo.
double original_cos_theta(int n, int a, int b, int c) {
  const double alpha = a * kPi / n, beta = b * kPi / n, gamma = c * kPi / n;
  const double lo[3] = {std::sin(alpha), 0.0, std::cos(alpha)};
  const double li[3] = {std::sin(beta), 0.0, std::cos(beta)};
  // Rx(gamma) = [1 0 0; 0 cos -sin; 0 sin cos]
  const double rx[3][3] = {{1.0, 0.0, 0.0},
                           {0.0, std::cos(gamma), -std::sin(gamma)},
                           {0.0, std::sin(gamma), std::cos(gamma)}};
  double lo_rot[3];
  for (int r = 0; r < 3; ++r) lo_rot[r] = rx[r][0] * lo[0] + rx[r][1] * lo[1] + rx[r][2] * lo[2];
  return lo_rot[0] * li[0] + lo_rot[1] * li[1] + lo_rot[2] * li[2];
}

double physical_cos_theta(int n, int a, int b, int c) {
  const double alpha = (a + 0.5) * kPi / n, beta = (b + 0.5) * kPi / n, gamma = (c + 0.5) * kPi / n;
  return -(std::cos(alpha) * std::cos(beta) + std::sin(alpha) * std::sin(beta) * std::cos(gamma));
}

// Value at linear index c*n^2 + a*n + b, read through the raw span so the test
// pins the storage layout rather than at()'s index convention.
float texel(const volren::Volume& table, int n, int a, int b, int c) {
  const auto data = table.view<float>();
  const std::size_t un = static_cast<std::size_t>(n);
  return data[static_cast<std::size_t>(c) * un * un + static_cast<std::size_t>(a) * un +
              static_cast<std::size_t>(b)];
}

// Texel indices worth checking: both ends, the middle and a couple of odd ones.
std::vector<int> probe_indices(int n) {
  std::vector<int> idx = {0, 1, n / 3, n / 2, n - 2, n - 1};
  std::vector<int> out;
  for (int i : idx) {
    if (i >= 0 && i < n) out.push_back(i);
  }
  return out;
}

void expect_near_relative(double actual, double expected, const std::string& where) {
  // The table is float32; 1e-5 relative is well above rounding (values are at
  // most ~4, the phase function is smooth in cos theta away from |g| = 1).
  EXPECT_NEAR(actual, expected, 1e-5 * std::abs(expected) + 1e-7) << where;
}

struct TableCase {
  int n;
  float g;
};

const TableCase kCases[] = {{2, 0.0f}, {5, 0.8f}, {8, -0.5f}, {16, 0.3f}, {33, 0.95f}, {64, 0.8f}};

template <class CosTheta>
void check_table(const volren::Volume& table, int n, float g, CosTheta cos_theta) {
  const auto un = static_cast<std::size_t>(n);
  ASSERT_EQ(table.dims(), (volren::Dims{un, un, un}));
  ASSERT_EQ(table.type(), volren::SampleType::float32);
  ASSERT_EQ(table.voxel_count(), un * un * un);
  for (int a : probe_indices(n)) {
    for (int b : probe_indices(n)) {
      for (int c : probe_indices(n)) {
        const double expected = hg_eq5(cos_theta(n, a, b, c), static_cast<double>(g));
        const std::string where = "n=" + std::to_string(n) + " g=" + std::to_string(g) +
                                  " a=" + std::to_string(a) + " b=" + std::to_string(b) +
                                  " c=" + std::to_string(c);
        expect_near_relative(texel(table, n, a, b, c), expected, where);
        // x fastest: linear index c*n^2 + a*n + b is voxel (i=b, j=a, k=c).
        EXPECT_EQ(table.at(static_cast<std::size_t>(b), static_cast<std::size_t>(a),
                           static_cast<std::size_t>(c)),
                  texel(table, n, a, b, c))
            << where;
      }
    }
  }
}

void expect_error_naming(const std::function<void()>& fn, const std::string& name) {
  try {
    fn();
    ADD_FAILURE() << "expected volren::Error naming " << name;
  } catch (const volren::Error& e) {
    EXPECT_EQ(e.category(), volren::ErrorCategory::invalid_argument) << e.what();
    EXPECT_EQ(e.argument(), name) << e.what();
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(IlluminationOriginal, TexelsMatchEq5) {
  for (const auto& tc : kCases) {
    SCOPED_TRACE("n=" + std::to_string(tc.n));
    check_table(volren::henyey_greenstein(tc.n, tc.g), tc.n, tc.g, original_cos_theta);
  }
}

TEST(IlluminationOriginal, HandComputedTexels) {
  // n = 4, g = 0.5: (a, b, c) = (0, 0, 0) is lo = li = z, cos theta = 1:
  // (1/4pi) * 0.75 / 0.25^1.5 = 0.75 / (4pi * 0.125) = 1.5 / pi.
  const volren::Volume t = volren::henyey_greenstein(4, 0.5f);
  EXPECT_NEAR(texel(t, 4, 0, 0, 0), 1.5 / kPi, 1e-6);
  // (a, b, c) = (2, 0, 0): lo = x, li = z, cos theta = 0: (1/4pi) 0.75 / 1.25^1.5.
  EXPECT_NEAR(texel(t, 4, 2, 0, 0), 0.75 / (4 * kPi * std::pow(1.25, 1.5)), 1e-6);
  // (a, b, c) = (0, 0, 2): lo = z rotated 90 degrees about x = -y, li = z: cos theta = 0.
  EXPECT_NEAR(texel(t, 4, 0, 0, 2), 0.75 / (4 * kPi * std::pow(1.25, 1.5)), 1e-6);
  // (a, b, c) = (2, 2, 3): lo = x stays x under Rx, li = x: cos theta = 1.
  EXPECT_NEAR(texel(t, 4, 2, 2, 3), 1.5 / kPi, 1e-6);
}

TEST(IlluminationOriginal, SymmetricInAlphaBeta) {
  // cos theta = sin a sin b + cos(gamma) cos a cos b is symmetric in a and b.
  for (const auto& tc : kCases) {
    const volren::Volume t = volren::henyey_greenstein(tc.n, tc.g);
    for (int c = 0; c < tc.n; ++c) {
      for (int a = 0; a < tc.n; ++a) {
        for (int b = 0; b < a; ++b) {
          ASSERT_NEAR(texel(t, tc.n, a, b, c), texel(t, tc.n, b, a, c),
                      1e-6 * std::abs(texel(t, tc.n, a, b, c)) + 1e-9)
              << "n=" << tc.n << " a=" << a << " b=" << b << " c=" << c;
        }
      }
    }
  }
}

TEST(IlluminationOriginal, LayoutDistinguishesAxes) {
  // With a != b the three axes hold different values; a transposed layout
  // would put value(a, b, c) where value(b, c, a) belongs. Check by value
  // against Eq. 5 at an index triple with all three distinct.
  const int n = 7;
  const float g = 0.6f;
  const volren::Volume t = volren::henyey_greenstein(n, g);
  const double v = hg_eq5(original_cos_theta(n, 1, 4, 2), g);
  const double w = hg_eq5(original_cos_theta(n, 4, 2, 1), g);
  ASSERT_GT(std::abs(v - w), 1e-3 * v);  // the check below is meaningful
  expect_near_relative(texel(t, n, 1, 4, 2), v, "(1,4,2)");
  expect_near_relative(texel(t, n, 4, 2, 1), w, "(4,2,1)");
}

TEST(IlluminationOriginal, GOfMagnitudeOneIsRejected) {
  // |g| = 1: (1 - g^2) = 0, so every texel would be 0 -- a table that reflects no light.
  for (float g : {1.0f, -1.0f}) {
    expect_error_naming([g] { (void)volren::henyey_greenstein(4, g); }, "g");
    expect_error_naming([g] { (void)volren::henyey_greenstein_physical(4, g); }, "g");
  }
  // Just inside: finite, with the forward peak (1/4pi)(1 + g)/(1 - g)^2 at cos theta = 1
  // (texel (0, 0, 0) of the original layout).
  const float g = 0.999f;
  const volren::Volume t = volren::henyey_greenstein(4, g);
  for (float v : t.view<float>()) ASSERT_TRUE(std::isfinite(v));
  const double gd = g;
  expect_near_relative(texel(t, 4, 0, 0, 0), (1.0 + gd) / (4 * kPi * (1.0 - gd) * (1.0 - gd)),
                       "peak");
}

TEST(IlluminationPhysical, TexelsMatchEq5) {
  for (const auto& tc : kCases) {
    SCOPED_TRACE("n=" + std::to_string(tc.n));
    check_table(volren::henyey_greenstein_physical(tc.n, tc.g), tc.n, tc.g, physical_cos_theta);
  }
}

TEST(IlluminationPhysical, SymmetricInAlphaBeta) {
  const int n = 12;
  const volren::Volume t = volren::henyey_greenstein_physical(n, 0.7f);
  for (int c = 0; c < n; ++c) {
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < a; ++b) {
        ASSERT_NEAR(texel(t, n, a, b, c), texel(t, n, b, a, c),
                    1e-6 * std::abs(texel(t, n, a, b, c)) + 1e-9);
      }
    }
  }
}

TEST(IlluminationPhysical, IntegratesToOneOverTheSphere) {
  // For each beta texel b: integral of HG over the outgoing direction (alpha,
  // gamma) by the midpoint rule. gamma in [0, pi] covers half the azimuth, the
  // other half is the mirror image, hence the factor 2.
  const int n = 64;
  const double h = kPi / n;
  for (float g : {-0.5f, 0.0f, 0.8f}) {
    const volren::Volume t = volren::henyey_greenstein_physical(n, g);
    double worst = 0.0;
    int worst_b = -1;
    for (int b = 0; b < n; ++b) {
      double integral = 0.0;
      for (int a = 0; a < n; ++a) {
        const double sin_alpha = std::sin((a + 0.5) * h);
        for (int c = 0; c < n; ++c) integral += texel(t, n, a, b, c) * sin_alpha;
      }
      integral *= h * h * 2.0;
      if (std::abs(integral - 1.0) > worst) {
        worst = std::abs(integral - 1.0);
        worst_b = b;
      }
    }
    EXPECT_LE(worst, 5e-3) << "g=" << g << " worst |integral - 1| at b=" << worst_b;
  }
}

TEST(IlluminationPhysical, IsotropicIsConstant) {
  // g = 0: HG = 1/(4 pi) in every direction.
  const volren::Volume t = volren::henyey_greenstein_physical(6, 0.0f);
  for (float v : t.view<float>()) EXPECT_NEAR(v, 1.0 / (4.0 * kPi), 1e-7);
}

TEST(IlluminationErrors, SizeBelowTwo) {
  for (int n : {1, 0, -3}) {
    SCOPED_TRACE("n=" + std::to_string(n));
    expect_error_naming([n] { (void)volren::henyey_greenstein(n, 0.5f); }, "n");
    expect_error_naming([n] { (void)volren::henyey_greenstein_physical(n, 0.5f); }, "n");
  }
}

TEST(IlluminationErrors, AnisotropyOutsideRange) {
  for (float g : {1.0001f, -1.0001f, 2.0f, -7.0f, std::numeric_limits<float>::infinity(),
                  std::numeric_limits<float>::quiet_NaN()}) {
    SCOPED_TRACE("g=" + std::to_string(g));
    expect_error_naming([g] { (void)volren::henyey_greenstein(8, g); }, "g");
    expect_error_naming([g] { (void)volren::henyey_greenstein_physical(8, g); }, "g");
  }
}

TEST(IlluminationErrors, SmallestValidSize) {
  const volren::Volume t = volren::henyey_greenstein(2, 0.2f);
  EXPECT_EQ(t.dims(), (volren::Dims{2, 2, 2}));
}
