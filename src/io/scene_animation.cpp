// Scene-file masks, stereo, animation, output options and variants (see scene_animation.hpp).
//
// Keyframes are written per frame in the file (what changes at frame N) but interpolated per
// property (volren::Animation's tracks): a property keyed in some keyframes and not in others is
// interpolated between the keyframes that give it, so a fade of one factor does not need every
// other value repeated.
#include "io/scene_animation.hpp"

#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "io/json_fields.hpp"
#include "io/scene_camera.hpp"
#include "io/scene_clipping.hpp"
#include "volren/animation.hpp"
#include "volren/camera.hpp"
#include "volren/error.hpp"

namespace volren::scene_detail {

namespace {

using nlohmann::json;

using json_fields::array_at;
using json_fields::boolean;
using json_fields::check_keys;
using json_fields::echo;
using json_fields::element;
using json_fields::fail;
using json_fields::find;
using json_fields::finite_float;
using json_fields::got;
using json_fields::integer;
using json_fields::key_list;
using json_fields::member;
using json_fields::number;
using json_fields::object_at;
using json_fields::opacity_threshold;
using json_fields::parse_factors;
using json_fields::require;
using json_fields::string_at;
using json_fields::vec3;
using json_fields::volume_ref;

// --- masks ---

Mask half_space(const json& j, const std::string& path) {
  object_at(j, path);
  check_keys(j, path, {"axis", "side", "at"});
  const std::string axis_path = member(path, "axis");
  const std::string axis = string_at(require(j, path, "axis"), axis_path);
  if (axis != "x" && axis != "y" && axis != "z") {
    fail(axis_path, "must be \"x\", \"y\" or \"z\", got " + detail::quoted(axis));
  }
  bool positive = true;
  if (const json* s = find(j, "side")) {
    const std::string side = string_at(*s, member(path, "side"));
    if (side != "+" && side != "-") {
      fail(member(path, "side"), "must be \"+\" or \"-\", got " + detail::quoted(side));
    }
    positive = side == "+";
  }
  float at = 0.0f;
  if (const json* a = find(j, "at")) {
    const double v = number(*a, member(path, "at"));
    if (v < -1.0 || v > 1.0) {
      fail(member(path, "at"), "is in box units and must be in [-1, 1], got " + echo(*a));
    }
    at = static_cast<float>(v);
  }
  return Mask::half_space(axis == "x" ? 0 : axis == "y" ? 1 : 2, positive, at);
}

class MaskBuilder {
 public:
  MaskBuilder(const json& defs, const std::map<std::string, Volume>& volumes)
      : defs_(defs), volumes_(volumes) {}
  /// For a pass's inline mask: names refer to the scene's masks, already built.
  MaskBuilder(const json& no_definitions, const std::map<std::string, Mask>& built,
              const std::map<std::string, Volume>& volumes)
      : defs_(no_definitions), volumes_(volumes), built_(built) {}

  /// The named mask, built (once) from its definition. `depth`: the operations around the
  /// reference (see expression()).
  const Mask& named(const std::string& name, const std::string& ref_path, int depth = 0) {
    if (const auto it = built_.find(name); it != built_.end()) return it->second;
    const auto def = defs_.find(name);
    if (def == defs_.end()) {
      std::set<std::string> names;
      for (const auto& item : defs_.items()) names.insert(item.key());
      for (const auto& [n, mask] : built_) names.insert(n);
      fail(ref_path, "unknown mask " + detail::quoted(name) + " (declared: " +
                         (names.empty() ? "none" : detail::printable_list(names)) + ")");
    }
    if (!building_.insert(name).second) {
      fail(ref_path, "mask " + detail::quoted(name) + " refers to itself");
    }
    Mask m = expression(*def, member("masks", name), depth);
    building_.erase(name);
    return built_.emplace(name, std::move(m)).first->second;
  }

