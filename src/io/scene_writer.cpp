// Scene -> scene-file JSON (scene_to_json, save_scene): the inverse of src/io/scene.cpp.
//
// parse_scene(scene_to_json(s)) must give s again field by field, so every value is written in
// the form the parser rebuilds exactly: floats as their shortest round-trip decimals, rotations
// as matrices (a rotate list would be recomputed with rounding), keyframe tracks at their own
// frames (the parser interpolates per property, so a key written alone stays alone), mask
// programs as union/intersect/subtract expressions whose left-to-right folding is the program.
// What only the parser's bookkeeping knows (where a volume came from, that a leaf is a half
// space) comes from Scene::sources and Mask::Leaf::half_space.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "io/json_fields.hpp"
#include "io/json_text.hpp"
#include "io/scene_transfer.hpp"
#include "io/volume_sources.hpp"
#include "volren/error.hpp"
#include "volren/interpolation.hpp"
#include "volren/io.hpp"
#include "volren/scene.hpp"

namespace volren {

namespace {

using json_fields::element;
using json_fields::fail;
using json_fields::member;
using json_text::Value;

bool same_bits(float a, float b) {
  return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}

bool same_bits(Vec3 a, Vec3 b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z);
}

template <class T>
Value num(T v, std::string_view path) {
  static_assert(std::is_floating_point_v<T>);
  if (!std::isfinite(v)) {
    fail(path, std::string(std::isnan(v) ? "is NaN" : "is infinite") +
                   ", which a JSON number cannot hold");
  }
  return Value::scalar(json_text::number(v));
}

Value integer(std::int64_t v) { return Value::scalar(json_text::integer(v)); }
Value str(std::string_view s, std::string_view path) {
  return Value::scalar(json_text::string(s, path));
}
Value boolean(bool b) { return Value::scalar(b ? "true" : "false"); }

Value vec(Vec3 v, std::string_view path) {
  Value a = Value::array();
  a.push(num(v.x, element(path, 0)));
  a.push(num(v.y, element(path, 1)));
  a.push(num(v.z, element(path, 2)));
  return a;
}

Value dims(const Dims& d) {
  Value a = Value::array();
  for (std::size_t n : {d.x, d.y, d.z}) a.push(integer(static_cast<std::int64_t>(n)));
  return a;
}

/// Rows of the matrix: the form camera.rotation is read in.
Value matrix(const Mat3& m, std::string_view path) {
  Value rows = Value::array();
  for (int r = 0; r < 3; ++r) {
    const std::string row = element(path, static_cast<std::size_t>(r));
    Value a = Value::array();
    for (int c = 0; c < 3; ++c) a.push(num(m.m[r][c], element(row, static_cast<std::size_t>(c))));
    rows.push(std::move(a));
  }
  return rows;
}

Value factors(const Factors& f, std::string_view path) {
  Value o = Value::object();
  o.add("emission", num(f.emission, member(path, "emission")));
  o.add("absorption", num(f.absorption, member(path, "absorption")));
  o.add("reflection", num(f.reflection, member(path, "reflection")));
  return o;
}

Value lights(const std::vector<Light>& ls, std::string_view path) {
  Value a = Value::array();
  for (std::size_t i = 0; i < ls.size(); ++i) {
    const std::string at = element(path, i);
    Value l = Value::object();
    l.add("position", vec(ls[i].position, member(at, "position")));
    l.add("color", vec(ls[i].color, member(at, "color")));
    a.push(std::move(l));
  }
  return a;
}

/// A pass's clip planes, then its boxes, as a "clip" list (the parser keeps each kind in order).
Value clip_list(const Clipping& c, std::string_view path) {
  Value a = Value::array();
  std::size_t i = 0;
  for (const ClipPlane& p : c.planes) {
    const std::string at = element(path, i++);
    const std::string pat = member(at, "plane");
    Value plane = Value::object();
    plane.add("normal", vec(p.normal, member(pat, "normal")));
    plane.add("offset", num(p.offset, member(pat, "offset")));
    Value o = Value::object();
    o.add("plane", std::move(plane));
    o.add("units", str(to_string(p.units), member(at, "units")));
    a.push(std::move(o));
  }
  for (const ClipBox& b : c.boxes) {
    const std::string at = element(path, i++);
    const std::string bat = member(at, "box");
    Value box = Value::object();
    box.add("center", vec(b.center, member(bat, "center")));
    box.add("size", vec(b.size, member(bat, "size")));
    box.add("rotation", matrix(b.rotation, member(bat, "rotation")));
    Value o = Value::object();
    o.add("box", std::move(box));
    o.add("units", str(to_string(b.units), member(at, "units")));
    a.push(std::move(o));
  }
  return a;
}

bool same_lights(const std::vector<Light>& a, const std::vector<Light>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const Light& x, const Light& y) {
    return same_bits(x.position, y.position) && same_bits(x.color, y.color);
  });
}

