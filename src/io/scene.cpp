// SPEC §14 scene files: JSON -> volren::Scene, with every error naming its key path.
//
// The parser is deliberately strict: unknown keys, duplicate keys, wrong types and missing
// required keys are errors, because a typo that passes silently renders a plausible but wrong
// image. Values the renderer would reject anyway (opacity threshold, spacing, step, ...) are
// checked here too, so the message names the key in the file rather than a C++ field.
#include "volren/scene.hpp"

#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "io/json_fields.hpp"
#include "io/scene_transfer.hpp"
#include "io/scene_animation.hpp"
#include "io/scene_camera.hpp"
#include "io/scene_clipping.hpp"
#include "io/scene_document.hpp"
#include "io/volume_sources.hpp"
#include "volren/error.hpp"
#include "volren/formats.hpp"
#include "volren/illumination.hpp"
#include "volren/interpolation.hpp"
#include "volren/io.hpp"
#include "volren/phantom.hpp"

namespace volren {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using json_fields::array_at;
using json_fields::check_keys;
using json_fields::echo;
using json_fields::element;
using json_fields::fail;
using json_fields::find;
using json_fields::finite_float;
using json_fields::got;
using json_fields::integer;
using json_fields::member;
using json_fields::number;
using json_fields::object_at;
using json_fields::positive_float;
using json_fields::require;
using json_fields::string_at;
using json_fields::vec3;
using json_fields::volume_ref;

Dims dims3(const json& j, const std::string& path) {
  array_at(j, path, 3);
  constexpr std::int64_t max_extent = std::int64_t{1} << 31;
  Dims d{static_cast<std::size_t>(integer(j[0], element(path, 0), 1, max_extent)),
         static_cast<std::size_t>(integer(j[1], element(path, 1), 1, max_extent)),
         static_cast<std::size_t>(integer(j[2], element(path, 2), 1, max_extent))};
  try {
    (void)d.count();
  } catch (const Error&) {
    fail(path, "the product of the dims overflows");
  }
  return d;
}

/// A parameter of a library call and the key of the scene entry that gives it.
struct KeyOf {
  std::string_view parameter;
  std::string_view key;
};

/// Runs `make`, turning a library error into one that names `path` (keeping its category): an
/// error naming one of the call's `parameters` names the entry's key for it instead
/// ("volumes.p.phantom.size", not "volumes.p.phantom: dims"), any other (a reader naming its
/// file) is prefixed with `path`.
template <class F>
auto at_path(const std::string& path, F&& make, std::initializer_list<KeyOf> parameters = {}) {
  try {
    return make();
  } catch (const Error& e) {
    for (const KeyOf& p : parameters) {
      if (e.argument() == p.parameter) throw Error(e.category(), member(path, p.key), e.rule());
    }
    throw Error(e.category(), path, e.what());
  }
}

std::vector<Light> parse_lights(const json& j, const std::string& path) {
  array_at(j, path);
  std::vector<Light> lights;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string at = element(path, i);
    const json& l = object_at(j[i], at);
    check_keys(l, at, {"position", "color"});
    Light light;
    light.position = vec3(require(l, at, "position"), member(at, "position"));
    if (const json* c = find(l, "color")) light.color = vec3(*c, member(at, "color"));
    lights.push_back(light);
  }
  return lights;
}

Camera parse_camera(const json& j) {
  const std::string path = "camera";
  object_at(j, path);
  check_keys(j, path,
             {"focal_length", "distance", "x_offset", "rotate", "rotation", "view", "look_at",
              "azimuth", "elevation"});
  Camera camera;
  if (const json* v = find(j, "focal_length")) {
    camera.focal_length = positive_float(*v, "camera.focal_length");
  }
  if (const json* v = find(j, "distance")) camera.distance = finite_float(*v, "camera.distance");
  if (const json* v = find(j, "x_offset")) camera.x_offset = finite_float(*v, "camera.x_offset");
  const scene_detail::CameraOrientation orientation =
      scene_detail::parse_camera_orientation(j, path);
  if (orientation.distance) camera.distance = *orientation.distance;
  if (orientation.rotation) {
    camera.rotation = *orientation.rotation;
    // Only the rotation can fail here (the other fields passed above); a long rotate list can
    // drift from orthonormal in float, and the file would not read back once written.
    try {
      camera.validate();
    } catch (const Error& e) {
      fail(orientation.key, json_fields::rule_of(e));
    }
  }
  return camera;
}

