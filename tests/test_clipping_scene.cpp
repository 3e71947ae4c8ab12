// Clip planes and boxes in scene files, keyframes and the command line (docs/clipping.md): the
// scene's and the passes' "clip" lists, the writer's round trip, frame k's clip as the
// interpolated one (and the opacity of a plane swept through a uniform cube), errors naming the
// key path, the example scene, and --clip-plane / --clip-box.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "support/cli_run.hpp"
#include "support/reference.hpp"
#include "support/scene_compare.hpp"
#include "volren/animation.hpp"
#include "volren/clipping.hpp"
#include "volren/error.hpp"
#include "volren/io.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"

namespace volren {
namespace {

Image render(std::span<const Pass> passes, const Camera& camera, int w, int h) {
  Renderer renderer({.backend = Backend::cpu});
  return renderer.render(passes, camera, w, h);
}

// --- Scene files ---

// A constant cube: the scene's "clip" applies to both passes, each adds its own.
constexpr const char* kClipScene = R"({
  "image": {"width": 5, "height": 5},
  "camera": {"distance": 40, "focal_length": 30},
  "volumes": {"fog": {"constant": 0.5}},
  "clip": [{"plane": {"normal": [0, 0, 2], "offset": 0.0}}],
  "passes": [
    {"emission": "fog", "absorption": "fog", "opacity_threshold": 1, "step": 0.001,
     "element_size": [10, 10, 10],
     "clip": [{"plane": {"normal": [1, 0, 0], "point": [-2.5, 0, 0]}, "units": "physical"},
              {"box": {"center": [0, 0, 0.5], "size": [1.5, 1.5, 0.5], "rotate": [[0, 0, 45]]}}]},
    {"emission": "fog", "absorption": "fog",
     "clip": [{"box": {"size": [1, 1, 1], "rotation": [[0, -1, 0], [1, 0, 0], [0, 0, 1]]},
               "units": "box"}]}
  ],
  "animation": {"frames": 11, "keyframes": [
    {"frame": 0, "passes": [{"clip_planes": [{"offset": -1.0}, {"normal": [1, 0, 0]}]},
                            {"clip_boxes": [{"center": [0, 0, 0], "size": [1, 1, 1]}]}]},
    {"frame": 10, "passes": [{"clip_planes": [{"offset": 1.0}, {"normal": [0, 1, 0]}]},
                             {"clip_boxes": [{"center": [0.5, 0, 0], "size": [2, 1, 0.5]}]}]}
  ]}
})";

TEST(ClippingScene, ParsesSceneAndPassClipLists) {
  const Scene scene = parse_scene(kClipScene, ".");
  ASSERT_EQ(scene.passes.size(), 2u);
  const Clipping& c0 = scene.passes[0].clipping;
  ASSERT_EQ(c0.planes.size(), 2u);  // the scene's, then the pass's
  EXPECT_EQ(c0.planes[0], (ClipPlane{{0, 0, 2}, 0.0f, ClipUnits::box}));
  EXPECT_EQ(c0.planes[1].normal, (Vec3{1, 0, 0}));
  EXPECT_EQ(c0.planes[1].offset, -2.5f);
  EXPECT_EQ(c0.planes[1].units, ClipUnits::physical);
  ASSERT_EQ(c0.boxes.size(), 1u);
  EXPECT_EQ(c0.boxes[0].center, (Vec3{0, 0, 0.5f}));
  EXPECT_EQ(c0.boxes[0].size, (Vec3{1.5f, 1.5f, 0.5f}));
  const Mat3 r45 = rotation_z(45.0);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(c0.boxes[0].rotation.m[i][j], r45.m[i][j], 1e-6);
  const Clipping& c1 = scene.passes[1].clipping;
  ASSERT_EQ(c1.planes.size(), 1u);
  ASSERT_EQ(c1.boxes.size(), 1u);
  EXPECT_EQ(c1.boxes[0].rotation.m[0][1], -1.0f);
}

