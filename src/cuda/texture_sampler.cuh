// The integrator's sampler interface (see core::SoftwareSampler) over CUDA
// texture objects.
//
// Each role is a 3-D texture with normalized coordinates, linear filtering and
// clamp addressing, which is exactly the cell-centred trilinear sampling of
// SPEC §2 (with the hardware's 8-bit fixed-point filter weights). uint8/uint16
// volumes are read with cudaReadModeNormalizedFloat, so they stay 1 or 2 bytes
// per voxel on the device; the normalized read is multiplied back by the type's
// maximum (`scale`), so every type samples in its stored units (SPEC §1). A
// 1x1x1 volume samples to one value everywhere and is held here as that value.
#pragma once

#include <cuda_runtime.h>

#include "core/interpolation.hpp"
#include "core/kernel_params.hpp"
#include "volren/math.hpp"

namespace volren::cuda {

struct TextureRole {
  cudaTextureObject_t texture = 0;
  float value = 0.0f;  ///< the sample everywhere when is_constant
  float scale = 1.0f;  ///< normalized integer read -> stored units (core::normalized_read_scale)
  bool is_constant = true;
  core::SampleWindow window{};  ///< the volume's window (SPEC §1); `value` is already windowed

  __device__ __forceinline__ float fetch(Vec3 q) const {
    return is_constant ? value
                       : core::apply_window(window, scale * tex3D<float>(texture, q.x, q.y, q.z));
  }
};

/// A role sampled with a cubic filter (core/interpolation.hpp): the B-spline from a texture of
/// its coefficients in 8 trilinear fetches (Sigg & Hadwiger, GPU Gems 2, ch. 20: along each axis
/// the two pairs of taps, whose weights have one sign, become one linear fetch each between
/// them), Catmull-Rom from the voxels' texture in 27 (its outer taps have negative weights: they
/// are fetched at their texel centres, the middle pair as one linear fetch). The hardware's
/// 8-bit filter weights make both differ from the software sum by about 1e-3 relative.
struct CubicRole {
  TextureRole role;  ///< the texture (coefficients or voxels), its scale and the volume's window
  int nx = 1, ny = 1, nz = 1;
  float floor = -3.402823466e+38f;  ///< core::sample_cubic's floor

  /// Positions (normalized) and weights of the linear fetches along one axis.
  struct AxisTaps {
    float pos[3];
    float w[3];
  };
  __device__ __forceinline__ static AxisTaps axis_taps(float q, int n, int kind) {
    const core::CubicAxis a = core::cubic_axis(q, n);
    const core::CubicWeights c = core::cubic_weights(kind, a.t);
    const float inv_n = 1.0f / static_cast<float>(n);
    const float i = static_cast<float>(a.i);
    AxisTaps t;
    if (kind == core::kInterpBspline) {
      const float g0 = c.w[0] + c.w[1], g1 = c.w[2] + c.w[3];
      t.pos[0] = (i - 1.0f + c.w[1] / g0 + 0.5f) * inv_n;
      t.pos[1] = (i + 1.0f + c.w[3] / g1 + 0.5f) * inv_n;
      t.w[0] = g0;
      t.w[1] = g1;
      t.pos[2] = 0.0f;
      t.w[2] = 0.0f;
    } else {
      const float m = c.w[1] + c.w[2];  // > 0 for t in [0, 1]
      t.pos[0] = (i - 0.5f) * inv_n;
      t.pos[1] = (i + c.w[2] / m + 0.5f) * inv_n;
      t.pos[2] = (i + 2.5f) * inv_n;
      t.w[0] = c.w[0];
      t.w[1] = m;
      t.w[2] = c.w[3];
    }
    return t;
  }

