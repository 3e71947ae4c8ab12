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

// VolumeRender.m renders its own pass (passes[0]) with one optional mask (masks[0]), then its
// Channels (passes[1], ...).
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
    {"passes[0].mode", "RenderingStyle"},
    {"passes[0].iso_level", "IsosurfaceValue"},
    {"passes[0].attenuation", "Attenuation"},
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

// "passes[0].clipping.planes[k].normal" -> "ClipPlanes(k+1, 1:3)", ".offset" -> "(k+1, 4)";
// "passes[0].clipping.boxes[k].center" -> "ClipBoxes(k+1, 1:3)", ".size" -> "(k+1, 4:6)".
bool clip_name(std::string_view argument, std::string& out) {
  for (const bool planes : {true, false}) {
    const std::string_view prefix =
        planes ? "passes[0].clipping.planes[" : "passes[0].clipping.boxes[";
    if (argument.substr(0, prefix.size()) != prefix) continue;
    std::size_t i = prefix.size();
    std::size_t k = 0;
    const std::size_t digits = i;
    while (i < argument.size() && std::isdigit(static_cast<unsigned char>(argument[i]))) {
      k = k * 10 + static_cast<std::size_t>(argument[i] - '0');
      ++i;
    }
    if (i == digits || argument.substr(i, 2) != "].") return false;
    const std::string_view field = argument.substr(i + 2);
    const std::string row = std::to_string(k + 1);
    if (planes && field == "normal")
      out = "ClipPlanes(" + row + ", 1:3)";
    else if (planes && field == "offset")
      out = "ClipPlanes(" + row + ", 4)";
    else if (!planes && field == "center")
      out = "ClipBoxes(" + row + ", 1:3)";
    else if (!planes && field == "size")
      out = "ClipBoxes(" + row + ", 4:6)";
    else
      return false;
    return true;
  }
  return false;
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
  // passes[k], k >= 1, is VolumeRender.Channels(k): its properties have the names of pass 0's.
  if (argument.rfind("passes[", 0) == 0) {
    const std::size_t close = argument.find(']');
    const std::string index = argument.substr(7, close == std::string::npos ? 0 : close - 7);
    if (close != std::string::npos && !index.empty() && index != "0" &&
        index.find_first_not_of("0123456789") == std::string::npos) {
      const std::string rest = argument.substr(close + 1);
      const std::string inner = property_name("passes[0]" + rest);
      const std::string channel = "Channels(" + index + ")";
      if (inner == "VolumeRender") return channel;
      return inner.rfind("passes[0]", 0) == 0 ? channel + rest : channel + "." + inner;
    }
  }
  std::string light;
  if (light_name(argument, light)) return light;
  if (clip_name(argument, light)) return light;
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
