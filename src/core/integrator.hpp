// The per-ray integrator (SPEC §4-6), written once for the CPU and the GPU.
//
// integrate_ray() is templated on the sampler (software trilinear on the CPU,
// texture objects in src/cuda/) and on a sample iterator policy (plain, or with
// empty-space skipping). Iteration -- which samples t_k = t0 + k*Delta exist and
// which may be skipped -- is kept apart from shading one sample.
#pragma once

#include "core/kernel_params.hpp"
#include "core/ray.hpp"
#include "core/shading.hpp"
#include "core/transfer.hpp"

namespace volren::core {

constexpr float kPi = 3.14159265358979323846f;
constexpr float kInvPi = 0.318309886183790671538f;

/// acos(c) for c in [-1, 1]. On the host a polynomial (Abramowitz & Stegun
/// 4.4.46, |error| <= 2e-8 rad, i.e. float rounding) replaces the libm call,
/// which costs more than a trilinear fetch; the GPU has a fast acosf.
VOLREN_HD_INLINE float acos_unit(float c) {
#if defined(__CUDA_ARCH__)
  return acosf(c);
#else
  const float x = c < 0.0f ? -c : c;
  float poly = -0.0012624911f;
  poly = poly * x + 0.0066700901f;
  poly = poly * x - 0.0170881256f;
  poly = poly * x + 0.0308918810f;
  poly = poly * x - 0.0501743046f;
  poly = poly * x + 0.0889789874f;
  poly = poly * x - 0.2145988016f;
  poly = poly * x + 1.5707963050f;
  const float r = sqrtf(1.0f - x) * poly;
  return c < 0.0f ? kPi - r : r;
#endif
}

/// Opacity alpha = 1 - exp(-x) of a sample with x = a*Delta (SPEC §5). On the
/// host, |x| < 1/16 -- the common case: a*Delta is about 1e-3 in the paper
/// scene -- uses the Taylor series to x^5 (truncation below x^6/720, i.e. a
/// relative 1.3e-9 at most), which also avoids the cancellation in
/// 1 - expf(-x) and the libm call; larger |x| calls expf. The GPU's expf is
/// cheap.
VOLREN_HD_INLINE float opacity_of(float x) {
#if !defined(__CUDA_ARCH__)
  if (x < 0.0625f && x > -0.0625f) {
    // x - x^2/2 + x^3/6 - x^4/24 + x^5/120, Horner form.
    return x * (1.0f + x * (-0.5f + x * (1.0f / 6.0f + x * (-1.0f / 24.0f + x * (1.0f / 120.0f)))));
  }
#endif
  return 1.0f - expf(-x);
}

/// Angle between a and b in radians; 0 when either is (numerically) zero.
VOLREN_HD_INLINE float angle_between(Vec3 a, Vec3 b) {
  const float denom = sqrtf(dot(a, a) * dot(b, b));  // |a||b| with one square root
  if (!(denom > 1e-30f)) return 0.0f;
  float c = dot(a, b) / denom;
  c = c < -1.0f ? -1.0f : (c > 1.0f ? 1.0f : c);
  return acos_unit(c);
}

/// Gradient of the unscaled emission volume at world point p (SPEC §5):
/// central differences at p +- h_axis along the world axes, divided by 2h
/// (world units) or, in the original toolbox's form, by 2 (P.grad_scale). In
/// box coordinates the offsets are q +- P.grad_dq (h / 2b), so the sampler can
/// share the work of the six fetches (emission_differences).
template <class Sampler>
VOLREN_HD_INLINE Vec3 gradient_at(const PassParams& P, const Sampler& S, Vec3 q) {
  if (P.precomputed_gradient) return S.sample_gradient(q);
  return hadamard(P.grad_scale, S.emission_differences(q, P.grad_dq));
}

/// Reflected light at one sample for material colour c, before the factor r (the caller
/// multiplies), in the pass's shading model (docs/shading.md): the table's sum_l I_l K_l * c
/// (SPEC §5), or analytic_light() (core/shading.hpp). The composite (shade_sample), the
/// isosurface (shade_isosurface) and the combined march all shade through this function.
template <class Sampler>
VOLREN_HD_INLINE Vec3 reflected_light(const PassParams& P, const Sampler& S, Vec3 p, Vec3 q,
                                      Vec3 eye, Vec3 c) {
  const Vec3 g = gradient_at(P, S, q);
  const float glen = length(g);
  // No defined normal: no reflected light (Blinn-Phong keeps its ambient term).
  if (!(glen > 1e-12f)) return light_without_normal(P, c);
  const Vec3 n = g / (-glen);
  if (P.shading != kShadingTable) return analytic_light(P, n, p, eye, c);
  Vec3 sum{0.0f, 0.0f, 0.0f};
  const Vec3 li = eye - p;  // towards the eye
  const float alpha_l = angle_between(n, li) * kInvPi;
  const Vec3 li_perp = li - dot(li, n) * n;
  const float li_perp_len = length(li_perp);
  const bool li_degenerate = !(li_perp_len > 1e-6f * length(li));
  const int count = shading_light_count(P);
  for (int l = 0; l < count; ++l) {
    const Light light = shading_light(P, l, eye);
    const Vec3 lo = light.position - p;  // towards the light
    const float beta_l = angle_between(n, lo) * kInvPi;
    const Vec3 lo_perp = lo - dot(lo, n) * n;
    float gamma_l = 0.0f;
    if (!li_degenerate && length(lo_perp) > 1e-6f * length(lo)) {
      gamma_l = angle_between(li_perp, lo_perp) * kInvPi;
    }
    const float I = S.sample_illumination({alpha_l, beta_l, gamma_l});
    sum = sum + I * light.color;
  }
  return hadamard(sum, c);
}

/// Whether q lies inside the pass's mask: the postfix program evaluated with a
/// bit stack (no arrays indexed at run time, so nothing spills on the GPU).
/// `e` is the unscaled emission sample at q: leaves over the emission volume
/// use it rather than fetching the same value again.
template <class Sampler>
VOLREN_HD_INLINE bool inside_mask(const MaskParams& M, const Sampler& S, Vec3 q, float e) {
  unsigned stack = 0;
  for (int i = 0; i < M.program_length; ++i) {
    const int code = M.program[i];
    if (code >= 0) {
      const float v = (M.emission_leaves >> code) & 1u ? e : S.sample_mask(code, q);
      stack = (stack << 1) | (v > M.threshold[code] ? 1u : 0u);
    } else {
      const unsigned b = stack & 1u, a = (stack >> 1) & 1u;
      stack >>= 2;
      const unsigned r = code == -1 ? (a | b) : (code == -2 ? (a & b) : (a & ~b & 1u));
      stack = (stack << 1) | r;
    }
  }
  return (stack & 1u) != 0;
}

/// Colour s of the sample of value v at world point p (SPEC §5); f_e and f_r are the emission
/// and reflection factors in effect at the sample. The colour of v is material_color (a
/// colormap's, or C).
template <class Sampler>
VOLREN_HD_INLINE Vec3 shade_sample(const PassParams& P, const Sampler& S, Vec3 p, Vec3 q, Vec3 eye,
                                   float v, float f_e, float f_r) {
  Vec3 s = P.step * emission_color(P, S, v, f_e);  // c_em = e * Delta * C (SPEC §5), or the map's
  if (P.illuminate) {
    const float r = f_r * S.sample_reflection(q);
    if (r != 0.0f) {
      s = s + r * reflected_light(P, S, p, q, eye, material_color(P, S, v));
    }
  }
  return s;
}

/// One sample of pass P at world point p, box coordinates q (SPEC §5): its
/// absorption a (f_a * A(q), or through the pass's opacity curves: transfer_absorption) and
/// colour s, the mask's factors applied inside the mask. Returns false, leaving s unset, when
/// a == 0: alpha = 1 - exp(0) = 0 exactly, so the sample cannot change S. The single-pass
/// composite loop (integrate_samples) and the combined march (core/combine.hpp) both shade
/// with this function.
template <class Sampler>
VOLREN_HD_INLINE bool absorption_and_colour(const PassParams& P, const Sampler& S, Vec3 p, Vec3 q,
                                            Vec3 eye, float& a, Vec3& s) {
  float v;
  S.sample_emission_absorption(q, v, a);
  a = transfer_absorption(P, S, v, a, [&] { return gradient_at(P, S, q); });
  if (a == 0.0f) return false;
  float f_e = P.f_e;
  float f_r = P.f_r;
  if (P.mask.program_length > 0 && inside_mask(P.mask, S, q, v)) {
    a *= P.mask.f_a;
    if (a == 0.0f) return false;
    f_e *= P.mask.f_e;
    f_r *= P.mask.f_r;
  }
  s = shade_sample(P, S, p, q, eye, v, f_e, f_r);
  return true;
}

/// Visits every sample index k of the segment; skips nothing. An iterator's
/// next(k, ...) returns the first index >= k whose sample may contribute (a
/// sample it skips must have a == 0), or `count` when none is left. Iterators
/// may keep per-ray state: integrate_ray() works on its own copy.
struct AllSamples {
  VOLREN_HD_INLINE int next(int k, const Ray&, float, float, int) const { return k; }
};

/// The samples t_k = t0 + k*Delta, first <= k < count, of one ray (SPEC §4): t0 is where the
/// ray enters the box, so clipping (first > 0, or a smaller count) removes samples without
/// moving the others. count == 0 when the ray misses the box or its clip region.
struct RaySamples {
  float t0 = 0.0f;
  int count = 0;
  int first = 0;
};

VOLREN_HD_INLINE RaySamples ray_samples(const PassParams& P, const Ray& ray) {
  RaySamples s;
  float t0, t1;
  if (!clip_to_box(ray, P.box_half, t0, t1)) return s;
  // Sample count: t_k = t0 + k*Delta <= t1.
  const float last = floorf((t1 - t0) / P.step);  // NaN fails the test below as well
  int count = last < static_cast<float>(kMaxSamplesPerRay - 1) ? static_cast<int>(last) + 1
                                                               : kMaxSamplesPerRay;
  int first = 0;
  if (P.clip_count > 0) {
    float c0 = t0, c1 = t1;
    if (!clip_interval(P.clips, P.clip_count, ray.origin, ray.dir, c0, c1)) return s;
    clip_sample_range(t0, P.step, c0, c1, first, count);
    if (first >= count) return s;
  }
  s.t0 = t0;
  s.count = count;
  s.first = first;
  return s;
}

/// Composites n >= 1 consecutive samples that all have the same opacity
/// 1 - exp(-x), x = a*Delta > 0, and the same colour s onto `acc`, as n steps
/// of SPEC §6 would, in closed form: after j samples
/// S_a = 1 - (1 - S_a0) exp(-j x) and S_rgb = S_rgb0 + (1 - S_a0)(1 - exp(-j x)) s.
/// Stops after the first j with S_a > tau; returns true then.
VOLREN_HD_INLINE bool composite_uniform_run(float x, Vec3 s, float tau, int n, Rgba& acc) {
  const float rest = 1.0f - acc.a;
  int j = n;
  bool stop = false;
  // S_a(j) > tau  <=>  j > J = ln(rest / (1 - tau)) / x. (acc.a <= tau here,
  // so J >= 0; tau >= 1 never stops.)
  if (tau < 1.0f) {
    const float J = logf(rest / (1.0f - tau)) / x;
    if (J < static_cast<float>(n)) {
      j = static_cast<int>(J) + 1;  // floor(J) + 1 <= n
      stop = true;
    }
  }
  const float w = -rest * expm1f(-static_cast<float>(j) * x);  // rest * (1 - exp(-j x))
  acc.r += w * s.x;
  acc.g += w * s.y;
  acc.b += w * s.z;
  acc.a += w;
  return stop;
}

/// Composites samples k_begin <= k < k_end of `ray` onto `acc` (SPEC §6):
/// front to back, premultiplied, stopping once S_a > tau. With acc = {} and
/// [0, count) this is the whole ray; a later segment started from the state
/// the earlier ones left gives exactly what the whole ray would.
template <class Sampler, class Iterator = AllSamples>
VOLREN_HD_INLINE Rgba integrate_samples(const PassParams& P, const Sampler& S, const Ray& ray,
                                        RaySamples span, int k_begin, int k_end, Rgba acc,
                                        Iterator iter = Iterator{}) {
  if (acc.a > P.tau) return acc;
  if (k_begin < span.first) k_begin = span.first;  // samples before a clip region are not taken
  const float t0 = span.t0;
  const float dt = P.step;
  // q = (p + b) / (2b) (box_from_world) with the three divisions hoisted.
  const Vec3 inv_2b{0.5f / P.box_half.x, 0.5f / P.box_half.y, 0.5f / P.box_half.z};
  for (int k = k_begin; k < k_end; ++k) {
    k = iter.next(k, ray, t0, dt, k_end);
    if (k >= k_end) break;
    if constexpr (requires { iter.runs.run_end; }) {
      if (iter.runs.run_end > k) {
        // Samples k .. run_end - 1 lie in a uniform cell (SkipWithRuns):
        // one a, one e, zero gradient, so no reflected light and no mask.
        const int n = (iter.runs.run_end < k_end ? iter.runs.run_end : k_end) - k;
        const float a = P.f_a * iter.runs.run_a;
        if (a != 0.0f) {  // (a > 0: the host allows runs only then)
          const Vec3 s = dt * emission_color(P, S, iter.runs.run_e, P.f_e);
          if (composite_uniform_run(a * dt, s, P.tau, n, acc)) break;
        }
        k += n - 1;
        continue;
      }
    }
    const Vec3 p = ray.origin + (t0 + static_cast<float>(k) * dt) * ray.dir;
    const Vec3 q = hadamard(p + P.box_half, inv_2b);
    float a;
    Vec3 s;
    if (!absorption_and_colour(P, S, p, q, ray.origin, a, s)) continue;
    const float alpha = opacity_of(a * dt);
    const float w = (1.0f - acc.a) * alpha;
    acc.r += w * s.x;
    acc.g += w * s.y;
    acc.b += w * s.z;
    acc.a += w;
    if (acc.a > P.tau) break;
  }
  return acc;
}

/// Integrates one pass along `ray` (SPEC §4, §6). Front to back, premultiplied,
/// early termination once S_a > tau.
template <class Sampler, class Iterator = AllSamples>
VOLREN_HD_INLINE Rgba integrate_ray(const PassParams& P, const Sampler& S, const Ray& ray,
                                    Iterator iter = Iterator{}) {
  const RaySamples span = ray_samples(P, ray);
  return integrate_samples(P, S, ray, span, span.first, span.count, Rgba{}, iter);
}

/// Segment k_begin..k_end of `count` samples when a ray is cut into
/// `segments` parts of (nearly) equal sample counts.
VOLREN_HD_INLINE int segment_begin(int count, int segment, int segments) {
  return static_cast<int>(static_cast<long long>(count) * segment / segments);
}

/// The first sample of segment `segment` when the samples first <= k < count of `span` are cut
/// into `segments` parts of (nearly) equal sample counts; segment == segments gives count.
VOLREN_HD_INLINE int segment_start(const RaySamples& span, int segment, int segments) {
  return span.first + segment_begin(span.count - span.first, segment, segments);
}

/// Composites a segment integrated on its own from S = 0 (`seg`) behind the
/// earlier segments' result `acc`. Front-to-back compositing is associative:
/// started from acc, the segment would give acc + (1 - acc.a) * seg, and its
/// running opacity acc.a + (1 - acc.a) * seg_a(k) passes tau exactly where
/// seg_a(k) passes (tau - acc.a) / (1 - acc.a) <= tau. seg_a only grows, and
/// the segment stops itself once seg_a > tau, so its final seg.a tells whether
/// the whole ray terminates inside it. Returns false then: that segment must
/// be integrated again from acc (integrate_samples) to stop at the right
/// sample, and later segments are not used.
VOLREN_HD_INLINE bool composite_segment(Rgba& acc, const Rgba& seg, float tau) {
  const float rest = 1.0f - acc.a;
  if (seg.a > 0.0f && acc.a + rest * seg.a > tau) return false;
  acc.r += rest * seg.r;
  acc.g += rest * seg.g;
  acc.b += rest * seg.b;
  acc.a += rest * seg.a;
  return true;
}

/// The whole ray from its `segments` parts, each integrated on its own from
/// S = 0 (`part(s)` gives segment s): composited front to back, and the
/// segment in which the ray's opacity passes tau integrated again from the
/// state in front of it, so the ray stops at the same sample as
/// integrate_ray(). Equal to integrate_ray() up to float rounding.
template <class Sampler, class Part, class Iterator = AllSamples>
VOLREN_HD_INLINE Rgba combine_segments(const PassParams& P, const Sampler& S, const Ray& ray,
                                       int segments, const Part& part, Iterator iter = Iterator{}) {
  Rgba acc;
  for (int s = 0; s < segments; ++s) {
    if (composite_segment(acc, part(s), P.tau)) continue;
    const RaySamples span = ray_samples(P, ray);
    return integrate_samples(P, S, ray, span, segment_start(span, s, segments),
                             segment_start(span, s + 1, segments), acc, iter);
  }
  return acc;
}

}  // namespace volren::core
