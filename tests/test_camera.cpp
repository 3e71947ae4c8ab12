// The camera (SPEC §3): rotate() composition against double matrices written
// here, eye and ray directions against the closed forms, validate(), and the
// slab clip against hand-worked cases.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>

#include "core/ray.hpp"
#include "render/prepare.hpp"
#include "volren/camera.hpp"
#include "volren/error.hpp"

namespace {

using M3 = std::array<std::array<double, 3>, 3>;
using V3 = std::array<double, 3>;

double rad(double deg) { return deg * std::numbers::pi / 180.0; }

M3 rx(double deg) {
  const double c = std::cos(rad(deg)), s = std::sin(rad(deg));
  return M3{{{1, 0, 0}, {0, c, -s}, {0, s, c}}};
}
M3 ry(double deg) {
  const double c = std::cos(rad(deg)), s = std::sin(rad(deg));
  return M3{{{c, 0, s}, {0, 1, 0}, {-s, 0, c}}};
}
M3 rz(double deg) {
  const double c = std::cos(rad(deg)), s = std::sin(rad(deg));
  return M3{{{c, -s, 0}, {s, c, 0}, {0, 0, 1}}};
}
M3 mul(const M3& a, const M3& b) {
  M3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[i][j] += a[i][k] * b[k][j];
  return r;
}
M3 identity() { return M3{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}; }
V3 column(const M3& m, int c) { return {m[0][c], m[1][c], m[2][c]}; }

M3 to_double(const volren::Mat3& m) {
  M3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = m.m[i][j];
  return r;
}

volren::Mat3 to_float(const M3& m) {
  volren::Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.m[i][j] = static_cast<float>(m[i][j]);
  return r;
}

void expect_matrix_near(const volren::Mat3& actual, const M3& expected, double tol) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(actual.m[i][j], expected[i][j], tol) << "element (" << i << ", " << j << ")";
}

void expect_vec_near(volren::Vec3 actual, const V3& expected, double tol, const std::string& what) {
  EXPECT_NEAR(actual.x, expected[0], tol) << what << ".x";
  EXPECT_NEAR(actual.y, expected[1], tol) << what << ".y";
  EXPECT_NEAR(actual.z, expected[2], tol) << what << ".z";
}

void expect_error_naming(const std::function<void()>& fn, const std::string& name) {
  try {
    fn();
    ADD_FAILURE() << "expected volren::Error naming " << name;
  } catch (const volren::Error& e) {
    EXPECT_EQ(e.category(), volren::ErrorCategory::invalid_argument) << e.what();
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

}  // namespace

TEST(CameraRotate, DefaultIsIdentity) {
  volren::Camera cam;
  expect_matrix_near(cam.rotation, identity(), 0.0);
  EXPECT_EQ(cam.distance, 6.0f);
  EXPECT_EQ(cam.focal_length, 3.0f);
  EXPECT_EQ(cam.x_offset, 0.0f);
}

TEST(CameraRotate, SingleAxisMatrices) {
  for (double deg : {30.0, -45.0, 90.0, 137.0}) {
    SCOPED_TRACE(deg);
    expect_matrix_near(volren::Camera().rotate(deg, 0, 0).rotation, rx(deg), 1e-6);
    expect_matrix_near(volren::Camera().rotate(0, deg, 0).rotation, ry(deg), 1e-6);
    expect_matrix_near(volren::Camera().rotate(0, 0, deg).rotation, rz(deg), 1e-6);
  }
}

TEST(CameraRotate, ComposesAsRxRyRz) {
  // Angles chosen so that every ordering of the three factors differs.
  const double a = 25, b = -40, c = 70;
  const M3 expected = mul(mul(rx(a), ry(b)), rz(c));
  expect_matrix_near(volren::Camera().rotate(a, b, c).rotation, expected, 1e-6);
  // The reversed order is far from it, so the check above has teeth.
  const M3 reversed = mul(mul(rz(c), ry(b)), rx(a));
  double diff = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) diff = std::max(diff, std::abs(expected[i][j] - reversed[i][j]));
  EXPECT_GT(diff, 0.1);
}

