// Ray generation and ray-box clipping (SPEC §3).
#pragma once

#include "core/kernel_params.hpp"

namespace volren::core {

struct Ray {
  Vec3 origin;
  Vec3 dir;  ///< unit length
};

/// The primary ray through the centre of pixel (px, py).
VOLREN_HD_INLINE Ray camera_ray(const CameraParams& cam, int px, int py) {
  const float u = 2.0f * (static_cast<float>(px) + 0.5f) / static_cast<float>(cam.width) - 1.0f;
  const float v = (2.0f * (static_cast<float>(py) + 0.5f) / static_cast<float>(cam.height) - 1.0f) *
                  (static_cast<float>(cam.height) / static_cast<float>(cam.width));
  const Vec3 d = u * cam.x_axis + v * cam.y_axis + cam.focal_length * cam.z_axis;
  return {cam.eye, d / length(d)};
}

/// Parametric interval [t0, t1] of `ray` inside the box [-b, b] (slab method,
/// Williams et al. 2005), with t0 clamped to 0. Returns false on a miss or
/// when the box lies wholly behind the origin.
VOLREN_HD_INLINE bool clip_to_box(const Ray& ray, Vec3 b, float& t0, float& t1) {
  float lo = -3.402823466e+38f;
  float hi = 3.402823466e+38f;
  for (int axis = 0; axis < 3; ++axis) {
    const float o = ray.origin[axis];
    const float d = ray.dir[axis];
    const float half = b[axis];
    if (d == 0.0f) {
      if (o < -half || o > half) return false;
      continue;
    }
    float ta = (-half - o) / d;
    float tb = (half - o) / d;
    if (ta > tb) {
      const float tmp = ta;
      ta = tb;
      tb = tmp;
    }
    lo = ta > lo ? ta : lo;
    hi = tb < hi ? tb : hi;
  }
  if (lo > hi || hi < 0.0f) return false;
  t0 = lo > 0.0f ? lo : 0.0f;
  t1 = hi;
  return true;
}

/// World point -> normalized box coordinates q = (p + b) / (2b) (SPEC §2).
VOLREN_HD_INLINE Vec3 box_from_world(Vec3 p, Vec3 b) {
  return {(p.x + b.x) / (2.0f * b.x), (p.y + b.y) / (2.0f * b.y), (p.z + b.z) / (2.0f * b.z)};
}

}  // namespace volren::core
