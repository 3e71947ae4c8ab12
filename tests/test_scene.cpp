// SPEC §14 scene files: values land in the right Camera/Pass fields, names share one Volume,
// and every malformed file fails with the key path of the offending entry.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

#include "support/scratch_dir.hpp"
#include "volren/error.hpp"
#include "volren/phantom.hpp"
#include "volren/scene.hpp"

namespace {

namespace fs = std::filesystem;
using volren::Error;
using volren::ErrorCategory;
using volren::Scene;
using volren::test::ScratchDir;

// 4 x 3 x 2 uint8 volume with sample i = 10 * i (x fastest).
std::string brain_bytes() {
  std::string b;
  for (int i = 0; i < 24; ++i) b += static_cast<char>(10 * i);
  return b;
}

constexpr const char* kFullScene = R"({
  "image":   {"width": 40, "height": 30},
  "backend": "cpu",
  "camera":  {"focal_length": 2.5, "distance": 5.0, "x_offset": 0.125,
              "rotate": [[90, 0, 0], [-15, 15, 15]]},
  "lights":  [{"position": [0, 15, -15], "color": [0.5, 0.5, 0.5]}],
  "volumes": {
    "brain": {"raw": "brain.raw", "dims": [4, 3, 2], "type": "uint8"},
    "one":   {"constant": 1.0},
    "half":  {"constant": 0.5},
    "hg":    {"henyey_greenstein": {"size": 4, "g": 0.5}},
    "hgp":   {"henyey_greenstein": {"size": 4, "g": -0.25, "convention": "physical"}}
  },
  "passes": [{
    "emission": "brain", "absorption": "brain", "reflection": "half", "illumination": "hg",
    "factors": {"emission": 2.0, "absorption": 0.5, "reflection": 3.0},
    "color": [1, 0.5, 0.25], "opacity_threshold": 0.9, "element_size": [1, 2, 3],
    "gradient": "on_the_fly", "step": 0.01
  }, {
    "emission": "one", "absorption": "brain", "illumination": "hgp",
    "gradient": {"x": "one", "y": "half", "z": "one"},
    "lights": [{"position": [1, 2, 3]}, {"position": [-1, 0, 0], "color": [0, 1, 0]}]
  }]
})";

double hg(double cos_theta, double g) {
  return (1.0 / (4.0 * std::numbers::pi)) * (1.0 - g * g) /
         std::pow(1.0 + g * g - 2.0 * g * cos_theta, 1.5);
}