  __device__ __forceinline__ float fetch(Vec3 q, int kind) const {
    if (role.is_constant) return role.value;
    const AxisTaps x = axis_taps(q.x, nx, kind), y = axis_taps(q.y, ny, kind),
                   z = axis_taps(q.z, nz, kind);
    const int taps = kind == core::kInterpBspline ? 2 : 3;
    float sum = 0.0f;
    for (int c = 0; c < taps; ++c) {
      float plane = 0.0f;
      for (int b = 0; b < taps; ++b) {
        float line = 0.0f;
        for (int a = 0; a < taps; ++a) {
          line += x.w[a] * tex3D<float>(role.texture, x.pos[a], y.pos[b], z.pos[c]);
        }
        plane += y.w[b] * line;
      }
      sum += z.w[c] * plane;
    }
    sum *= role.scale;
    return core::apply_window(role.window, sum < floor ? floor : sum);
  }
};

struct TextureSampler {
  TextureRole emission;
  TextureRole absorption;
  TextureRole reflection;
  TextureRole gradient[3];
  TextureRole illumination;
  TextureRole mask[core::kMaxMaskLeaves];
  bool absorption_is_emission = false;  ///< one fetch serves both roles
  /// The pass's transfer tables (core/transfer.hpp) as 1-D textures: normalized coordinates,
  /// linear filtering, clamp addressing, float4 (colormap) and float; 0 where the pass has none.
  cudaTextureObject_t colormap = 0;
  cudaTextureObject_t opacity = 0;
  cudaTextureObject_t gradient_opacity = 0;

  __device__ __forceinline__ float sample_emission(Vec3 q) const { return fetch_emission(q); }
  /// (E(q + dq.x*e_x) - E(q - dq.x*e_x), likewise y, z): the central
  /// differences of core::gradient_at (of the cubic E with a cubic interpolation).
  __device__ __forceinline__ Vec3 emission_differences(Vec3 q, Vec3 dq) const {
    return {fetch_emission({q.x + dq.x, q.y, q.z}) - fetch_emission({q.x - dq.x, q.y, q.z}),
            fetch_emission({q.x, q.y + dq.y, q.z}) - fetch_emission({q.x, q.y - dq.y, q.z}),
            fetch_emission({q.x, q.y, q.z + dq.z}) - fetch_emission({q.x, q.y, q.z - dq.z})};
  }
  __device__ __forceinline__ void sample_emission_absorption(Vec3 q, float& e, float& a) const {
    e = fetch_emission(q);
    if (absorption_is_emission) {
      a = e;
    } else {
      a = interpolation != core::kInterpTrilinear ? cubic_absorption.fetch(q, interpolation)
                                                  : absorption.fetch(q);
    }
  }
  __device__ __forceinline__ float sample_reflection(Vec3 q) const { return reflection.fetch(q); }
  __device__ __forceinline__ Vec3 sample_gradient(Vec3 q) const {
    return {gradient[0].fetch(q), gradient[1].fetch(q), gradient[2].fetch(q)};
  }
  __device__ __forceinline__ float sample_illumination(Vec3 q) const {
    return illumination.fetch(q);
  }
  __device__ __forceinline__ float sample_mask(int leaf, Vec3 q) const { return mask[leaf].fetch(q); }
  __device__ __forceinline__ Vec3 sample_colormap(float u) const {
    const float4 c = tex1D<float4>(colormap, u);
    return {c.x, c.y, c.z};
  }
  __device__ __forceinline__ float sample_opacity(float u) const {
    return tex1D<float>(opacity, u);
  }
  __device__ __forceinline__ float sample_gradient_opacity(float u) const {
    return tex1D<float>(gradient_opacity, u);
  }

  // Interpolation (docs/interpolation.md): with a cubic one, E and A are sampled through these.
  int interpolation = core::kInterpTrilinear;  ///< PassParams::interpolation
  CubicRole cubic_emission;
  CubicRole cubic_absorption;

  __device__ __forceinline__ float fetch_emission(Vec3 q) const {
    return interpolation != core::kInterpTrilinear ? cubic_emission.fetch(q, interpolation)
                                                   : emission.fetch(q);
  }
};

}  // namespace volren::cuda
