// Plain-data descriptions of a camera and a pass, as the integrator sees them.
//
// Everything here is trivially copyable and free of owning pointers, so the
// same structs are passed by value to the CPU tile loop and to the CUDA
// kernel. The host side (src/prepare.cpp) fills them from the public API types.
#pragma once

#include <type_traits>

#include "core/clipping.hpp"
#include "volren/config.hpp"
#include "volren/light.hpp"
#include "volren/math.hpp"

namespace volren::core {

/// A volume's window (SPEC §1) as the samplers apply it after the trilinear fetch:
/// clamp((v - lo) * inv_width, 0, 1) when `on`. NaN stays NaN.
struct SampleWindow {
  float lo = 0.0f;
  float inv_width = 1.0f;  ///< 1 / (hi - lo)
  bool on = false;
};

VOLREN_HD_INLINE float apply_window(const SampleWindow& w, float v) {
  if (!w.on) return v;
  const float x = (v - w.lo) * w.inv_width;
  return x < 0.0f ? 0.0f : (x > 1.0f ? 1.0f : x);
}

/// SPEC §3 camera, reduced to what ray generation needs.
struct CameraParams {
  Vec3 x_axis;      ///< x^ (column 0 of R)
  Vec3 y_axis;      ///< y^
  Vec3 z_axis;      ///< z^
  Vec3 eye;         ///< o = c*x^ - d*z^
  float focal_length;
  int width;
  int height;
};

/// A pass's mask (Pass::masks) as the integrator sees it: a postfix program
/// over at most kMaxMaskLeaves thresholded volumes (see volren::Mask).
constexpr int kMaxMaskLeaves = 4;
constexpr int kMaxMaskProgram = 2 * kMaxMaskLeaves - 1;

struct MaskParams {
  int program_length;               ///< 0 = no mask
  int program[kMaxMaskProgram];     ///< >= 0: push leaf; -1 unite, -2 intersect, -3 subtract
  float threshold[kMaxMaskLeaves];  ///< inside leaf i where its sample > threshold[i]
  unsigned emission_leaves;         ///< bit i set: leaf i's volume is E (its sample is e)
  float f_e, f_a, f_r;              ///< factors applied inside the mask
};

/// Most samples one ray may take (SPEC §4 t_k, k < this). prepare_scene rejects steps that would
/// need more along the box diagonal; the integrator clamps to it, so its int sample index can
/// never overflow (float rounding far from the box can inflate t1 - t0).
constexpr int kMaxSamplesPerRay = 1 << 24;

/// A pass's transfer functions (docs/transfer.md, core/transfer.hpp). The tables themselves are
/// the sampler's (host arrays on the CPU, 1-D textures on the GPU).
struct TransferParams {
  bool colormap = false;          ///< the material colour is cmap(t) * C
  bool opacity = false;           ///< the absorption is f_a * opacity(t) instead of f_a * A
  bool gradient_opacity = false;  ///< the absorption is multiplied by a curve of |grad v|
  SampleWindow window{};          ///< t = window(v): E's automatic window when E has none
  float gradient_inv_end = 1.0f;  ///< 1 / the gradient curve's last value (its table's end)
  int table_size = 2;             ///< entries per table (kTransferTableSize)
};

/// SPEC §2-6 parameters of one pass. Light list lives in memory the backend
/// owns (host array for the CPU, device buffer for CUDA).
struct PassParams {
  Vec3 box_half;       ///< b: the box is [-b, +b] (SPEC §2)
  Vec3 grad_offset;    ///< h = (1/nx, 1/ny, 1/nz) of E, world units (SPEC §5)
  Vec3 grad_dq;        ///< h / (2b): the same offsets in box coordinates
  /// What the central differences are multiplied by: 1 / (2h) per axis, the gradient in world
  /// units (SPEC §5), or 1/2 on every axis for the original toolbox's form.
  Vec3 grad_scale;
  Vec3 color;          ///< material colour C
  float step;          ///< Delta, world units (SPEC §4)
  float tau;           ///< opacity threshold
  float f_e;           ///< emission factor
  float f_a;           ///< absorption factor
  float f_r;           ///< reflection factor
  const Light* lights; ///< light_count lights in world coordinates
  int light_count;
  MaskParams mask;
  bool precomputed_gradient;  ///< sample Gx, Gy, Gz instead of central differences
  bool illuminate;            ///< an illumination table and at least one light exist

  // Clipping (volren/clipping.hpp): the pass's clip planes and boxes as clip_count slabs in
  // memory the backend owns, like the light list; ray_samples() cuts each ray's interval to them.
  const ClipSlab* clips;
  int clip_count;
  // Rendering mode (core/render_mode.hpp, docs/modes.md).
  int mode;         ///< kModeComposite ... kModeIsosurface (volren::RenderMode's order)
  float iso_level;  ///< isosurface level of the value u
  /// attenuated_mip: lambda * Delta / delta_x, what each sample's clamped value adds to the
  /// exponent of the samples behind it (delta_x = 2 / n_x, E's voxel length along x).
  float attenuation_per_sample;
  /// Bounds of every sample's value u (from E's window or type and the factors; +-inf when
  /// unknown): a MIP stops once it reaches value_hi, a MinIP once it reaches value_lo.
  float value_lo;
  float value_hi;
  // Transfer functions (colormap, opacity curves).
  TransferParams transfer;
  // Interpolation (core/interpolation.hpp, docs/interpolation.md).
  int interpolation;  ///< kInterpTrilinear, kInterpBspline or kInterpCatmullRom
  // Shading (core/shading.hpp, docs/shading.md).
  int shading;     ///< kShadingTable ... kShadingNone (volren::ShadingModel's order)
  bool headlight;  ///< a light at the eye (the ray's origin) of headlight_color
  Vec3 headlight_color;
  float k_ambient, k_diffuse, k_specular, shininess;  ///< Blinn-Phong material
};

/// PassParams::mode codes, in volren::RenderMode's order.
constexpr int kModeComposite = 0;
constexpr int kModeMip = 1;
constexpr int kModeMinip = 2;
constexpr int kModeAverage = 3;
constexpr int kModeAttenuatedMip = 4;
constexpr int kModeIsosurface = 5;

static_assert(std::is_trivially_copyable_v<CameraParams>);
static_assert(std::is_trivially_copyable_v<PassParams>);
static_assert(std::is_trivially_copyable_v<MaskParams>);
static_assert(std::is_trivially_copyable_v<SampleWindow>);
static_assert(std::is_trivially_copyable_v<TransferParams>);

/// Premultiplied RGBA accumulator.
struct Rgba {
  float r = 0.0f;
  float g = 0.0f;
  float b = 0.0f;
  float a = 0.0f;
};

}  // namespace volren::core