const char* file_format_key(FileFormat f) {
  switch (f) {
    case FileFormat::hdf5:
      return "hdf5";
    case FileFormat::tiff:
      return "tiff";
    case FileFormat::nrrd:
      return "nrrd";
    case FileFormat::nifti:
      return "nifti";
  }
  return "hdf5";
}

/// The key (frame) of a sorted track at `frame`, if it has one.
template <class T>
const T* key_at(const std::vector<Key<T>>& track, int frame) {
  const auto it = std::lower_bound(track.begin(), track.end(), frame,
                                   [](const Key<T>& k, int f) { return k.frame < f; });
  return it != track.end() && it->frame == frame ? &it->value : nullptr;
}

template <class T>
void add_frames(const std::vector<Key<T>>& track, std::set<int>& frames) {
  for (const Key<T>& k : track) frames.insert(k.frame);
}

/// {"emission": f, ...} with the keys of three factor tracks at `frame`; empty when none.
Value keyed_factors(const std::vector<Key<float>>& e, const std::vector<Key<float>>& a,
                    const std::vector<Key<float>>& r, int frame, std::string_view path) {
  Value o = Value::object();
  if (const float* v = key_at(e, frame)) o.add("emission", num(*v, member(path, "emission")));
  if (const float* v = key_at(a, frame)) o.add("absorption", num(*v, member(path, "absorption")));
  if (const float* v = key_at(r, frame)) o.add("reflection", num(*v, member(path, "reflection")));
  return o;
}

Value pass_key(const PassAnimation& p, int frame, std::string_view path) {
  Value o = Value::object();
  Value f = keyed_factors(p.emission, p.absorption, p.reflection, frame, member(path, "factors"));
  if (!f.empty()) o.add("factors", std::move(f));
  if (const Vec3* c = key_at(p.color, frame)) o.add("color", vec(*c, member(path, "color")));
  if (const float* t = key_at(p.opacity_threshold, frame)) {
    o.add("opacity_threshold", num(*t, member(path, "opacity_threshold")));
  }
  Value m = keyed_factors(p.mask_emission, p.mask_absorption, p.mask_reflection, frame,
                          member(path, "mask_factors"));
  if (!m.empty()) o.add("mask_factors", std::move(m));
  // Clip tracks: entries up to the last plane (box) keyed at `frame`, {} for those in between.
  std::vector<Value> planes;
  std::size_t used = 0;
  for (std::size_t i = 0; i < p.clip_planes.size(); ++i) {
    const std::string at = element(member(path, "clip_planes"), i);
    Value k = Value::object();
    if (const Vec3* n = key_at(p.clip_planes[i].normal, frame)) {
      k.add("normal", vec(*n, member(at, "normal")));
    }
    if (const float* d = key_at(p.clip_planes[i].offset, frame)) {
      k.add("offset", num(*d, member(at, "offset")));
    }
    if (!k.empty()) used = i + 1;
    planes.push_back(std::move(k));
  }
  if (used > 0) {
    Value list = Value::array();
    for (std::size_t i = 0; i < used; ++i) list.push(std::move(planes[i]));
    o.add("clip_planes", std::move(list));
  }
  std::vector<Value> boxes;
  used = 0;
  for (std::size_t i = 0; i < p.clip_boxes.size(); ++i) {
    const std::string at = element(member(path, "clip_boxes"), i);
    Value k = Value::object();
    if (const Vec3* c = key_at(p.clip_boxes[i].center, frame)) {
      k.add("center", vec(*c, member(at, "center")));
    }
    if (const Vec3* s = key_at(p.clip_boxes[i].size, frame)) {
      k.add("size", vec(*s, member(at, "size")));
    }
    if (!k.empty()) used = i + 1;
    boxes.push_back(std::move(k));
  }
  if (used > 0) {
    Value list = Value::array();
    for (std::size_t i = 0; i < used; ++i) list.push(std::move(boxes[i]));
    o.add("clip_boxes", std::move(list));
  }
  return o;
}

