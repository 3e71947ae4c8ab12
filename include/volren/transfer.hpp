// Transfer functions of a pass (docs/transfer.md): a colormap (the colour of a value) and
// opacity curves (the absorption from a value or from the gradient magnitude).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "volren/math.hpp"

namespace volren {

/// Entries of the table each map is baked into, for both backends. Entry i holds the map at
/// x_lo + i/(kTransferTableSize - 1) * (x_hi - x_lo), so the 256-entry published colormaps (entry
/// k at k/255) land on every 16th entry and are reproduced exactly.
constexpr int kTransferTableSize = 4081;

/// One point of a colormap: the colour at `position` in [0, 1].
struct ColorPoint {
  float position = 0.0f;
  Vec3 color{0.0f, 0.0f, 0.0f};
  friend bool operator==(const ColorPoint&, const ColorPoint&) = default;
};

/// One point of an opacity curve: `opacity` (>= 0) at `value`.
struct OpacityPoint {
  float value = 0.0f;
  float opacity = 0.0f;
  friend bool operator==(const OpacityPoint&, const OpacityPoint&) = default;
};

/// A colour per value: piecewise linear between its points, clamped outside them (the colour of
/// the first point below it, of the last above). Immutable; copies share the baked table.
class Colormap {
 public:
  /// A built-in map by name: grey (alias gray), viridis, magma, inferno, plasma, cividis, green,
  /// magenta, cyan, red, blue, yellow, fire (names()). Throws Error(invalid_argument) naming
  /// `argument` and listing the names.
  static Colormap named(const std::string& name, const std::string& argument = "colormap");
  /// A map through `points`: at least 2, positions finite in [0, 1] and strictly increasing,
  /// colour components finite and >= 0. Throws Error(invalid_argument) naming `argument` (and the
  /// point, e.g. "colormap[2].position").
  static Colormap from_points(std::vector<ColorPoint> points,
                              const std::string& argument = "colormap");
  /// The built-in names, in the order above (the alias gray is accepted but not listed).
  static const std::vector<std::string>& names();

  /// The built-in name, or "" for a map made from points.
  const std::string& name() const;
  /// The control points (for a built-in map, its published entries).
  const std::vector<ColorPoint>& points() const;
  /// The map at t (clamped to the points), evaluated in double from the points.
  Vec3 at(double t) const;
  /// The baked table: kTransferTableSize RGBA entries (A = 1) over [0, 1].
  const std::vector<float>& table() const;
  /// A hash of the table's contents (equal tables, equal hashes): the device cache's key.
  std::uint64_t content_hash() const;

  friend bool operator==(const Colormap& a, const Colormap& b) {
    return a.name() == b.name() && a.points() == b.points();
  }

  struct Impl;

 private:
  explicit Colormap(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;
};

/// A number per value (an opacity, or an absorption factor per gradient magnitude): piecewise
/// linear between its points, clamped outside them. Immutable; copies share the baked table.
class OpacityCurve {
 public:
  /// A curve through `points`: at least 2, values finite, >= 0 and strictly increasing, opacities
  /// finite and >= 0. Throws Error(invalid_argument) naming `argument` (and the point, e.g.
  /// "opacity[1].value").
  static OpacityCurve from_points(std::vector<OpacityPoint> points,
                                  const std::string& argument = "opacity");

  const std::vector<OpacityPoint>& points() const;
  /// The curve at x (clamped to the points), evaluated in double from the points.
  double at(double x) const;
  /// The baked table: kTransferTableSize entries over [0, table_end()].
  const std::vector<float>& table() const;
  /// The value the table's last entry stands for: the last point's value.
  float table_end() const;
  std::uint64_t content_hash() const;

  friend bool operator==(const OpacityCurve& a, const OpacityCurve& b) {
    return a.points() == b.points();
  }

  struct Impl;

 private:
  explicit OpacityCurve(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;
};

struct Pass;

/// Applies a colormap choice as front ends take it: "NAME" gives every pass the built-in map
/// NAME, "I:NAME" only pass I (0-based). Throws Error(invalid_argument) naming `argument` for an
/// unknown name or a pass index the list does not have.
void apply_colormap_choice(std::span<Pass> passes, const std::string& choice,
                           const std::string& argument = "colormap");

}  // namespace volren
