// Small value types for 3-D math used by the public API and by the kernels.
#pragma once

#include <cmath>

#include "volren/config.hpp"

namespace volren {

struct Vec3 {
  float x = 0.0f;
  float y = 0.0f;
  float z = 0.0f;

  constexpr Vec3() = default;
  VOLREN_HD_INLINE constexpr Vec3(float x_, float y_, float z_) : x(x_), y(y_), z(z_) {}

  VOLREN_HD_INLINE constexpr float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
};

VOLREN_HD_INLINE constexpr Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
VOLREN_HD_INLINE constexpr Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
VOLREN_HD_INLINE constexpr Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
VOLREN_HD_INLINE constexpr Vec3 operator*(Vec3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
VOLREN_HD_INLINE constexpr Vec3 operator*(float s, Vec3 a) { return {a.x * s, a.y * s, a.z * s}; }
VOLREN_HD_INLINE constexpr Vec3 operator/(Vec3 a, float s) { return {a.x / s, a.y / s, a.z / s}; }
VOLREN_HD_INLINE constexpr Vec3 operator/(Vec3 a, Vec3 b) { return {a.x / b.x, a.y / b.y, a.z / b.z}; }
/// Component-wise product (colours).
VOLREN_HD_INLINE constexpr Vec3 hadamard(Vec3 a, Vec3 b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
VOLREN_HD_INLINE constexpr float dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
VOLREN_HD_INLINE float length(Vec3 a) { return sqrtf(dot(a, a)); }
VOLREN_HD_INLINE constexpr bool operator==(Vec3 a, Vec3 b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

/// 3x3 matrix, row-major: m[row][col]. A camera rotation's columns are the
/// camera axes expressed in world coordinates (SPEC §3).
struct Mat3 {
  float m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

  static constexpr Mat3 identity() { return Mat3{}; }
  VOLREN_HD_INLINE constexpr Vec3 column(int c) const { return {m[0][c], m[1][c], m[2][c]}; }
};

Mat3 operator*(const Mat3& a, const Mat3& b);
/// Rotation about x by `degrees` (right-handed): [1 0 0; 0 c -s; 0 s c].
Mat3 rotation_x(double degrees);
/// Rotation about y by `degrees`: [c 0 s; 0 1 0; -s 0 c].
Mat3 rotation_y(double degrees);
/// Rotation about z by `degrees`: [c -s 0; s c 0; 0 0 1].
Mat3 rotation_z(double degrees);

}  // namespace volren