// --- masks ---

bool same_leaf(const Mask::Leaf& a, const Mask::Leaf& b) {
  if (a.half_space || b.half_space) return a.half_space == b.half_space;
  return a.volume.same_as(b.volume) && same_bits(a.threshold, b.threshold);
}

/// A mask's postfix program as a tree. Every subtree is a contiguous slice of the program
/// (postfix order) over a contiguous run of leaves.
class MaskTree {
 public:
  struct Node {
    std::size_t begin = 0, end = 0;  ///< [begin, end) of the program
    int code = 0;                    ///< a leaf index (>= 0) or Mask::kUnite, ...
    int left = -1, right = -1;       ///< operands of an operation
  };

  explicit MaskTree(const Mask& mask) : mask_(mask) {
    std::vector<int> stack;
    const std::vector<int>& program = mask.program();
    for (std::size_t i = 0; i < program.size(); ++i) {
      Node n;
      n.end = i + 1;
      n.code = program[i];
      if (n.code >= 0) {
        n.begin = i;
      } else {
        n.right = stack.back();
        stack.pop_back();
        n.left = stack.back();
        stack.pop_back();
        n.begin = nodes_[static_cast<std::size_t>(n.left)].begin;
      }
      nodes_.push_back(n);
      stack.push_back(static_cast<int>(nodes_.size()) - 1);
    }
  }

  int root() const { return static_cast<int>(nodes_.size()) - 1; }
  const Node& node(int i) const { return nodes_[static_cast<std::size_t>(i)]; }
  const Mask& mask() const { return mask_; }

  /// Whether subtree `i` is the same expression as `other` (same operations, same leaves).
  bool equals(int i, const Mask& other) const {
    const Node& n = node(i);
    const std::vector<int>& p = mask_.program();
    const std::vector<int>& q = other.program();
    if (n.end - n.begin != q.size()) return false;
    const int offset = p[n.begin];  // a postfix slice starts with its first leaf
    for (std::size_t k = 0; k < q.size(); ++k) {
      const int a = p[n.begin + k];
      const int b = q[k];
      if ((a < 0) != (b < 0)) return false;
      if (a < 0) {
        if (a != b) return false;
      } else if (a - offset != b || !same_leaf(mask_.leaves()[static_cast<std::size_t>(a)],
                                               other.leaves()[static_cast<std::size_t>(b)])) {
        return false;
      }
    }
    return true;
  }

 private:
  const Mask& mask_;
  std::vector<Node> nodes_;
};

const char* operation_key(int code) {
  return code == Mask::kUnite ? "union" : code == Mask::kIntersect ? "intersect" : "subtract";
}

class Writer {
 public:
  explicit Writer(const Scene& scene) : s_(scene) {}

