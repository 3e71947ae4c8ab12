// The combined march (docs/combine.md): all passes of a frame composited in one ray march, as
// one medium in which the passes occlude each other.
//
// At a common sample t_k = T0 + k*Delta every pass whose own sample span covers t_k is shaded
// with core::absorption_and_colour (the single-pass loop's shading); the absorptions add,
// a = sum_i a_i, the sample's opacity is 1 - exp(-a*Delta), and its colour is the
// absorption-weighted mix s = sum_i a_i s_i / a. With one pass this is the single-pass
// composite (integrate_ray with AllSamples), sample for sample.
#pragma once

#include <type_traits>

#include "core/integrator.hpp"

namespace volren::core {

/// Most passes one combined march takes (prepare_scene rejects more).
constexpr int kMaxCombinedPasses = 16;

/// What the combined march shares between its passes. Each pass's PassParams::step is the
/// common step too (its colour e*Delta*C uses it).
struct CombinedParams {
  float step = 0.0f;  ///< Delta: the smallest of the passes' steps
  float tau = 1.0f;   ///< opacity threshold: the largest of the passes' thresholds
  int pass_count = 0;
};

static_assert(std::is_trivially_copyable_v<CombinedParams>);

/// Passes whose samplers all have one type (the CUDA texture sampler; tests): the pass set
/// interface integrate_combined() uses. count() passes; params(i); sample(i, ...) shades pass
/// i at one point as absorption_and_colour does.
template <class Sampler>
struct UniformPassSet {
  const PassParams* params_of = nullptr;
  const Sampler* samplers = nullptr;
  int passes = 0;

  VOLREN_HD_INLINE int count() const { return passes; }
  VOLREN_HD_INLINE const PassParams& params(int i) const { return params_of[i]; }
  VOLREN_HD_INLINE bool sample(int i, Vec3 p, Vec3 q, Vec3 eye, float& a, Vec3& s) const {
    return absorption_and_colour(params_of[i], samplers[i], p, q, eye, a, s);
  }
};

/// Where pass i takes part in the common samples of one ray: k_begin <= k < k_end.
struct CombinedSpan {
  float t0 = 0.0f;  ///< T0: the first sample of the pass that starts first
  int count = 0;    ///< samples of the march (0: the ray misses every box)
  int k_begin[kMaxCombinedPasses];
  int k_end[kMaxCombinedPasses];
};

/// The common samples of `ray` and each pass's part of them. Pass i's own samples would be
/// t_i + j*Delta, j < n_i: those core::ray_samples keeps (clipping included), t_i the first; it
/// takes part at the common samples t_k = T0 + k*Delta with t_i <= t_k <= t_i + (n_i-1)*Delta,
/// T0 = min_i t_i over the passes the ray meets.
template <class PassSet>
VOLREN_HD_INLINE CombinedSpan combined_span(const CombinedParams& C, const PassSet& set,
                                            const Ray& ray) {
  CombinedSpan span;
  // Pass i's kept samples (clipping keeps first <= j < count of ray_samples): from t_i on, n_i.
  float t_first[kMaxCombinedPasses];
  int n[kMaxCombinedPasses];
  bool any = false;
  for (int i = 0; i < C.pass_count; ++i) {
    const RaySamples own = ray_samples(set.params(i), ray);
    n[i] = own.count - own.first;
    t_first[i] = own.t0 + static_cast<float>(own.first) * set.params(i).step;
    if (n[i] > 0 && (!any || t_first[i] < span.t0)) span.t0 = t_first[i];
    any = any || n[i] > 0;
  }
  for (int i = 0; i < C.pass_count; ++i) {
    span.k_begin[i] = 0;
    span.k_end[i] = 0;
    if (n[i] <= 0) continue;
    // The offset o of the pass's first sample in common steps: k_begin = ceil(o) and
    // k_end - 1 = floor(o + n - 1). The pass that starts first has o = 0 exactly.
    const float o = (t_first[i] - span.t0) / C.step;
    const int whole = static_cast<int>(floorf(o));
    span.k_begin[i] = whole + (static_cast<float>(whole) < o ? 1 : 0);
    const long long end = static_cast<long long>(whole) + n[i];
    span.k_end[i] = end < kMaxSamplesPerRay ? static_cast<int>(end) : kMaxSamplesPerRay;
    span.count = span.k_end[i] > span.count ? span.k_end[i] : span.count;
  }
  return span;
}

/// Composites all passes of `set` along `ray` in one march (docs/combine.md): front to back,
/// premultiplied (SPEC §6), stopping once S_a > C.tau. Every sample is visited: a sample may be
/// skipped only where every pass's absorption is 0, and the single-pass occupancy grids do not
/// say that for the common samples.
template <class PassSet>
VOLREN_HD_INLINE Rgba integrate_combined(const CombinedParams& C, const PassSet& set,
                                         const Ray& ray) {
  Rgba acc;
  const CombinedSpan span = combined_span(C, set, ray);
  const float dt = C.step;
  for (int k = 0; k < span.count; ++k) {
    const Vec3 p = ray.origin + (span.t0 + static_cast<float>(k) * dt) * ray.dir;
    float a_sum = 0.0f;
    Vec3 weighted{0.0f, 0.0f, 0.0f};  // sum_i a_i s_i
    Vec3 only{0.0f, 0.0f, 0.0f};      // s_i of the one pass, while only one has a_i != 0
    int lit = 0;
    for (int i = 0; i < C.pass_count; ++i) {
      if (k < span.k_begin[i] || k >= span.k_end[i]) continue;
      const Vec3 b = set.params(i).box_half;
      // q = (p + b) / (2b) in the same operations as integrate_samples.
      const Vec3 inv_2b{0.5f / b.x, 0.5f / b.y, 0.5f / b.z};
      const Vec3 q = hadamard(p + b, inv_2b);
      float a;
      Vec3 s;
      if (!set.sample(i, p, q, ray.origin, a, s)) continue;
      a_sum += a;
      weighted = weighted + a * s;
      only = s;
      ++lit;
    }
    // Sum a = 0: alpha = 0, the sample cannot change S (and has no mixed colour).
    if (a_sum == 0.0f) continue;
    const Vec3 s = lit == 1 ? only : weighted / a_sum;
    const float w = (1.0f - acc.a) * opacity_of(a_sum * dt);
    acc.r += w * s.x;
    acc.g += w * s.y;
    acc.b += w * s.z;
    acc.a += w;
    if (acc.a > C.tau) break;
  }
  return acc;
}

}  // namespace volren::core
