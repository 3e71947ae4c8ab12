// Illumination lookup tables (SPEC §7).
#include "volren/illumination.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "volren/error.hpp"
#include "volren/limits.hpp"

namespace volren {

double henyey_greenstein_phase(double cos_theta, double g) {
  const double denom = 1.0 + g * g - 2.0 * g * cos_theta;
  if (!(denom > 0.0)) return 0.0;
  return (1.0 / (4.0 * std::numbers::pi)) * (1.0 - g * g) / (denom * std::sqrt(denom));
}

namespace {

void validate_table_args(int n, float g) {
  if (n < 2) {
    throw Error(ErrorCategory::invalid_argument, "n",
                "illumination table size must be >= 2, got " + std::to_string(n));
  }
  // At |g| = 1 the phase function is a delta function: (1 - g^2) makes every texel 0, a table
  // that reflects no light at all, so it is refused rather than returned.
  if (!(g > -1.0f && g < 1.0f)) {
    throw Error(ErrorCategory::invalid_argument, "g",
                "anisotropy must be in (-1, 1), got " + std::to_string(g) +
                    (std::abs(g) == 1.0f ? " (at |g| = 1 the phase function is a delta "
                                           "function, which a table holds as zeros)"
                                         : ""));
  }
}

template <class CosTheta>
Volume make_table(int n, float g, CosTheta cos_theta) {
  validate_table_args(n, g);
  const auto un = static_cast<std::size_t>(n);
  // n^3 overflows size_t for n > 2642245, so the product is checked in two steps.
  check_host_allocation(un * un, un * sizeof(float), "n");
  std::vector<float> data(un * un * un);
  for (int c = 0; c < n; ++c) {
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) {
        const std::size_t idx =
            static_cast<std::size_t>(c) * un * un + static_cast<std::size_t>(a) * un + b;
        data[idx] = static_cast<float>(henyey_greenstein_phase(cos_theta(a, b, c), g));
      }
    }
  }
  return Volume::from_vector(Dims{un, un, un}, std::move(data));
}

}  // namespace

Volume henyey_greenstein(int n, float g) {
  const double step = std::numbers::pi / n;
  return make_table(n, g, [step](int a, int b, int c) {
    const double alpha = a * step, beta = b * step, gamma = c * step;
    // lo' = Rx(gamma) (sin a, 0, cos a) = (sin a, -sin g cos a, cos g cos a); li = (sin b, 0, cos
    // b).
    return std::sin(alpha) * std::sin(beta) + std::cos(gamma) * std::cos(alpha) * std::cos(beta);
  });
}

Volume henyey_greenstein_physical(int n, float g) {
  const double step = std::numbers::pi / n;
  return make_table(n, g, [step](int a, int b, int c) {
    const double alpha = (a + 0.5) * step, beta = (b + 0.5) * step, gamma = (c + 0.5) * step;
    return -(std::cos(alpha) * std::cos(beta) + std::sin(alpha) * std::sin(beta) * std::cos(gamma));
  });
}

}  // namespace volren