  Value scene() const {
    Value root = Value::object();
    if (s_.width != 0 || s_.height != 0) {  // 0 x 0: a scene read without "image"
      Value image = Value::object();
      image.add("width", integer(s_.width));
      image.add("height", integer(s_.height));
      root.add("image", std::move(image));
    }
    root.add("backend", str(to_string(s_.backend), "backend"));
    if (s_.combine != PassCombine::sum) root.add("combine", str(to_string(s_.combine), "combine"));
    root.add("camera", camera());

    // Scene-level lights when every pass has the same (the parser gives each pass a copy).
    const bool shared = !s_.passes.empty() && !s_.passes.front().lights.empty() &&
                        std::all_of(s_.passes.begin(), s_.passes.end(), [&](const Pass& p) {
                          return same_lights(p.lights, s_.passes.front().lights);
                        });
    if (shared) root.add("lights", lights(s_.passes.front().lights, "lights"));

    Value volumes = Value::object();
    for (const auto& [name, volume] : s_.volumes) {
      if (name.empty()) fail("volumes", "a volume name is empty");
      volumes.add(name, source(name, volume));
    }
    root.add("volumes", std::move(volumes));

    if (!s_.masks.empty()) {
      Value masks = Value::object();
      for (const auto& [name, mask] : s_.masks) {
        if (name.empty()) fail("masks", "a mask name is empty");
        masks.add(name, mask_expression(mask, member("masks", name), false));
      }
      root.add("masks", std::move(masks));
    }

    Value passes = Value::array();
    for (std::size_t i = 0; i < s_.passes.size(); ++i) {
      passes.push(pass(s_.passes[i], element("passes", i), !shared));
    }
    root.add("passes", std::move(passes));

    if (s_.stereo) {
      Value st = Value::object();
      st.add("mode", Value::scalar(s_.stereo->mode == StereoMode::anaglyph ? "\"anaglyph\""
                                                                           : "\"side_by_side\""));
      st.add("x_offset", num(s_.stereo->x_offset, "stereo.x_offset"));
      root.add("stereo", std::move(st));
    }
    if (s_.animation) root.add("animation", animation(*s_.animation));
    Value out = output();
    if (!out.empty()) root.add("output", std::move(out));
    return root;
  }

 private:
  Value camera() const {
    const Camera& c = s_.camera;
    Value o = Value::object();
    o.add("focal_length", num(c.focal_length, "camera.focal_length"));
    o.add("distance", num(c.distance, "camera.distance"));
    o.add("x_offset", num(c.x_offset, "camera.x_offset"));
    o.add("rotation", matrix(c.rotation, "camera.rotation"));
    return o;
  }

  /// The name under which `v` is in the scene's volumes (same_as); nullptr when it is not.
  const std::string* find_name(const Volume& v) const {
    for (const auto& [name, volume] : s_.volumes) {
      if (volume.same_as(v)) return &name;
    }
    return nullptr;
  }

  Value volume_name(const Volume& v, const std::string& path) const {
    const std::string* name = find_name(v);
    if (name == nullptr) {
      fail(path,
           "is a volume that is not in the scene's volumes; add it there by name, with a "
           "source");
    }
    return str(*name, path);
  }

  Value source(const std::string& name, const Volume& volume) const {
    const std::string path = member("volumes", name);
    const auto it = s_.sources.find(name);
    if (it == s_.sources.end()) {
      fail(path,
           "is a volume made in memory; write it to a file (write_raw) and give it a source "
           "(Scene::sources)");
    }
    Value o = Value::object();
    std::visit(
        [&](const auto& src) {
          using S = std::decay_t<decltype(src)>;
          if constexpr (std::is_same_v<S, RawSource>) {
            if (!(src.dims == volume.dims()) || src.type != volume.type()) {
              fail(path, "has a raw source of dims " + io_detail::dims_text(src.dims) + ", " +
                             to_string(src.type) + " but the volume is " +
                             io_detail::dims_text(volume.dims()) + ", " + to_string(volume.type()));
            }
            o.add("raw", str(src.file, member(path, "raw")));
            o.add("dims", dims(src.dims));
            o.add("type", str(to_string(src.type), member(path, "type")));
            o.add("endian", str(src.endian == Endian::big ? "big" : "little", path));
          } else if constexpr (std::is_same_v<S, ConstantSource>) {
            o.add("constant", num(src.value, member(path, "constant")));
          } else if constexpr (std::is_same_v<S, HenyeyGreensteinSource>) {
            const std::string at = member(path, "henyey_greenstein");
            Value hg = Value::object();
            hg.add("size", integer(src.size));
            hg.add("g", num(src.g, member(at, "g")));
            hg.add("convention",
                   str(src.convention == HgConvention::physical ? "physical" : "original", at));
            o.add("henyey_greenstein", std::move(hg));
          } else if constexpr (std::is_same_v<S, PhantomSource>) {
            Value ph = Value::object();
            ph.add("channel",
                   str(src.channel == PhantomChannel::anatomy ? "anatomy" : "expression", path));
            ph.add("size", dims(src.size));
            ph.add("seed", integer(src.seed));
            o.add("phantom", std::move(ph));
          } else {
            const char* key = file_format_key(src.format);
            o.add(key, str(src.file, member(path, key)));
            if (src.format == FileFormat::hdf5 && !src.dataset.empty()) {
              o.add("dataset", str(src.dataset, member(path, "dataset")));
            }
            if (src.pick.channel)
              o.add("channel", integer(static_cast<std::int64_t>(*src.pick.channel)));
            if (src.pick.time) o.add("time", integer(static_cast<std::int64_t>(*src.pick.time)));
            if (src.pick.index) {
              Value list = Value::array();
              for (std::size_t i : *src.pick.index)
                list.push(integer(static_cast<std::int64_t>(i)));
              o.add("index", std::move(list));
            }
            if (src.dims) o.add("dims", dims(*src.dims));
          }
        },
        it->second);
    if (const std::optional<Window> w = volume.window()) {
      if (w->is_automatic) {
        o.add("window", str("auto", member(path, "window")));
      } else {
        Value a = Value::array();
        a.push(num(w->lo, element(member(path, "window"), 0)));
        a.push(num(w->hi, element(member(path, "window"), 1)));
        o.add("window", std::move(a));
      }
    }
    return o;
  }