TEST(CameraRotate, SuccessiveCallsRightMultiply) {
  const M3 first = mul(mul(rx(90), ry(0)), rz(0));
  const M3 second = mul(mul(rx(-15), ry(15)), rz(15));
  volren::Camera cam;
  cam.rotate(90, 0, 0).rotate(-15, 15, 15);
  expect_matrix_near(cam.rotation, mul(first, second), 1e-6);

  const M3 p = mul(mul(rx(10), ry(20)), rz(30));
  const M3 q = mul(mul(rx(-50), ry(65)), rz(-80));
  volren::Camera cam2;
  cam2.rotate(10, 20, 30);
  cam2.rotate(-50, 65, -80);
  expect_matrix_near(cam2.rotation, mul(p, q), 1e-6);
  // Left multiplication (Q * P) would be a different matrix.
  const M3 wrong = mul(q, p);
  double diff = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) diff = std::max(diff, std::abs(wrong[i][j] - mul(p, q)[i][j]));
  EXPECT_GT(diff, 0.1);
}

TEST(CameraRotate, StartsFromCurrentRotation) {
  volren::Camera cam;
  cam.rotation = to_float(rz(33));
  cam.rotate(12, 0, -7);
  expect_matrix_near(cam.rotation, mul(rz(33), mul(mul(rx(12), ry(0)), rz(-7))), 1e-6);
}

TEST(CameraRotate, NinetyAboutXByHand) {
  // Rx(90) = [1 0 0; 0 0 -1; 0 1 0]: x^ = (1,0,0), y^ = (0,0,1), z^ = (0,-1,0).
  volren::Camera cam;
  cam.rotate(90, 0, 0);
  expect_vec_near(cam.rotation.column(0), {1, 0, 0}, 1e-6, "x^");
  expect_vec_near(cam.rotation.column(1), {0, 0, 1}, 1e-6, "y^");
  expect_vec_near(cam.rotation.column(2), {0, -1, 0}, 1e-6, "z^");
  // The eye sits at -d z^ = (0, d, 0) and looks along -y.
  expect_vec_near(cam.eye(), {0, 6, 0}, 1e-5, "eye");
}

TEST(CameraRotate, StaysOrthonormalOverManyCalls) {
  volren::Camera cam;
  for (int i = 0; i < 240; ++i) cam.rotate(0, 5, 0);  // 1200 degrees, as in SPEC §13
  const M3 r = to_double(cam.rotation);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double d = 0;
      for (int k = 0; k < 3; ++k) d += r[k][i] * r[k][j];
      EXPECT_NEAR(d, i == j ? 1.0 : 0.0, 1e-4);
    }
  }
  EXPECT_NO_THROW(cam.validate());
  // 1200 = 3*360 + 120.
  expect_matrix_near(cam.rotation, ry(120), 1e-4);
}

TEST(CameraEye, OffsetAlongXMinusDistanceAlongZ) {
  volren::Camera cam;
  cam.rotate(-20, 35, 110);
  cam.distance = 4.5f;
  cam.x_offset = 0.3f;
  const M3 r = mul(mul(rx(-20), ry(35)), rz(110));
  const V3 x = column(r, 0), z = column(r, 2);
  const V3 expected = {0.3 * x[0] - 4.5 * z[0], 0.3 * x[1] - 4.5 * z[1], 0.3 * x[2] - 4.5 * z[2]};
  expect_vec_near(cam.eye(), expected, 1e-5, "eye");
}