TEST(ClippingScene, WritesWhatItReadsBack) {
  const Scene scene = parse_scene(kClipScene, ".");
  const Scene again = parse_scene(scene_to_json(scene), ".");
  EXPECT_EQ(test::SceneComparison::first_difference(scene, again), "");
  ASSERT_EQ(again.passes.size(), scene.passes.size());
  for (std::size_t i = 0; i < scene.passes.size(); ++i) {
    EXPECT_EQ(again.passes[i].clipping, scene.passes[i].clipping) << "pass " << i;
  }
  ASSERT_TRUE(again.animation);
  const PassAnimation& a = again.animation->passes[0];
  ASSERT_EQ(a.clip_planes.size(), 2u);
  ASSERT_EQ(a.clip_planes[0].offset.size(), 2u);
  EXPECT_EQ(a.clip_planes[0].offset[1].value, 1.0f);
  EXPECT_EQ(a.clip_planes[1].normal[1].value, (Vec3{0, 1, 0}));
  ASSERT_EQ(again.animation->passes[1].clip_boxes.size(), 1u);
  EXPECT_EQ(again.animation->passes[1].clip_boxes[0].size[1].value, (Vec3{2, 1, 0.5f}));
}

TEST(ClippingScene, FrameKClipsAreTheInterpolatedOnes) {
  const Scene scene = parse_scene(kClipScene, ".");
  for (int k : {0, 3, 5, 10}) {
    SCOPED_TRACE(k);
    const std::vector<Pass> passes = animate_passes(scene.passes, *scene.animation, k);
    const double t = k / 10.0;
    const ClipPlane& p = passes[0].clipping.planes[0];
    EXPECT_FLOAT_EQ(p.offset, static_cast<float>(-1.0 + 2.0 * t));
    EXPECT_EQ(p.normal, (Vec3{0, 0, 2}));  // its normal is not keyed
    const ClipPlane& q = passes[0].clipping.planes[1];
    EXPECT_FLOAT_EQ(q.normal.x, static_cast<float>(1.0 - t));
    EXPECT_FLOAT_EQ(q.normal.y, static_cast<float>(t));
    EXPECT_EQ(q.offset, -2.5f);  // not keyed
    const ClipBox& b = passes[1].clipping.boxes[0];
    EXPECT_FLOAT_EQ(b.center.x, static_cast<float>(0.5 * t));
    EXPECT_FLOAT_EQ(b.size.x, static_cast<float>(1.0 + t));
    EXPECT_FLOAT_EQ(b.size.z, static_cast<float>(1.0 - 0.5 * t));
  }
  // A plane swept through the cube: the opacity of frame k is that of its offset d_k, the
  // chord from z = d_k to z = 1 (pass 0 alone, its other clip objects removed).
  Scene sweep = parse_scene(kClipScene, ".");
  sweep.passes.resize(1);
  sweep.passes[0].clipping.planes.resize(1);
  sweep.passes[0].clipping.boxes.clear();
  sweep.animation->passes.resize(1);
  sweep.animation->passes[0].clip_planes.resize(1);
  for (int k : {2, 5, 8}) {
    const std::vector<Pass> passes = animate_passes(sweep.passes, *sweep.animation, k);
    const Image img = render(passes, sweep.camera, 5, 5);
    const double d = -1.0 + 2.0 * k / 10.0;
    EXPECT_NEAR(img.pixel(2, 2)[3], 1.0 - std::exp(-0.5 * (1.0 - d)), 1.5 * 0.5 * 1e-3) << k;
  }
}

void expect_scene_error(const std::string& from, const std::string& to, const char* path) {
  std::string text = kClipScene;
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  try {
    parse_scene(text, ".");
    ADD_FAILURE() << "no error at " << path;
  } catch (const Error& e) {
    EXPECT_EQ(e.argument(), path) << e.what();
  }
}