/// Phantoms are generated once per (dims, seed), however many volumes pick a channel of one.
using PhantomKey = std::tuple<std::size_t, std::size_t, std::size_t, std::uint32_t>;

class VolumeBuilder {
 public:
  explicit VolumeBuilder(fs::path base_dir) : base_dir_(std::move(base_dir)) {}

  /// The volume of entry `name`, seen through its "window" when the entry gives one (SPEC §1).
  Volume build(const std::string& name, const json& entry) {
    const std::string path = member("volumes", name);
    object_at(entry, path);
    const json* window = find(entry, "window");
    if (window == nullptr) return build_source(name, path, entry);
    const std::optional<Window> w = parse_window(*window, member(path, "window"));
    json j = entry;
    j.erase("window");
    Volume v = build_source(name, path, j);
    // Phantom channels are shared between entries naming the same phantom: a window belongs to
    // this entry's volume only.
    if (j.contains("phantom")) v = at_path(path, [&] { return v.clone(); });
    v.set_window(w);
    return v;
  }

  /// "window": [lo, hi] (finite, lo < hi) or "auto".
  static std::optional<Window> parse_window(const json& j, const std::string& at) {
    if (j.is_string()) {
      if (j.get<std::string>() != "auto") {
        fail(at, "must be [lo, hi] or \"auto\", got " + echo(j));
      }
      return Window::automatic();
    }
    if (!j.is_array()) fail(at, "expected [lo, hi] or \"auto\", " + got(j));
    array_at(j, at, 2);
    const double lo = number(j[0], element(at, 0));
    const double hi = number(j[1], element(at, 1));
    if (!(lo < hi)) fail(at, "must have lo < hi, got " + echo(j));
    return Window{lo, hi};
  }

 private:
  Volume build_source(const std::string& name, const std::string& path, const json& j) {
    static constexpr std::string_view kinds[] = {
        "raw", "constant", "henyey_greenstein", "phantom", "hdf5", "tiff", "nrrd", "nifti"};
    std::string_view kind;
    int found = 0;
    for (std::string_view k : kinds) {
      if (j.contains(k)) {
        kind = k;
        ++found;
      }
    }
    if (found != 1) {
      fail(path, std::string(found == 0 ? "names no volume source" : "names several sources") +
                     "; expected exactly one of: raw, constant, henyey_greenstein, phantom, "
                     "hdf5, tiff, nrrd, nifti");
    }
    if (kind == "raw") return raw(name, path, j);
    if (io_detail::is_file_volume_kind(kind)) {
      FileSource source;
      LoadedVolume loaded = io_detail::load_file_volume(j, path, base_dir_, source);
      file_spacing_[name] = loaded.spacing;
      warnings_.insert(warnings_.end(), loaded.warnings.begin(), loaded.warnings.end());
      sources_[name] = std::move(source);
      return loaded.volume;
    }
    if (kind == "constant") {
      check_keys(j, path, {"constant"}, "for a constant volume");
      const float v = finite_float(j["constant"], member(path, "constant"));
      sources_[name] = ConstantSource{v};
      return Volume::constant(v);
    }
    if (kind == "henyey_greenstein") return henyey_greenstein_table(name, path, j);
    return phantom(name, path, j);
  }

 public:
  std::map<std::string, VolumeSource> take_sources() { return std::move(sources_); }

 private:
  Volume raw(const std::string& name, const std::string& path, const json& j) {
    check_keys(j, path, {"raw", "dims", "type", "endian"}, "for a raw volume");
    const std::string file_path = member(path, "raw");
    const std::string file = json_fields::file_name(j["raw"], file_path);
    const Dims dims = dims3(require(j, path, "dims"), member(path, "dims"));
    const std::string type_path = member(path, "type");
    const SampleType type =
        parse_sample_type(string_at(require(j, path, "type"), type_path), type_path);
    Endian endian = Endian::little;
    if (const json* e = find(j, "endian")) {
      const std::string endian_path = member(path, "endian");
      endian = parse_endian(string_at(*e, endian_path), endian_path);
    }
    fs::path p(file);
    if (p.is_relative()) p = base_dir_ / p;
    Volume v = at_path(file_path, [&] { return read_raw(p, dims, type, endian); });
    sources_[name] = RawSource{file, dims, type, endian};
    return v;
  }

