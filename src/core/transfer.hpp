// Transfer functions at one sample (docs/transfer.md), for the CPU and the GPU.
//
// A pass's value v at a sample is its emission sample as sampled (stored units, or E's window
// applied). The colormap and the opacity curve read t = v through TransferParams::window (E's
// automatic window when E has none, so that t is in [0, 1]); the gradient-magnitude curve reads
// |grad v| in world units (SPEC §5). Each map is a table of n entries over [0, end], sampled as
// a CUDA 1-D texture with normalized coordinates, linear filtering and clamp addressing:
// entry i stands for x_i = i/(n-1) * end, at texture coordinate (i + 0.5)/n (cell-centred).
#pragma once

#include "core/kernel_params.hpp"

namespace volren::core {

/// Where a table of `n` entries over [0, end] (`inv_end` = 1/end) is read for x: cell-centred,
/// so that x_i = i/(n-1) * end falls on entry i's centre.
VOLREN_HD_INLINE float table_coordinate(float x, float inv_end, int n) {
  const float fn = static_cast<float>(n);
  return (x * inv_end * (fn - 1.0f) + 0.5f) / fn;
}

/// A 1-D table sampled as CUDA's normalized, linear, clamped texture fetch would: g = u*n - 0.5,
/// neighbours floor(g) and floor(g) + 1 clamped to [0, n-1], weights (1-w, w). `stride` floats per
/// entry (4 for the colormap's RGBA), component `c`.
VOLREN_HD_INLINE float sample_table(const float* table, int n, int stride, int c, float u) {
  float g = u * static_cast<float>(n) - 0.5f;
  g = g > -1.0f ? g : -1.0f;  // (keeps the int conversion defined; every index clamps anyway)
  g = g < static_cast<float>(n) ? g : static_cast<float>(n);
  const float f = floorf(g);
  const float w = g - f;
  int i0 = static_cast<int>(f);
  int i1 = i0 + 1;
  i0 = i0 < 0 ? 0 : (i0 > n - 1 ? n - 1 : i0);
  i1 = i1 < 0 ? 0 : (i1 > n - 1 ? n - 1 : i1);
  const float a = table[i0 * stride + c], b = table[i1 * stride + c];
  return a + w * (b - a);
}

/// The host's view of a pass's baked tables (null where the pass has no such map).
struct TransferTables {
  const float* colormap = nullptr;  ///< n RGBA entries
  const float* opacity = nullptr;
  const float* gradient_opacity = nullptr;
  int n = 0;

  VOLREN_HD_INLINE Vec3 colormap_at(float u) const {
    return {sample_table(colormap, n, 4, 0, u), sample_table(colormap, n, 4, 1, u),
            sample_table(colormap, n, 4, 2, u)};
  }
  VOLREN_HD_INLINE float opacity_at(float u) const { return sample_table(opacity, n, 1, 0, u); }
  VOLREN_HD_INLINE float gradient_opacity_at(float u) const {
    return sample_table(gradient_opacity, n, 1, 0, u);
  }
};

/// The material colour at value v: cmap(t) * C with a colormap, C without (SPEC §5 amended,
/// docs/transfer.md). This is "the colour of a value" every shading rule uses.
template <class Sampler>
VOLREN_HD_INLINE Vec3 material_color(const PassParams& P, const Sampler& S, float v) {
  if (!P.transfer.colormap) return P.color;
  const float t = apply_window(P.transfer.window, v);
  return hadamard(S.sample_colormap(table_coordinate(t, 1.0f, P.transfer.table_size)), P.color);
}

/// Emission per unit length of a sample of value v with emission factor f_e: f_e * cmap(t) * C
/// with a colormap, f_e * v * C without (SPEC §5's e * C).
template <class Sampler>
VOLREN_HD_INLINE Vec3 emission_color(const PassParams& P, const Sampler& S, float v, float f_e) {
  if (!P.transfer.colormap) return (f_e * v) * P.color;
  return f_e * material_color(P, S, v);
}

/// The absorption a of a sample of value v at q before the mask's factor: f_a * A(q) (`a_sample`),
/// or f_a * opacity(t) with an opacity curve; times gradient_opacity(|grad v|) with that curve.
template <class Sampler, class Gradient>
VOLREN_HD_INLINE float transfer_absorption(const PassParams& P, const Sampler& S, float v,
                                           float a_sample, const Gradient& gradient) {
  const TransferParams& T = P.transfer;
  float a = a_sample;
  if (T.opacity) {
    const float t = apply_window(T.window, v);
    a = S.sample_opacity(table_coordinate(t, 1.0f, T.table_size));
  }
  a *= P.f_a;
  if (T.gradient_opacity && a != 0.0f) {
    const Vec3 g = gradient();
    a *= S.sample_gradient_opacity(table_coordinate(length(g), T.gradient_inv_end, T.table_size));
  }
  return a;
}

/// Whether skipping the empty cells of the absorption volume's occupancy grid is exact for the
/// pass: with an opacity curve the absorption does not come from A, so the pass visits every
/// sample (docs/transfer.md). A gradient term only multiplies A's absorption: zero stays zero.
VOLREN_HD_INLINE bool transfer_keeps_empty_space(const TransferParams& T) { return !T.opacity; }

/// Whether uniform cells may be composited in closed form: not with an opacity curve or a
/// gradient term, whose absorption a uniform cell of A does not fix.
VOLREN_HD_INLINE bool transfer_keeps_uniform_runs(const TransferParams& T) {
  return !T.opacity && !T.gradient_opacity;
}

}  // namespace volren::core
