// Keyframe interpolation: frame index -> pass and camera values.
//
// Rotations interpolate as unit quaternions in double precision: a matrix lerp would leave the
// rotation group, and float quaternions raised to the 240th power drift visibly.
#include "volren/animation.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>

#include "volren/error.hpp"

namespace volren {

namespace {

[[noreturn]] void fail(const std::string& argument, const std::string& rule) {
  throw Error(ErrorCategory::invalid_argument, argument, rule);
}

double qdot(const Quat& a, const Quat& b) { return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z; }

Quat normalized(Quat q) {
  const double n = std::sqrt(qdot(q, q));
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}

Quat multiply(const Quat& a, const Quat& b) {
  return {
      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

/// Rotation by `degrees` about the unit axis (ax, ay, az).
Quat axis_angle(double ax, double ay, double az, double degrees) {
  const double half = degrees * std::numbers::pi / 360.0;
  const double s = std::sin(half);
  return {std::cos(half), ax * s, ay * s, az * s};
}

/// q^t: the same axis, t times the angle.
Quat power(Quat q, double t) {
  if (q.w < 0.0) q = {-q.w, -q.x, -q.y, -q.z};  // the shorter way round, angle in [0, pi]
  const double s = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
  if (s < 1e-15) return {};
  const double half = std::atan2(s, q.w);
  const double k = std::sin(t * half) / s;
  return {std::cos(t * half), q.x * k, q.y * k, q.z * k};
}

template <class T, class Blend>
T interpolate_track(std::span<const Key<T>> keys, double frame, const T& fallback, Blend blend) {
  if (keys.empty()) return fallback;
  if (frame <= keys.front().frame) return keys.front().value;
  if (frame >= keys.back().frame) return keys.back().value;
  // First key after `frame`; its predecessor is at or before it.
  const auto next = std::upper_bound(keys.begin(), keys.end(), frame,
                                     [](double f, const Key<T>& k) { return f < k.frame; });
  const Key<T>& b = *next;
  const Key<T>& a = *(next - 1);
  if (frame == a.frame) return a.value;
  const double t = (frame - a.frame) / static_cast<double>(b.frame - a.frame);
  return blend(a.value, b.value, t);
}

float lerp(float a, float b, double t) {
  return static_cast<float>(static_cast<double>(a) + t * (static_cast<double>(b) - a));
}

template <class T>
void validate_keys(const std::vector<Key<T>>& keys, int frames, const std::string& path,
                   const auto& check_value) {
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const std::string at = path + "[" + std::to_string(k) + "]";
    if (keys[k].frame < 0 || keys[k].frame >= frames) {
      fail(at + ".frame",
           "must be in [0, " + std::to_string(frames) + "), got " + std::to_string(keys[k].frame));
    }
    if (k > 0 && keys[k].frame <= keys[k - 1].frame) {
      fail(at + ".frame", "keys must have strictly increasing frames, got " +
                              std::to_string(keys[k].frame) + " after " +
                              std::to_string(keys[k - 1].frame));
    }
    check_value(keys[k].value, at + ".value");
  }
}

void require_finite(float v, const std::string& at) {
  if (!std::isfinite(v)) fail(at, "must be finite");
}

void require_finite3(Vec3 v, const std::string& at) {
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) fail(at, "must be finite");
}

/// The clip tracks of one pass's animation (`at`: "animation.passes[i]") against its clipping.
void validate_clip_tracks(const PassAnimation& p, const Clipping& clipping, int n,
                          const std::string& at) {
  const auto finite = [](float v, const std::string& where) { require_finite(v, where); };
  const auto normal = [](Vec3 v, const std::string& where) {
    require_finite3(v, where);
    if (v.x == 0.0f && v.y == 0.0f && v.z == 0.0f) {
      fail(where, "a clip plane normal must not be zero");
    }
  };
  const auto size = [](Vec3 v, const std::string& where) {
    require_finite3(v, where);
    if (!(v.x > 0.0f && v.y > 0.0f && v.z > 0.0f)) fail(where, "each edge length must be > 0");
  };
  const auto finite3 = [](Vec3 v, const std::string& where) { require_finite3(v, where); };
  for (std::size_t j = 0; j < p.clip_planes.size(); ++j) {
    const std::string pat = at + ".clip_planes[" + std::to_string(j) + "]";
    const PassAnimation::ClipPlaneTracks& t = p.clip_planes[j];
    if ((!t.normal.empty() || !t.offset.empty()) && j >= clipping.planes.size()) {
      fail(pat, "keys clip plane " + std::to_string(j) + " but the pass has " +
                    std::to_string(clipping.planes.size()) + " clip planes");
    }
    validate_keys(t.normal, n, pat + ".normal", normal);
    validate_keys(t.offset, n, pat + ".offset", finite);
  }
  for (std::size_t j = 0; j < p.clip_boxes.size(); ++j) {
    const std::string bat = at + ".clip_boxes[" + std::to_string(j) + "]";
    const PassAnimation::ClipBoxTracks& t = p.clip_boxes[j];
    if ((!t.center.empty() || !t.size.empty()) && j >= clipping.boxes.size()) {
      fail(bat, "keys clip box " + std::to_string(j) + " but the pass has " +
                    std::to_string(clipping.boxes.size()) + " clip boxes");
    }
    validate_keys(t.center, n, bat + ".center", finite3);
    validate_keys(t.size, n, bat + ".size", size);
  }
}

}  // namespace

Quat quat_from_matrix(const Mat3& r, const char* argument) {
  double m[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (!std::isfinite(r.m[i][j])) fail(argument, "must be finite");
      m[i][j] = r.m[i][j];
    }
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double d = 0.0;
      for (int k = 0; k < 3; ++k) d += m[k][i] * m[k][j];
      if (std::abs(d - (i == j ? 1.0 : 0.0)) > 1e-3) fail(argument, "must be orthonormal");
    }
  }
  const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                     m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  if (det < 0.0) fail(argument, "must be a rotation (determinant +1), not a reflection");
  // Shepperd's method: divide by the largest of the four candidates for stability.
  const double trace = m[0][0] + m[1][1] + m[2][2];
  Quat q;
  if (trace > m[0][0] && trace > m[1][1] && trace > m[2][2]) {
    const double s = 2.0 * std::sqrt(1.0 + trace);
    q = {0.25 * s, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s};
  } else if (m[0][0] >= m[1][1] && m[0][0] >= m[2][2]) {
    const double s = 2.0 * std::sqrt(1.0 + m[0][0] - m[1][1] - m[2][2]);
    q = {(m[2][1] - m[1][2]) / s, 0.25 * s, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s};
  } else if (m[1][1] >= m[2][2]) {
    const double s = 2.0 * std::sqrt(1.0 + m[1][1] - m[0][0] - m[2][2]);
    q = {(m[0][2] - m[2][0]) / s, (m[0][1] + m[1][0]) / s, 0.25 * s, (m[1][2] + m[2][1]) / s};
  } else {
    const double s = 2.0 * std::sqrt(1.0 + m[2][2] - m[0][0] - m[1][1]);
    q = {(m[1][0] - m[0][1]) / s, (m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, 0.25 * s};
  }
  return normalized(q);
}

