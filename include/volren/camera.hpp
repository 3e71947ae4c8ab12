// The pinhole camera of SPEC §3 (paper §2.3.2, Eq. 10).
#pragma once

#include "volren/math.hpp"

namespace volren {

struct Camera {
  /// The largest focal_length validate() accepts (ray directions overflow float near 1.8e19).
  static constexpr float kMaxFocalLength = 1e18f;

  /// Columns are the camera axes x^, y^, z^ in world coordinates.
  Mat3 rotation = Mat3::identity();
  /// Distance from the eye to the box centre along -z^.
  float distance = 6.0f;
  /// Distance eye -> image plane, in normalized image units (the plane spans u in [-1, 1]).
  float focal_length = 3.0f;
  /// Horizontal eye offset c along x^ (stereo, SPEC §8); 0 for mono.
  float x_offset = 0.0f;

  /// The toolbox's rotate(a, b, c), in degrees: R <- R * Rx(a) * Ry(b) * Rz(c).
  Camera& rotate(double a_deg, double b_deg, double c_deg);

  /// Eye position o = c*x^ - d*z^.
  Vec3 eye() const;

  /// Throws Error(invalid_argument) naming the field when a value is not finite,
  /// focal_length is not in (0, kMaxFocalLength], or rotation is not orthonormal (tolerance
  /// 1e-3).
  void validate() const;
};

/// Off-axis stereo (SPEC §8): how the two eye images are combined.
enum class StereoMode { anaglyph, side_by_side };

/// A scene's "stereo": every image is an off-axis pair (docs/stereo.md).
struct StereoOptions {
  StereoMode mode = StereoMode::anaglyph;
  /// c_total: the requested camera x-offset; each eye is offset by +-c_total/2.
  float x_offset = 0.06f;
};

}  // namespace volren
