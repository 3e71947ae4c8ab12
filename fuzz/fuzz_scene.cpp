// libFuzzer target: scene files (SPEC §14) through volren::parse_scene, then the writer, then a
// tiny render.
//
// The base directory holds a few small volume files (fixtures() and LLVMFuzzerInitialize) so
// that seeds and mutants can reference real files. Invariants: every scene that parses is
// written by scene_to_json, and the text parses back into an equal scene
// (tests/support/scene_compare.hpp) that writes the same text again. Every scene that parses is
// rendered on the CPU at no more than 8 x 8 pixels, which drives validation (SPEC §12) and the
// integrator with whatever numbers the fuzzer invents; with no negative absorption anywhere, each
// pixel's alpha is finite and in [0, number of passes] (each pass composites to at most 1).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "../tests/support/scene_compare.hpp"
#include "fuzz_support.hpp"
#include "volren/error.hpp"
#include "volren/formats.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"

namespace {

struct Fixture {
  const char* name;
  std::vector<unsigned char> bytes;
};

std::vector<unsigned char> float_bytes(std::initializer_list<float> values) {
  std::vector<unsigned char> out;
  for (float v : values) {
    const auto* p = reinterpret_cast<const unsigned char*>(&v);
    out.insert(out.end(), p, p + sizeof v);  // the fuzz host is little endian (x86-64)
  }
  return out;
}

// Referenced by the seed corpus in fuzz/corpus/scene/.
std::vector<Fixture> fixtures() {
  std::vector<Fixture> f;
  f.push_back({"f32_2x2x2.raw", float_bytes({0.0f, 0.5f, 1.0f, 2.0f, 0.25f, 0.75f, 1.5f, 3.0f})});
  f.push_back({"nan_2x1x1.raw", float_bytes({1.0f, NAN})});
  f.push_back({"neg_2x1x1.raw", float_bytes({-1.0f, 1.0f})});
  std::vector<unsigned char> u8(64);
  for (std::size_t i = 0; i < u8.size(); ++i) u8[i] = static_cast<unsigned char>(i * 4);
  f.push_back({"u8_4x4x4.raw", u8});
  std::vector<unsigned char> u16(12);
  for (std::size_t i = 0; i < u16.size(); ++i) u16[i] = static_cast<unsigned char>(40 * i);
  f.push_back({"u16_3x2x1.raw", u16});
  return f;
}

bool has_negative_absorption(const volren::Scene& scene) {
  for (const volren::Pass& pass : scene.passes) {
    if (pass.factors.absorption < 0.0f) return true;
    if (pass.absorption && pass.absorption->stats().negative > 0) return true;
  }
  return false;
}

/// Write, parse, compare, write again.
void check_round_trip(const volren::Scene& scene) {
  std::string text;
  try {
    text = volren::scene_to_json(scene);
  } catch (const volren::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    volren::fuzz::invariant_failed("a scene that parses cannot be written");
  }
  volren::Scene again;
  try {
    again = volren::parse_scene(text, volren::fuzz::scratch_dir());
  } catch (const volren::Error& e) {
    // Both scenes' volumes are held at once: the second may pass the fuzzing memory limit.
    if (e.category() == volren::ErrorCategory::out_of_host_memory) return;
    std::fprintf(stderr, "%s\n%s", e.what(), text.c_str());
    volren::fuzz::invariant_failed("a written scene does not parse");
  }
  if (const std::string d = volren::test::scene_difference(scene, again); !d.empty()) {
    std::fprintf(stderr, "%s\n%s", d.c_str(), text.c_str());
    volren::fuzz::invariant_failed("a written scene parses into a different scene");
  }
  if (volren::scene_to_json(again) != text) {
    volren::fuzz::invariant_failed("a written scene, parsed and written again, differs");
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  volren::fuzz::initialize();
  for (const Fixture& f : fixtures())
    volren::fuzz::write_file(f.name, f.bytes.data(), f.bytes.size());
  // The file formats' scene entries ({"nrrd": ...}, ...) where the build has them.
  const auto& dir = volren::fuzz::scratch_dir();
  std::vector<float> ramp(2 * 2 * 2);
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = 0.125f * static_cast<float>(i);
  const volren::Volume v = volren::Volume::from_vector(volren::Dims{2, 2, 2}, ramp);
  const volren::Vec3 spacing{1.0f, 2.0f, 0.5f};
  if (volren::have_nrrd()) volren::write_nrrd(dir / "v.nrrd", v, &spacing);
  if (volren::have_tiff()) volren::write_tiff_stack(dir / "v.tif", v, &spacing);
  if (volren::have_hdf5()) volren::write_hdf5(dir / "v.h5", "/group/v", v, &spacing);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  volren::Scene scene;
  try {
    scene = volren::parse_scene(text, volren::fuzz::scratch_dir());
  } catch (const volren::Error&) {
    return 0;
  }

  check_round_trip(scene);

  volren::RendererOptions options;
  options.backend = volren::Backend::cpu;
  options.threads = 1;
  volren::Renderer renderer(options);
  const int width = std::min(scene.width, 8);
  const int height = std::min(scene.height, 8);
  volren::Image image;
  try {
    image = renderer.render(scene.passes, scene.camera, width, height);
  } catch (const volren::Error&) {
    return 0;
  }
  if (image.width != width || image.height != height) {
    volren::fuzz::invariant_failed("image size differs from the requested size");
  }
  if (!has_negative_absorption(scene)) {
    const float max_alpha = static_cast<float>(scene.passes.size()) * (1.0f + 1e-5f);
    for (std::size_t i = 3; i < image.rgba.size(); i += 4) {
      const float a = image.rgba[i];
      if (!std::isfinite(a) || a < 0.0f || a > max_alpha) {
        volren::fuzz::invariant_failed("alpha outside [0, passes] without negative absorption");
      }
    }
  }
  return 0;
}