  /// The named mask that subtree `i` is, if any.
  const std::string* named(const MaskTree& t, int i) const {
    for (const auto& [name, mask] : s_.masks) {
      if (t.equals(i, mask)) return &name;
    }
    return nullptr;
  }

  Value leaf(const Mask::Leaf& l, const std::string& path) const {
    Value o = Value::object();
    if (l.half_space) {
      const std::string at = member(path, "half_space");
      const Mask::HalfSpace& h = *l.half_space;
      Value hs = Value::object();
      hs.add("axis", Value::scalar(h.axis == 0 ? "\"x\"" : h.axis == 1 ? "\"y\"" : "\"z\""));
      hs.add("side", Value::scalar(h.positive_side ? "\"+\"" : "\"-\""));
      hs.add("at", num(h.at, member(at, "at")));
      o.add("half_space", std::move(hs));
    } else {
      const std::string at = member(path, "threshold");
      Value th = Value::object();
      th.add("volume", volume_name(l.volume, member(at, "volume")));
      th.add("above", num(l.threshold, member(at, "above")));
      o.add("threshold", std::move(th));
    }
    return o;
  }

  Value node(const MaskTree& t, int i, const std::string& path, bool may_name) const {
    if (may_name) {
      if (const std::string* name = named(t, i)) return str(*name, path);
    }
    const MaskTree::Node& n = t.node(i);
    if (n.code >= 0) return leaf(t.mask().leaves()[static_cast<std::size_t>(n.code)], path);
    // [a, b, c] folds left ((a op b) op c): unfold a left operand of the same operation.
    std::vector<int> operands{n.right};
    int left = n.left;
    while (t.node(left).code == n.code && named(t, left) == nullptr) {
      operands.push_back(t.node(left).right);
      left = t.node(left).left;
    }
    operands.push_back(left);
    std::reverse(operands.begin(), operands.end());
    const std::string at = member(path, operation_key(n.code));
    Value list = Value::array();
    for (std::size_t k = 0; k < operands.size(); ++k) {
      list.push(node(t, operands[k], element(at, k), true));
    }
    Value o = Value::object();
    o.add(operation_key(n.code), std::move(list));
    return o;
  }

  /// A mask as an expression; `may_name`: the whole mask may be written as a named mask's name.
  Value mask_expression(const Mask& m, const std::string& path, bool may_name) const {
    if (m.empty()) fail(path, "is an empty mask (inside nowhere), which a scene file cannot hold");
    const MaskTree tree(m);
    return node(tree, tree.root(), path, may_name);
  }