TEST(CameraParams, CopiesAxesEyeAndSize) {
  volren::Camera cam;
  cam.rotate(15, -60, 45);
  cam.distance = 7.0f;
  cam.focal_length = 2.5f;
  cam.x_offset = -0.2f;
  const M3 r = mul(mul(rx(15), ry(-60)), rz(45));
  const volren::core::CameraParams p = volren::detail::make_camera_params(cam, 37, 19);
  expect_vec_near(p.x_axis, column(r, 0), 1e-6, "x_axis");
  expect_vec_near(p.y_axis, column(r, 1), 1e-6, "y_axis");
  expect_vec_near(p.z_axis, column(r, 2), 1e-6, "z_axis");
  const V3 x = column(r, 0), z = column(r, 2);
  expect_vec_near(p.eye, {-0.2 * x[0] - 7 * z[0], -0.2 * x[1] - 7 * z[1], -0.2 * x[2] - 7 * z[2]},
                  1e-5, "eye");
  EXPECT_EQ(p.focal_length, 2.5f);
  EXPECT_EQ(p.width, 37);
  EXPECT_EQ(p.height, 19);
}

TEST(CameraRays, PixelCentresAndDirections) {
  volren::Camera cam;
  cam.rotate(-15, 15, 15);
  cam.distance = 5.0f;
  cam.focal_length = 1.7f;
  cam.x_offset = 0.4f;
  const M3 r = mul(mul(rx(-15), ry(15)), rz(15));
  const V3 x = column(r, 0), y = column(r, 1), z = column(r, 2);
  const int w = 10, h = 6;
  const auto params = volren::detail::make_camera_params(cam, w, h);
  for (int py : {0, 1, 3, h - 1}) {
    for (int px : {0, 4, 7, w - 1}) {
      const double u = 2.0 * (px + 0.5) / w - 1.0;
      const double v = (2.0 * (py + 0.5) / h - 1.0) * (static_cast<double>(h) / w);
      V3 d;
      for (int i = 0; i < 3; ++i) d[i] = u * x[i] + v * y[i] + 1.7 * z[i];
      const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      for (double& c : d) c /= len;
      const volren::core::Ray ray = volren::core::camera_ray(params, px, py);
      const std::string where = "px=" + std::to_string(px) + " py=" + std::to_string(py);
      expect_vec_near(ray.dir, d, 1e-6, where + " dir");
      EXPECT_NEAR(volren::length(ray.dir), 1.0, 1e-6) << where;
      expect_vec_near(ray.origin,
                      {0.4 * x[0] - 5 * z[0], 0.4 * x[1] - 5 * z[1], 0.4 * x[2] - 5 * z[2]}, 1e-5,
                      where + " origin");
    }
  }
}

TEST(CameraRays, AspectRatioScalesV) {
  // Identity rotation: dir = normalize(u, v, f), so u = f dx/dz and v = f dy/dz.
  const float f = 2.0f;
  volren::Camera cam;
  cam.focal_length = f;
  for (auto [w, h] : {std::pair{8, 4}, std::pair{4, 8}, std::pair{5, 5}}) {
    const auto params = volren::detail::make_camera_params(cam, w, h);
    const double aspect = static_cast<double>(h) / w;
    auto uv = [&](int px, int py) {
      const volren::core::Ray ray = volren::core::camera_ray(params, px, py);
      return std::pair<double, double>{f * ray.dir.x / ray.dir.z, f * ray.dir.y / ray.dir.z};
    };
    // Extreme pixel centres lie half a pixel inside +-1 (u) and +-H/W (v).
    EXPECT_NEAR(uv(0, 0).first, -1.0 + 1.0 / w, 1e-6) << w << "x" << h;
    EXPECT_NEAR(uv(w - 1, 0).first, 1.0 - 1.0 / w, 1e-6) << w << "x" << h;
    EXPECT_NEAR(uv(0, 0).second, -aspect * (1.0 - 1.0 / h), 1e-6) << w << "x" << h;
    EXPECT_NEAR(uv(0, h - 1).second, aspect * (1.0 - 1.0 / h), 1e-6) << w << "x" << h;
    // Square pixels: one pixel step is the same in u and in v.
    EXPECT_NEAR(uv(1, 0).first - uv(0, 0).first, uv(0, 1).second - uv(0, 0).second, 1e-6);
  }
}

