// Clip planes and clip boxes of a pass (docs/clipping.md): convex regions that cut each ray's
// sample interval before it is marched, so samples outside them are never taken.
//
// A plane keeps the side its normal points to; a box keeps its inside; several clip objects
// keep their intersection. Samples stay on the grid t_k = t0 + k*Delta of the unclipped ray
// (SPEC §4): clipping removes samples, it never moves them.
#pragma once

#include <string>
#include <vector>

#include "volren/math.hpp"

namespace volren {

/// What a clip object's coordinates are measured in.
enum class ClipUnits {
  /// World coordinates: the pass's box is [-b, b] with b = (1, ...) (SPEC §2), origin at its
  /// centre. 1 is half the box's x extent.
  box,
  /// The pass's element_size units (e.g. micrometres), measured from the box centre along the
  /// world axes: a length L here is L * 2 / (s_x * n_x) world units (n_x, s_x: E's x dims and
  /// spacing), the same scale on every axis.
  physical,
};
const char* to_string(ClipUnits units) noexcept;
/// Parses "box" | "physical"; throws Error(invalid_argument) naming `argument`.
ClipUnits parse_clip_units(const std::string& name, const std::string& argument = "units");

/// Keeps the points x with dot(normalize(normal), x) >= offset: the side the normal points to.
/// `offset` is the plane's signed distance from the box centre along the unit normal, so 0 is a
/// plane through the centre. The normal need not be unit length; it must not be zero.
struct ClipPlane {
  Vec3 normal{0.0f, 0.0f, 1.0f};
  float offset = 0.0f;
  ClipUnits units = ClipUnits::box;

  /// The plane through `point` with `normal` (offset = dot(normalize(normal), point)). Throws
  /// Error(invalid_argument) naming "normal" for a zero or non-finite normal.
  static ClipPlane through(Vec3 point, Vec3 normal, ClipUnits units = ClipUnits::box);
  friend bool operator==(const ClipPlane&, const ClipPlane&) = default;
};

/// Keeps the inside of an oriented box: the points x with |dot(axis_i, x - center)| <= size_i/2
/// for the three axes, axis_i = column i of `rotation` (a rotation matrix, like a camera's).
struct ClipBox {
  Vec3 center{0.0f, 0.0f, 0.0f};
  Vec3 size{2.0f, 2.0f, 2.0f};  ///< full edge lengths along the box's own axes, each > 0
  Mat3 rotation = Mat3::identity();
  ClipUnits units = ClipUnits::box;

  friend bool operator==(const ClipBox& a, const ClipBox& b);
};

/// Every clip object of a pass; the pass keeps their intersection. Empty: nothing is clipped.
struct Clipping {
  std::vector<ClipPlane> planes;
  std::vector<ClipBox> boxes;

  bool empty() const { return planes.empty() && boxes.empty(); }
  friend bool operator==(const Clipping&, const Clipping&) = default;
};

/// Throws Error(invalid_argument) naming the field ("<argument>.planes[1].normal") when a
/// normal is zero or not finite, an offset or centre is not finite, a size is not finite and
/// > 0, or a box's rotation is not a rotation (orthonormal within 1e-3, determinant +1).
void validate_clipping(const Clipping& clipping, const std::string& argument = "clipping");

}  // namespace volren