  /// A name (string) or an inline expression (object).
  Mask operand(const json& j, const std::string& path, int depth) {
    if (j.is_string()) return named(j.get<std::string>(), path, depth);
    if (j.is_object()) return expression(j, path, depth);
    fail(path, "expected a mask name or a mask object, " + got(j));
  }

  /// `depth`: the union, intersect and subtract operations this expression is an operand of,
  /// counting through names (a chain of masks each using the next by name is as deep as its
  /// length, however shallow the JSON).
  Mask expression(const json& j, const std::string& path, int depth = 0) {
    object_at(j, path);
    if (j.size() != 1) {
      fail(path, "a mask is exactly one of: threshold, half_space, union, intersect, subtract");
    }
    check_keys(j, path, {"threshold", "half_space", "union", "intersect", "subtract"});
    // A named iterator: a reference from a temporary one's value() would look dangling.
    const auto only = j.begin();
    const std::string key = only.key();
    const json& value = only.value();
    const std::string at = member(path, key);
    if (key == "threshold") {
      object_at(value, at);
      check_keys(value, at, {"volume", "above"});
      const Volume& v = volume_ref(require(value, at, "volume"), member(at, "volume"), volumes_);
      float above = 0.5f;
      if (const json* a = find(value, "above")) above = finite_float(*a, member(at, "above"));
      return Mask::threshold(v, above);
    }
    if (key == "half_space") return half_space(value, at);
    // An operation combines at least 2 masks and each operation around it adds at least one
    // more, so kMaxOperationDepth + 1 nested operations combine more volumes than a mask may:
    // stopped before building (and recursing into) them.
    if (depth >= kMaxOperationDepth) {
      fail(at, "is operation " + std::to_string(depth + 1) +
                   " nested in one mask (counting masks used by name); a mask combines at most " +
                   std::to_string(Mask::kMaxLeaves) + " volumes, so at most " +
                   std::to_string(kMaxOperationDepth) + " operations can nest");
    }
    array_at(value, at);
    if (value.size() < 2) fail(at, "needs at least 2 masks, got " + std::to_string(value.size()));
    Mask m = operand(value[0], element(at, 0), depth + 1);
    for (std::size_t i = 1; i < value.size(); ++i) {
      const Mask rhs = operand(value[i], element(at, i), depth + 1);
      try {
        m = key == "union" ? m.unite(rhs) : key == "intersect" ? m.intersect(rhs) : m.subtract(rhs);
      } catch (const Error& e) {
        fail(at, e.rule());
      }
    }
    return m;
  }

  std::map<std::string, Mask> take() { return std::move(built_); }

 private:
  static constexpr int kMaxOperationDepth = Mask::kMaxLeaves - 1;