TEST(SceneParse, FullSceneValues) {
  ScratchDir dir;
  dir.write("brain.raw", brain_bytes());
  const Scene s = volren::parse_scene(kFullScene, dir.path());

  EXPECT_EQ(s.width, 40);
  EXPECT_EQ(s.height, 30);
  EXPECT_EQ(s.backend, volren::Backend::cpu);
  EXPECT_FLOAT_EQ(s.camera.focal_length, 2.5f);
  EXPECT_FLOAT_EQ(s.camera.distance, 5.0f);
  EXPECT_FLOAT_EQ(s.camera.x_offset, 0.125f);
  volren::Camera in_order;
  in_order.rotate(90, 0, 0).rotate(-15, 15, 15);
  volren::Camera reversed;
  reversed.rotate(-15, 15, 15).rotate(90, 0, 0);
  double diff_reversed = 0.0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      EXPECT_FLOAT_EQ(s.camera.rotation.m[r][c], in_order.rotation.m[r][c]) << r << "," << c;
      diff_reversed += std::abs(s.camera.rotation.m[r][c] - reversed.rotation.m[r][c]);
    }
  EXPECT_GT(diff_reversed, 0.1) << "the two orders must be distinguishable for this test";

  ASSERT_EQ(s.volumes.size(), 5u);
  ASSERT_EQ(s.passes.size(), 2u);
  const volren::Pass& p0 = s.passes[0];
  ASSERT_TRUE(p0.emission && p0.absorption && p0.illumination);
  EXPECT_TRUE(p0.emission->same_as(*p0.absorption)) << "E = A must be one Volume";
  EXPECT_TRUE(p0.emission->same_as(s.volumes.at("brain")));
  EXPECT_TRUE(s.passes[1].absorption->same_as(s.volumes.at("brain")));
  EXPECT_TRUE(p0.reflection.same_as(s.volumes.at("half")));
  EXPECT_EQ(p0.emission->dims(), (volren::Dims{4, 3, 2}));
  EXPECT_EQ(p0.emission->type(), volren::SampleType::uint8);
  EXPECT_FLOAT_EQ(p0.emission->at(3, 2, 1), 230.0f);  // i = 3 + 4*(2 + 3*1) = 23
  EXPECT_FLOAT_EQ(p0.emission->at(1, 1, 0), 50.0f);   // i = 5
  EXPECT_FLOAT_EQ(p0.factors.emission, 2.0f);
  EXPECT_FLOAT_EQ(p0.factors.absorption, 0.5f);
  EXPECT_FLOAT_EQ(p0.factors.reflection, 3.0f);
  EXPECT_EQ(p0.color, (volren::Vec3{1.0f, 0.5f, 0.25f}));
  EXPECT_FLOAT_EQ(p0.opacity_threshold, 0.9f);
  EXPECT_EQ(p0.element_size, (volren::Vec3{1.0f, 2.0f, 3.0f}));
  ASSERT_TRUE(p0.step.has_value());
  EXPECT_FLOAT_EQ(*p0.step, 0.01f);
  EXPECT_FALSE(p0.has_precomputed_gradient());
  ASSERT_EQ(p0.lights.size(), 1u);  // the scene's lights
  EXPECT_EQ(p0.lights[0].position, (volren::Vec3{0.0f, 15.0f, -15.0f}));
  EXPECT_EQ(p0.lights[0].color, (volren::Vec3{0.5f, 0.5f, 0.5f}));

  // HG table, original convention, n = 4, g = 0.5: texel (a=1, b=2, c=0) at index c*n^2+a*n+b
  // has alpha = pi/4, beta = pi/2, gamma = 0, so cos(theta) = sin(pi/4) sin(pi/2) = sqrt(1/2).
  const auto table = p0.illumination->view<float>();
  ASSERT_EQ(p0.illumination->dims(), (volren::Dims{4, 4, 4}));
  EXPECT_NEAR(table[1 * 4 + 2], hg(std::sqrt(0.5), 0.5), 1e-6);

  const volren::Pass& p1 = s.passes[1];
  EXPECT_TRUE(p1.emission->same_as(s.volumes.at("one")));
  ASSERT_TRUE(p1.has_precomputed_gradient());
  EXPECT_TRUE(p1.gradient_x->same_as(s.volumes.at("one")));
  EXPECT_TRUE(p1.gradient_y->same_as(s.volumes.at("half")));
  EXPECT_TRUE(p1.gradient_z->same_as(s.volumes.at("one")));
  ASSERT_EQ(p1.lights.size(), 2u);  // its own lights replace the scene's
  EXPECT_EQ(p1.lights[0].position, (volren::Vec3{1.0f, 2.0f, 3.0f}));
  EXPECT_EQ(p1.lights[0].color, (volren::Vec3{1.0f, 1.0f, 1.0f}));
  EXPECT_EQ(p1.lights[1].color, (volren::Vec3{0.0f, 1.0f, 0.0f}));
  // Physical convention, g = -0.25, texel (0, 0, 0): alpha = beta = gamma = pi/8 at texel
  // centres, cos(theta) = -(cos^2 + sin^2 cos(gamma)).
  const double t = std::numbers::pi / 8.0;
  const double cos_theta = -(std::cos(t) * std::cos(t) + std::sin(t) * std::sin(t) * std::cos(t));
  EXPECT_NEAR(p1.illumination->view<float>()[0], hg(cos_theta, -0.25), 1e-6);
  // Unset fields keep the C++ defaults.
  EXPECT_FLOAT_EQ(p1.factors.emission, 1.0f);
  EXPECT_FLOAT_EQ(p1.opacity_threshold, 0.95f);
  EXPECT_EQ(p1.color, (volren::Vec3{1.0f, 1.0f, 1.0f}));
  EXPECT_FALSE(p1.step.has_value());
  EXPECT_TRUE(p1.reflection.is_constant());
  EXPECT_FLOAT_EQ(p1.reflection.at(0, 0, 0), 1.0f);
}

