// Names and rules of the shading models (volren/shading.hpp).
#include "volren/shading.hpp"

#include <cmath>
#include <utility>

#include "model/echo.hpp"
#include "volren/error.hpp"

namespace volren {

namespace {
struct ModelName {
  ShadingModel model;
  const char* name;
};
constexpr ModelName kModelNames[] = {
    {ShadingModel::table, "table"},
    {ShadingModel::lambert, "lambert"},
    {ShadingModel::blinn_phong, "blinn_phong"},
    {ShadingModel::none, "none"},
};
}  // namespace

const char* to_string(ShadingModel model) noexcept {
  for (const ModelName& m : kModelNames) {
    if (m.model == model) return m.name;
  }
  return "table";
}

ShadingModel parse_shading_model(const std::string& name, const std::string& argument) {
  std::string names;
  for (const ModelName& m : kModelNames) {
    if (name == m.name) return m.model;
    names += std::string(names.empty() ? "\"" : ", \"") + m.name + "\"";
  }
  throw Error(ErrorCategory::invalid_argument, argument,
              "must be one of " + names + ", got " + detail::quoted(name));
}

void validate_shading(const Shading& shading, const std::string& argument) {
  if (shading.headlight) {
    const Vec3 c = *shading.headlight;
    if (!(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z))) {
      throw Error(ErrorCategory::invalid_argument, argument + ".headlight",
                  "every component must be finite");
    }
  }
  if (shading.model != ShadingModel::blinn_phong) return;
  const BlinnPhong& m = shading.blinn_phong;
  const std::pair<float, const char*> terms[] = {
      {m.ambient, "ambient"}, {m.diffuse, "diffuse"}, {m.specular, "specular"}};
  for (const auto& [value, name] : terms) {
    if (!(std::isfinite(value) && value >= 0.0f)) {
      throw Error(ErrorCategory::invalid_argument, argument + ".blinn_phong." + name,
                  "must be finite and >= 0, got " + std::to_string(value));
    }
  }
  if (!(std::isfinite(m.shininess) && m.shininess >= 1.0f)) {
    throw Error(ErrorCategory::invalid_argument, argument + ".blinn_phong.shininess",
                "must be finite and >= 1, got " + std::to_string(m.shininess));
  }
}

}  // namespace volren
