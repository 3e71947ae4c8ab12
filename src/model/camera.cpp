// Camera orientations (rotate, named views, orbit, look-at) and validation (SPEC §3, §12;
// docs/conventions.md).
#include "volren/camera.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "model/echo.hpp"
#include "volren/error.hpp"

namespace volren {

namespace {

constexpr std::array<CameraView, 6> kViews = {CameraView::front, CameraView::back,
                                              CameraView::left,  CameraView::right,
                                              CameraView::top,   CameraView::bottom};

struct D3 {
  double x, y, z;
};
D3 operator-(D3 a, D3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
D3 operator*(double s, D3 a) { return {s * a.x, s * a.y, s * a.z}; }
double dot(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
D3 cross(D3 a, D3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double norm(D3 a) { return std::sqrt(dot(a, a)); }
D3 to_d3(Vec3 v) { return {v.x, v.y, v.z}; }

void require_finite(Vec3 v, const char* name) {
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
    throw Error(ErrorCategory::invalid_argument, name, "must be finite");
  }
}

/// The rotation whose columns are x^, y^, z^.
Mat3 from_axes(D3 x, D3 y, D3 z) {
  Mat3 r;
  const D3 axes[3] = {x, y, z};
  for (int c = 0; c < 3; ++c) {
    r.m[0][c] = static_cast<float>(axes[c].x);
    r.m[1][c] = static_cast<float>(axes[c].y);
    r.m[2][c] = static_cast<float>(axes[c].z);
  }
  return r;
}

}  // namespace

const char* to_string(CameraView view) noexcept {
  switch (view) {
    case CameraView::front:
      return "front";
    case CameraView::back:
      return "back";
    case CameraView::left:
      return "left";
    case CameraView::right:
      return "right";
    case CameraView::top:
      return "top";
    case CameraView::bottom:
      return "bottom";
  }
  return "front";
}

CameraView parse_camera_view(std::string_view name, const std::string& argument) {
  std::string names;
  for (CameraView v : kViews) {
    if (name == to_string(v)) return v;
    names += std::string(names.empty() ? "" : ", ") + to_string(v);
  }
  throw Error(ErrorCategory::invalid_argument, argument,
              "must be one of " + names + ", got " + detail::quoted(name));
}

Mat3 camera_view_rotation(CameraView view) {
  // Columns x^, y^, z^ (docs/conventions.md, "Named views"); y^ = +y except for top and bottom,
  // which turn the front camera about x^ by -90 and +90 degrees.
  switch (view) {
    case CameraView::front:
      return from_axes({1, 0, 0}, {0, 1, 0}, {0, 0, 1});  // identity
    case CameraView::back:
      return from_axes({-1, 0, 0}, {0, 1, 0}, {0, 0, -1});  // Ry(180)
    case CameraView::left:
      return from_axes({0, 0, -1}, {0, 1, 0}, {1, 0, 0});  // Ry(90): eye on the -x side
    case CameraView::right:
      return from_axes({0, 0, 1}, {0, 1, 0}, {-1, 0, 0});  // Ry(-90): eye on the +x side
    case CameraView::top:
      return from_axes({1, 0, 0}, {0, 0, -1}, {0, 1, 0});  // Rx(-90): eye on the -y side
    case CameraView::bottom:
      return from_axes({1, 0, 0}, {0, 0, 1}, {0, -1, 0});  // Rx(90): eye on the +y side
  }
  return Mat3::identity();
}

Camera& Camera::rotate(double a_deg, double b_deg, double c_deg) {
  rotation = rotation * rotation_x(a_deg) * rotation_y(b_deg) * rotation_z(c_deg);
  return *this;
}

Camera& Camera::set_view(CameraView view) {
  rotation = camera_view_rotation(view);
  return *this;
}

Camera& Camera::orbit(double azimuth_deg, double elevation_deg) {
  if (!std::isfinite(azimuth_deg)) {
    throw Error(ErrorCategory::invalid_argument, "azimuth", "must be finite (degrees)");
  }
  if (!std::isfinite(elevation_deg) || elevation_deg < -90.0 || elevation_deg > 90.0) {
    throw Error(ErrorCategory::invalid_argument, "elevation",
                "must be in [-90, 90] degrees (90 = top, -90 = bottom), got " +
                    std::to_string(elevation_deg));
  }
  // Ry(-az) * Rx(-el), in closed form and double precision, so that the quarter turns (az 90,
  // el 90, ...) give the named views' exact zeros.
  const double k = std::numbers::pi / 180.0;
  const auto exact = [](double v) { return std::abs(v) < 1e-15 ? 0.0 : v; };
  const double sa = exact(std::sin(azimuth_deg * k)), ca = exact(std::cos(azimuth_deg * k));
  const double se = exact(std::sin(elevation_deg * k)), ce = exact(std::cos(elevation_deg * k));
  rotation = from_axes({ca, 0.0, sa}, {sa * se, ce, -ca * se}, {-sa * ce, se, ca * ce});
  return *this;
}

Camera& Camera::look_at(Vec3 eye, Vec3 target, Vec3 up) {
  require_finite(eye, "eye");
  require_finite(target, "target");
  require_finite(up, "up");
  const D3 e = to_d3(eye), t = to_d3(target), u = to_d3(up);
  const double d = norm(e);
  if (!(d > 0.0)) {
    throw Error(ErrorCategory::invalid_argument, "eye",
                "must not be the box centre (0, 0, 0): the camera looks through the centre, so "
                "its eye needs a distance from it");
  }
  const D3 view = t - e;
  const double reach = norm(view);
  if (!(reach > 0.0)) {
    throw Error(ErrorCategory::invalid_argument, "target", "must differ from the eye");
  }
  const D3 z = (1.0 / d) * (-1.0 * e);  // o = -d z^: the axis from the eye through the centre
  if (norm(cross(view, z)) > 1e-4 * reach || dot(view, z) <= 0.0) {
    throw Error(ErrorCategory::invalid_argument, "target",
                "must lie on the ray from the eye through the box centre (0, 0, 0): the camera "
                "of SPEC §3 always looks through the centre (give the centre, or a point "
                "between the eye and it, or beyond it)");
  }
  const D3 up_across = u - dot(u, z) * z;
  const double across = norm(up_across);
  if (!(across > 1e-6 * norm(u))) {
    throw Error(ErrorCategory::invalid_argument, "up",
                "must not be zero or parallel to the viewing direction (eye to target)");
  }
  const D3 y = (-1.0 / across) * up_across;  // image rows grow along +y^: up is -y^
  rotation = from_axes(cross(y, z), y, z);
  distance = static_cast<float>(d);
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