  const json& defs_;
  const std::map<std::string, Volume>& volumes_;
  std::map<std::string, Mask> built_;
  std::set<std::string> building_;
};

// --- stereo, output ---

StereoOptions parse_stereo(const json& j, const Camera& camera) {
  const std::string path = "stereo";
  object_at(j, path);
  check_keys(j, path, {"mode", "x_offset"});
  StereoOptions s;
  if (const json* m = find(j, "mode")) {
    const std::string mode = string_at(*m, "stereo.mode");
    if (mode == "anaglyph") {
      s.mode = StereoMode::anaglyph;
    } else if (mode == "side_by_side") {
      s.mode = StereoMode::side_by_side;
    } else {
      fail("stereo.mode", "must be \"anaglyph\" or \"side_by_side\", got " + detail::quoted(mode));
    }
  }
  if (const json* x = find(j, "x_offset")) {
    s.x_offset = finite_float(*x, "stereo.x_offset");
    if (s.x_offset < 0.0f) fail("stereo.x_offset", "must be >= 0, got " + echo(*x));
  }
  if (camera.x_offset != 0.0f) {
    fail("camera.x_offset",
         "must be 0 when \"stereo\" is given (stereo.x_offset is the eye "
         "separation; each eye is offset by half of it)");
  }
  return s;
}

OutputOptions parse_output(const json& j, bool animated) {
  const std::string path = "output";
  object_at(j, path);
  check_keys(j, path, {"normalize", "sqrt", "gamma", "complement", "fps", "png_frames"});
  OutputOptions o;
  o.normalize = animated ? Normalization::sequence : Normalization::image;
  if (const json* n = find(j, "normalize")) {
    const std::string v = string_at(*n, "output.normalize");
    if (v == "image") {
      o.normalize = Normalization::image;
    } else if (v == "sequence") {
      o.normalize = Normalization::sequence;
    } else if (v == "none") {
      o.normalize = Normalization::none;
    } else {
      fail("output.normalize",
           "must be \"image\", \"sequence\" or \"none\", got " + detail::quoted(v));
    }
  }
  const json* sqrt_key = find(j, "sqrt");
  const json* gamma_key = find(j, "gamma");
  if (sqrt_key != nullptr && gamma_key != nullptr) {
    fail("output.gamma", "give either \"sqrt\" or \"gamma\" (sqrt is gamma 0.5), not both");
  }
  if (sqrt_key != nullptr && boolean(*sqrt_key, "output.sqrt")) o.gamma = 0.5;
  if (gamma_key != nullptr) {
    o.gamma = number(*gamma_key, "output.gamma");
    if (!(o.gamma > 0.0)) fail("output.gamma", "must be > 0, got " + echo(*gamma_key));
  }
  if (const json* c = find(j, "complement")) o.complement = boolean(*c, "output.complement");
  if (const json* f = find(j, "fps")) {
    const double fps = number(*f, "output.fps");
    if (!(fps > 0.0 && fps <= 1000.0)) fail("output.fps", "must be in (0, 1000], got " + echo(*f));
    o.fps = fps;
  }
  if (const json* p = find(j, "png_frames")) {
    array_at(*p, "output.png_frames");
    for (std::size_t i = 0; i < p->size(); ++i) {
      o.png_frames.push_back(static_cast<int>(
          integer((*p)[i], element("output.png_frames", i), 0, std::numeric_limits<int>::max())));
    }
  }
  return o;
}

// --- animation ---

int keyed_frame(const json& key, const std::string& path, int frames, int previous) {
  const std::string at = member(path, "frame");
  const int f = static_cast<int>(
      integer(require(key, path, "frame"), at, 0, std::numeric_limits<int>::max()));
  if (f >= frames) {
    fail(at, "must be < animation.frames (" + std::to_string(frames) + "), got " +
                 std::to_string(f) + " (frames are 0-based)");
  }
  if (f <= previous) {
    fail(at, "keyframes must be in strictly increasing frame order, got " + std::to_string(f) +
                 " after " + std::to_string(previous));
  }
  return f;
}

void parse_pass_key(const json& j, const std::string& path, int frame, const Pass& pass,
                    PassAnimation& out) {
  object_at(j, path);
  check_keys(
      j, path,
      {"factors", "color", "opacity_threshold", "mask_factors", "clip_planes", "clip_boxes"});
  parse_clip_keys(j, path, frame, pass, out);
  if (const json* f = find(j, "factors")) {
    const std::string at = member(path, "factors");
    object_at(*f, at);
    check_keys(*f, at, {"emission", "absorption", "reflection"});
    if (const json* v = find(*f, "emission")) {
      out.emission.push_back({frame, finite_float(*v, member(at, "emission"))});
    }
    if (const json* v = find(*f, "absorption")) {
      out.absorption.push_back({frame, finite_float(*v, member(at, "absorption"))});
    }
    if (const json* v = find(*f, "reflection")) {
      out.reflection.push_back({frame, finite_float(*v, member(at, "reflection"))});
    }
  }
  if (const json* c = find(j, "color"))
    out.color.push_back({frame, vec3(*c, member(path, "color"))});
  if (const json* t = find(j, "opacity_threshold")) {
    out.opacity_threshold.push_back(
        {frame, opacity_threshold(*t, member(path, "opacity_threshold"))});
  }
  if (const json* m = find(j, "mask_factors")) {
    const std::string at = member(path, "mask_factors");
    if (pass.masks.empty()) fail(at, "the pass has no \"mask\" whose factors could be keyed");
    object_at(*m, at);
    check_keys(*m, at, {"emission", "absorption", "reflection"});
    if (const json* v = find(*m, "emission")) {
      out.mask_emission.push_back({frame, finite_float(*v, member(at, "emission"))});
    }
    if (const json* v = find(*m, "absorption")) {
      out.mask_absorption.push_back({frame, finite_float(*v, member(at, "absorption"))});
    }
    if (const json* v = find(*m, "reflection")) {
      out.mask_reflection.push_back({frame, finite_float(*v, member(at, "reflection"))});
    }
  }
}

Animation parse_animation(const json& j, const Scene& scene) {
  const std::string path = "animation";
  object_at(j, path);
  check_keys(j, path, {"frames", "fps", "rotate_per_frame", "keyframes", "camera_keyframes"});
  Animation a;
  a.frames = static_cast<int>(integer(require(j, path, "frames"), "animation.frames", 1, 1000000));
  if (const json* f = find(j, "fps")) {
    a.fps = number(*f, "animation.fps");
    if (!(a.fps > 0.0 && a.fps <= 1000.0)) {
      fail("animation.fps", "must be in (0, 1000], got " + echo(*f));
    }
  }
  if (const json* r = find(j, "rotate_per_frame")) {
    a.rotate_per_frame = vec3(*r, "animation.rotate_per_frame");
  }
  if (const json* keys = find(j, "keyframes")) {
    array_at(*keys, "animation.keyframes");
    int previous = -1;
    for (std::size_t k = 0; k < keys->size(); ++k) {
      const std::string at = element("animation.keyframes", k);
      const json& key = object_at((*keys)[k], at);
      check_keys(key, at, {"frame", "passes"});
      const int frame = keyed_frame(key, at, a.frames, previous);
      previous = frame;
      const json& passes = array_at(require(key, at, "passes"), member(at, "passes"));
      if (passes.size() > scene.passes.size()) {
        fail(member(at, "passes"), "has " + std::to_string(passes.size()) +
                                       " entries but the scene has " +
                                       std::to_string(scene.passes.size()) + " passes");
      }
      if (a.passes.size() < passes.size()) a.passes.resize(passes.size());
      for (std::size_t p = 0; p < passes.size(); ++p) {
        parse_pass_key(passes[p], element(member(at, "passes"), p), frame, scene.passes[p],
                       a.passes[p]);
      }
    }
  }
  if (const json* keys = find(j, "camera_keyframes")) {
    array_at(*keys, "animation.camera_keyframes");
    int previous = -1;
    for (std::size_t k = 0; k < keys->size(); ++k) {
      const std::string at = element("animation.camera_keyframes", k);
      const json& key = object_at((*keys)[k], at);
      check_keys(key, at,
                 {"frame", "rotate", "rotation", "view", "look_at", "azimuth", "elevation",
                  "distance", "focal_length"});
      const int frame = keyed_frame(key, at, a.frames, previous);
      previous = frame;
      // The same orientation keys as "camera" (src/io/scene_camera.cpp): a keyed rotation, and
      // with look_at a keyed distance.
      const CameraOrientation orientation = parse_camera_orientation(key, at);
      if (orientation.rotation) {
        // A rotation: orthonormal, det +1.
        (void)quat_from_matrix(*orientation.rotation, orientation.key.c_str());
        a.camera.rotation.push_back({frame, *orientation.rotation});
      }
      if (orientation.distance) a.camera.distance.push_back({frame, *orientation.distance});
      if (const json* d = find(key, "distance")) {
        a.camera.distance.push_back({frame, finite_float(*d, member(at, "distance"))});
      }
      if (const json* f = find(key, "focal_length")) {
        const float v = finite_float(*f, member(at, "focal_length"));
        if (!(v > 0.0f)) fail(member(at, "focal_length"), "must be > 0, got " + echo(*f));
        a.camera.focal_length.push_back({frame, v});
      }
    }
  }
  try {
    validate_animation(a, scene.passes);
  } catch (const Error& e) {
    fail("animation", e.what());  // a bug here: the checks above should have caught it
  }
  return a;
}

}  // namespace

std::map<std::string, Mask> parse_masks(const json& j,
                                        const std::map<std::string, Volume>& volumes) {
  object_at(j, "masks");
  MaskBuilder builder(j, volumes);
  for (const auto& item : j.items()) {
    if (item.key().empty()) fail("masks", "a mask name is empty");
    builder.named(item.key(), member("masks", item.key()));
  }
  return builder.take();
}

MaskedFactors parse_pass_mask(const json& j, const std::string& path,
                              const std::map<std::string, Mask>& masks,
                              const std::map<std::string, Volume>& volumes) {
  object_at(j, path);
  check_keys(j, path, {"mask", "factors"});
  MaskedFactors mf;
  const std::string at = member(path, "mask");
  const json& m = require(j, path, "mask");
  if (m.is_string()) {
    const auto it = masks.find(m.get<std::string>());
    if (it == masks.end()) {
      fail(at, "unknown mask " + detail::quoted(m.get_ref<const std::string&>()) +
                   " (declared in \"masks\": " + key_list(masks) + ")");
    }
    mf.mask = it->second;
  } else if (m.is_object()) {
    const json no_definitions = json::object();
    MaskBuilder inline_builder(no_definitions, masks, volumes);
    mf.mask = inline_builder.expression(m, at);
  } else {
    fail(at, "expected a mask name or a mask object, " + got(m));
  }
  if (const json* f = find(j, "factors")) parse_factors(*f, member(path, "factors"), mf.factors);
  return mf;
}

void parse_scene_extensions(const json& root, Scene& scene) {
  if (const json* v = find(root, "stereo")) scene.stereo = parse_stereo(*v, scene.camera);
  if (const json* v = find(root, "animation")) {
    scene.animation = parse_animation(*v, scene);
    // A turning camera (rotate_per_frame, keyed rotations) is interpolated as a quaternion, so
    // its rotation must have one: a reflection fails on every frame. Frame 0 finds it now, under
    // the key the file gives ("camera.rotate" or "camera.rotation").
    try {
      (void)animate_camera(scene.camera, *scene.animation, 0);
    } catch (const Error& e) {
      const json* camera = find(root, "camera");
      const bool rotate = camera != nullptr && camera->is_object() && camera->contains("rotate");
      fail(rotate ? "camera.rotate" : e.argument(),
           e.rule() + ", as the animation turns the camera (rotate_per_frame or keyed rotations)");
    }
  }
  scene.output.normalize = scene.animation ? Normalization::sequence : Normalization::image;
  if (const json* v = find(root, "output")) {
    scene.output = parse_output(*v, scene.animation.has_value());
    for (std::size_t i = 0; i < scene.output.png_frames.size(); ++i) {
      const std::string at = element("output.png_frames", i);
      if (!scene.animation) fail(at, "png_frames needs an \"animation\"");
      if (scene.output.png_frames[i] >= scene.animation->frames) {
        fail(at, "must be < animation.frames (" + std::to_string(scene.animation->frames) +
                     "), got " + std::to_string(scene.output.png_frames[i]));
      }
    }
  }
  if (const json* v = find(root, "variants")) {
    // Applied by front ends before parsing (a JSON merge patch, RFC 7386); here only checked.
    object_at(*v, "variants");
    for (const auto& item : v->items()) object_at(item.value(), member("variants", item.key()));
  }
}

}  // namespace volren::scene_detail
