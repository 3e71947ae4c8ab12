// The software cell-centred trilinear sampler (SPEC §2).
//
// It reproduces CUDA's normalized-coordinate, linear-filter, clamp-address
// texture fetch in full float precision and runs anywhere; it is the reference
// sampler of the CPU backend. Fetching the eight neighbours is separate from
// the blend so that other fetch schemes can reuse the weights.
#pragma once

#include <cstdint>

#include "core/kernel_params.hpp"
#include "core/transfer.hpp"
#include "volren/volume.hpp"

// The host's SSE2 blend of float volumes (x86-64 always has SSE2); device
// code and other hosts use the scalar blend.
#if defined(__SSE2__) && !defined(__CUDACC__)
#include <immintrin.h>
#define VOLREN_SAMPLER_SSE2 1
#endif

namespace volren::core {

/// A non-owning view of volume samples in host (or device) memory.
struct VolumeView {
  const void* data = nullptr;
  SampleType type = SampleType::float32;
  int nx = 1;
  int ny = 1;
  int nz = 1;
  SampleWindow window{};  ///< applied to every sample (SPEC §1)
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
  // g1 = g + 1 with g = q*n - 0.5 the SPEC §2 texel coordinate. Clamped to
  // [0, n + 1] it is never negative, so truncation is floor (one conversion,
  // no correction), and the float->int conversion stays defined far outside
  // the box, where every index clamps to the same edge voxel anyway.
  // (Written as single compares so that they become min/max instructions.)
  float g1 = q * fn + 0.5f;
  g1 = g1 > 0.0f ? g1 : 0.0f;
  g1 = g1 < fn + 1.0f ? g1 : fn + 1.0f;
  const int t = static_cast<int>(g1);  // floor(g) + 1
  AxisCell c;
  c.w = g1 - static_cast<float>(t);
  const int last = n - 1;
  const int lo = t - 1;  // floor(g) >= -1
  c.i0 = lo > 0 ? (lo < last ? lo : last) : 0;
  c.i1 = t < last ? t : last;
  return c;
}

/// The cells of q along x, y and z (axis_cell of each coordinate). On the
/// host the three are computed together in one 4-wide vector (GCC/Clang
/// vector extensions: the same operations lane by lane, in whatever
/// instructions the target has).
struct Cells {
  AxisCell x, y, z;
};

#if defined(__GNUC__) && !defined(__CUDACC__)
namespace vec {
typedef float f4 __attribute__((vector_size(16)));
typedef int i4 __attribute__((vector_size(16)));
}  // namespace vec

VOLREN_HD_INLINE Cells cells_of(Vec3 q, int nx, int ny, int nz) {
  const vec::i4 n = {nx, ny, nz, 1};
  const vec::f4 fn = __builtin_convertvector(n, vec::f4);
  const vec::f4 fn1 = fn + 1.0f;
  const vec::f4 zero = {0.0f, 0.0f, 0.0f, 0.0f};
  vec::f4 g1 = vec::f4{q.x, q.y, q.z, 0.0f} * fn + 0.5f;
  g1 = g1 > zero ? g1 : zero;
  g1 = g1 < fn1 ? g1 : fn1;
  const vec::i4 t = __builtin_convertvector(g1, vec::i4);
  const vec::f4 w = g1 - __builtin_convertvector(t, vec::f4);
  const vec::i4 last = n - 1;
  const vec::i4 izero = {0, 0, 0, 0};
  vec::i4 lo = t - 1;
  lo = lo > izero ? lo : izero;
  const vec::i4 i0 = lo < last ? lo : last;
  const vec::i4 i1 = t < last ? t : last;
  return {{i0[0], i1[0], w[0]}, {i0[1], i1[1], w[1]}, {i0[2], i1[2], w[2]}};
}
#else
VOLREN_HD_INLINE Cells cells_of(Vec3 q, int nx, int ny, int nz) {
  return {axis_cell(q.x, nx), axis_cell(q.y, ny), axis_cell(q.z, nz)};
}
#endif

/// A voxel as sampled: every type in its stored units (SPEC §1), so a uint16
/// 4000 samples as 4000.
template <class T>
VOLREN_HD_INLINE float stored_sample(T v) {
  return static_cast<float>(v);
}

/// What a normalized-integer read (v / max, as CUDA's normalized-float texture
/// mode returns it) is multiplied by to give the stored value back; 1 for float.
VOLREN_HD_INLINE float normalized_read_scale(SampleType type) {
  switch (type) {
    case SampleType::uint16: return 65535.0f;
    case SampleType::uint8: return 255.0f;
    case SampleType::float32:
    default: return 1.0f;
  }
}

VOLREN_HD_INLINE float lerp(float a, float b, float w) { return a + w * (b - a); }

template <class T>
VOLREN_HD_INLINE float trilinear_scalar(const T* d, int nx, int ny, AxisCell cx, AxisCell cy,
                                        AxisCell cz) {
  const long long sx = 1;
  const long long sy = nx;
  const long long sz = static_cast<long long>(nx) * ny;
  const long long y0 = cy.i0 * sy, y1 = cy.i1 * sy, z0 = cz.i0 * sz, z1 = cz.i1 * sz;
  const long long x0 = cx.i0 * sx, x1 = cx.i1 * sx;
  const float v000 = stored_sample<T>(d[x0 + y0 + z0]);
  const float v100 = stored_sample<T>(d[x1 + y0 + z0]);
  const float v010 = stored_sample<T>(d[x0 + y1 + z0]);
  const float v110 = stored_sample<T>(d[x1 + y1 + z0]);
  const float v001 = stored_sample<T>(d[x0 + y0 + z1]);
  const float v101 = stored_sample<T>(d[x1 + y0 + z1]);
  const float v011 = stored_sample<T>(d[x0 + y1 + z1]);
  const float v111 = stored_sample<T>(d[x1 + y1 + z1]);
  const float c00 = lerp(v000, v100, cx.w);
  const float c10 = lerp(v010, v110, cx.w);
  const float c01 = lerp(v001, v101, cx.w);
  const float c11 = lerp(v011, v111, cx.w);
  return lerp(lerp(c00, c10, cy.w), lerp(c01, c11, cy.w), cz.w);
}

template <class T>
VOLREN_HD_INLINE float trilinear_typed(const T* d, int nx, int ny, AxisCell cx, AxisCell cy,
                                       AxisCell cz) {
  return trilinear_scalar(d, nx, ny, cx, cy, cz);
}

#if defined(VOLREN_SAMPLER_SSE2)
/// Float volumes on the host: the two x neighbours are adjacent in memory
/// (except where the x index clamps), so the eight voxels are four 8-byte
/// loads and the blend is two 4-wide lerps (z, then y) and one scalar lerp
/// (x). Same weights as the scalar form, blended in another order, so the
/// result differs from it by float rounding only.
template <>
inline float trilinear_typed<float>(const float* d, int nx, int ny, AxisCell cx, AxisCell cy,
                                    AxisCell cz) {
  if (cx.i1 != cx.i0 + 1) return trilinear_scalar(d, nx, ny, cx, cy, cz);
  const long long sy = nx;
  const long long sz = static_cast<long long>(nx) * ny;
  const float* base = d + cx.i0;
  const long long y0 = cy.i0 * sy, y1 = cy.i1 * sy, z0 = cz.i0 * sz, z1 = cz.i1 * sz;
  // [v000 v100 v010 v110] and [v001 v101 v011 v111] (x, then y, at z0 and z1)
  __m128 lo = _mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64*>(base + y0 + z0));
  lo = _mm_loadh_pi(lo, reinterpret_cast<const __m64*>(base + y1 + z0));
  __m128 hi = _mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64*>(base + y0 + z1));
  hi = _mm_loadh_pi(hi, reinterpret_cast<const __m64*>(base + y1 + z1));
  const __m128 z = _mm_add_ps(lo, _mm_mul_ps(_mm_set1_ps(cz.w), _mm_sub_ps(hi, lo)));
  const __m128 zy1 = _mm_movehl_ps(z, z);  // the y1 pair
  const __m128 y = _mm_add_ps(z, _mm_mul_ps(_mm_set1_ps(cy.w), _mm_sub_ps(zy1, z)));
  const float x0 = _mm_cvtss_f32(y);
  const float x1 = _mm_cvtss_f32(_mm_shuffle_ps(y, y, 1));
  return lerp(x0, x1, cx.w);
}
#endif

