// Clip objects as the integrator sees them: slabs that cut a ray's parameter interval.
//
// Every clip plane and every clip box of a pass (volren/clipping.hpp) reduces on the host to
// slabs lo <= dot(n, p) <= hi in world coordinates: a plane is one slab with no upper bound, a
// box three (one per axis). All are convex, so their intersection along a ray is one interval,
// found once per ray; no sample is tested.
#pragma once

#include <type_traits>

#include "volren/config.hpp"
#include "volren/math.hpp"

namespace volren::core {

/// hi of a slab that is bounded below only (a clip plane).
constexpr float kNoUpperBound = 3.402823466e+38f;

/// Keeps the world points p with lo <= dot(normal, p) <= hi (hi == kNoUpperBound: no upper
/// bound). `normal` is unit length.
struct ClipSlab {
  Vec3 normal;
  float lo;
  float hi;
};
static_assert(std::is_trivially_copyable_v<ClipSlab>);

/// Narrows [t0, t1] of the ray origin + t*dir to the part inside every slab. Returns false when
/// nothing is left (t0 > t1 afterwards, or the ray runs parallel outside a slab).
VOLREN_HD_INLINE bool clip_interval(const ClipSlab* slabs, int count, Vec3 origin, Vec3 dir,
                                    float& t0, float& t1) {
  for (int i = 0; i < count; ++i) {
    const ClipSlab s = slabs[i];
    const float at = dot(s.normal, origin);  // dot(n, p(t)) = at + t * rate
    const float rate = dot(s.normal, dir);
    const bool bounded = s.hi < kNoUpperBound;
    if (rate == 0.0f) {
      if (at < s.lo || (bounded && at > s.hi)) return false;
      continue;
    }
    const float t_lo = (s.lo - at) / rate;  // where dot(n, p) = lo
    if (rate > 0.0f) {
      t0 = t_lo > t0 ? t_lo : t0;
      if (bounded) {
        const float t_hi = (s.hi - at) / rate;
        t1 = t_hi < t1 ? t_hi : t1;
      }
    } else {
      t1 = t_lo < t1 ? t_lo : t1;
      if (bounded) {
        const float t_hi = (s.hi - at) / rate;
        t0 = t_hi > t0 ? t_hi : t0;
      }
    }
  }
  return t0 <= t1;
}

/// The samples t_k = t_box + k*dt, first <= k < end, of a ray whose box interval starts at
/// t_box and holds samples 0 <= k < end, that lie inside the clip interval [c0, c1]
/// (t_k >= c0 and t_k <= c1). Indices are kept, not renumbered: clipping never moves a sample.
/// first >= end when none is left.
VOLREN_HD_INLINE void clip_sample_range(float t_box, float dt, float c0, float c1, int& first,
                                        int& end) {
  const float k_lo = (c0 - t_box) / dt;
  if (k_lo > 0.0f) {
    const float up = ceilf(k_lo);
    first = up < static_cast<float>(end) ? static_cast<int>(up) : end;
  }
  const float k_hi = floorf((c1 - t_box) / dt);  // the last kept index
  if (k_hi < static_cast<float>(end - 1)) end = k_hi < 0.0f ? 0 : static_cast<int>(k_hi) + 1;
}

}  // namespace volren::core
