// SceneFile: a scene file's JSON document, parsed once, from which Scenes are built with or
// without one of its variants (include/volren/scene.hpp).
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "io/json_fields.hpp"
#include "io/scene_document.hpp"
#include "volren/error.hpp"
#include "volren/io.hpp"
#include "volren/scene.hpp"

namespace volren {

namespace fs = std::filesystem;
using nlohmann::json;

struct SceneFile::Impl {
  json root;
  fs::path base_dir;
  std::optional<fs::path> file;  ///< set by load(): errors name it

  /// Runs `f`, naming the file in its errors when there is one (keeping their category).
  template <class F>
  auto naming_file(F&& f) const {
    try {
      return f();
    } catch (const Error& e) {
      if (!file) throw;
      throw Error(e.category(), file->string(), e.what());
    }
  }

  const json* variants() const { return json_fields::find(root, "variants"); }

  /// What a front end reads before building a Scene (backend, variant names) must be there to
  /// be read: the rest waits for scene().
  static std::unique_ptr<Impl> parse(std::string_view text, const fs::path& base_dir) {
    auto impl = std::make_unique<Impl>();
    impl->root = scene_detail::parse_document(text);
    impl->base_dir = base_dir;
    json_fields::object_at(impl->root, "scene");
    if (const json* v = impl->variants()) {
      json_fields::object_at(*v, "variants");
      for (const auto& item : v->items()) {
        json_fields::object_at(item.value(), json_fields::member("variants", item.key()));
      }
    }
    return impl;
  }
};

SceneFile::SceneFile(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SceneFile::SceneFile(SceneFile&&) noexcept = default;
SceneFile& SceneFile::operator=(SceneFile&&) noexcept = default;
SceneFile::~SceneFile() = default;

SceneFile SceneFile::parse(std::string_view json_text, const fs::path& base_dir) {
  return SceneFile(Impl::parse(json_text, base_dir));
}

SceneFile SceneFile::load(const fs::path& path) {
  const std::string text = read_text_file(path);  // its errors name the file already
  try {
    // An empty base keeps relative names relative to the working directory, like the scene's.
    std::unique_ptr<Impl> impl = Impl::parse(text, path.parent_path());
    impl->file = path;
    return SceneFile(std::move(impl));
  } catch (const Error& e) {
    throw Error(e.category(), path.string(), e.what());
  }
}

Backend SceneFile::backend() const {
  return impl_->naming_file([&] {
    const json* v = json_fields::find(impl_->root, "backend");
    return v == nullptr ? Backend::automatic
                        : parse_backend(json_fields::string_at(*v, "backend"), "backend");
  });
}

std::vector<std::string> SceneFile::variant_names() const {
  std::vector<std::string> names;
  if (const json* v = impl_->variants()) {
    for (const auto& item : v->items()) names.push_back(item.key());  // a json object is sorted
  }
  return names;
}

bool SceneFile::has_variant(std::string_view name) const {
  const json* v = impl_->variants();
  return v != nullptr && v->contains(name);
}

std::string SceneFile::default_variant(Backend rendering_on) const {
  return rendering_on == Backend::cuda && has_variant("cuda") ? "cuda" : "";
}

Scene SceneFile::scene(std::string_view variant) const {
  return impl_->naming_file([&] {
    if (variant.empty() || variant == "none") {
      return scene_detail::build_scene(impl_->root, impl_->base_dir);
    }
    if (!has_variant(variant)) {
      const std::vector<std::string> names = variant_names();
      json_fields::fail("variant",
                        "the scene has no variant " + detail::quoted(variant) + " (it has: " +
                            (names.empty() ? "none" : detail::printable_list(names)) + ")");
    }
    json patched = impl_->root;
    patched.merge_patch((*impl_->variants())[std::string(variant)]);
    return scene_detail::build_scene(patched, impl_->base_dir);
  });
}

}  // namespace volren