TEST(SceneParse, MinimalSceneDefaults) {
  const Scene s = volren::parse_scene(R"({"image": {"width": 8, "height": 6},
      "volumes": {"v": {"constant": 0.25}}, "passes": [{"emission": "v", "absorption": "v"}]})",
                                      ".");
  EXPECT_EQ(s.backend, volren::Backend::automatic);
  const volren::Camera def;
  EXPECT_EQ(s.camera.focal_length, def.focal_length);
  EXPECT_EQ(s.camera.distance, def.distance);
  EXPECT_EQ(s.camera.x_offset, def.x_offset);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(s.camera.rotation.m[r][c], r == c ? 1.0f : 0.0f);
  ASSERT_EQ(s.passes.size(), 1u);
  EXPECT_TRUE(s.passes[0].lights.empty());
  EXPECT_FALSE(s.passes[0].illumination.has_value());
  EXPECT_FLOAT_EQ(s.passes[0].emission->at(0, 0, 0), 0.25f);
  EXPECT_EQ(s.passes[0].element_size, (volren::Vec3{1.0f, 1.0f, 1.0f}));
}

TEST(SceneParse, PhantomVolumesShareOneGeneration) {
  const Scene s = volren::parse_scene(R"({"image": {"width": 8, "height": 6},
      "volumes": {
        "a":  {"phantom": {"channel": "anatomy", "size": [16, 10, 10]}},
        "a2": {"phantom": {"channel": "anatomy", "size": [16, 10, 10], "seed": 1}},
        "e":  {"phantom": {"channel": "expression", "size": [16, 10, 10]}},
        "s2": {"phantom": {"channel": "anatomy", "size": [16, 10, 10], "seed": 2}}},
      "passes": [{"emission": "a", "absorption": "a2"}, {"emission": "e", "absorption": "e"}]})",
                                      ".");
  const auto& v = s.volumes;
  EXPECT_EQ(v.at("a").dims(), (volren::Dims{16, 10, 10}));
  // Same size and seed: one phantom, so the anatomy channel is literally the same Volume.
  EXPECT_TRUE(v.at("a").same_as(v.at("a2")));
  EXPECT_FALSE(v.at("a").same_as(v.at("s2")));
  EXPECT_FALSE(v.at("a").same_as(v.at("e")));
  // The channels are the ones make_phantom returns under those names.
  const volren::Phantom ref = volren::make_phantom({{16, 10, 10}, 1});
  const auto e = v.at("e").view<float>();
  const auto a = v.at("a").view<float>();
  ASSERT_EQ(e.size(), ref.expression.view<float>().size());
  EXPECT_TRUE(std::equal(e.begin(), e.end(), ref.expression.view<float>().begin()));
  EXPECT_TRUE(std::equal(a.begin(), a.end(), ref.anatomy.view<float>().begin()));
}

TEST(SceneLoad, RelativePathsResolveAgainstTheSceneFile) {
  ScratchDir dir;
  fs::create_directories(dir / "data");
  dir.write("data/brain.raw", brain_bytes());
  dir.write("scene.json", R"({"image": {"width": 8, "height": 6},
      "volumes": {"b": {"raw": "data/brain.raw", "dims": [4, 3, 2], "type": "uint8"}},
      "passes": [{"emission": "b", "absorption": "b"}]})");
  const Scene s = volren::load_scene(dir / "scene.json");
  EXPECT_FLOAT_EQ(s.volumes.at("b").at(2, 0, 0), 20.0f);

  try {
    volren::load_scene(dir / "missing.json");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::io);
    EXPECT_NE(std::string(e.what()).find("missing.json"), std::string::npos) << e.what();
  }
}

TEST(SceneLoad, ExampleScenesParse) {
  for (const char* name : {"constant_cube.json", "phantom_small.json"}) {
    SCOPED_TRACE(name);
    const Scene s = volren::load_scene(fs::path(VOLREN_SOURCE_DIR) / "examples/scenes" / name);
    EXPECT_GE(s.passes.size(), 1u);
  }
}

// ---- errors -----------------------------------------------------------------------------------

// A valid scene with one raw volume; `patch` replaces the text `from` by `to`.
std::string scene_with(const std::string& from, const std::string& to) {
  std::string s = R"({
  "image": {"width": 8, "height": 6},
  "camera": {"focal_length": 3, "rotate": [[90, 0, 0]]},
  "lights": [{"position": [0, 1, 2]}],
  "volumes": {"brain": {"raw": "brain.raw", "dims": [4, 3, 2], "type": "uint8"},
              "one": {"constant": 1},
              "hg": {"henyey_greenstein": {"size": 4, "g": 0.8}}},
  "passes": [{"emission": "brain", "absorption": "brain", "illumination": "hg"},
             {"emission": "one", "absorption": "brain", "factors": {"emission": 0.5},
              "gradient": "on_the_fly"}]
})";
  if (from.empty()) return s;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: \"" << from << "\" not in the scene";
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

