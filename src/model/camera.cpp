// Camera rotation composition and validation (SPEC §3, §12).
#include "volren/camera.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "volren/error.hpp"

namespace volren {

Camera& Camera::rotate(double a_deg, double b_deg, double c_deg) {
  rotation = rotation * rotation_x(a_deg) * rotation_y(b_deg) * rotation_z(c_deg);
  return *this;
}

Vec3 Camera::eye() const { return x_offset * rotation.column(0) - distance * rotation.column(2); }

namespace {
void require_finite(float v, const char* name) {
  if (!std::isfinite(v)) {
    throw Error(ErrorCategory::invalid_argument, name, "must be finite, got " + std::to_string(v));
  }
}
}  // namespace

void Camera::validate() const {
  require_finite(distance, "camera.distance");
  require_finite(focal_length, "camera.focal_length");
  require_finite(x_offset, "camera.x_offset");
  if (!(focal_length > 0.0f)) {
    throw Error(ErrorCategory::invalid_argument, "camera.focal_length",
                "must be > 0, got " + std::to_string(focal_length));
  }
  // A ray's direction (u, v, f) is normalized in float: its length overflows from f = 1.8e19
  // on, and every ray then misses the box (a black image). The bound leaves a wide margin.
  if (focal_length > kMaxFocalLength) {
    char got[32];
    std::snprintf(got, sizeof got, "%g", static_cast<double>(focal_length));
    throw Error(ErrorCategory::invalid_argument, "camera.focal_length",
                std::string("must be <= 1e18 (a field of view of 2e-18 radians; larger values "
                            "overflow the ray directions in float), got ") +
                    got);
  }
  for (const auto& row : rotation.m) {
    for (float v : row) {
      if (!std::isfinite(v)) {
        throw Error(ErrorCategory::invalid_argument, "camera.rotation", "must be finite");
      }
    }
  }
  // R^T R = I within 1e-3: the columns must be the camera's unit axes.
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double d = dot(rotation.column(i), rotation.column(j)) - (i == j ? 1.0 : 0.0);
      if (std::abs(d) > 1e-3) {
        throw Error(ErrorCategory::invalid_argument, "camera.rotation",
                    "must be orthonormal (columns are the camera axes)");
      }
    }
  }
}

}  // namespace volren
