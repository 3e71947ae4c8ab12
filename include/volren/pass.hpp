// One render pass: the volumes in their roles and the material (SPEC §1, §5).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "volren/clipping.hpp"
#include "volren/interpolation.hpp"
#include "volren/light.hpp"
#include "volren/math.hpp"
#include "volren/render_mode.hpp"
#include "volren/shading.hpp"
#include "volren/transfer.hpp"
#include "volren/volume.hpp"

namespace volren {

/// Scalar multipliers applied to samples of E, A and Rf [2.3.3].
struct Factors {
  float emission = 1.0f;
  float absorption = 1.0f;
  float reflection = 1.0f;
};

/// A region of the box for masks (the paper's Boolean operations, §4.1.1):
/// where a volume's trilinear sample exceeds a threshold, combined with union,
/// intersection and difference into any expression of at most kMaxLeaves
/// volumes. Evaluated per sample in box coordinates, like every role, so a fade
/// changes no volume data. A default-constructed Mask is empty (inside nowhere).
class Mask {
 public:
  static constexpr int kMaxLeaves = 4;

  /// The half of the box on one side of a plane normal to an axis (0 = x, 1 = y, 2 = z): inside
  /// where the box coordinate along the axis is > `at` (positive_side) or < `at`, with `at` in
  /// [-1, 1] box units (the box spans [-b, b]; 0 is through the centre).
  struct HalfSpace {
    int axis = 0;
    bool positive_side = true;
    float at = 0.0f;
    friend bool operator==(const HalfSpace&, const HalfSpace&) = default;
  };
  struct Leaf {
    Volume volume;
    float threshold = 0.5f;
    /// Set for the leaves half_space() makes (`volume` is then its ramp), so that a scene file
    /// can name the half space instead of a volume it never declared.
    std::optional<HalfSpace> half_space;
  };
  /// Postfix program: code >= 0 pushes "leaf[code](q) > threshold"; the
  /// negative codes pop two values and push their combination.
  static constexpr int kUnite = -1;
  static constexpr int kIntersect = -2;
  static constexpr int kSubtract = -3;

  Mask() = default;
  /// Inside where volume(q) > threshold.
  static Mask threshold(Volume volume, float threshold = 0.5f);
  /// A half space (see HalfSpace) as one threshold leaf over a ramp volume of kRampVoxels
  /// voxels along the axis. Throws Error(invalid_argument) naming "axis" or "at".
  static Mask half_space(int axis, bool positive_side, float at = 0.0f);
  static constexpr std::size_t kRampVoxels = 256;
  Mask unite(const Mask& other) const;      ///< this OR other
  Mask intersect(const Mask& other) const;  ///< this AND other
  Mask subtract(const Mask& other) const;   ///< this AND NOT other

  bool empty() const { return program_.empty(); }
  const std::vector<Leaf>& leaves() const { return leaves_; }
  const std::vector<int>& program() const { return program_; }

 private:
  Mask combined(const Mask& other, int op) const;
  std::vector<Leaf> leaves_;
  std::vector<int> program_;
};

/// Factors applied to E, A, Rf samples inside a mask (multiplied with the pass factors).
struct MaskedFactors {
  Mask mask;
  Factors factors;
};

/// How gradients are taken when no precomputed gradient volumes are given (SPEC §5).
enum class GradientMode : std::uint8_t {
  on_the_fly,           ///< central differences of E divided by 2h: the gradient in world units
  on_the_fly_original,  ///< the original toolbox's form: the same differences divided by 2
};
const char* to_string(GradientMode mode) noexcept;
/// Parses "on_the_fly" | "on_the_fly_original"; throws Error naming `argument`.
GradientMode parse_gradient_mode(const std::string& name, const std::string& argument = "gradient");

/// Parameters (type, default, meaning) are documented once in docs/parameters.md.
struct Pass {
  std::optional<Volume> emission;              ///< E; defines the box (SPEC §2). Required.
  std::optional<Volume> absorption;            ///< A. Required. May be the same Volume as E.
  Volume reflection = Volume::constant(1.0f);  ///< Rf
  /// Precomputed gradient: all three or none (none = central differences of E).
  std::optional<Volume> gradient_x, gradient_y, gradient_z;
  /// Central differences' form when the gradient volumes are not given.
  GradientMode gradient_mode = GradientMode::on_the_fly;
  /// Illumination table L(alpha, beta, gamma) (SPEC §7); none = no reflected light.
  std::optional<Volume> illumination;
  std::vector<Light> lights;
  Factors factors;
  Vec3 color{1.0f, 1.0f, 1.0f};         ///< material colour C
  float opacity_threshold = 0.95f;      ///< tau, in (0, 1]
  Vec3 element_size{1.0f, 1.0f, 1.0f};  ///< voxel spacing (x, y, z), each > 0
  /// Step along the ray in world units; unset = SPEC §4 default from E's dims.
  std::optional<float> step;
  /// Region-dependent factors (at most one in this version; see Mask).
  std::vector<MaskedFactors> masks;
  /// NaN/Inf voxels: false = error, true = warning with the count (they are
  /// then sampled as they are and may spread to pixels).
  bool allow_nonfinite = false;

  // Clipping (docs/clipping.md): only the intersection of these clip planes and boxes is
  // rendered; the ray's samples outside it are never taken. Empty: nothing is clipped.
  Clipping clipping;

  // Rendering mode (docs/modes.md).
  /// What the pass writes into a pixel; composite = SPEC §6.
  RenderMode mode = RenderMode::composite;
  /// isosurface: the level of the value u = f_e * E(q) whose first crossing along the ray is
  /// drawn. Finite.
  float iso_level = 0.5f;
  /// attenuated_mip: lambda >= 0, per unit of (clamped) value per x-voxel length of E.
  float attenuation = 1.0f;

  // Transfer functions (docs/transfer.md) of the pass's value v (the emission sample; t = v
  // through E's window, or E's automatic window when E has none).
  /// The material colour becomes colormap(t) * C, for emission (f_e * colormap(t) * C instead of
  /// e * C) and reflected light.
  std::optional<Colormap> colormap;
  /// The absorption becomes f_a * opacity(t) instead of f_a * A; values in [0, 1].
  std::optional<OpacityCurve> opacity;
  /// The absorption is multiplied by this curve of |grad v| (world units, SPEC §5).
  std::optional<OpacityCurve> gradient_opacity;

  // Interpolation (docs/interpolation.md).
  /// The filter E and A are sampled with, for the pass's values and its on-the-fly gradient
  /// (the other roles stay trilinear); trilinear = SPEC §2.
  Interpolation interpolation = Interpolation::trilinear;

  // Shading (docs/shading.md): the model of the reflected light and an optional headlight.
  Shading shading;

  bool has_precomputed_gradient() const {
    return gradient_x.has_value() && gradient_y.has_value() && gradient_z.has_value();
  }
};

}  // namespace volren
