// The rendering modes other than the SPEC §6 composite (docs/modes.md), written once for the
// CPU and the GPU.
//
// Every mode reads the same samples t_k = t0 + k*Delta as the composite (core::ray_samples)
// and the same value per sample: u = f_e * E(q), times the mask's emission factor inside the
// mask (sample_value). The absorption volume is not used. An iterator may skip samples only
// where E's voxels are all 0 and E's window keeps 0 at 0, i.e. where u = 0 exactly: each mode
// folds such samples in as u = 0 (the host turns skipping off where that would not be exact).
#pragma once

#include "core/integrator.hpp"
#include "core/kernel_params.hpp"
#include "core/transfer.hpp"

namespace volren::core {

/// The colour a value u is drawn with: u * C (u already holds f_e), or with a colormap
/// cmap(t(u)) * C, t the colormap's window (docs/transfer.md; material_color). The one place
/// that maps a value to a colour for the modes.
template <class Sampler>
VOLREN_HD_INLINE Vec3 color_of_value(const PassParams& P, const Sampler& S, float u) {
  if (!P.transfer.colormap) return u * P.color;
  return material_color(P, S, u);
}

/// The value u of the sample at q, and the reflection factor in effect there (`f_r`).
template <class Sampler>
VOLREN_HD_INLINE float sample_value(const PassParams& P, const Sampler& S, Vec3 q, float& f_r) {
  const float e = S.sample_emission(q);
  float u = e * P.f_e;
  f_r = P.f_r;
  if (P.mask.program_length > 0 && inside_mask(P.mask, S, q, e)) {
    u *= P.mask.f_e;
    f_r *= P.mask.f_r;
  }
  return u;
}

/// Bisection steps refining an isosurface hit between two samples: the hit lies within
/// Delta / 2^kIsoBisections of the crossing of the trilinear value along the ray.
constexpr int kIsoBisections = 12;

/// The isosurface pixel of a crossing between t_lo (u < level) and t_hi (u >= level): the
/// bisected hit point, shaded with the reflected light there (reflected_light, times r, of the
/// colour of the level), or the colour of the level alone when the pass has no reflected light.
template <class Sampler>
VOLREN_HD_INLINE Rgba shade_isosurface(const PassParams& P, const Sampler& S, const Ray& ray,
                                       float t_lo, float t_hi, bool refine) {
  const Vec3 inv_2b{0.5f / P.box_half.x, 0.5f / P.box_half.y, 0.5f / P.box_half.z};
  float f_r = P.f_r;
  if (refine) {
    for (int i = 0; i < kIsoBisections; ++i) {
      const float t_mid = 0.5f * (t_lo + t_hi);
      const Vec3 q = hadamard(ray.origin + t_mid * ray.dir + P.box_half, inv_2b);
      if (sample_value(P, S, q, f_r) >= P.iso_level) {
        t_hi = t_mid;
      } else {
        t_lo = t_mid;
      }
    }
  }
  const Vec3 p = ray.origin + t_hi * ray.dir;
  const Vec3 q = hadamard(p + P.box_half, inv_2b);
  (void)sample_value(P, S, q, f_r);  // the reflection factor at the hit (mask)
  const Vec3 c = color_of_value(P, S, P.iso_level);
  Vec3 s = c;
  if (P.illuminate) {
    const float r = f_r * S.sample_reflection(q);
    s = r == 0.0f ? Vec3{0.0f, 0.0f, 0.0f} : r * reflected_light(P, S, p, q, ray.origin, c);
  }
  return {s.x, s.y, s.z, 1.0f};
}

/// Integrates one pass in a mode other than composite along `ray` (docs/modes.md). `iter`
/// skips only samples whose value is 0 (see the file comment); uniform runs must be off.
template <class Sampler, class Iterator = AllSamples>
VOLREN_HD_INLINE Rgba integrate_mode(const PassParams& P, const Sampler& S, const Ray& ray,
                                     Iterator iter = Iterator{}) {
  const RaySamples span = ray_samples(P, ray);
  if (span.count == 0) return Rgba{};
  const float t0 = span.t0;
  const float dt = P.step;
  const int count = span.count;
  const Vec3 inv_2b{0.5f / P.box_half.x, 0.5f / P.box_half.y, 0.5f / P.box_half.z};
  const int mode = P.mode;
  const bool maximum = mode == kModeMip || mode == kModeAttenuatedMip;
  float m = maximum ? -3.402823466e+38f : 3.402823466e+38f;  // running max / min
  float sum = 0.0f;      // average: sum of u; attenuated_mip: the exponent so far
  bool skipped = false;  // some sample (u = 0) was skipped
  // Clipping keeps samples span.first <= k < count (ray_samples).
  for (int k = span.first; k < count; ++k) {
    const int next = iter.next(k, ray, t0, dt, count);
    // Skipped samples have u = 0; for an isosurface (level > 0 when skipping is on) they lie
    // below the level, so the sample before a crossing is still below it.
    if (next > k) skipped = true;
    if (next >= count) break;
    k = next;
    const float t = t0 + static_cast<float>(k) * dt;
    const Vec3 q = hadamard(ray.origin + t * ray.dir + P.box_half, inv_2b);
    float f_r;
    const float u = sample_value(P, S, q, f_r);
    if (mode == kModeIsosurface) {
      if (u >= P.iso_level) return shade_isosurface(P, S, ray, t - dt, t, k > span.first);
      continue;
    }
    if (mode == kModeMip) {
      m = u > m ? u : m;
      if (m >= P.value_hi) break;  // no sample can exceed it
    } else if (mode == kModeMinip) {
      m = u < m ? u : m;
      if (m <= P.value_lo) break;
    } else if (mode == kModeAverage) {
      sum += u;
    } else {  // attenuated_mip
      const float a = u * expf(-sum);
      m = a > m ? a : m;
      const float c = u < 0.0f ? 0.0f : (u > 1.0f ? 1.0f : u);
      sum += c * P.attenuation_per_sample;
      // With every u in [0, value_hi], no later sample exceeds value_hi * exp(-sum).
      if (P.value_lo >= 0.0f && P.value_hi * expf(-sum) <= m) break;
    }
  }
  if (mode == kModeIsosurface) return Rgba{};  // no crossing: the pixel stays empty
  float value;
  if (mode == kModeAverage) {
    value = sum / static_cast<float>(count - span.first);
  } else {
    if (skipped) m = maximum ? (m > 0.0f ? m : 0.0f) : (m < 0.0f ? m : 0.0f);
    value = m;
  }
  const Vec3 c = color_of_value(P, S, value);
  return {c.x, c.y, c.z, 1.0f};
}

/// One pass along `ray` in the pass's mode: integrate_ray() for composite, integrate_mode()
/// otherwise.
template <class Sampler, class Iterator = AllSamples>
VOLREN_HD_INLINE Rgba integrate_pass(const PassParams& P, const Sampler& S, const Ray& ray,
                                     Iterator iter = Iterator{}) {
  if (P.mode == kModeComposite) return integrate_ray(P, S, ray, iter);
  return integrate_mode(P, S, ray, iter);
}

}  // namespace volren::core