  Volume henyey_greenstein_table(const std::string& name, const std::string& path, const json& j) {
    check_keys(j, path, {"henyey_greenstein"}, "for a henyey_greenstein volume");
    const std::string at = member(path, "henyey_greenstein");
    const json& hg = object_at(j["henyey_greenstein"], at);
    check_keys(hg, at, {"size", "g", "convention"});
    // n^3 floats: 1024 is already 4 GiB, so anything larger is a typo.
    const int n = static_cast<int>(integer(require(hg, at, "size"), member(at, "size"), 2, 1024));
    float g = 0.8f;
    if (const json* v = find(hg, "g")) {
      g = finite_float(*v, member(at, "g"));
      if (g < -1.0f || g > 1.0f) fail(member(at, "g"), "must be in [-1, 1], got " + echo(*v));
    }
    bool physical = false;
    if (const json* v = find(hg, "convention")) {
      const std::string c = string_at(*v, member(at, "convention"));
      if (c == "physical") {
        physical = true;
      } else if (c != "original") {
        fail(member(at, "convention"),
             "must be \"original\" or \"physical\", got " + detail::quoted(c));
      }
    }
    Volume v = at_path(
        at, [&] { return physical ? henyey_greenstein_physical(n, g) : henyey_greenstein(n, g); },
        {{"n", "size"}, {"g", "g"}});
    sources_[name] =
        HenyeyGreensteinSource{n, g, physical ? HgConvention::physical : HgConvention::original};
    return v;
  }

  Volume phantom(const std::string& name, const std::string& path, const json& j) {
    check_keys(j, path, {"phantom"}, "for a phantom volume");
    const std::string at = member(path, "phantom");
    const json& ph = object_at(j["phantom"], at);
    check_keys(ph, at, {"channel", "size", "seed"});
    const std::string channel_path = member(at, "channel");
    const std::string channel = string_at(require(ph, at, "channel"), channel_path);
    if (channel != "anatomy" && channel != "expression") {
      fail(channel_path, "must be \"anatomy\" or \"expression\", got " + detail::quoted(channel));
    }
    PhantomOptions options;
    if (const json* v = find(ph, "size")) options.dims = dims3(*v, member(at, "size"));
    if (const json* v = find(ph, "seed")) {
      options.seed = static_cast<std::uint32_t>(
          integer(*v, member(at, "seed"), 0, std::numeric_limits<std::uint32_t>::max()));
    }
    const PhantomKey key{options.dims.x, options.dims.y, options.dims.z, options.seed};
    auto it = phantoms_.find(key);
    if (it == phantoms_.end()) {
      it = phantoms_
               .emplace(key, at_path(at, [&] { return make_phantom(options); }, {{"dims", "size"}}))
               .first;
    }
    const bool anatomy = channel == "anatomy";
    sources_[name] = PhantomSource{anatomy ? PhantomChannel::anatomy : PhantomChannel::expression,
                                   options.dims, options.seed};
    return anatomy ? it->second.anatomy : it->second.expression;
  }

  fs::path base_dir_;
  std::map<std::string, VolumeSource> sources_;
  std::map<PhantomKey, Phantom> phantoms_;

 public:
  /// The spacing recorded by the file of a file-format volume (hdf5, tiff, nrrd, nifti).
  const Vec3* file_spacing(const std::string& name) const {
    const auto it = file_spacing_.find(name);
    return it == file_spacing_.end() ? nullptr : &it->second;
  }
  std::vector<std::string>& warnings() { return warnings_; }

 private:
  std::map<std::string, Vec3> file_spacing_;
  std::vector<std::string> warnings_;
};