TEST(CameraRays, CentrePixelOfOddImageLooksAtBoxCentre) {
  volren::Camera cam;
  cam.rotate(30, 60, -10);
  const auto params = volren::detail::make_camera_params(cam, 9, 7);
  const volren::core::Ray ray = volren::core::camera_ray(params, 4, 3);
  const V3 z = column(mul(mul(rx(30), ry(60)), rz(-10)), 2);
  expect_vec_near(ray.dir, z, 1e-6, "dir");
}

TEST(CameraValidate, AcceptsDefaultsAndRotations) {
  EXPECT_NO_THROW(volren::Camera().validate());
  volren::Camera cam;
  cam.rotate(90, 0, 0).rotate(-15, 15, 15);
  cam.x_offset = -0.5f;
  EXPECT_NO_THROW(cam.validate());
}

TEST(CameraValidate, NonFiniteFields) {
  for (float bad : {kNaN, kInf, -kInf}) {
    SCOPED_TRACE(bad);
    expect_error_naming(
        [&] {
          volren::Camera c;
          c.distance = bad;
          c.validate();
        },
        "camera.distance");
    expect_error_naming(
        [&] {
          volren::Camera c;
          c.focal_length = bad;
          c.validate();
        },
        "camera.focal_length");
    expect_error_naming(
        [&] {
          volren::Camera c;
          c.x_offset = bad;
          c.validate();
        },
        "camera.x_offset");
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        expect_error_naming(
            [&] {
              volren::Camera c;
              c.rotation.m[i][j] = bad;
              c.validate();
            },
            "camera.rotation");
      }
    }
  }
}

TEST(CameraValidate, FocalLengthMustBePositive) {
  for (float f : {0.0f, -0.0f, -1.0f, -1e-6f}) {
    SCOPED_TRACE(f);
    expect_error_naming(
        [&] {
          volren::Camera c;
          c.focal_length = f;
          c.validate();
        },
        "camera.focal_length");
  }
  volren::Camera tiny;
  tiny.focal_length = 1e-6f;
  EXPECT_NO_THROW(tiny.validate());
}

TEST(CameraValidate, RotationMustBeOrthonormal) {
  volren::Camera scaled;
  scaled.rotation.m[0][0] = 2.0f;
  expect_error_naming([&] { scaled.validate(); }, "camera.rotation");
  volren::Camera sheared;
  sheared.rotation.m[0][1] = 0.5f;
  expect_error_naming([&] { sheared.validate(); }, "camera.rotation");
}

namespace {

bool clip(volren::Vec3 o, volren::Vec3 d, volren::Vec3 b, float& t0, float& t1) {
  const float len = volren::length(d);
  return volren::core::clip_to_box({o, d / len}, b, t0, t1);
}

}  // namespace

TEST(CameraClip, AxisAlignedHitFromOutside) {
  float t0 = -1, t1 = -1;
  ASSERT_TRUE(clip({0, 0, -6}, {0, 0, 1}, {1, 1, 1}, t0, t1));
  EXPECT_FLOAT_EQ(t0, 5.0f);
  EXPECT_FLOAT_EQ(t1, 7.0f);
  // Non-cubic box, b = (1, 0.5, 2).
  ASSERT_TRUE(clip({0, 0, -6}, {0, 0, 1}, {1, 0.5f, 2}, t0, t1));
  EXPECT_FLOAT_EQ(t0, 4.0f);
  EXPECT_FLOAT_EQ(t1, 8.0f);
  // Negative direction along x.
  ASSERT_TRUE(clip({5, 0.2f, -0.3f}, {-1, 0, 0}, {1, 1, 1}, t0, t1));
  EXPECT_FLOAT_EQ(t0, 4.0f);
  EXPECT_FLOAT_EQ(t1, 6.0f);
}