/// Sample `v` at normalized coordinates q with clamp-to-edge, before its window.
VOLREN_HD_INLINE float sample_unwindowed(const VolumeView& v, Vec3 q) {
  if (v.nx == 1 && v.ny == 1 && v.nz == 1) {
    switch (v.type) {
      case SampleType::float32: return static_cast<const float*>(v.data)[0];
      case SampleType::uint16: return stored_sample(static_cast<const std::uint16_t*>(v.data)[0]);
      case SampleType::uint8: return stored_sample(static_cast<const std::uint8_t*>(v.data)[0]);
    }
  }
  const Cells c = cells_of(q, v.nx, v.ny, v.nz);
  switch (v.type) {
    case SampleType::uint16:
      return trilinear_typed(static_cast<const std::uint16_t*>(v.data), v.nx, v.ny, c.x, c.y, c.z);
    case SampleType::uint8:
      return trilinear_typed(static_cast<const std::uint8_t*>(v.data), v.nx, v.ny, c.x, c.y, c.z);
    case SampleType::float32:
    default:
      return trilinear_typed(static_cast<const float*>(v.data), v.nx, v.ny, c.x, c.y, c.z);
  }
}

/// Sample `v` at normalized coordinates q with clamp-to-edge, through its window (SPEC §1, §2).
VOLREN_HD_INLINE float sample_trilinear(const VolumeView& v, Vec3 q) {
  return apply_window(v.window, sample_unwindowed(v, q));
}

