// The software cell-centred trilinear sampler (SPEC §2).
//
// It reproduces CUDA's normalized-coordinate, linear-filter, clamp-address
// texture fetch in full float precision and runs anywhere; it is the reference
// sampler of the CPU backend. Fetching the eight neighbours is separate from
// the blend so that other fetch schemes can reuse the weights.
#pragma once

#include <cstdint>

#include "core/kernel_params.hpp"
#include "volren/volume.hpp"

namespace volren::core {

/// A non-owning view of volume samples in host (or device) memory.
struct VolumeView {
  const void* data = nullptr;
  SampleType type = SampleType::float32;
  int nx = 1;
  int ny = 1;
  int nz = 1;
};

/// Cell coordinates along one axis: lower/upper neighbour (clamped) and weight.
struct AxisCell {
  int i0;
  int i1;
  float w;
};

/// floor(x) as an int for |x| well inside int range. On the host this avoids
/// the libm call that floorf() becomes without SSE4.1.
VOLREN_HD_INLINE int floor_to_int(float x) {
#if defined(__CUDA_ARCH__)
  return static_cast<int>(floorf(x));
#else
  const int i = static_cast<int>(x);  // truncates towards zero
  return i - (static_cast<float>(i) > x);
#endif
}

VOLREN_HD_INLINE AxisCell axis_cell(float q, int n) {
  const float fn = static_cast<float>(n);
  float g = q * fn - 0.5f;
  // Keep the float->int conversion defined far outside the box; every index
  // clamps to the same edge voxel there, so the weight does not matter.
  // (Written as single compares so that they become min/max instructions.)
  g = g > -1.0f ? g : -1.0f;
  g = g < fn ? g : fn;
  const int t = static_cast<int>(g);  // truncation; g >= -1
  const float ft = static_cast<float>(t);
  const int i = t - (ft > g);         // floor
  AxisCell c;
  c.w = g - (ft > g ? ft - 1.0f : ft);
  const int last = n - 1;
  const int lo = i > 0 ? i : 0;
  c.i0 = lo < last ? lo : last;
  c.i1 = i + 1 < last ? i + 1 : last;  // i >= -1, so i + 1 >= 0
  return c;
}

template <class T>
VOLREN_HD_INLINE float normalized_sample(T v);
template <>
VOLREN_HD_INLINE float normalized_sample<float>(float v) { return v; }
template <>
VOLREN_HD_INLINE float normalized_sample<std::uint16_t>(std::uint16_t v) {
  return static_cast<float>(v) * (1.0f / 65535.0f);
}
template <>
VOLREN_HD_INLINE float normalized_sample<std::uint8_t>(std::uint8_t v) {
  return static_cast<float>(v) * (1.0f / 255.0f);
}

VOLREN_HD_INLINE float lerp(float a, float b, float w) { return a + w * (b - a); }

template <class T>
VOLREN_HD_INLINE float trilinear_typed(const T* d, int nx, int ny, AxisCell cx, AxisCell cy,
                                       AxisCell cz) {
  const long long sx = 1;
  const long long sy = nx;
  const long long sz = static_cast<long long>(nx) * ny;
  const long long y0 = cy.i0 * sy, y1 = cy.i1 * sy, z0 = cz.i0 * sz, z1 = cz.i1 * sz;
  const long long x0 = cx.i0 * sx, x1 = cx.i1 * sx;
  const float v000 = normalized_sample<T>(d[x0 + y0 + z0]);
  const float v100 = normalized_sample<T>(d[x1 + y0 + z0]);
  const float v010 = normalized_sample<T>(d[x0 + y1 + z0]);
  const float v110 = normalized_sample<T>(d[x1 + y1 + z0]);
  const float v001 = normalized_sample<T>(d[x0 + y0 + z1]);
  const float v101 = normalized_sample<T>(d[x1 + y0 + z1]);
  const float v011 = normalized_sample<T>(d[x0 + y1 + z1]);
  const float v111 = normalized_sample<T>(d[x1 + y1 + z1]);
  const float c00 = lerp(v000, v100, cx.w);
  const float c10 = lerp(v010, v110, cx.w);
  const float c01 = lerp(v001, v101, cx.w);
  const float c11 = lerp(v011, v111, cx.w);
  return lerp(lerp(c00, c10, cy.w), lerp(c01, c11, cy.w), cz.w);
}

/// Sample `v` at normalized coordinates q with clamp-to-edge.
VOLREN_HD_INLINE float sample_trilinear(const VolumeView& v, Vec3 q) {
  if (v.nx == 1 && v.ny == 1 && v.nz == 1) {
    switch (v.type) {
      case SampleType::float32: return static_cast<const float*>(v.data)[0];
      case SampleType::uint16: return normalized_sample(static_cast<const std::uint16_t*>(v.data)[0]);
      case SampleType::uint8: return normalized_sample(static_cast<const std::uint8_t*>(v.data)[0]);
    }
  }
  const AxisCell cx = axis_cell(q.x, v.nx);
  const AxisCell cy = axis_cell(q.y, v.ny);
  const AxisCell cz = axis_cell(q.z, v.nz);
  switch (v.type) {
    case SampleType::uint16:
      return trilinear_typed(static_cast<const std::uint16_t*>(v.data), v.nx, v.ny, cx, cy, cz);
    case SampleType::uint8:
      return trilinear_typed(static_cast<const std::uint8_t*>(v.data), v.nx, v.ny, cx, cy, cz);
    case SampleType::float32:
    default:
      return trilinear_typed(static_cast<const float*>(v.data), v.nx, v.ny, cx, cy, cz);
  }
}

/// A view whose sample type is known at compile time (the hot emission role).
template <class T>
struct TypedView {
  const T* data = nullptr;
  int nx = 1;
  int ny = 1;
  int nz = 1;
};

template <class T>
VOLREN_HD_INLINE float sample_trilinear(const TypedView<T>& v, Vec3 q) {
  return trilinear_typed(v.data, v.nx, v.ny, axis_cell(q.x, v.nx), axis_cell(q.y, v.ny),
                         axis_cell(q.z, v.nz));
}

/// The integrator's sampler interface implemented over VolumeViews. The
/// emission role (fetched 7 times per shaded sample with on-the-fly gradients)
/// is typed; the other roles dispatch on their type at run time.
template <class TE>
struct SoftwareSamplerT {
  TypedView<TE> emission;
  VolumeView absorption;
  VolumeView reflection;
  VolumeView gradient[3];
  VolumeView illumination;
  VolumeView mask[kMaxMaskLeaves];
  bool absorption_is_emission = false;  ///< one fetch serves both roles