  Value pass(const Pass& p, const std::string& path, bool own_lights) const {
    Value o = Value::object();
    if (!p.emission) fail(member(path, "emission"), "is required");
    if (!p.absorption) fail(member(path, "absorption"), "is required");
    o.add("emission", volume_name(*p.emission, member(path, "emission")));
    o.add("absorption", volume_name(*p.absorption, member(path, "absorption")));
    // Without the key the parser's Pass keeps its default, an unnamed constant 1.
    const bool default_reflection =
        find_name(p.reflection) == nullptr && p.reflection.dims() == Dims{1, 1, 1} &&
        p.reflection.type() == SampleType::float32 && p.reflection.at(0, 0, 0) == 1.0f;
    if (!default_reflection) {
      o.add("reflection", volume_name(p.reflection, member(path, "reflection")));
    }
    if (p.illumination) {
      o.add("illumination", volume_name(*p.illumination, member(path, "illumination")));
    }
    o.add("factors", factors(p.factors, member(path, "factors")));
    o.add("color", vec(p.color, member(path, "color")));
    o.add("opacity_threshold", num(p.opacity_threshold, member(path, "opacity_threshold")));
    o.add("element_size", vec(p.element_size, member(path, "element_size")));
    const std::string gradient = member(path, "gradient");
    if (p.has_precomputed_gradient()) {
      Value g = Value::object();
      g.add("x", volume_name(*p.gradient_x, member(gradient, "x")));
      g.add("y", volume_name(*p.gradient_y, member(gradient, "y")));
      g.add("z", volume_name(*p.gradient_z, member(gradient, "z")));
      o.add("gradient", std::move(g));
    } else if (p.gradient_x || p.gradient_y || p.gradient_z) {
      fail(gradient, "has some of gradient_x, gradient_y, gradient_z; give all three or none");
    } else {
      o.add("gradient", Value::scalar(std::string("\"") + to_string(p.gradient_mode) + "\""));
    }
    if (p.step) o.add("step", num(*p.step, member(path, "step")));
    if (own_lights && !p.lights.empty()) o.add("lights", lights(p.lights, member(path, "lights")));
    if (p.masks.size() > 1) {
      fail(member(path, "mask"),
           "a scene file holds one mask per pass, the pass has " + std::to_string(p.masks.size()));
    }
    if (!p.masks.empty()) {
      const std::string at = member(path, "mask");
      Value m = Value::object();
      m.add("mask", mask_expression(p.masks.front().mask, member(at, "mask"), true));
      m.add("factors", factors(p.masks.front().factors, member(at, "factors")));
      o.add("mask", std::move(m));
    }
    if (p.allow_nonfinite) o.add("allow_nonfinite", boolean(true));
    if (!p.clipping.empty()) o.add("clip", clip_list(p.clipping, member(path, "clip")));
    // Rendering mode: each key where it is not the default or its mode uses it.
    if (p.mode != RenderMode::composite) {
      o.add("mode", Value::scalar(std::string("\"") + to_string(p.mode) + "\""));
    }
    if (p.mode == RenderMode::isosurface || p.iso_level != Pass{}.iso_level) {
      o.add("iso_level", num(p.iso_level, member(path, "iso_level")));
    }
    if (p.mode == RenderMode::attenuated_mip || p.attenuation != Pass{}.attenuation) {
      o.add("attenuation", num(p.attenuation, member(path, "attenuation")));
    }
    scene_detail::write_pass_transfer(p, path, o);
    if (p.interpolation != Interpolation::trilinear) {
      o.add("interpolation", Value::scalar(std::string("\"") + to_string(p.interpolation) + "\""));
    }
    // Shading (docs/shading.md): the model where it is not the table, the headlight where set.
    const std::string shading = member(path, "shading");
    if (p.shading.model == ShadingModel::blinn_phong) {
      const BlinnPhong& m = p.shading.blinn_phong;
      const std::string bat = member(shading, "blinn_phong");
      Value bp = Value::object();
      bp.add("ambient", num(m.ambient, member(bat, "ambient")));
      bp.add("diffuse", num(m.diffuse, member(bat, "diffuse")));
      bp.add("specular", num(m.specular, member(bat, "specular")));
      bp.add("shininess", num(m.shininess, member(bat, "shininess")));
      Value sh = Value::object();
      sh.add("blinn_phong", std::move(bp));
      o.add("shading", std::move(sh));
    } else if (p.shading.model != ShadingModel::table) {
      o.add("shading", Value::scalar(std::string("\"") + to_string(p.shading.model) + "\""));
    }
    if (p.shading.headlight) {
      o.add("headlight", vec(*p.shading.headlight, member(path, "headlight")));
    }
    return o;
  }

