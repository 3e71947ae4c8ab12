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

  __device__ __forceinline__ float sample_emission(Vec3 q) const { return emission.fetch(q); }
  /// (E(q + dq.x*e_x) - E(q - dq.x*e_x), likewise y, z): the central
  /// differences of core::gradient_at.
  __device__ __forceinline__ Vec3 emission_differences(Vec3 q, Vec3 dq) const {
    return {emission.fetch({q.x + dq.x, q.y, q.z}) - emission.fetch({q.x - dq.x, q.y, q.z}),
            emission.fetch({q.x, q.y + dq.y, q.z}) - emission.fetch({q.x, q.y - dq.y, q.z}),
            emission.fetch({q.x, q.y, q.z + dq.z}) - emission.fetch({q.x, q.y, q.z - dq.z})};
  }
  __device__ __forceinline__ void sample_emission_absorption(Vec3 q, float& e, float& a) const {
    e = emission.fetch(q);
    a = absorption_is_emission ? e : absorption.fetch(q);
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
};

}  // namespace volren::cuda