/// A view whose sample type is known at compile time (the hot emission role).
template <class T>
struct TypedView {
  const T* data = nullptr;
  int nx = 1;
  int ny = 1;
  int nz = 1;
  SampleWindow window{};
};

template <class T>
VOLREN_HD_INLINE float sample_trilinear(const TypedView<T>& v, Vec3 q) {
  const Cells c = cells_of(q, v.nx, v.ny, v.nz);
  return apply_window(v.window, trilinear_typed(v.data, v.nx, v.ny, c.x, c.y, c.z));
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
  TransferTables transfer;              ///< the pass's colormap and opacity tables

  VOLREN_HD_INLINE float sample_emission(Vec3 q) const { return sample_trilinear(emission, q); }
  /// (E(q + dq.x*e_x) - E(q - dq.x*e_x), likewise y, z): the central
  /// differences of core::gradient_at. Each pair shares the cells of the two
  /// other axes, which are the cells of q itself.
  VOLREN_HD_INLINE Vec3 emission_differences(Vec3 q, Vec3 dq) const {
    const TypedView<TE>& v = emission;
    const Cells c = cells_of(q, v.nx, v.ny, v.nz);
    const Cells p = cells_of(q + dq, v.nx, v.ny, v.nz);
    const Cells m = cells_of(q - dq, v.nx, v.ny, v.nz);
    auto at = [&v](AxisCell x, AxisCell y, AxisCell z) {
      return apply_window(v.window, trilinear_typed(v.data, v.nx, v.ny, x, y, z));
    };
    return {at(p.x, c.y, c.z) - at(m.x, c.y, c.z), at(c.x, p.y, c.z) - at(c.x, m.y, c.z),
            at(c.x, c.y, p.z) - at(c.x, c.y, m.z)};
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
  /// The transfer tables at texture coordinate u (core::table_coordinate).
  VOLREN_HD_INLINE Vec3 sample_colormap(float u) const { return transfer.colormap_at(u); }
  VOLREN_HD_INLINE float sample_opacity(float u) const { return transfer.opacity_at(u); }
  VOLREN_HD_INLINE float sample_gradient_opacity(float u) const {
    return transfer.gradient_opacity_at(u);
  }
};

/// The float32 instance, used where the emission type is float (tests, tools).
using SoftwareSampler = SoftwareSamplerT<float>;

}  // namespace volren::core