class SceneErrors : public ::testing::Test {
 protected:
  void SetUp() override { dir_.write("brain.raw", brain_bytes()); }

  // Parsing must fail with an Error whose argument is exactly `path`.
  void expect_error_at(const std::string& text, const std::string& path,
                       const std::string& mentions = "",
                       ErrorCategory category = ErrorCategory::invalid_argument) {
    try {
      volren::parse_scene(text, dir_.path());
      ADD_FAILURE() << "expected an error at " << path;
    } catch (const Error& e) {
      EXPECT_EQ(e.argument(), path) << e.what();
      EXPECT_EQ(e.category(), category) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
      if (!mentions.empty()) {
        EXPECT_NE(std::string(e.what()).find(mentions), std::string::npos) << e.what();
      }
    }
  }

  ScratchDir dir_;
};

TEST_F(SceneErrors, BaseSceneIsValid) {
  EXPECT_NO_THROW(volren::parse_scene(scene_with("", ""), dir_.path()));
}

TEST_F(SceneErrors, UnknownKeys) {
  expect_error_at(scene_with(R"("image")", R"("imagee": {}, "image")"), "imagee", "unknown key");
  expect_error_at(scene_with(R"("focal_length")", R"("focal")"), "camera.focal");
  expect_error_at(
      scene_with(R"("illumination": "hg"})", R"("illumination": "hg", "colour": [1, 1, 1]})"),
      "passes[0].colour");
  expect_error_at(scene_with(R"({"emission": 0.5})", R"({"emisson": 0.5})"),
                  "passes[1].factors.emisson");
  expect_error_at(
      scene_with(R"("one": {"constant": 1})", R"("one": {"constant": 1, "dims": [1, 1, 1]})"),
      "volumes.one.dims");
  expect_error_at(scene_with(R"("g": 0.8)", R"("g": 0.8, "n": 3)"),
                  "volumes.hg.henyey_greenstein.n");
  expect_error_at(
      scene_with(R"({"position": [0, 1, 2]})", R"({"position": [0, 1, 2], "power": 2})"),
      "lights[0].power");
  expect_error_at(scene_with(R"("type": "uint8"})", R"("type": "uint8", "spacing": 1})"),
                  "volumes.brain.spacing");
}

TEST_F(SceneErrors, WrongTypes) {
  expect_error_at(scene_with(R"({"emission": 0.5})", R"({"emission": "0.5"})"),
                  "passes[1].factors.emission", "number");
  expect_error_at(scene_with(R"("width": 8)", R"("width": 8.5)"), "image.width", "integer");
  expect_error_at(scene_with(R"("width": 8)", R"("width": 0)"), "image.width");
  expect_error_at(scene_with(R"("rotate": [[90, 0, 0]])", R"("rotate": [[90, 0]])"),
                  "camera.rotate[0]");
  expect_error_at(scene_with(R"("rotate": [[90, 0, 0]])", R"("rotate": [[90, "0", 0]])"),
                  "camera.rotate[0][1]");
  expect_error_at(scene_with(R"("focal_length": 3)", R"("focal_length": -3)"),
                  "camera.focal_length");
  expect_error_at(R"({"image": {"width": 8, "height": 6}, "volumes": {}, "passes": {"a": 1}})",
                  "passes", "array");
  expect_error_at(
      scene_with(R"("lights": [{"position": [0, 1, 2]}])", R"("lights": [{"position": [0, 1]}])"),
      "lights[0].position", "3 elements");
  expect_error_at(
      scene_with(R"("illumination": "hg"})", R"("illumination": "hg", "opacity_threshold": 0})"),
      "passes[0].opacity_threshold", "(0, 1]");
  expect_error_at(
      scene_with(R"("illumination": "hg"})", R"("illumination": "hg", "element_size": [1, 0, 1]})"),
      "passes[0].element_size[1]");
  expect_error_at(scene_with(R"("illumination": "hg"})", R"("illumination": "hg", "step": -0.1})"),
                  "passes[0].step");
  expect_error_at(scene_with(R"("gradient": "on_the_fly")", R"("gradient": "central")"),
                  "passes[1].gradient");
  expect_error_at(scene_with(R"("g": 0.8)", R"("g": 1.5)"), "volumes.hg.henyey_greenstein.g");
  expect_error_at(scene_with(R"("size": 4)", R"("size": 1)"), "volumes.hg.henyey_greenstein.size");
  expect_error_at(scene_with(R"("g": 0.8)", R"("g": 0.8, "convention": "modern")"),
                  "volumes.hg.henyey_greenstein.convention");
  expect_error_at(scene_with(R"("image")", R"("backend": "gpu", "image")"), "backend");
}

