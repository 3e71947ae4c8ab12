// Transfer-function keys of scene files (scene_transfer.hpp).
#include "io/scene_transfer.hpp"

#include <nlohmann/json.hpp>
#include <vector>

#include "io/json_fields.hpp"
#include "volren/transfer.hpp"

namespace volren::scene_detail {

using json_fields::array_at;
using json_fields::element;
using json_fields::fail;
using json_fields::find;
using json_fields::finite_float;
using json_fields::got;
using json_fields::json;
using json_fields::member;

namespace {

/// A list of points, each an array of `width` numbers.
std::vector<std::vector<float>> point_list(const json& j, const std::string& at, std::size_t width,
                                           const char* form) {
  if (!j.is_array()) fail(at, std::string("expected ") + form + ", " + got(j));
  std::vector<std::vector<float>> points;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string pat = element(at, i);
    if (!j[i].is_array() || j[i].size() != width) {
      fail(pat, "expected " + std::to_string(width) + " numbers " + form + ", " + got(j[i]));
    }
    std::vector<float> p;
    for (std::size_t k = 0; k < width; ++k) p.push_back(finite_float(j[i][k], element(pat, k)));
    points.push_back(std::move(p));
  }
  return points;
}

OpacityCurve curve(const json& j, const std::string& at) {
  std::vector<OpacityPoint> points;
  for (const auto& p : point_list(j, at, 2, "[value, opacity]")) points.push_back({p[0], p[1]});
  return OpacityCurve::from_points(std::move(points), at);
}

json_text::Value curve_value(const OpacityCurve& c) {
  json_text::Value a = json_text::Value::array();
  for (std::size_t i = 0; i < c.points().size(); ++i) {
    json_text::Value p = json_text::Value::array();
    p.push(json_text::Value::scalar(json_text::number(c.points()[i].value)));
    p.push(json_text::Value::scalar(json_text::number(c.points()[i].opacity)));
    a.push(std::move(p));
  }
  return a;
}

}  // namespace

void parse_pass_transfer(const json& j, const std::string& path, Pass& pass) {
  if (const json* v = find(j, "colormap")) {
    const std::string at = member(path, "colormap");
    if (v->is_string()) {
      pass.colormap = Colormap::named(v->get<std::string>(), at);
    } else {
      std::vector<ColorPoint> points;
      for (const auto& p : point_list(*v, at, 4, "[position, r, g, b]")) {
        points.push_back({p[0], {p[1], p[2], p[3]}});
      }
      pass.colormap = Colormap::from_points(std::move(points), at);
    }
  }
  if (const json* v = find(j, "opacity")) pass.opacity = curve(*v, member(path, "opacity"));
  if (const json* v = find(j, "gradient_opacity")) {
    pass.gradient_opacity = curve(*v, member(path, "gradient_opacity"));
  }
}

void write_pass_transfer(const Pass& pass, const std::string& path, json_text::Value& o) {
  if (pass.colormap) {
    const std::string at = member(path, "colormap");
    if (!pass.colormap->name().empty()) {
      o.add("colormap", json_text::Value::scalar(json_text::string(pass.colormap->name(), at)));
    } else {
      json_text::Value a = json_text::Value::array();
      for (const ColorPoint& c : pass.colormap->points()) {
        json_text::Value p = json_text::Value::array();
        for (const float x : {c.position, c.color.x, c.color.y, c.color.z}) {
          p.push(json_text::Value::scalar(json_text::number(x)));
        }
        a.push(std::move(p));
      }
      o.add("colormap", std::move(a));
    }
  }
  if (pass.opacity) o.add("opacity", curve_value(*pass.opacity));
  if (pass.gradient_opacity) {
    o.add("gradient_opacity", curve_value(*pass.gradient_opacity));
  }
}

}  // namespace volren::scene_detail
