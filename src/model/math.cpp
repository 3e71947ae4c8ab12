// Rotation matrices for the camera (conventions in docs/conventions.md).
#include "volren/math.hpp"

#include <cmath>
#include <numbers>

namespace volren {

Mat3 operator*(const Mat3& a, const Mat3& b) {
  // Accumulate in double so that long rotate() chains drift as little as possible.
  Mat3 r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double s = 0.0;
      for (int k = 0; k < 3; ++k) s += static_cast<double>(a.m[i][k]) * b.m[k][j];
      r.m[i][j] = static_cast<float>(s);
    }
  }
  return r;
}

namespace {
struct SinCos {
  float s;
  float c;
};
SinCos sincos_degrees(double degrees) {
  const double rad = degrees * std::numbers::pi / 180.0;
  return {static_cast<float>(std::sin(rad)), static_cast<float>(std::cos(rad))};
}
}  // namespace

Mat3 rotation_x(double degrees) {
  const auto [s, c] = sincos_degrees(degrees);
  Mat3 r;
  r.m[1][1] = c;
  r.m[1][2] = -s;
  r.m[2][1] = s;
  r.m[2][2] = c;
  return r;
}

Mat3 rotation_y(double degrees) {
  const auto [s, c] = sincos_degrees(degrees);
  Mat3 r;
  r.m[0][0] = c;
  r.m[0][2] = s;
  r.m[2][0] = -s;
  r.m[2][2] = c;
  return r;
}

Mat3 rotation_z(double degrees) {
  const auto [s, c] = sincos_degrees(degrees);
  Mat3 r;
  r.m[0][0] = c;
  r.m[0][1] = -s;
  r.m[1][0] = s;
  r.m[1][1] = c;
  return r;
}

}  // namespace volren
