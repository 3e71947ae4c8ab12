// Colormaps and opacity curves: validation, the built-in maps, evaluation and the baked tables.
#include "volren/transfer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <string>

#include "model/colormap_data.hpp"
#include "volren/error.hpp"
#include "volren/pass.hpp"

namespace volren {

namespace {

[[noreturn]] void fail(const std::string& argument, const std::string& rule) {
  throw Error(ErrorCategory::invalid_argument, argument, rule);
}

std::string point_at(const std::string& argument, std::size_t i, const char* field) {
  return argument + "[" + std::to_string(i) + "]." + field;
}

// ImageJ's "fire" lookup table (ij/plugin/LutLoader.java, fire(); ImageJ is public domain): 32
// control values, which ImageJ interpolates linearly to 256 entries with control j at entry 8j
// and entries 248-255 equal to the last one. Here control j stands at position 8j/255 and the
// last value also at 1, which gives ImageJ's table before its truncation to integers.
constexpr int kFireR[32] = {0,   0,   1,   25,  49,  73,  98,  122, 146, 162, 173,
                            184, 195, 207, 217, 229, 240, 252, 255, 255, 255, 255,
                            255, 255, 255, 255, 255, 255, 255, 255, 255, 255};
constexpr int kFireG[32] = {0,   0,   0,   0,   0,   0,   0,   0,   0,   0,   0,
                            0,   0,   14,  35,  57,  79,  101, 117, 133, 147, 161,
                            175, 190, 205, 219, 234, 248, 255, 255, 255, 255};
constexpr int kFireB[32] = {0,   61, 96, 130, 165, 192, 220, 227, 210, 181, 151,
                            122, 93, 64, 35,  5,   0,   0,   0,   0,   0,   0,
                            0,   0,  0,  0,   0,   35,  98,  160, 223, 255};

std::vector<ColorPoint> table_points(const float (&table)[256][3]) {
  std::vector<ColorPoint> p(256);
  for (int k = 0; k < 256; ++k) {
    p[k] = {static_cast<float>(k / 255.0), {table[k][0], table[k][1], table[k][2]}};
  }
  return p;
}

std::vector<ColorPoint> fire_points() {
  std::vector<ColorPoint> p;
  for (int j = 0; j < 32; ++j) {
    p.push_back({static_cast<float>(8.0 * j / 255.0),
                 {kFireR[j] / 255.0f, kFireG[j] / 255.0f, kFireB[j] / 255.0f}});
  }
  p.push_back({1.0f, p.back().color});
  return p;
}

std::vector<ColorPoint> ramp(Vec3 hue) { return {{0.0f, {0.0f, 0.0f, 0.0f}}, {1.0f, hue}}; }

/// FNV-1a over the bytes of `v`.
std::uint64_t hash_floats(const std::vector<float>& v) {
  std::uint64_t h = 14695981039346656037ull;
  const auto* bytes = reinterpret_cast<const unsigned char*>(v.data());
  for (std::size_t i = 0; i < v.size() * sizeof(float); ++i) {
    h ^= bytes[i];
    h *= 1099511628211ull;
  }
  return h;
}

/// Piecewise-linear interpolation through (x[i], y(i)), clamped outside; x strictly increasing.
template <class X, class Y>
auto piecewise_linear(double t, std::size_t n, const X& x, const Y& y) {
  if (!(t > x(0))) return y(0);  // (NaN takes the first point)
  if (t >= x(n - 1)) return y(n - 1);
  const std::size_t hi = [&] {
    std::size_t lo = 0, up = n - 1;  // x(lo) <= t < x(up): bisect to neighbours
    while (up - lo > 1) {
      const std::size_t mid = (lo + up) / 2;
      (x(mid) > t ? up : lo) = mid;
    }
    return up;
  }();
  const double x0 = x(hi - 1), x1 = x(hi);
  const double w = (t - x0) / (x1 - x0);
  return y(hi - 1) * (1.0 - w) + y(hi) * w;
}

struct Rgb {
  double r, g, b;
  Rgb operator*(double s) const { return {r * s, g * s, b * s}; }
  Rgb operator+(const Rgb& o) const { return {r + o.r, g + o.g, b + o.b}; }
};

}  // namespace

struct Colormap::Impl {
  std::string name;
  std::vector<ColorPoint> points;
  std::vector<float> table;
  std::uint64_t hash = 0;

