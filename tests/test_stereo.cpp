// Off-axis stereo (SPEC §8): delta against hand-computed values, the eye images against the
// float64 reference rendered at (W + delta) x H with the eye at -b / +b and cropped by hand, the
// anaglyph's channel sources and the side-by-side layout, and the scene-file key.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "support/reference.hpp"
#include "volren/error.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"
#include "volren/stereo.hpp"

namespace {

using volren::Camera;
using volren::Error;
using volren::Image;
using volren::Pass;

TEST(StereoDelta, HandValues) {
  // delta = round(b W / (2 f tan(phi/2))), phi = 2 atan(1/f), b = c/2: tan(phi/2) = 1/f, so
  // delta = round(c W / 4) whatever f is.
  EXPECT_EQ(volren::stereo_delta(0.06f, 3.0f, 800), 12);  // 0.03 * 800 / 2
  EXPECT_EQ(volren::stereo_delta(0.06f, 1.5f, 800), 12);
  EXPECT_EQ(volren::stereo_delta(0.26f, 3.0f, 50), 3);   // 3.25
  EXPECT_EQ(volren::stereo_delta(0.1f, 0.5f, 401), 10);  // 10.025
  EXPECT_EQ(volren::stereo_delta(0.3f, 3.0f, 30), 2);    // 2.25
  EXPECT_EQ(volren::stereo_delta(0.0f, 3.0f, 800), 0);
  EXPECT_THROW(volren::stereo_delta(-0.1f, 3.0f, 800), Error);
  EXPECT_THROW(volren::stereo_delta(0.1f, 0.0f, 800), Error);
  EXPECT_THROW(volren::stereo_delta(0.1f, 3.0f, 0), Error);
  EXPECT_THROW(volren::stereo_delta(NAN, 3.0f, 8), Error);
}

// A volume without mirror symmetry, so the two eyes see different images.
Pass asymmetric_pass() {
  std::vector<float> v;
  const volren::Dims d{6, 5, 4};
  for (std::size_t k = 0; k < d.z; ++k)
    for (std::size_t j = 0; j < d.y; ++j)
      for (std::size_t i = 0; i < d.x; ++i)
        v.push_back(0.05f + 0.15f * static_cast<float>(i * i) / 25.0f +
                    0.1f * static_cast<float>(j + k) / 7.0f);
  Pass p;
  p.emission = volren::Volume::from_vector(d, std::move(v));
  p.absorption = p.emission;
  p.color = {1.0f, 0.6f, 0.3f};
  p.factors = {3.0f, 2.0f, 1.0f};
  return p;
}

// Columns [x0, x0 + w) of a reference image `full` of width `full_w`.
std::vector<double> crop(const std::vector<double>& full, int full_w, int h, int x0, int w) {
  std::vector<double> out;
  for (int y = 0; y < h; ++y)
    for (int x = x0; x < x0 + w; ++x)
      for (int c = 0; c < 4; ++c)
        out.push_back(full[(static_cast<std::size_t>(y) * full_w + x) * 4 + c]);
  return out;
}

TEST(Stereo, EyeImagesAreCropsOfTheOffsetRendersAndChannelsComeFromTheRightEye) {
  const std::vector<Pass> passes{asymmetric_pass()};
  Camera camera;
  camera.rotate(20, -30, 10);
  camera.distance = 4.0f;
  camera.focal_length = 2.0f;
  const int w = 50, h = 30;
  const float c_total = 0.26f;  // b = 0.13, delta = round(0.13 * 50 / 2) = 3
  const int delta = 3;
  ASSERT_EQ(volren::stereo_delta(c_total, camera.focal_length, w), delta);

  volren::Renderer renderer({volren::Backend::cpu, 2, 0});
  const volren::StereoPair pair =
      volren::render_stereo_pair(renderer, passes, camera, w, h, c_total);
  ASSERT_EQ(pair.left.width, w);
  ASSERT_EQ(pair.left.height, h);
  ASSERT_EQ(pair.right.width, w);

  Camera left = camera, right = camera;
  left.x_offset = -0.13f;
  right.x_offset = 0.13f;
  const std::vector<double> left_full = volren::test::reference_render(passes, left, w + delta, h);
  const std::vector<double> right_full =
      volren::test::reference_render(passes, right, w + delta, h);
  EXPECT_LT(volren::test::relative_l2(pair.left, crop(left_full, w + delta, h, delta, w)), 1e-4);
  EXPECT_LT(volren::test::relative_l2(pair.right, crop(right_full, w + delta, h, 0, w)), 1e-4);
  // The other crop (or the other eye) is measurably wrong, so the checks above can fail.
  EXPECT_GT(volren::test::relative_l2(pair.left, crop(left_full, w + delta, h, 0, w)), 1e-2);
  EXPECT_GT(volren::test::relative_l2(pair.right, crop(left_full, w + delta, h, delta, w)), 1e-2);

  const Image anaglyph = volren::compose_stereo(pair, volren::StereoMode::anaglyph);
  ASSERT_EQ(anaglyph.width, w);
  ASSERT_EQ(anaglyph.height, h);
  int red_differs = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float* a = anaglyph.pixel(x, y);
      const float* l = pair.left.pixel(x, y);
      const float* r = pair.right.pixel(x, y);
      EXPECT_EQ(a[0], l[0]);
      EXPECT_EQ(a[1], r[1]);
      EXPECT_EQ(a[2], r[2]);
      EXPECT_FLOAT_EQ(a[3], 0.5f * (l[3] + r[3]));
      red_differs += l[0] != r[0] ? 1 : 0;
    }
  }
  EXPECT_GT(red_differs, w * h / 10);

  const Image sbs = volren::compose_stereo(pair, volren::StereoMode::side_by_side);
  ASSERT_EQ(sbs.width, 2 * w);
  ASSERT_EQ(sbs.height, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 4; ++c) {
        EXPECT_EQ(sbs.pixel(x, y)[c], pair.left.pixel(x, y)[c]);
        EXPECT_EQ(sbs.pixel(w + x, y)[c], pair.right.pixel(x, y)[c]);
      }
    }
  }

  // render_stereo is the composition of the two.
  const Image direct = volren::render_stereo(renderer, passes, camera, w, h,
                                             {volren::StereoMode::anaglyph, c_total});
  EXPECT_EQ(direct.rgba, anaglyph.rgba);
}