/// NaN/Inf voxels, which the renderer rejects too (src/render/prepare.cpp) but under the C++
/// API's names (Pass::gradient_x) and only when it renders: checked here, so the error names the
/// pass's key and the file's way to allow them, and a SceneFile's error names the file.
void check_finite_voxels(const Pass& pass, const json& j, const std::string& path,
                         const std::map<std::string, Volume>& volumes) {
  if (pass.allow_nonfinite) return;
  const std::string allow = "; give the pass \"allow_nonfinite\": true to render anyway";
  const auto check_role = [&](const json& ref, const std::string& at) {
    const std::string& name = ref.get_ref<const std::string&>();
    if (const std::size_t n = volumes.at(name).stats().nonfinite; n > 0) {
      fail(at, "has " + std::to_string(n) + " NaN/Inf voxels (volume " + detail::quoted(name) +
                   ")" + allow);
    }
  };
  for (const char* role : {"emission", "absorption", "reflection", "illumination"}) {
    if (const json* v = find(j, role)) check_role(*v, member(path, role));
  }
  if (const json* g = find(j, "gradient"); g != nullptr && g->is_object()) {
    for (const char* axis : {"x", "y", "z"}) {
      check_role((*g)[axis], member(member(path, "gradient"), axis));
    }
  }
  for (const MaskedFactors& mf : pass.masks) {
    for (const Mask::Leaf& leaf : mf.mask.leaves()) {
      const std::size_t n = leaf.volume.stats().nonfinite;
      if (n == 0) continue;
      std::string name;
      for (const auto& [volume_name, volume] : volumes) {
        if (volume.same_as(leaf.volume)) name = volume_name;
      }
      fail(member(path, "mask"), "has " + std::to_string(n) +
                                     " NaN/Inf voxels in threshold volume " + detail::quoted(name) +
                                     allow);
    }
  }
}

/// The rendering mode keys of a pass (docs/modes.md): "mode", "iso_level", "attenuation".
void parse_pass_mode(const json& j, const std::string& path, Pass& pass) {
  if (const json* v = find(j, "mode")) {
    const std::string at = member(path, "mode");
    if (!v->is_string()) fail(at, "expected a mode name (a string), " + got(*v));
    pass.mode = parse_render_mode(v->get<std::string>(), at);
  }
  if (const json* v = find(j, "iso_level")) {
    pass.iso_level = json_fields::finite_float(*v, member(path, "iso_level"));
  }
  if (const json* v = find(j, "attenuation")) {
    const std::string at = member(path, "attenuation");
    pass.attenuation = json_fields::finite_float(*v, at);
    if (!(pass.attenuation >= 0.0f)) fail(at, "must be >= 0, got " + echo(*v));
  }
}

/// The shading keys of a pass (docs/shading.md): "shading" is a model name or
/// {"blinn_phong": {"ambient", "diffuse", "specular", "shininess"}} (each optional); "headlight"
/// is the headlight's colour [r, g, b].
void parse_pass_shading(const json& j, const std::string& path, Pass& pass) {
  if (const json* v = find(j, "shading")) {
    const std::string at = member(path, "shading");
    if (v->is_string()) {
      pass.shading.model = parse_shading_model(v->get<std::string>(), at);
    } else if (v->is_object()) {
      check_keys(*v, at, {"blinn_phong"});
      const json* bp = find(*v, "blinn_phong");
      if (bp == nullptr) {
        fail(at, "expected a model name or {\"blinn_phong\": {...}}, got an empty object");
      }
      const std::string bat = member(at, "blinn_phong");
      object_at(*bp, bat);
      check_keys(*bp, bat, {"ambient", "diffuse", "specular", "shininess"});
      pass.shading.model = ShadingModel::blinn_phong;
      BlinnPhong& m = pass.shading.blinn_phong;
      const std::pair<float*, const char*> terms[] = {{&m.ambient, "ambient"},
                                                      {&m.diffuse, "diffuse"},
                                                      {&m.specular, "specular"},
                                                      {&m.shininess, "shininess"}};
      for (const auto& [value, name] : terms) {
        if (const json* t = find(*bp, name)) *value = finite_float(*t, member(bat, name));
      }
    } else {
      fail(at, "expected a model name (a string) or {\"blinn_phong\": {...}}, " + got(*v));
    }
  }
  if (const json* v = find(j, "headlight")) {
    pass.shading.headlight = vec3(*v, member(path, "headlight"));
  }
  validate_shading(pass.shading, member(path, "shading"));
}