  VOLREN_HD_INLINE float sample_emission(Vec3 q) const { return sample_trilinear(emission, q); }
  /// E(q + dq*e_axis) - E(q - dq*e_axis): the two fetches share the cells of
  /// the other two axes.
  template <int Axis>
  VOLREN_HD_INLINE float emission_difference(Vec3 q, float dq) const {
    const TypedView<TE>& v = emission;
    const AxisCell cx = Axis == 0 ? AxisCell{} : axis_cell(q.x, v.nx);
    const AxisCell cy = Axis == 1 ? AxisCell{} : axis_cell(q.y, v.ny);
    const AxisCell cz = Axis == 2 ? AxisCell{} : axis_cell(q.z, v.nz);
    const int n = Axis == 0 ? v.nx : (Axis == 1 ? v.ny : v.nz);
    const AxisCell plus = axis_cell(q[Axis] + dq, n);
    const AxisCell minus = axis_cell(q[Axis] - dq, n);
    const float ep = trilinear_typed(v.data, v.nx, v.ny, Axis == 0 ? plus : cx,
                                     Axis == 1 ? plus : cy, Axis == 2 ? plus : cz);
    const float em = trilinear_typed(v.data, v.nx, v.ny, Axis == 0 ? minus : cx,
                                     Axis == 1 ? minus : cy, Axis == 2 ? minus : cz);
    return ep - em;
  }
  VOLREN_HD_INLINE void sample_emission_absorption(Vec3 q, float& e, float& a) const {
    e = sample_trilinear(emission, q);
    a = absorption_is_emission ? e : sample_trilinear(absorption, q);
  }
  VOLREN_HD_INLINE float sample_reflection(Vec3 q) const { return sample_trilinear(reflection, q); }
  VOLREN_HD_INLINE Vec3 sample_gradient(Vec3 q) const {
    return {sample_trilinear(gradient[0], q), sample_trilinear(gradient[1], q),
            sample_trilinear(gradient[2], q)};
  }
  VOLREN_HD_INLINE float sample_illumination(Vec3 q) const {
    return sample_trilinear(illumination, q);
  }
  VOLREN_HD_INLINE float sample_mask(int leaf, Vec3 q) const { return sample_trilinear(mask[leaf], q); }
};

/// The float32 instance, used where the emission type is float (tests, tools).
using SoftwareSampler = SoftwareSamplerT<float>;

}  // namespace volren::core