  Rgb eval(double t) const {
    return piecewise_linear(
        t, points.size(), [this](std::size_t i) { return static_cast<double>(points[i].position); },
        [this](std::size_t i) {
          const Vec3 c = points[i].color;
          return Rgb{c.x, c.y, c.z};
        });
  }
};

struct OpacityCurve::Impl {
  std::vector<OpacityPoint> points;
  std::vector<float> table;
  std::uint64_t hash = 0;

  double eval(double x) const {
    return piecewise_linear(
        x, points.size(), [this](std::size_t i) { return static_cast<double>(points[i].value); },
        [this](std::size_t i) { return static_cast<double>(points[i].opacity); });
  }
};

namespace {

std::shared_ptr<const Colormap::Impl> make_colormap(std::string name,
                                                    std::vector<ColorPoint> points,
                                                    const std::string& argument) {
  if (points.size() < 2) {
    fail(argument, "needs at least 2 points, got " + std::to_string(points.size()));
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    const ColorPoint& p = points[i];
    if (!(std::isfinite(p.position) && p.position >= 0.0f && p.position <= 1.0f)) {
      fail(point_at(argument, i, "position"),
           "must be a finite number in [0, 1], got " + std::to_string(p.position));
    }
    if (i > 0 && !(p.position > points[i - 1].position)) {
      fail(point_at(argument, i, "position"), "positions must be strictly increasing, got " +
                                                  std::to_string(points[i - 1].position) +
                                                  " then " + std::to_string(p.position));
    }
    for (const float c : {p.color.x, p.color.y, p.color.z}) {
      if (!(std::isfinite(c) && c >= 0.0f)) {
        fail(point_at(argument, i, "color"),
             "each component must be finite and >= 0, got " + std::to_string(c));
      }
    }
  }
  auto impl = std::make_shared<Colormap::Impl>();
  impl->name = std::move(name);
  impl->points = std::move(points);
  impl->table.resize(4 * static_cast<std::size_t>(kTransferTableSize));
  for (int i = 0; i < kTransferTableSize; ++i) {
    const Rgb c = impl->eval(static_cast<double>(i) / (kTransferTableSize - 1));
    float* e = impl->table.data() + 4 * static_cast<std::size_t>(i);
    e[0] = static_cast<float>(c.r);
    e[1] = static_cast<float>(c.g);
    e[2] = static_cast<float>(c.b);
    e[3] = 1.0f;
  }
  impl->hash = hash_floats(impl->table);
  return impl;
}

}  // namespace

const std::vector<std::string>& Colormap::names() {
  static const std::vector<std::string> kNames = {
      "grey",    "viridis", "magma", "inferno", "plasma", "cividis", "green",
      "magenta", "cyan",    "red",   "blue",    "yellow", "fire"};
  return kNames;
}

Colormap Colormap::named(const std::string& name, const std::string& argument) {
  const std::string key = name == "gray" ? "grey" : name;
  std::vector<ColorPoint> p;
  if (key == "grey")
    p = ramp({1.0f, 1.0f, 1.0f});
  else if (key == "viridis")
    p = table_points(detail::kViridisTable);
  else if (key == "magma")
    p = table_points(detail::kMagmaTable);
  else if (key == "inferno")
    p = table_points(detail::kInfernoTable);
  else if (key == "plasma")
    p = table_points(detail::kPlasmaTable);
  else if (key == "cividis")
    p = table_points(detail::kCividisTable);
  else if (key == "green")
    p = ramp({0.0f, 1.0f, 0.0f});
  else if (key == "magenta")
    p = ramp({1.0f, 0.0f, 1.0f});
  else if (key == "cyan")
    p = ramp({0.0f, 1.0f, 1.0f});
  else if (key == "red")
    p = ramp({1.0f, 0.0f, 0.0f});
  else if (key == "blue")
    p = ramp({0.0f, 0.0f, 1.0f});
  else if (key == "yellow")
    p = ramp({1.0f, 1.0f, 0.0f});
  else if (key == "fire")
    p = fire_points();
  else {
    std::string list;
    for (const std::string& n : names()) list += (list.empty() ? "" : ", ") + n;
    fail(argument, "unknown colormap \"" + name + "\"; the built-in maps are " + list +
                       " (gray is grey), or give a list of points");
  }
  return Colormap(make_colormap(key, std::move(p), argument));
}

Colormap Colormap::from_points(std::vector<ColorPoint> points, const std::string& argument) {
  return Colormap(make_colormap("", std::move(points), argument));
}

const std::string& Colormap::name() const { return impl_->name; }
const std::vector<ColorPoint>& Colormap::points() const { return impl_->points; }
Vec3 Colormap::at(double t) const {
  const Rgb c = impl_->eval(t);
  return {static_cast<float>(c.r), static_cast<float>(c.g), static_cast<float>(c.b)};
}
const std::vector<float>& Colormap::table() const { return impl_->table; }
std::uint64_t Colormap::content_hash() const { return impl_->hash; }

OpacityCurve OpacityCurve::from_points(std::vector<OpacityPoint> points,
                                       const std::string& argument) {
  if (points.size() < 2) {
    fail(argument, "needs at least 2 points, got " + std::to_string(points.size()));
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    const OpacityPoint& p = points[i];
    if (!(std::isfinite(p.value) && p.value >= 0.0f)) {
      fail(point_at(argument, i, "value"),
           "must be finite and >= 0, got " + std::to_string(p.value));
    }
    if (i > 0 && !(p.value > points[i - 1].value)) {
      fail(point_at(argument, i, "value"), "values must be strictly increasing, got " +
                                               std::to_string(points[i - 1].value) + " then " +
                                               std::to_string(p.value));
    }
    if (!(std::isfinite(p.opacity) && p.opacity >= 0.0f)) {
      fail(point_at(argument, i, "opacity"),
           "must be finite and >= 0, got " + std::to_string(p.opacity));
    }
  }
  auto impl = std::make_shared<Impl>();
  impl->points = std::move(points);
  impl->table.resize(kTransferTableSize);
  const double end = impl->points.back().value;
  for (int i = 0; i < kTransferTableSize; ++i) {
    impl->table[i] =
        static_cast<float>(impl->eval(end * static_cast<double>(i) / (kTransferTableSize - 1)));
  }
  // The table stands for [0, end]: the same entries over another range are another curve.
  std::vector<float> key = impl->table;
  key.push_back(impl->points.back().value);
  impl->hash = hash_floats(key);
  return OpacityCurve(std::move(impl));
}

const std::vector<OpacityPoint>& OpacityCurve::points() const { return impl_->points; }
double OpacityCurve::at(double x) const { return impl_->eval(x); }
const std::vector<float>& OpacityCurve::table() const { return impl_->table; }
float OpacityCurve::table_end() const { return impl_->points.back().value; }
std::uint64_t OpacityCurve::content_hash() const { return impl_->hash; }

void apply_colormap_choice(std::span<Pass> passes, const std::string& choice,
                           const std::string& argument) {
  const std::size_t colon = choice.find(':');
  std::string name = choice;
  std::optional<std::size_t> only;
  if (colon != std::string::npos) {
    const std::string index = choice.substr(0, colon);
    name = choice.substr(colon + 1);
    const bool digits = !index.empty() && index.size() <= 9 &&
                        index.find_first_not_of("0123456789") == std::string::npos;
    if (!digits) {
      fail(argument, "expected NAME or I:NAME with I a pass index, got \"" + choice + "\"");
    }
    only = static_cast<std::size_t>(std::stoul(index));
    if (*only >= passes.size()) {
      fail(argument, "pass " + index + " does not exist: the scene has " +
                         std::to_string(passes.size()) + " pass(es), numbered from 0");
    }
  }
  const Colormap map = Colormap::named(name, argument);
  for (std::size_t i = 0; i < passes.size(); ++i) {
    if (!only || *only == i) passes[i].colormap = map;
  }
}

}  // namespace volren
