// The shading models other than the illumination table (docs/shading.md, volren/shading.hpp),
// written once for the CPU and the GPU. core::reflected_light (core/integrator.hpp) takes the
// normal and calls analytic_light() for these models; the table's lookup stays there.
#pragma once

#include "core/kernel_params.hpp"

namespace volren::core {

/// PassParams::shading codes, in volren::ShadingModel's order.
constexpr int kShadingTable = 0;
constexpr int kShadingLambert = 1;
constexpr int kShadingBlinnPhong = 2;
constexpr int kShadingNone = 3;

/// How many lights shine on pass P: its list, plus the headlight when it has one.
VOLREN_HD_INLINE int shading_light_count(const PassParams& P) {
  return P.light_count + (P.headlight ? 1 : 0);
}

/// Light l < shading_light_count(P): P.lights[l], or the headlight at the eye after them.
VOLREN_HD_INLINE Light shading_light(const PassParams& P, int l, Vec3 eye) {
  if (l < P.light_count) return P.lights[l];
  return Light{eye, P.headlight_color};
}

/// v / |v|, or 0 where v is (numerically) 0.
VOLREN_HD_INLINE Vec3 unit_or_zero(Vec3 v) {
  const float len = sqrtf(dot(v, v));
  return len > 1e-30f ? v / len : Vec3{0.0f, 0.0f, 0.0f};
}

/// The reflected light of the Lambert or Blinn-Phong model at world point p with unit normal n,
/// seen from `eye`, for material colour c (before the factor r):
///   lambert:     sum_l K_l |n.L_l| c
///   blinn_phong: (k_a + sum_l K_l k_d |n.L_l|) c + sum_l K_l k_s max(0, n_v.H_l)^s
/// with L_l = normalize(P_l - p), V = normalize(eye - p), H_l = normalize(L_l + V) and n_v the
/// normal turned towards the viewer (n_v.V >= 0). The specular term is not coloured by c.
VOLREN_HD_INLINE Vec3 analytic_light(const PassParams& P, Vec3 n, Vec3 p, Vec3 eye, Vec3 c) {
  const bool phong = P.shading == kShadingBlinnPhong;
  const Vec3 V = unit_or_zero(eye - p);
  const Vec3 n_v = dot(n, V) < 0.0f ? -n : n;
  Vec3 diffuse{0.0f, 0.0f, 0.0f};
  Vec3 specular{0.0f, 0.0f, 0.0f};
  const int count = shading_light_count(P);
  for (int l = 0; l < count; ++l) {
    const Light light = shading_light(P, l, eye);
    const Vec3 L = unit_or_zero(light.position - p);
    diffuse = diffuse + fabsf(dot(n, L)) * light.color;
    if (phong && P.k_specular != 0.0f) {
      const float nh = dot(n_v, unit_or_zero(L + V));
      if (nh > 0.0f) specular = specular + powf(nh, P.shininess) * light.color;
    }
  }
  if (!phong) return hadamard(diffuse, c);
  const Vec3 d = P.k_ambient * Vec3{1.0f, 1.0f, 1.0f} + P.k_diffuse * diffuse;
  return hadamard(d, c) + P.k_specular * specular;
}

/// The reflected light where the normal is undefined (zero gradient): only Blinn-Phong's
/// ambient k_a c.
VOLREN_HD_INLINE Vec3 light_without_normal(const PassParams& P, Vec3 c) {
  if (P.shading == kShadingBlinnPhong) return P.k_ambient * c;
  return Vec3{0.0f, 0.0f, 0.0f};
}

}  // namespace volren::core
