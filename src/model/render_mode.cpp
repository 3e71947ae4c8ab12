// Names of the rendering modes (volren/render_mode.hpp).
#include "volren/render_mode.hpp"

#include "model/echo.hpp"
#include "volren/error.hpp"

namespace volren {

namespace {
struct ModeName {
  RenderMode mode;
  const char* name;
};
constexpr ModeName kModeNames[] = {
    {RenderMode::composite, "composite"},
    {RenderMode::mip, "mip"},
    {RenderMode::minip, "minip"},
    {RenderMode::average, "average"},
    {RenderMode::attenuated_mip, "attenuated_mip"},
    {RenderMode::isosurface, "isosurface"},
};
}  // namespace

const char* to_string(RenderMode mode) noexcept {
  for (const ModeName& m : kModeNames) {
    if (m.mode == mode) return m.name;
  }
  return "composite";
}

RenderMode parse_render_mode(const std::string& name, const std::string& argument) {
  std::string names;
  for (const ModeName& m : kModeNames) {
    if (name == m.name) return m.mode;
    names += std::string(names.empty() ? "\"" : ", \"") + m.name + "\"";
  }
  throw Error(ErrorCategory::invalid_argument, argument,
              "must be one of " + names + ", got " + detail::quoted(name));
}

}  // namespace volren