Pass parse_pass(const json& j, const std::string& path,
                const std::map<std::string, Volume>& volumes,
                const std::vector<Light>& scene_lights, const std::map<std::string, Mask>& masks,
                const Clipping& scene_clipping) {
  object_at(j, path);
  check_keys(j, path,
             {"emission", "absorption", "reflection", "illumination", "factors", "color",
              "opacity_threshold", "element_size", "gradient", "step", "lights", "mask",
              "allow_nonfinite", "clip", "mode", "iso_level", "attenuation", "colormap", "opacity",
              "gradient_opacity", "interpolation", "shading", "headlight"});
  Pass pass;
  pass.emission = volume_ref(require(j, path, "emission"), member(path, "emission"), volumes);
  pass.absorption = volume_ref(require(j, path, "absorption"), member(path, "absorption"), volumes);
  if (const json* v = find(j, "reflection")) {
    pass.reflection = volume_ref(*v, member(path, "reflection"), volumes);
  }
  if (const json* v = find(j, "illumination")) {
    pass.illumination = volume_ref(*v, member(path, "illumination"), volumes);
  }
  if (const json* v = find(j, "factors")) {
    json_fields::parse_factors(*v, member(path, "factors"), pass.factors);
  }
  if (const json* v = find(j, "color")) pass.color = vec3(*v, member(path, "color"));
  if (const json* v = find(j, "opacity_threshold")) {
    pass.opacity_threshold = json_fields::opacity_threshold(*v, member(path, "opacity_threshold"));
  }
  if (const json* v = find(j, "element_size")) {
    const std::string at = member(path, "element_size");
    array_at(*v, at, 3);
    pass.element_size = {positive_float((*v)[0], element(at, 0)),
                         positive_float((*v)[1], element(at, 1)),
                         positive_float((*v)[2], element(at, 2))};
  }
  if (const json* v = find(j, "gradient")) {
    const std::string at = member(path, "gradient");
    if (v->is_string()) {
      const std::string mode = v->get<std::string>();
      if (mode != "on_the_fly" && mode != "on_the_fly_original") {
        fail(at,
             "must be \"on_the_fly\", \"on_the_fly_original\" or {\"x\": id, \"y\": id, \"z\": "
             "id}, got " +
                 echo(*v));
      }
      pass.gradient_mode = parse_gradient_mode(mode, at);
    } else if (v->is_object()) {
      check_keys(*v, at, {"x", "y", "z"});
      for (const char* axis : {"x", "y", "z"}) {
        if (!v->contains(axis)) {
          fail(member(at, axis),
               "required key is missing (a precomputed gradient needs all of x, y, z)");
        }
      }
      pass.gradient_x = volume_ref((*v)["x"], member(at, "x"), volumes);
      pass.gradient_y = volume_ref((*v)["y"], member(at, "y"), volumes);
      pass.gradient_z = volume_ref((*v)["z"], member(at, "z"), volumes);
    } else {
      fail(at,
           "expected \"on_the_fly\", \"on_the_fly_original\" or an object {x, y, z}, " + got(*v));
    }
  }
  if (const json* v = find(j, "step")) pass.step = positive_float(*v, member(path, "step"));
  pass.lights = scene_lights;
  if (const json* v = find(j, "lights")) pass.lights = parse_lights(*v, member(path, "lights"));
  if (const json* v = find(j, "mask")) {
    pass.masks.push_back(scene_detail::parse_pass_mask(*v, member(path, "mask"), masks, volumes));
  }
  if (const json* v = find(j, "allow_nonfinite")) {
    pass.allow_nonfinite = json_fields::boolean(*v, member(path, "allow_nonfinite"));
  }
  // The scene's clip objects apply to every pass; the pass's own are added (the intersection).
  pass.clipping = scene_clipping;
  if (const json* v = find(j, "clip")) {
    scene_detail::parse_clip_list(*v, member(path, "clip"), pass.clipping);
  }
  parse_pass_mode(j, path, pass);
  scene_detail::parse_pass_transfer(j, path, pass);
  // Interpolation (docs/interpolation.md).
  if (const json* v = find(j, "interpolation")) {
    const std::string at = member(path, "interpolation");
    if (!v->is_string()) fail(at, "expected an interpolation name (a string), " + got(*v));
    pass.interpolation = parse_interpolation(v->get<std::string>(), at);
  }
  parse_pass_shading(j, path, pass);
  check_finite_voxels(pass, j, path, volumes);
  return pass;
}

