// Tricubic sampling (docs/interpolation.md), written once for the CPU and the GPU.
//
// A cubic filter weighs the 4 voxels around g = q*n - 0.5 along each axis (64 in all). The
// coordinate is clamped to the voxel centres [0, n - 1] (clamp to edge: outside them the sample
// is the edge voxel's value, as for SPEC §2's trilinear filter) and the taps' indices to
// [0, n - 1]; for the B-spline the taps are the prefiltered coefficients of
// volren::bspline_coefficients, whose mirrored extension those clamped taps are.
#pragma once

#include <cstdint>

#include "core/sampler.hpp"

namespace volren::core {

/// PassParams::interpolation codes, in volren::Interpolation's order.
constexpr int kInterpTrilinear = 0;
constexpr int kInterpBspline = 1;
constexpr int kInterpCatmullRom = 2;

/// The four weights of the taps floor(g) - 1 .. floor(g) + 2 at fraction t = g - floor(g).
struct CubicWeights {
  float w[4];
};

/// Uniform cubic B-spline: (1-t)^3/6, (3t^3 - 6t^2 + 4)/6, (-3t^3 + 3t^2 + 3t + 1)/6, t^3/6.
VOLREN_HD_INLINE CubicWeights bspline_weights(float t) {
  const float t2 = t * t, t3 = t2 * t, s = 1.0f - t;
  return {{s * s * s * (1.0f / 6.0f), (3.0f * t3 - 6.0f * t2 + 4.0f) * (1.0f / 6.0f),
           (-3.0f * t3 + 3.0f * t2 + 3.0f * t + 1.0f) * (1.0f / 6.0f), t3 * (1.0f / 6.0f)}};
}

/// Catmull-Rom: (-t^3 + 2t^2 - t)/2, (3t^3 - 5t^2 + 2)/2, (-3t^3 + 4t^2 + t)/2, (t^3 - t^2)/2.
VOLREN_HD_INLINE CubicWeights catmull_rom_weights(float t) {
  const float t2 = t * t, t3 = t2 * t;
  return {{0.5f * (-t3 + 2.0f * t2 - t), 0.5f * (3.0f * t3 - 5.0f * t2 + 2.0f),
           0.5f * (-3.0f * t3 + 4.0f * t2 + t), 0.5f * (t3 - t2)}};
}

/// The cubic coordinate along one axis: g = q*n - 0.5 clamped to [0, n - 1], its integer part
/// i = floor(g) and fraction t.
struct CubicAxis {
  int i;
  float t;
};

VOLREN_HD_INLINE CubicAxis cubic_axis(float q, int n) {
  float g = q * static_cast<float>(n) - 0.5f;
  const float last = static_cast<float>(n - 1);
  g = g > 0.0f ? g : 0.0f;  // (a NaN coordinate becomes 0)
  g = g < last ? g : last;
  const int i = static_cast<int>(g);  // g >= 0: truncation is floor
  return {i, g - static_cast<float>(i)};
}

VOLREN_HD_INLINE CubicWeights cubic_weights(int kind, float t) {
  return kind == kInterpCatmullRom ? catmull_rom_weights(t) : bspline_weights(t);
}

VOLREN_HD_INLINE int clamp_index(int i, int n) { return i < 0 ? 0 : (i >= n ? n - 1 : i); }

/// The 64-tap sum over data of type T (stored units) at q, before the window.
template <class T>
VOLREN_HD_INLINE float cubic_typed(const T* d, int nx, int ny, int nz, Vec3 q, int kind) {
  const CubicAxis ax = cubic_axis(q.x, nx), ay = cubic_axis(q.y, ny), az = cubic_axis(q.z, nz);
  const CubicWeights wx = cubic_weights(kind, ax.t), wy = cubic_weights(kind, ay.t),
                     wz = cubic_weights(kind, az.t);
  int ix[4];
  for (int a = 0; a < 4; ++a) ix[a] = clamp_index(ax.i - 1 + a, nx);
  const long long sy = nx, sz = static_cast<long long>(nx) * ny;
  float sum = 0.0f;
  for (int c = 0; c < 4; ++c) {
    const long long zoff = clamp_index(az.i - 1 + c, nz) * sz;
    float plane = 0.0f;
    for (int b = 0; b < 4; ++b) {
      const T* row = d + zoff + clamp_index(ay.i - 1 + b, ny) * sy;
      const float line = wx.w[0] * stored_sample<T>(row[ix[0]]) +
                         wx.w[1] * stored_sample<T>(row[ix[1]]) +
                         wx.w[2] * stored_sample<T>(row[ix[2]]) +
                         wx.w[3] * stored_sample<T>(row[ix[3]]);
      plane += wy.w[b] * line;
    }
    sum += wz.w[c] * plane;
  }
  return sum;
}

/// Cubic sample of `v` at q, at least `floor`, through its window. For kInterpBspline `v` holds
/// the B-spline coefficients (float32), for kInterpCatmullRom the voxels themselves. `floor` is 0
/// for a volume without negative voxels (a cubic filter rings below 0 next to an edge, which
/// would be negative absorption and light) and -infinity otherwise.
VOLREN_HD_INLINE float sample_cubic(const VolumeView& v, Vec3 q, int kind,
                                    float floor = -3.402823466e+38f) {
  float s;
  switch (v.type) {
    case SampleType::uint16:
      s = cubic_typed(static_cast<const std::uint16_t*>(v.data), v.nx, v.ny, v.nz, q, kind);
      break;
    case SampleType::uint8:
      s = cubic_typed(static_cast<const std::uint8_t*>(v.data), v.nx, v.ny, v.nz, q, kind);
      break;
    case SampleType::float32:
    default:
      s = cubic_typed(static_cast<const float*>(v.data), v.nx, v.ny, v.nz, q, kind);
      break;
  }
  s = s < floor ? floor : s;
  return apply_window(v.window, s);
}

/// The `floor` of sample_cubic for a volume with or without negative voxels.
VOLREN_HD_INLINE float cubic_floor(bool non_negative) {
  return non_negative ? 0.0f : -3.402823466e+38f;
}

/// The software sampler of a pass with a cubic filter: E and A (values and the central
/// differences of the on-the-fly gradient) are sampled with the cubic filter; the other roles
/// (reflection, gradient volumes, illumination table, mask volumes) stay trilinear, as in the
/// base sampler. `emission` and `absorption` are the cubic views (coefficients or voxels).
struct CubicSoftwareSampler : SoftwareSamplerT<float> {
  VolumeView cubic_emission;
  VolumeView cubic_absorption;
  int kind = kInterpBspline;
  float emission_floor = -3.402823466e+38f;  ///< see sample_cubic
  float absorption_floor = -3.402823466e+38f;

  VOLREN_HD_INLINE float sample_emission(Vec3 q) const {
    return sample_cubic(cubic_emission, q, kind, emission_floor);
  }
  /// (E(q + dq.x*e_x) - E(q - dq.x*e_x), likewise y, z) of the cubic E: core::gradient_at's
  /// central differences, taken of the cubic samples.
  VOLREN_HD_INLINE Vec3 emission_differences(Vec3 q, Vec3 dq) const {
    auto E = [this](Vec3 p) { return sample_cubic(cubic_emission, p, kind, emission_floor); };
    return {E({q.x + dq.x, q.y, q.z}) - E({q.x - dq.x, q.y, q.z}),
            E({q.x, q.y + dq.y, q.z}) - E({q.x, q.y - dq.y, q.z}),
            E({q.x, q.y, q.z + dq.z}) - E({q.x, q.y, q.z - dq.z})};
  }
  VOLREN_HD_INLINE void sample_emission_absorption(Vec3 q, float& e, float& a) const {
    e = sample_cubic(cubic_emission, q, kind, emission_floor);
    a = absorption_is_emission ? e : sample_cubic(cubic_absorption, q, kind, absorption_floor);
  }
};

}  // namespace volren::core