TEST_F(SceneErrors, VolumeReferencesAndRequiredKeys) {
  expect_error_at(scene_with(R"("emission": "brain")", R"("emission": "brian")"),
                  "passes[0].emission", "brian");
  expect_error_at(scene_with(R"("emission": "brain", )", ""), "passes[0].emission", "missing");
  expect_error_at(scene_with(R"("absorption": "brain", "factors")", R"("factors")"),
                  "passes[1].absorption", "missing");
  expect_error_at(
      scene_with(R"("gradient": "on_the_fly")", R"("gradient": {"x": "one", "y": "one"})"),
      "passes[1].gradient.z", "missing");
  expect_error_at(scene_with(R"("gradient": "on_the_fly")",
                             R"("gradient": {"x": "one", "y": "one", "z": "none"})"),
                  "passes[1].gradient.z", "none");
  expect_error_at(scene_with(R"("illumination": "hg"})", R"("illumination": "hgg"})"),
                  "passes[0].illumination");
  // A scene without "image" parses (SceneImage.MissingImageLeavesTheSizeToTheCaller); one with
  // an "image" needs both sizes.
  expect_error_at(scene_with(R"("width": 8, )", ""), "image.width", "missing");
  expect_error_at(scene_with(R"("dims": [4, 3, 2], )", ""), "volumes.brain.dims", "missing");
  expect_error_at(R"({"image": {"width": 8, "height": 6}, "volumes": {}, "passes": []})", "passes",
                  "at least one");
  expect_error_at(R"({"image": {"width": 8, "height": 6}, "passes": []})", "volumes", "missing");
  expect_error_at(scene_with(R"("one": {"constant": 1})", R"("one": {"constant": 1, "raw": "x"})"),
                  "volumes.one", "exactly one");
  expect_error_at(scene_with(R"("one": {"constant": 1})", R"("one": {})"), "volumes.one");
  expect_error_at(
      scene_with(R"("one": {"constant": 1})", R"("one": {"phantom": {"channel": "brain"}})"),
      "volumes.one.phantom.channel");
}

TEST_F(SceneErrors, RawVolumes) {
  expect_error_at(scene_with(R"("type": "uint8")", R"("type": "float64")"), "volumes.brain.type",
                  "float64");
  expect_error_at(scene_with(R"("dims": [4, 3, 2])", R"("dims": [4, 3])"), "volumes.brain.dims");
  expect_error_at(scene_with(R"("dims": [4, 3, 2])", R"("dims": [4, 0, 2])"),
                  "volumes.brain.dims[1]");
  expect_error_at(scene_with(R"("type": "uint8")", R"("type": "uint8", "endian": "middle")"),
                  "volumes.brain.endian");
  // 24 bytes on disk; 4x3x2 uint16 needs 48. The message names the file and both sizes.
  expect_error_at(scene_with(R"("type": "uint8")", R"("type": "uint16")"), "volumes.brain.raw",
                  "48", ErrorCategory::io);
  expect_error_at(scene_with(R"("type": "uint8")", R"("type": "uint16")"), "volumes.brain.raw",
                  (dir_ / "brain.raw").string(), ErrorCategory::io);
  expect_error_at(scene_with(R"("brain.raw")", R"("other.raw")"), "volumes.brain.raw", "other.raw",
                  ErrorCategory::io);
}

TEST_F(SceneErrors, MalformedJsonAndDuplicates) {
  expect_error_at(scene_with(R"("width": 8,)", R"("width": 8,,)"), "scene", "line 2");
  expect_error_at("[1, 2]", "scene", "object");
  expect_error_at(scene_with(R"("factors": {"emission": 0.5})",
                             R"("factors": {"emission": 0.5, "emission": 2})"),
                  "passes[1].factors.emission", "duplicate");
  expect_error_at(scene_with(R"("image": {)", R"("image": {"width": 9, )"), "image.width",
                  "duplicate");
}

}  // namespace
