// Shading models of a pass (docs/shading.md): how the reflected light of a sample is computed
// from its normal n = -grad v / |grad v|, the light vectors and the view vector.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "volren/math.hpp"

namespace volren {

/// The reflected light per unit of the factor r = f_r * Rf at a sample (docs/shading.md states
/// each rule as a formula). Every model adds to the emission as in SPEC §5.
enum class ShadingModel : std::uint8_t {
  table,        ///< the illumination table L(alpha, beta, gamma) (SPEC §5, §7; the default)
  lambert,      ///< sum_l K_l |n.L| C (two-sided)
  blinn_phong,  ///< (k_a + sum_l K_l k_d |n.L|) C + sum_l K_l k_s max(0, n_v.H)^s (white
                ///< highlights)
  none,         ///< no reflected light: emission only
};

/// The scene-file name of a model: "table", "lambert", "blinn_phong", "none".
const char* to_string(ShadingModel model) noexcept;
/// Parses a name of to_string(); throws Error(invalid_argument) naming `argument` otherwise.
ShadingModel parse_shading_model(const std::string& name, const std::string& argument = "shading");

/// The Blinn-Phong material (ShadingModel::blinn_phong): ambient k_a, diffuse k_d, specular k_s
/// (each finite and >= 0) and the shininess s (finite, >= 1).
struct BlinnPhong {
  float ambient = 0.1f;
  float diffuse = 0.7f;
  float specular = 0.2f;
  float shininess = 32.0f;
  friend bool operator==(const BlinnPhong&, const BlinnPhong&) = default;
};

/// A pass's shading (Pass::shading).
struct Shading {
  ShadingModel model = ShadingModel::table;
  BlinnPhong blinn_phong{};  ///< used by ShadingModel::blinn_phong
  /// A light at the eye of this colour (finite), added to the pass's lights; every model but
  /// none uses it. Unset: no headlight.
  std::optional<Vec3> headlight;
};

/// Checks Shading's rules (the headlight finite; in blinn_phong, k_a, k_d, k_s finite and >= 0,
/// s finite and >= 1); throws Error(invalid_argument) naming argument + ".headlight" or
/// argument + ".blinn_phong.<member>".
void validate_shading(const Shading& shading, const std::string& argument = "shading");

}  // namespace volren