Mat3 matrix_from_quat(const Quat& q_in) {
  const Quat q = normalized(q_in);
  const double w = q.w, x = q.x, y = q.y, z = q.z;
  const double m[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                          {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                          {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  Mat3 r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r.m[i][j] = static_cast<float>(m[i][j]);
  }
  return r;
}

Quat slerp(Quat a, Quat b, double t) {
  a = normalized(a);
  b = normalized(b);
  double d = qdot(a, b);
  if (d < 0.0) {  // q and -q are the same rotation; take the shorter arc
    b = {-b.w, -b.x, -b.y, -b.z};
    d = -d;
  }
  if (d > 1.0 - 1e-12) {
    // (Nearly) the same rotation: sin(theta) underflows, and the lerp is exact enough.
    return normalized({a.w + t * (b.w - a.w), a.x + t * (b.x - a.x), a.y + t * (b.y - a.y),
                       a.z + t * (b.z - a.z)});
  }
  const double theta = std::acos(d);
  const double s = std::sin(theta);
  const double wa = std::sin((1.0 - t) * theta) / s;
  const double wb = std::sin(t * theta) / s;
  return {wa * a.w + wb * b.w, wa * a.x + wb * b.x, wa * a.y + wb * b.y, wa * a.z + wb * b.z};
}

Mat3 rotation_power(const Mat3& rotation, double t) {
  return matrix_from_quat(power(quat_from_matrix(rotation), t));
}

bool PassAnimation::empty() const {
  return emission.empty() && absorption.empty() && reflection.empty() && color.empty() &&
         opacity_threshold.empty() && mask_emission.empty() && mask_absorption.empty() &&
         mask_reflection.empty() &&
         std::all_of(
             clip_planes.begin(), clip_planes.end(),
             [](const ClipPlaneTracks& t) { return t.normal.empty() && t.offset.empty(); }) &&
         std::all_of(clip_boxes.begin(), clip_boxes.end(),
                     [](const ClipBoxTracks& t) { return t.center.empty() && t.size.empty(); });
}

float interpolate(std::span<const Key<float>> keys, double frame, float fallback) {
  return interpolate_track<float>(keys, frame, fallback, lerp);
}

Vec3 interpolate(std::span<const Key<Vec3>> keys, double frame, Vec3 fallback) {
  return interpolate_track<Vec3>(keys, frame, fallback, [](Vec3 a, Vec3 b, double t) {
    return Vec3{lerp(a.x, b.x, t), lerp(a.y, b.y, t), lerp(a.z, b.z, t)};
  });
}

Mat3 interpolate(std::span<const Key<Mat3>> keys, double frame, const Mat3& fallback) {
  return interpolate_track<Mat3>(keys, frame, fallback, [](const Mat3& a, const Mat3& b, double t) {
    return matrix_from_quat(slerp(quat_from_matrix(a), quat_from_matrix(b), t));
  });
}

void validate_animation(const Animation& animation, std::span<const Pass> passes) {
  const int n = animation.frames;
  if (n < 1) fail("animation.frames", "must be >= 1, got " + std::to_string(n));
  if (!std::isfinite(animation.fps) || !(animation.fps > 0.0)) {
    fail("animation.fps", "must be finite and > 0, got " + std::to_string(animation.fps));
  }
  require_finite3(animation.rotate_per_frame, "animation.rotate_per_frame");
  if (animation.passes.size() > passes.size()) {
    fail("animation.passes", "has " + std::to_string(animation.passes.size()) +
                                 " entries but the scene has " + std::to_string(passes.size()) +
                                 " passes");
  }
  const auto finite = [](float v, const std::string& at) { require_finite(v, at); };
  const auto finite3 = [](Vec3 v, const std::string& at) { require_finite3(v, at); };
  for (std::size_t i = 0; i < animation.passes.size(); ++i) {
    const PassAnimation& p = animation.passes[i];
    const std::string at = "animation.passes[" + std::to_string(i) + "]";
    validate_keys(p.emission, n, at + ".emission", finite);
    validate_keys(p.absorption, n, at + ".absorption", finite);
    validate_keys(p.reflection, n, at + ".reflection", finite);
    validate_keys(p.color, n, at + ".color", finite3);
    validate_keys(p.opacity_threshold, n, at + ".opacity_threshold",
                  [](float v, const std::string& where) {
                    if (!(v > 0.0f && v <= 1.0f)) {
                      fail(where, "opacity threshold must be in (0, 1], got " + std::to_string(v));
                    }
                  });
    validate_keys(p.mask_emission, n, at + ".mask_emission", finite);
    validate_keys(p.mask_absorption, n, at + ".mask_absorption", finite);
    validate_keys(p.mask_reflection, n, at + ".mask_reflection", finite);
    const bool keyed_mask =
        !p.mask_emission.empty() || !p.mask_absorption.empty() || !p.mask_reflection.empty();
    if (keyed_mask && passes[i].masks.size() != 1) {
      fail(at + ".mask_emission", "mask factors are keyed but passes[" + std::to_string(i) +
                                      "] has " + std::to_string(passes[i].masks.size()) +
                                      " masks (needs exactly 1)");
    }
    validate_clip_tracks(p, passes[i].clipping, n, at);
  }
  validate_keys(
      animation.camera.rotation, n, "animation.camera.rotation",
      [](const Mat3& r, const std::string& at) { (void)quat_from_matrix(r, at.c_str()); });
  validate_keys(animation.camera.distance, n, "animation.camera.distance", finite);
  validate_keys(animation.camera.focal_length, n, "animation.camera.focal_length",
                [](float v, const std::string& at) {
                  if (!std::isfinite(v) || !(v > 0.0f)) fail(at, "must be finite and > 0");
                });
}

std::vector<Pass> animate_passes(std::span<const Pass> base, const Animation& animation,
                                 int frame) {
  std::vector<Pass> out(base.begin(), base.end());
  const double f = frame;
  for (std::size_t i = 0; i < out.size() && i < animation.passes.size(); ++i) {
    const PassAnimation& a = animation.passes[i];
    Pass& p = out[i];
    p.factors.emission = interpolate(a.emission, f, p.factors.emission);
    p.factors.absorption = interpolate(a.absorption, f, p.factors.absorption);
    p.factors.reflection = interpolate(a.reflection, f, p.factors.reflection);
    p.color = interpolate(a.color, f, p.color);
    p.opacity_threshold = interpolate(a.opacity_threshold, f, p.opacity_threshold);
    if (!p.masks.empty()) {
      Factors& m = p.masks.front().factors;
      m.emission = interpolate(a.mask_emission, f, m.emission);
      m.absorption = interpolate(a.mask_absorption, f, m.absorption);
      m.reflection = interpolate(a.mask_reflection, f, m.reflection);
    }
    for (std::size_t j = 0; j < a.clip_planes.size() && j < p.clipping.planes.size(); ++j) {
      ClipPlane& plane = p.clipping.planes[j];
      plane.normal = interpolate(a.clip_planes[j].normal, f, plane.normal);
      plane.offset = interpolate(a.clip_planes[j].offset, f, plane.offset);
    }
    for (std::size_t j = 0; j < a.clip_boxes.size() && j < p.clipping.boxes.size(); ++j) {
      ClipBox& box = p.clipping.boxes[j];
      box.center = interpolate(a.clip_boxes[j].center, f, box.center);
      box.size = interpolate(a.clip_boxes[j].size, f, box.size);
    }
  }
  return out;
}

Camera animate_camera(const Camera& base, const Animation& animation, int frame) {
  Camera c = base;
  const double f = frame;
  c.distance = interpolate(animation.camera.distance, f, c.distance);
  c.focal_length = interpolate(animation.camera.focal_length, f, c.focal_length);
  const Vec3 r = animation.rotate_per_frame;
  const bool turning = r.x != 0.0f || r.y != 0.0f || r.z != 0.0f;
  if (animation.camera.rotation.empty() && !turning) return c;
  // The keyed rotation times the per-frame step to the f-th power, all in double: multiplying
  // f float matrices would accumulate rounding, this does not.
  Quat keyed = quat_from_matrix(c.rotation, "camera.rotation");
  if (!animation.camera.rotation.empty()) {
    keyed = quat_from_matrix(interpolate(animation.camera.rotation, f, c.rotation));
  }
  // Camera::rotate(a, b, c) is R * Rx(a) * Ry(b) * Rz(c): the same order of quaternion products.
  const Quat step = multiply(multiply(axis_angle(1, 0, 0, r.x), axis_angle(0, 1, 0, r.y)),
                             axis_angle(0, 0, 1, r.z));
  c.rotation = matrix_from_quat(multiply(keyed, power(step, f)));
  return c;
}

}  // namespace volren
