// The names a VolumeRender user knows, in place of the library's (mex_names.hpp).
#include "mex_names.hpp"

#include <cctype>
#include <string_view>

#include "mex_state.hpp"

namespace volren::mex {
namespace {

struct Name {
  std::string_view library;
  std::string_view property;
};

// VolumeRender.m renders one pass (passes[0]) with one optional mask (masks[0]).
constexpr Name kNames[] = {
    {"width", "ImageResolution(1)"},
    {"height", "ImageResolution(2)"},
    {"camera.focal_length", "FocalLength"},
    {"focal_length", "FocalLength"},
    {"camera.distance", "DistanceToObject"},
    {"camera.x_offset", "CameraXOffset"},
    {"x_offset", "CameraXOffset"},
    {"camera.rotation", "RotationMatrix"},
    {"allow_nonfinite", "AllowNonFinite"},
    {"passes", "VolumeRender"},
    {"passes[0]", "VolumeRender"},
    {"passes[0].emission", "VolumeEmission"},
    {"passes[0].absorption", "VolumeAbsorption"},
    {"passes[0].reflection", "VolumeReflection"},
    {"passes[0].gradient", "VolumeGradientX/Y/Z"},
    {"passes[0].gradient_x", "VolumeGradientX"},
    {"passes[0].gradient_y", "VolumeGradientY"},
    {"passes[0].gradient_z", "VolumeGradientZ"},
    {"passes[0].illumination", "VolumeIllumination"},
    {"passes[0].opacity_threshold", "OpacityThreshold"},
    {"passes[0].element_size", "ElementSizeUm"},
    {"passes[0].step", "VolumeEmission"},  // the default step comes from its size
    {"passes[0].factors.emission", "FactorEmission"},
    {"passes[0].factors.absorption", "FactorAbsorption"},
    {"passes[0].factors.reflection", "FactorReflection"},
    {"passes[0].color", "Color"},
    {"passes[0].colormap", "Colormap"},
    {"passes[0].opacity", "Alphamap"},
    {"passes[0].masks", "VolumeMask"},
    {"passes[0].masks[0].mask", "VolumeMask"},
    {"passes[0].masks[0].mask.leaves[0].threshold", "MaskThreshold"},
    {"passes[0].masks[0].factors.emission", "MaskFactorEmission"},
    {"passes[0].masks[0].factors.absorption", "MaskFactorAbsorption"},
    {"passes[0].masks[0].factors.reflection", "MaskFactorReflection"},
};

// "passes[0].lights[k].position" -> "LightSources(k+1).Position" (the class counts from 1).
bool light_name(std::string_view argument, std::string& out) {
  constexpr std::string_view prefix = "passes[0].lights[";
  if (argument.substr(0, prefix.size()) != prefix) return false;
  std::size_t i = prefix.size();
  std::size_t k = 0;
  const std::size_t digits = i;
  while (i < argument.size() && std::isdigit(static_cast<unsigned char>(argument[i]))) {
    k = k * 10 + static_cast<std::size_t>(argument[i] - '0');
    ++i;
  }
  if (i == digits || argument.substr(i, 2) != "].") return false;
  const std::string_view field = argument.substr(i + 2);
  if (field != "position" && field != "color") return false;
  out =
      "LightSources(" + std::to_string(k + 1) + ")." + (field == "position" ? "Position" : "Color");
  return true;
}

bool is_word_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '[' ||
         c == ']';
}

}  // namespace

std::string property_name(const std::string& argument) {
  for (const Name& n : kNames) {
    if (n.library == argument) return std::string(n.property);
  }
  std::string light;
  if (light_name(argument, light)) return light;
  return argument;
}

std::string with_property_names(const std::string& text) {
  std::string out;
  std::size_t start = 0;
  const std::size_t colon = text.find(": ");
  if (colon != std::string::npos && colon > 0 &&
      text.find_first_of(" ,;") > colon) {  // "argument: rule" -- the argument is one word
    out = property_name(text.substr(0, colon));
    start = colon;
  }
  for (std::size_t i = start; i < text.size();) {
    const bool begins = (std::isalpha(static_cast<unsigned char>(text[i])) || text[i] == '_') &&
                        (i == 0 || !is_word_char(text[i - 1]));
    if (!begins) {
      out += text[i++];
      continue;
    }
    std::size_t end = i;
    while (end < text.size() && is_word_char(text[end])) ++end;
    while (end > i && text[end - 1] == '.') --end;  // a full stop is not part of the name
    const std::string word = text.substr(i, end - i);
    out += word.find_first_of("._[") == std::string::npos ? word : property_name(word);
    i = end;
  }
  return out;
}

Error with_property_names(const Error& e) {
  return Error(e.category(), property_name(e.argument()), with_property_names(e.rule()));
}

void rename_warnings(std::size_t first) {
  std::vector<Warning>& warnings = state().warnings;
  for (std::size_t i = first; i < warnings.size(); ++i) {
    warnings[i].message = with_property_names(warnings[i].message);
  }
}

}  // namespace volren::mex