TEST(ClippingScene, BadKeysAreErrorsNamingTheKeyPath) {
  expect_scene_error(R"("normal": [0, 0, 2])", R"("normal": [0, 0, 0])", "clip[0].plane.normal");
  expect_scene_error(R"("normal": [0, 0, 2], "offset": 0.0)", R"("normal": [0, 0, 2])",
                     "clip[0].plane");
  expect_scene_error(R"("offset": 0.0})", R"("offset": 0.0, "point": [0, 0, 0]})", "clip[0].plane");
  expect_scene_error(R"("size": [1.5, 1.5, 0.5])", R"("size": [1.5, 0, 0.5])",
                     "passes[0].clip[1].box.size[1]");
  expect_scene_error(R"("size": [1.5, 1.5, 0.5])", R"("size": [1.5, -1, 0.5])",
                     "passes[0].clip[1].box.size[1]");
  expect_scene_error(R"("units": "box")", R"("units": "mm")", "passes[1].clip[0].units");
  expect_scene_error(R"("rotation": [[0, -1, 0])", R"("rotation": [[0, -2, 0])",
                     "passes[1].clip[0].box.rotation");
  expect_scene_error(R"("center": [0, 0, 0.5], )", R"("centre": [0, 0, 0.5], )",
                     "passes[0].clip[1].box.centre");
  expect_scene_error(R"({"box": {"size": [1, 1, 1])",
                     R"({"plane": {"normal": [1, 0, 0], "offset": 0}, "box": {"size": [1, 1, 1])",
                     "passes[1].clip[0]");
  expect_scene_error(R"({"clip_boxes": [{"center")", R"({"clip_boxes": [{}, {"center")",
                     "animation.keyframes[0].passes[1].clip_boxes");
  expect_scene_error(R"({"normal": [0, 1, 0]})", R"({"normal": [0, 0, 0]})",
                     "animation.keyframes[1].passes[0].clip_planes[1].normal");
  expect_scene_error(R"("size": [2, 1, 0.5])", R"("size": [2, 0, 0.5])",
                     "animation.keyframes[1].passes[1].clip_boxes[0].size[1]");
}

TEST(ClippingScene, AnimationTracksMustNameExistingClipObjects) {
  Scene scene = parse_scene(kClipScene, ".");
  scene.passes[1].clipping.boxes.clear();
  try {
    validate_animation(*scene.animation, scene.passes);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.argument(), "animation.passes[1].clip_boxes[0]");
  }
}

TEST(ClippingScene, ExampleSceneRenders) {
  const Scene scene =
      load_scene(std::filesystem::path(VOLREN_SOURCE_DIR) / "examples/scenes/clip_phantom.json");
  ASSERT_FALSE(scene.passes[0].clipping.empty());
  const Image img = render(scene.passes, scene.camera, 80, 50);
  std::vector<Pass> unclipped = scene.passes;
  for (Pass& p : unclipped) p.clipping = {};
  const Image plain = render(unclipped, scene.camera, 80, 50);
  EXPECT_TRUE(test::all_finite(img));
  double sum = 0.0, diff = 0.0;
  for (std::size_t i = 0; i < img.rgba.size(); ++i) {
    sum += img.rgba[i];
    diff += std::abs(img.rgba[i] - plain.rgba[i]);
  }
  EXPECT_GT(sum, 1.0);
  EXPECT_GT(diff, 0.1 * sum);  // the cut shows
}

#if defined(VOLREN_CLI_PATH)
TEST(ClippingCli, FlagsAddClipObjectsToEveryPass) {
  test::ScratchDir dir;
  dir.write("cube.json", R"({
    "image": {"width": 5, "height": 5},
    "camera": {"distance": 40, "focal_length": 30},
    "volumes": {"fog": {"constant": 0.5}},
    "passes": [{"emission": "fog", "absorption": "fog", "opacity_threshold": 1, "step": 0.001}]
  })");
  const std::string scene = test::shell_quote((dir.path() / "cube.json").string());
  const std::string out = test::shell_quote((dir.path() / "c.npy").string());
  const test::CliRun r = test::run_cli(
      dir,
      "render " + scene + " -o " + out +
          " --backend cpu --clip-plane 0 0 1 0 --clip-box 0 0 0 1 1 1.5 --clip-plane 0 0 -1 -0.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // z >= 0, z <= 0.5 and |z| <= 0.75: the chord from 0 to 0.5.
  const Image img = read_npy(dir.path() / "c.npy");
  EXPECT_NEAR(img.pixel(2, 2)[3], 1.0 - std::exp(-0.5 * 0.5), 1.5 * 0.5 * 1e-3);
  const test::CliRun bad =
      test::run_cli(dir, "render " + scene + " -o " + out +
                             " --backend cpu --clip-plane 1 0 0 0 --clip-plane 0 0 0 1");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--clip-plane: #2 normal: must not be zero"), std::string::npos)
      << bad.err;
}
#endif

}  // namespace
}  // namespace volren