// The document is built here rather than by json::parse: nlohmann::json keeps the last of
// duplicate keys silently, and its parser callback (the way to see keys as they are read) scans
// the enclosing container after every object, which makes a file of many objects quadratic.
// Nesting is limited while reading, before any recursive code (merge_patch, copies, dump, the
// mask builder) sees the document. Each key is looked up once in the map that stores it; key
// paths are put together only for an error.
class DocumentBuilder {
 public:
  explicit DocumentBuilder(json& root) : root_(root) {}

  bool null() { return value(json(nullptr)); }
  bool boolean(bool b) { return value(json(b)); }
  bool number_integer(json::number_integer_t v) { return value(json(v)); }
  bool number_unsigned(json::number_unsigned_t v) { return value(json(v)); }
  bool number_float(json::number_float_t v, const json::string_t& /*text*/) {
    return value(json(v));
  }
  bool string(json::string_t& s) { return value(json(std::move(s))); }
  bool binary(json::binary_t& b) { return value(json::binary(b)); }  // not in JSON text
  bool start_object(std::size_t /*elements*/) { return open(json::object()); }
  bool start_array(std::size_t /*elements*/) { return open(json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(json::string_t& k) {
    Frame& f = stack_.back();
    auto [it, inserted] = f.node->get_ref<json::object_t&>().try_emplace(std::move(k));
    if (!inserted) fail(member(path(stack_.size() - 1), it->first), "duplicate key");
    f.slot = &it->second;
    f.key = &it->first;
    return true;
  }

  bool parse_error(std::size_t /*position*/, const std::string& last_token,
                   const json::exception& e) {
    // parse_error, and out_of_range for numbers beyond double ("1e400"; found by fuzz_scene).
    // Drop nlohmann's "[json.exception.parse_error.101] " prefix; keep line and column. The
    // token read last is quoted whole: cut it to what an error message shows.
    std::string what = e.what();
    if (const auto close = what.find("] ");
        what.rfind("[json.exception", 0) == 0 && close != std::string::npos) {
      what = what.substr(close + 2);
    }
    if (const auto at = what.find("'" + last_token + "'"); at != std::string::npos) {
      what.replace(at + 1, last_token.size(), detail::printable(last_token));
    }
    fail("scene", "invalid JSON: " + what);
  }

 private:
  struct Frame {
    json* node = nullptr;
    json* slot = nullptr;              ///< an object's member being read
    const std::string* key = nullptr;  ///< its key (stored in the object)
  };

  /// Where the next value goes: the root, the end of the array or the object's current slot.
  json& place(json v) {
    if (stack_.empty()) return root_ = std::move(v);
    Frame& f = stack_.back();
    if (f.node->is_array()) return f.node->get_ref<json::array_t&>().emplace_back(std::move(v));
    return *f.slot = std::move(v);
  }

  bool value(json v) {
    place(std::move(v));
    return true;
  }

  bool open(json container) {
    json& node = place(std::move(container));
    if (stack_.size() >= scene_detail::kMaxNesting) {
      const std::string at = path(stack_.size());
      fail(at.empty() ? "scene" : at,
           "is nested " + std::to_string(stack_.size() + 1) +
               " levels deep; arrays and objects in a scene file nest at most " +
               std::to_string(scene_detail::kMaxNesting) + " levels");
    }
    stack_.push_back({&node, nullptr, nullptr});
    return true;
  }

  bool close() {
    stack_.pop_back();
    return true;
  }

  /// The key path of the value being read in the first `frames` open containers.
  std::string path(std::size_t frames) const {
    std::string out;
    for (std::size_t i = 0; i < frames; ++i) {
      const Frame& f = stack_[i];
      out = f.node->is_array() ? element(out, f.node->size() - 1) : member(out, *f.key);
    }
    return out;
  }

  json& root_;
  std::vector<Frame> stack_;
};

/// Runs `f`; an Error leaving it has its control characters escaped wherever they are in the
/// message (the fields echo values through detail::quoted already; a reader naming a file the
/// scene gives does not).
template <class F>
auto printable_errors(F&& f) {
  try {
    return f();
  } catch (const Error& e) {
    constexpr std::size_t kWhole = std::string::npos;
    throw Error(e.category(), detail::printable(e.argument(), kWhole),
                detail::printable(e.rule(), kWhole));
  }
}

Scene build(const json& root, const fs::path& base_dir);

}  // namespace

namespace scene_detail {

json parse_document(std::string_view json_text) {
  return printable_errors([&] {
    json root;
    DocumentBuilder builder(root);
    json::sax_parse(json_text.begin(), json_text.end(), &builder);
    return root;
  });
}

Scene build_scene(const json& root, const fs::path& base_dir) {
  return printable_errors([&] { return build(root, base_dir); });
}

}  // namespace scene_detail

namespace {

Scene build(const json& root, const fs::path& base_dir) {
  object_at(root, "scene");
  // "masks", "stereo", "animation", "output", "variants": src/io/scene_animation.cpp.
  check_keys(root, "",
             {"image", "backend", "combine", "camera", "lights", "volumes", "passes", "masks",
              "stereo", "animation", "output", "variants", "clip"});
  Scene scene;

  // Without "image" the size stays 0 x 0, for a front end to set (volren render --width
  // --height); rendering such a scene is an error naming "image" (require_image_size).
  if (const json* v = find(root, "image")) {
    const json& image = object_at(*v, "image");
    check_keys(image, "image", {"width", "height"});
    constexpr std::int64_t max_size = std::numeric_limits<int>::max();
    scene.width =
        static_cast<int>(integer(require(image, "image", "width"), "image.width", 1, max_size));
    scene.height =
        static_cast<int>(integer(require(image, "image", "height"), "image.height", 1, max_size));
  }

  if (const json* v = find(root, "backend")) {
    scene.backend = parse_backend(string_at(*v, "backend"), "backend");
  }
  if (const json* v = find(root, "combine")) {
    scene.combine = parse_pass_combine(string_at(*v, "combine"), "combine");
  }
  if (const json* v = find(root, "camera")) scene.camera = parse_camera(*v);

  std::vector<Light> lights;
  if (const json* v = find(root, "lights")) lights = parse_lights(*v, "lights");
  Clipping clipping;
  if (const json* v = find(root, "clip")) scene_detail::parse_clip_list(*v, "clip", clipping);

  const json& volumes = object_at(require(root, "", "volumes"), "volumes");
  VolumeBuilder builder(base_dir);
  for (const auto& item : volumes.items()) {
    if (item.key().empty()) fail("volumes", "a volume name is empty");
    scene.volumes.emplace(item.key(), builder.build(item.key(), item.value()));
  }

  if (const json* v = find(root, "masks")) {
    scene.masks = scene_detail::parse_masks(*v, scene.volumes);
  }

  const json& passes = array_at(require(root, "", "passes"), "passes");
  if (passes.empty()) fail("passes", "needs at least one pass");
  for (std::size_t i = 0; i < passes.size(); ++i) {
    scene.passes.push_back(
        parse_pass(passes[i], element("passes", i), scene.volumes, lights, scene.masks, clipping));
    // Spacing is a pass property (SPEC §14), but files record it per volume: a pass that gives
    // no element_size takes its emission volume's file spacing.
    if (!passes[i].contains("element_size")) {
      if (const Vec3* s = builder.file_spacing(passes[i]["emission"].get<std::string>())) {
        scene.passes.back().element_size = *s;
      }
    }
  }
  scene.sources = builder.take_sources();
  scene.warnings = std::move(builder.warnings());
  scene_detail::parse_scene_extensions(root, scene);
  return scene;
}

}  // namespace

Scene parse_scene(std::string_view json_text, const fs::path& base_dir) {
  return scene_detail::build_scene(scene_detail::parse_document(json_text), base_dir);
}

Scene load_scene(const fs::path& path) {
  // An empty base keeps relative names relative to the working directory, like the scene's.
  return parse_scene(read_text_file(path), path.parent_path());
}

}  // namespace volren
