// Animation: per-frame pass and camera values interpolated from keyframes.
//
// Everything here is a pure function of its arguments (frame index -> Pass/Camera values), so the
// interpolation is unit-testable without rendering. The scene-file
// keys that fill these structs are documented in docs/animation.md.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "volren/camera.hpp"
#include "volren/math.hpp"
#include "volren/pass.hpp"

namespace volren {

/// Unit quaternion w + xi + yj + zk, in double so that slerp and powers do not drift.
struct Quat {
  double w = 1.0;
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

/// The rotation of an orthonormal, right-handed matrix (throws Error(invalid_argument) naming
/// `argument` when it is not orthonormal within 1e-3 or has determinant -1).
Quat quat_from_matrix(const Mat3& rotation, const char* argument = "rotation");
Mat3 matrix_from_quat(const Quat& q);

/// Spherical linear interpolation along the shorter arc: t = 0 gives a, t = 1 gives b (as a
/// rotation; the quaternion may be -b). t outside [0, 1] extrapolates along the same great circle.
Quat slerp(Quat a, Quat b, double t);

/// R^t for a rotation R and any real t (t = 3: R*R*R), about R's own axis.
Mat3 rotation_power(const Mat3& rotation, double t);

/// A value keyed at a frame (0-based).
template <class T>
struct Key {
  int frame = 0;
  T value{};
};

/// Keyframed values of one pass. An empty track leaves the pass's own value alone; a track with
/// keys is linear between neighbouring keys and holds the first (last) key's value before
/// (after) it. Keys are sorted by strictly increasing frame.
struct PassAnimation {
  std::vector<Key<float>> emission, absorption, reflection;  ///< Pass::factors
  std::vector<Key<Vec3>> color;                              ///< Pass::color
  std::vector<Key<float>> opacity_threshold;                 ///< Pass::opacity_threshold
  /// Pass::masks[0].factors (the factors applied inside the pass's mask).
  std::vector<Key<float>> mask_emission, mask_absorption, mask_reflection;

  // Clipping (docs/clipping.md): tracks of Pass::clipping.planes[i] and .boxes[i], by index (an
  // entry with empty tracks keys nothing). A keyed normal or offset replaces the plane's, a keyed
  // centre or size the box's; units and box rotations are not keyed.
  struct ClipPlaneTracks {
    std::vector<Key<Vec3>> normal;
    std::vector<Key<float>> offset;
  };
  struct ClipBoxTracks {
    std::vector<Key<Vec3>> center, size;
  };
  std::vector<ClipPlaneTracks> clip_planes;
  std::vector<ClipBoxTracks> clip_boxes;

  bool empty() const;
};

/// Keyframed camera values: rotation by quaternion slerp, distance and focal length linearly.
struct CameraAnimation {
  std::vector<Key<Mat3>> rotation;
  std::vector<Key<float>> distance, focal_length;
};

struct Animation {
  int frames = 1;     ///< frame count, >= 1
  double fps = 24.0;  ///< frames per second of the timeline (the movie's rate unless overridden)
  /// Degrees [a, b, c]: each frame applies Camera::rotate(a, b, c) once more, after the keyed
  /// rotation: R(f) = R_keyed(f) * (Rx(a) Ry(b) Rz(c))^f. [0, 5, 0] turns 5 degrees per frame
  /// about the camera's vertical axis, as the paper's case study does.
  Vec3 rotate_per_frame{0.0f, 0.0f, 0.0f};
  /// One entry per scene pass (index = pass index); may be shorter than the pass list.
  std::vector<PassAnimation> passes;
  CameraAnimation camera;
};

/// Throws Error(invalid_argument) naming the field ("animation.passes[1].emission[2].frame") when
/// frames < 1, fps is not finite and > 0, keys are outside [0, frames) or not strictly increasing,
/// a keyed value is not finite, an opacity threshold leaves (0, 1], there are more pass entries
/// than passes, a mask track belongs to a pass without exactly one mask, a clip track names a
/// plane or box the pass does not have, a keyed normal is zero or a keyed box size is not > 0.
void validate_animation(const Animation& animation, std::span<const Pass> passes);

/// Linear interpolation of a track at `frame` (fallback when the track is empty). Endpoints are
/// exact: at a key's frame the key's value is returned unchanged.
float interpolate(std::span<const Key<float>> keys, double frame, float fallback);
Vec3 interpolate(std::span<const Key<Vec3>> keys, double frame, Vec3 fallback);
/// Rotation tracks interpolate by quaternion slerp.
Mat3 interpolate(std::span<const Key<Mat3>> keys, double frame, const Mat3& fallback);

/// The passes at `frame`: copies of `base` with the keyed values of `animation` applied.
std::vector<Pass> animate_passes(std::span<const Pass> base, const Animation& animation, int frame);
/// The camera at `frame`: keyed rotation, distance and focal length, then rotate_per_frame.
Camera animate_camera(const Camera& base, const Animation& animation, int frame);

}  // namespace volren