  Value animation(const Animation& a) const {
    validate_animation(a, s_.passes);  // keys the parser would reject are not written
    Value o = Value::object();
    o.add("frames", integer(a.frames));
    o.add("fps", num(a.fps, "animation.fps"));
    o.add("rotate_per_frame", vec(a.rotate_per_frame, "animation.rotate_per_frame"));

    std::set<int> frames;
    for (const PassAnimation& p : a.passes) {
      for (const auto* t : {&p.emission, &p.absorption, &p.reflection, &p.opacity_threshold,
                            &p.mask_emission, &p.mask_absorption, &p.mask_reflection}) {
        add_frames(*t, frames);
      }
      add_frames(p.color, frames);
      for (const PassAnimation::ClipPlaneTracks& t : p.clip_planes) {
        add_frames(t.normal, frames);
        add_frames(t.offset, frames);
      }
      for (const PassAnimation::ClipBoxTracks& t : p.clip_boxes) {
        add_frames(t.center, frames);
        add_frames(t.size, frames);
      }
    }
    Value keys = Value::array();
    std::size_t k = 0;
    for (const int f : frames) {
      const std::string at = element("animation.keyframes", k++);
      Value passes = Value::array();
      std::vector<Value> entries;
      std::size_t used = 0;  // entries up to the last pass keyed at f
      for (std::size_t p = 0; p < a.passes.size(); ++p) {
        entries.push_back(pass_key(a.passes[p], f, element(member(at, "passes"), p)));
        if (!entries.back().empty()) used = p + 1;
      }
      for (std::size_t p = 0; p < used; ++p) passes.push(std::move(entries[p]));
      Value key = Value::object();
      key.add("frame", integer(f));
      key.add("passes", std::move(passes));
      keys.push(std::move(key));
    }
    if (!keys.empty()) o.add("keyframes", std::move(keys));

    const CameraAnimation& c = a.camera;
    std::set<int> camera_frames;
    add_frames(c.rotation, camera_frames);
    add_frames(c.distance, camera_frames);
    add_frames(c.focal_length, camera_frames);
    Value camera_keys = Value::array();
    k = 0;
    for (const int f : camera_frames) {
      const std::string at = element("animation.camera_keyframes", k++);
      Value key = Value::object();
      key.add("frame", integer(f));
      if (const Mat3* r = key_at(c.rotation, f))
        key.add("rotation", matrix(*r, member(at, "rotation")));
      if (const float* d = key_at(c.distance, f))
        key.add("distance", num(*d, member(at, "distance")));
      if (const float* fl = key_at(c.focal_length, f)) {
        key.add("focal_length", num(*fl, member(at, "focal_length")));
      }
      camera_keys.push(std::move(key));
    }
    if (!camera_keys.empty()) o.add("camera_keyframes", std::move(camera_keys));
    return o;
  }

  /// The "output" keys whose values differ from what the parser assumes without them.
  Value output() const {
    const OutputOptions& out = s_.output;
    const Normalization assumed = s_.animation ? Normalization::sequence : Normalization::image;
    Value o = Value::object();
    if (out.normalize != assumed) {
      o.add("normalize", Value::scalar(out.normalize == Normalization::image      ? "\"image\""
                                       : out.normalize == Normalization::sequence ? "\"sequence\""
                                                                                  : "\"none\""));
    }
    if (out.gamma != 1.0) o.add("gamma", num(out.gamma, "output.gamma"));
    if (out.complement) o.add("complement", boolean(true));
    if (out.fps) o.add("fps", num(*out.fps, "output.fps"));
    if (!out.png_frames.empty()) {
      Value frames = Value::array();
      for (int f : out.png_frames) frames.push(integer(f));
      o.add("png_frames", std::move(frames));
    }
    return o;
  }

  const Scene& s_;
};

}  // namespace

std::string scene_to_json(const Scene& scene) { return Writer(scene).scene().text() + "\n"; }

void save_scene(const std::filesystem::path& path, const Scene& scene) {
  write_text_file(path, scene_to_json(scene));
}

}  // namespace volren
