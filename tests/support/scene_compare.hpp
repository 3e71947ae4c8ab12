// Field-by-field comparison of two Scenes, for the scene-file round-trip checks
// (tests/test_scene_file.cpp, fuzz/fuzz_scene.cpp). Floats compare by their bits (so -0 and 0
// differ); volumes by name, source, dims, type and sample bytes; the volumes a pass or a mask
// leaf uses by the names they have in their scene (same_as), or by content where unnamed
// (the default reflection, half-space ramps).
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "volren/scene.hpp"

namespace volren::test {

class SceneComparison {
 public:
  /// The first difference, "" when the scenes are equal.
  static std::string first_difference(const Scene& a, const Scene& b) {
    SceneComparison c(a, b);
    c.scene();
    return c.difference_;
  }

 private:
  SceneComparison(const Scene& a, const Scene& b) : a_(a), b_(b) {}

  bool differ(const std::string& path, const std::string& what) {
    if (difference_.empty()) difference_ = path + ": " + what;
    return false;
  }

  static std::string text(double v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
  }

  bool same(float x, float y, const std::string& path) {
    if (std::bit_cast<std::uint32_t>(x) == std::bit_cast<std::uint32_t>(y)) return true;
    return differ(path, text(x) + " vs " + text(y));
  }
  bool same(double x, double y, const std::string& path) {
    if (std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y)) return true;
    return differ(path, text(x) + " vs " + text(y));
  }
  template <class T>
  bool same_value(const T& x, const T& y, const std::string& path) {
    if (x == y) return true;
    return differ(path, "differs");
  }
  bool same(Vec3 x, Vec3 y, const std::string& path) {
    return same(x.x, y.x, path + "[0]") && same(x.y, y.y, path + "[1]") &&
           same(x.z, y.z, path + "[2]");
  }
  bool same(const Mat3& x, const Mat3& y, const std::string& path) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        if (!same(x.m[r][c], y.m[r][c],
                  path + "[" + std::to_string(r) + "][" + std::to_string(c) + "]")) {
          return false;
        }
      }
    }
    return true;
  }
  template <class T>
  bool same(const std::optional<T>& x, const std::optional<T>& y, const std::string& path) {
    if (x.has_value() != y.has_value()) return differ(path, "set in one scene only");
    return !x || same(*x, *y, path);
  }

  bool same_content(const Volume& x, const Volume& y, const std::string& path) {
    if (!(x.dims() == y.dims())) return differ(path, "dims differ");
    if (x.type() != y.type()) return differ(path, "sample types differ");
    if (std::memcmp(x.data(), y.data(), x.bytes()) != 0) return differ(path, "samples differ");
    if (x.window() != y.window()) return differ(path, "windows differ");
    return true;
  }

  static std::string name_in(const Scene& s, const Volume& v) {
    for (const auto& [name, volume] : s.volumes) {
      if (volume.same_as(v)) return name;
    }
    return "";
  }

  /// A volume a pass or mask uses: the same name in both scenes, or unnamed and equal.
  bool same_use(const Volume& x, const Volume& y, const std::string& path) {
    const std::string nx = name_in(a_, x);
    const std::string ny = name_in(b_, y);
    if (nx != ny) return differ(path, "\"" + nx + "\" vs \"" + ny + "\"");
    return !nx.empty() || same_content(x, y, path);
  }
  bool same_use(const std::optional<Volume>& x, const std::optional<Volume>& y,
                const std::string& path) {
    if (x.has_value() != y.has_value()) return differ(path, "set in one scene only");
    return !x || same_use(*x, *y, path);
  }

  bool same(const Factors& x, const Factors& y, const std::string& path) {
    return same(x.emission, y.emission, path + ".emission") &&
           same(x.absorption, y.absorption, path + ".absorption") &&
           same(x.reflection, y.reflection, path + ".reflection");
  }

  bool same(const std::vector<Light>& x, const std::vector<Light>& y, const std::string& path) {
    if (x.size() != y.size()) return differ(path, "light counts differ");
    for (std::size_t i = 0; i < x.size(); ++i) {
      const std::string at = path + "[" + std::to_string(i) + "]";
      if (!same(x[i].position, y[i].position, at + ".position") ||
          !same(x[i].color, y[i].color, at + ".color")) {
        return false;
      }
    }
    return true;
  }

  bool same(const Mask& x, const Mask& y, const std::string& path) {
    if (x.program() != y.program()) return differ(path, "programs differ");
    if (x.leaves().size() != y.leaves().size()) return differ(path, "leaf counts differ");
    for (std::size_t i = 0; i < x.leaves().size(); ++i) {
      const Mask::Leaf& lx = x.leaves()[i];
      const Mask::Leaf& ly = y.leaves()[i];
      const std::string at = path + ".leaves[" + std::to_string(i) + "]";
      if (lx.half_space.has_value() != ly.half_space.has_value()) {
        return differ(at, "a half space in one scene only");
      }
      if (lx.half_space && !(*lx.half_space == *ly.half_space)) {
        return differ(at, "half spaces differ");
      }
      if (!same(lx.threshold, ly.threshold, at + ".threshold")) return false;
      if (lx.half_space ? !same_content(lx.volume, ly.volume, at + ".volume")
                        : !same_use(lx.volume, ly.volume, at + ".volume")) {
        return false;
      }
    }
    return true;
  }

  bool same(const Pass& x, const Pass& y, const std::string& path) {
    if (!same_use(x.emission, y.emission, path + ".emission") ||
        !same_use(x.absorption, y.absorption, path + ".absorption") ||
        !same_use(x.reflection, y.reflection, path + ".reflection") ||
        !same_use(x.illumination, y.illumination, path + ".illumination") ||
        !same_use(x.gradient_x, y.gradient_x, path + ".gradient_x") ||
        !same_use(x.gradient_y, y.gradient_y, path + ".gradient_y") ||
        !same_use(x.gradient_z, y.gradient_z, path + ".gradient_z") ||
        !same(x.factors, y.factors, path + ".factors") ||
        !same(x.color, y.color, path + ".color") ||
        !same(x.opacity_threshold, y.opacity_threshold, path + ".opacity_threshold") ||
        !same(x.element_size, y.element_size, path + ".element_size") ||
        !same(x.step, y.step, path + ".step") || !same(x.lights, y.lights, path + ".lights") ||
        !same_value(x.allow_nonfinite, y.allow_nonfinite, path + ".allow_nonfinite") ||
        !same_value(x.gradient_mode, y.gradient_mode, path + ".gradient_mode") ||
        !same_value(x.interpolation, y.interpolation, path + ".interpolation")) {
      return false;
    }
    if (x.masks.size() != y.masks.size()) return differ(path + ".masks", "mask counts differ");
    for (std::size_t i = 0; i < x.masks.size(); ++i) {
      const std::string at = path + ".masks[" + std::to_string(i) + "]";
      if (!same(x.masks[i].mask, y.masks[i].mask, at + ".mask") ||
          !same(x.masks[i].factors, y.masks[i].factors, at + ".factors")) {
        return false;
      }
    }
    if (!same_value(x.shading.model, y.shading.model, path + ".shading.model") ||
        !same_value(x.shading.headlight.has_value(), y.shading.headlight.has_value(),
                    path + ".shading.headlight")) {
      return false;
    }
    if (x.shading.headlight &&
        !same(*x.shading.headlight, *y.shading.headlight, path + ".shading.headlight")) {
      return false;
    }
    if (x.shading.model == ShadingModel::blinn_phong) {
      const BlinnPhong &m = x.shading.blinn_phong, &n = y.shading.blinn_phong;
      const std::string at = path + ".shading.blinn_phong";
      if (!same(m.ambient, n.ambient, at + ".ambient") ||
          !same(m.diffuse, n.diffuse, at + ".diffuse") ||
          !same(m.specular, n.specular, at + ".specular") ||
          !same(m.shininess, n.shininess, at + ".shininess")) {
        return false;
      }
    }
    return same(x.clipping, y.clipping, path + ".clipping");
  }

  bool same(const Clipping& x, const Clipping& y, const std::string& path) {
    if (x.planes.size() != y.planes.size()) return differ(path + ".planes", "counts differ");
    if (x.boxes.size() != y.boxes.size()) return differ(path + ".boxes", "counts differ");
    for (std::size_t i = 0; i < x.planes.size(); ++i) {
      const std::string at = path + ".planes[" + std::to_string(i) + "]";
      if (!same(x.planes[i].normal, y.planes[i].normal, at + ".normal") ||
          !same(x.planes[i].offset, y.planes[i].offset, at + ".offset") ||
          !same_value(x.planes[i].units, y.planes[i].units, at + ".units")) {
        return false;
      }
    }
    for (std::size_t i = 0; i < x.boxes.size(); ++i) {
      const std::string at = path + ".boxes[" + std::to_string(i) + "]";
      if (!same(x.boxes[i].center, y.boxes[i].center, at + ".center") ||
          !same(x.boxes[i].size, y.boxes[i].size, at + ".size") ||
          !same(x.boxes[i].rotation, y.boxes[i].rotation, at + ".rotation") ||
          !same_value(x.boxes[i].units, y.boxes[i].units, at + ".units")) {
        return false;
      }
    }
    return true;
  }

  /// Clip tracks by index; an index missing from the shorter list keys nothing.
  template <class Tracks, class Same>
  bool same_tracks(const std::vector<Tracks>& x, const std::vector<Tracks>& y,
                   const std::string& path, Same same_entry) {
    const Tracks none{};
    for (std::size_t i = 0; i < std::max(x.size(), y.size()); ++i) {
      if (!same_entry(i < x.size() ? x[i] : none, i < y.size() ? y[i] : none,
                      path + "[" + std::to_string(i) + "]")) {
        return false;
      }
    }
    return true;
  }

  template <class T>
  bool same(const std::vector<Key<T>>& x, const std::vector<Key<T>>& y, const std::string& path) {
    if (x.size() != y.size()) return differ(path, "key counts differ");
    for (std::size_t i = 0; i < x.size(); ++i) {
      const std::string at = path + "[" + std::to_string(i) + "]";
      if (x[i].frame != y[i].frame) return differ(at + ".frame", "differs");
      if (!same(x[i].value, y[i].value, at + ".value")) return false;
    }
    return true;
  }

  bool same(const PassAnimation& x, const PassAnimation& y, const std::string& path) {
    return same(x.emission, y.emission, path + ".emission") &&
           same(x.absorption, y.absorption, path + ".absorption") &&
           same(x.reflection, y.reflection, path + ".reflection") &&
           same(x.color, y.color, path + ".color") &&
           same(x.opacity_threshold, y.opacity_threshold, path + ".opacity_threshold") &&
           same(x.mask_emission, y.mask_emission, path + ".mask_emission") &&
           same(x.mask_absorption, y.mask_absorption, path + ".mask_absorption") &&
           same(x.mask_reflection, y.mask_reflection, path + ".mask_reflection") &&
           same_tracks(x.clip_planes, y.clip_planes, path + ".clip_planes",
                       [this](const PassAnimation::ClipPlaneTracks& a,
                              const PassAnimation::ClipPlaneTracks& b, const std::string& at) {
                         return same(a.normal, b.normal, at + ".normal") &&
                                same(a.offset, b.offset, at + ".offset");
                       }) &&
           same_tracks(x.clip_boxes, y.clip_boxes, path + ".clip_boxes",
                       [this](const PassAnimation::ClipBoxTracks& a,
                              const PassAnimation::ClipBoxTracks& b, const std::string& at) {
                         return same(a.center, b.center, at + ".center") &&
                                same(a.size, b.size, at + ".size");
                       });
  }

  bool same(const Animation& x, const Animation& y, const std::string& path) {
    if (x.frames != y.frames) return differ(path + ".frames", "differs");
    if (!same(x.fps, y.fps, path + ".fps") ||
        !same(x.rotate_per_frame, y.rotate_per_frame, path + ".rotate_per_frame")) {
      return false;
    }
    // A pass without keys may be missing from the shorter list: it animates nothing either way.
    const PassAnimation none;
    for (std::size_t i = 0; i < std::max(x.passes.size(), y.passes.size()); ++i) {
      if (!same(i < x.passes.size() ? x.passes[i] : none, i < y.passes.size() ? y.passes[i] : none,
                path + ".passes[" + std::to_string(i) + "]")) {
        return false;
      }
    }
    return same(x.camera.rotation, y.camera.rotation, path + ".camera.rotation") &&
           same(x.camera.distance, y.camera.distance, path + ".camera.distance") &&
           same(x.camera.focal_length, y.camera.focal_length, path + ".camera.focal_length");
  }

  bool same(const StereoOptions& x, const StereoOptions& y, const std::string& path) {
    return same_value(x.mode, y.mode, path + ".mode") &&
           same(x.x_offset, y.x_offset, path + ".x_offset");
  }

  void scene() {
    const Scene& a = a_;
    const Scene& b = b_;
    if (a.width != b.width)
      differ("width", std::to_string(a.width) + " vs " + std::to_string(b.width));
    if (a.height != b.height) differ("height", "differs");
    same_value(a.backend, b.backend, "backend");
    same_value(a.combine, b.combine, "combine");
    same(a.camera.focal_length, b.camera.focal_length, "camera.focal_length");
    same(a.camera.distance, b.camera.distance, "camera.distance");
    same(a.camera.x_offset, b.camera.x_offset, "camera.x_offset");
    same(a.camera.rotation, b.camera.rotation, "camera.rotation");

    if (a.volumes.size() != b.volumes.size()) differ("volumes", "volume counts differ");
    for (const auto& [name, v] : a.volumes) {
      const auto it = b.volumes.find(name);
      if (it == b.volumes.end()) {
        differ("volumes." + name, "missing in the second scene");
        continue;
      }
      same_content(v, it->second, "volumes." + name);
    }
    same_value(a.sources, b.sources, "sources");
    same_value(a.warnings, b.warnings, "warnings");

    if (a.masks.size() != b.masks.size()) differ("masks", "mask counts differ");
    for (const auto& [name, m] : a.masks) {
      const auto it = b.masks.find(name);
      if (it == b.masks.end()) {
        differ("masks." + name, "missing in the second scene");
        continue;
      }
      same(m, it->second, "masks." + name);
    }

    if (a.passes.size() != b.passes.size()) differ("passes", "pass counts differ");
    for (std::size_t i = 0; i < std::min(a.passes.size(), b.passes.size()); ++i) {
      same(a.passes[i], b.passes[i], "passes[" + std::to_string(i) + "]");
    }
    same(a.stereo, b.stereo, "stereo");
    same(a.animation, b.animation, "animation");

    same_value(a.output.normalize, b.output.normalize, "output.normalize");
    same(a.output.gamma, b.output.gamma, "output.gamma");
    same_value(a.output.complement, b.output.complement, "output.complement");
    same(a.output.fps, b.output.fps, "output.fps");
    same_value(a.output.png_frames, b.output.png_frames, "output.png_frames");
  }

  const Scene& a_;
  const Scene& b_;
  std::string difference_;
};

/// The first field in which two scenes differ ("passes[1].factors.emission: 0.5 vs 0.25"), or
/// "" when they are equal.
inline std::string scene_difference(const Scene& a, const Scene& b) {
  return SceneComparison::first_difference(a, b);
}

}  // namespace volren::test
