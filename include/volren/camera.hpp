// The pinhole camera of SPEC §3 (paper §2.3.2, Eq. 10).
#pragma once

#include <string>
#include <string_view>

#include "volren/math.hpp"

namespace volren {

/// The six named views (docs/conventions.md, "Named views"): the front view is the default
/// camera (identity rotation, eye on the -z side); the others turn it about the image's vertical
/// axis (left, right, back) or horizontal axis (top, bottom), so that "top" is the side the front
/// view shows at the top of the image (world -y, as image rows grow along +y).
enum class CameraView { front, back, left, right, top, bottom };

/// "front", "back", "left", "right", "top", "bottom".
const char* to_string(CameraView view) noexcept;
/// Parses a view name; throws Error(invalid_argument) naming `argument` and listing the names.
CameraView parse_camera_view(std::string_view name, const std::string& argument = "view");
/// The rotation of a named view (exact: every entry is 0, 1 or -1).
Mat3 camera_view_rotation(CameraView view);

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

  /// Sets the rotation to the named view's (camera_view_rotation); distance, focal length and
  /// x offset are kept.
  Camera& set_view(CameraView view);

  /// Sets the rotation to the eye's position on the sphere of radius `distance` around the box
  /// centre, in degrees: azimuth about the vertical axis (world -y, the front view's image up),
  /// counter-clockwise seen from above, 0 = front, 90 = right, -90 = left, 180 = back; elevation
  /// above the horizontal plane, 90 = top, -90 = bottom. R = Ry(-azimuth) * Rx(-elevation): the
  /// eye is at d * (sin az cos el, -sin el, -cos az cos el) and x^ stays horizontal. Throws
  /// Error(invalid_argument) naming "azimuth" (not finite) or "elevation" (not finite or
  /// outside [-90, 90]).
  Camera& orbit(double azimuth_deg, double elevation_deg);

  /// Puts the eye at `eye`, looking at `target`, with `up` in the upper half of the image:
  /// z^ = normalize(target - eye), y^ = -(up without its z^ part, normalized), x^ = y^ x z^,
  /// distance = |eye|. The SPEC §3 camera always looks through the box centre (its eye is
  /// o = -d z^), so `target` must lie on the ray from the eye through the centre (the default,
  /// the centre itself, does). Throws Error(invalid_argument) naming "eye" (not finite, or at the
  /// centre), "target" (not finite, at the eye, or off that ray, by more than 1e-4 of the
  /// distances) or "up" (not finite, or parallel to the viewing direction).
  Camera& look_at(Vec3 eye, Vec3 target = {0.0f, 0.0f, 0.0f}, Vec3 up = {0.0f, -1.0f, 0.0f});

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