TEST(Stereo, ZeroOffsetGivesTwoEqualEyesAndBadPairsAreRejected) {
  const std::vector<Pass> passes{asymmetric_pass()};
  volren::Renderer renderer({volren::Backend::cpu, 1, 0});
  const volren::StereoPair same =
      volren::render_stereo_pair(renderer, passes, Camera{}, 9, 7, 0.0f);
  EXPECT_EQ(same.left.rgba, same.right.rgba);
  EXPECT_EQ(same.left.rgba, renderer.render(passes, Camera{}, 9, 7).rgba);

  volren::StereoPair bad{Image(4, 3), Image(5, 3)};
  EXPECT_THROW(volren::compose_stereo(bad, volren::StereoMode::anaglyph), Error);
  EXPECT_THROW(volren::render_stereo_pair(renderer, passes, Camera{}, 0, 7, 0.1f), Error);
}

TEST(StereoScene, KeyIsParsedAndChecked) {
  const auto scene = [](const std::string& extra, const std::string& camera = "{}") {
    return R"({"image": {"width": 8, "height": 6}, "camera": )" + camera +
           R"(, "volumes": {"v": {"constant": 1}},
      "passes": [{"emission": "v", "absorption": "v"}])" +
           extra + "}";
  };
  const volren::Scene s =
      volren::parse_scene(scene(R"(, "stereo": {"mode": "side_by_side", "x_offset": 0.1})"), ".");
  ASSERT_TRUE(s.stereo.has_value());
  EXPECT_EQ(s.stereo->mode, volren::StereoMode::side_by_side);
  EXPECT_FLOAT_EQ(s.stereo->x_offset, 0.1f);
  const volren::Scene d = volren::parse_scene(scene(R"(, "stereo": {})"), ".");
  ASSERT_TRUE(d.stereo.has_value());
  EXPECT_EQ(d.stereo->mode, volren::StereoMode::anaglyph);
  EXPECT_FLOAT_EQ(d.stereo->x_offset, 0.06f);
  EXPECT_FALSE(volren::parse_scene(scene(""), ".").stereo.has_value());

  const auto expect_error_at = [](const std::string& json, const std::string& path) {
    try {
      (void)volren::parse_scene(json, ".");
      ADD_FAILURE() << "accepted; expected an error at " << path;
    } catch (const Error& e) {
      EXPECT_EQ(e.argument(), path) << e.what();
    }
  };
  expect_error_at(scene(R"(, "stereo": {"mode": "toe_in"})"), "stereo.mode");
  expect_error_at(scene(R"(, "stereo": {"x_offset": -0.1})"), "stereo.x_offset");
  expect_error_at(scene(R"(, "stereo": {"eyes": 2})"), "stereo.eyes");
  expect_error_at(scene(R"(, "stereo": {})", R"({"x_offset": 0.1})"), "camera.x_offset");
}

}  // namespace