TEST(CameraClip, DiagonalHit) {
  // From (-3,-3,-3) along (1,1,1)/sqrt3: enters at (-1,-1,-1), leaves at (1,1,1).
  float t0, t1;
  ASSERT_TRUE(clip({-3, -3, -3}, {1, 1, 1}, {1, 1, 1}, t0, t1));
  EXPECT_NEAR(t0, 2.0 * std::sqrt(3.0), 1e-5);
  EXPECT_NEAR(t1, 4.0 * std::sqrt(3.0), 1e-5);
  // Oblique: p = (-3, 0, -6) + t'(1, 0, 2), t = sqrt5 t'. The x slab holds
  // t' in [2, 4], the z slab t' in [2.5, 3.5]; the hit is their overlap.
  ASSERT_TRUE(clip({-3, 0, -6}, {1, 0, 2}, {1, 1, 1}, t0, t1));
  EXPECT_NEAR(t0, 2.5 * std::sqrt(5.0), 1e-5);
  EXPECT_NEAR(t1, 3.5 * std::sqrt(5.0), 1e-5);
}

TEST(CameraClip, OriginInsideStartsAtZero) {
  float t0, t1;
  ASSERT_TRUE(clip({0, 0, 0}, {0, 0, 1}, {1, 1, 1}, t0, t1));
  EXPECT_EQ(t0, 0.0f);
  EXPECT_FLOAT_EQ(t1, 1.0f);
  ASSERT_TRUE(clip({0.5f, 0, 0}, {-1, 0, 0}, {1, 1, 1}, t0, t1));
  EXPECT_EQ(t0, 0.0f);
  EXPECT_FLOAT_EQ(t1, 1.5f);
}

TEST(CameraClip, Misses) {
  float t0, t1;
  // Parallel to z, outside the y slab.
  EXPECT_FALSE(clip({0, 2, -6}, {0, 0, 1}, {1, 1, 1}, t0, t1));
  // Box behind the origin.
  EXPECT_FALSE(clip({0, 0, 6}, {0, 0, 1}, {1, 1, 1}, t0, t1));
  // Oblique miss: x = t/sqrt2 reaches 1 before z = -6 + t/sqrt2 reaches -1.
  EXPECT_FALSE(clip({0, 0, -6}, {1, 0, 1}, {1, 1, 1}, t0, t1));
  // Passes beside an edge: p = (-3, 0, -6) + t'(1, 0, 1); x slab t' in [2, 4],
  // z slab t' in [5, 7] -- no overlap.
  EXPECT_FALSE(clip({-3, 0, -6}, {1, 0, 1}, {1, 1, 1}, t0, t1));
  // Pointing away while outside on x.
  EXPECT_FALSE(clip({3, 0, 0}, {1, 0, 0}, {1, 1, 1}, t0, t1));
}

TEST(CameraClip, CameraCentreRayHitsBox) {
  // The default camera's centre ray meets the unit box at t = d - 1 and d + 1.
  volren::Camera cam;
  cam.rotate(40, -25, 10);
  const auto params = volren::detail::make_camera_params(cam, 3, 3);
  const volren::core::Ray ray = volren::core::camera_ray(params, 1, 1);
  float t0, t1;
  // The ray runs along z^, not an axis of the box, so the hit interval is
  // inside [d - sqrt3, d + sqrt3] and contains the centre at t = d.
  ASSERT_TRUE(volren::core::clip_to_box(ray, {1, 1, 1}, t0, t1));
  EXPECT_LE(t0, 6.0f);
  EXPECT_GE(t1, 6.0f);
  EXPECT_GE(t0, 6.0f - std::sqrt(3.0f) - 1e-4f);
  EXPECT_LE(t1, 6.0f + std::sqrt(3.0f) + 1e-4f);
  // With identity rotation it is exactly d -/+ 1.
  const auto p0 = volren::detail::make_camera_params(volren::Camera(), 3, 3);
  ASSERT_TRUE(volren::core::clip_to_box(volren::core::camera_ray(p0, 1, 1), {1, 1, 1}, t0, t1));
  EXPECT_FLOAT_EQ(t0, 5.0f);
  EXPECT_FLOAT_EQ(t1, 7.0f);
}
