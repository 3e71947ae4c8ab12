// Animation: keyframe interpolation (lerp, quaternion slerp, per-frame rotation) against values
// worked out by hand, the output post-processing of SPEC §9 on known pixels, and the scene-file
// keys for masks, animation and output with the key paths of their errors.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "support/scratch_dir.hpp"
#include "volren/animation.hpp"
#include "volren/error.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"

namespace {

using volren::Animation;
using volren::Camera;
using volren::Error;
using volren::ErrorCategory;
using volren::Image;
using volren::Key;
using volren::Mat3;
using volren::Vec3;

constexpr double kPi = std::numbers::pi;

// R about z by `deg`, written out (not through the library's rotation_z).
Mat3 rz(double deg) {
  const double c = std::cos(deg * kPi / 180.0), s = std::sin(deg * kPi / 180.0);
  Mat3 m;
  m.m[0][0] = static_cast<float>(c);
  m.m[0][1] = static_cast<float>(-s);
  m.m[1][0] = static_cast<float>(s);
  m.m[1][1] = static_cast<float>(c);
  return m;
}

void expect_mat_near(const Mat3& a, const Mat3& b, double tol, const std::string& what) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(a.m[i][j], b.m[i][j], tol) << what << " [" << i << j << "]";
  }
}

// Row-major product in double of the float matrices.
Mat3 mul(const Mat3& a, const Mat3& b) {
  Mat3 r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double s = 0.0;
      for (int k = 0; k < 3; ++k) s += static_cast<double>(a.m[i][k]) * b.m[k][j];
      r.m[i][j] = static_cast<float>(s);
    }
  }
  return r;
}

TEST(Interpolate, FloatTrackIsLinearHeldOutsideAndExactAtKeys) {
  const std::vector<Key<float>> keys{{10, 2.0f}, {20, 4.0f}, {40, 0.1f}};
  EXPECT_EQ(volren::interpolate(keys, 0, 9.0f), 2.0f);  // before the first key: held
  EXPECT_EQ(volren::interpolate(keys, 10, 9.0f), 2.0f);
  EXPECT_FLOAT_EQ(volren::interpolate(keys, 15, 9.0f), 3.0f);
  EXPECT_EQ(volren::interpolate(keys, 20, 9.0f), 4.0f);
  EXPECT_FLOAT_EQ(volren::interpolate(keys, 30, 9.0f), 2.05f);  // halfway from 4 to 0.1
  EXPECT_FLOAT_EQ(volren::interpolate(keys, 35, 9.0f), 4.0f + 0.75f * (0.1f - 4.0f));
  EXPECT_EQ(volren::interpolate(keys, 40, 9.0f), 0.1f);  // exact, not 4 + 1*(0.1 - 4)
  EXPECT_EQ(volren::interpolate(keys, 99, 9.0f), 0.1f);
  EXPECT_EQ(volren::interpolate(std::vector<Key<float>>{}, 5, 9.0f), 9.0f);
  EXPECT_EQ(volren::interpolate(std::vector<Key<float>>{{3, 7.0f}}, 100, 9.0f), 7.0f);
}

TEST(Interpolate, ColourTrack) {
  const std::vector<Key<Vec3>> keys{{0, {1, 0, 0}}, {4, {0, 1, 0.5f}}};
  const Vec3 c = volren::interpolate(keys, 1, Vec3{});
  EXPECT_FLOAT_EQ(c.x, 0.75f);
  EXPECT_FLOAT_EQ(c.y, 0.25f);
  EXPECT_FLOAT_EQ(c.z, 0.125f);
  EXPECT_EQ(volren::interpolate(keys, 4, Vec3{}), (Vec3{0, 1, 0.5f}));
}

TEST(Quaternion, MatrixRoundTripAndRejection) {
  Camera c;
  c.rotate(90, 0, 0).rotate(-15, 15, 15);
  expect_mat_near(volren::matrix_from_quat(volren::quat_from_matrix(c.rotation)), c.rotation, 1e-6,
                  "round trip");
  // 180 degrees about x: the w = 0 branch of the conversion.
  Mat3 flip;
  flip.m[1][1] = -1;
  flip.m[2][2] = -1;
  const volren::Quat q = volren::quat_from_matrix(flip);
  EXPECT_NEAR(std::abs(q.x), 1.0, 1e-12);
  EXPECT_NEAR(q.w, 0.0, 1e-12);
  expect_mat_near(volren::matrix_from_quat(q), flip, 1e-6, "flip");

  Mat3 mirror;
  mirror.m[0][0] = -1;
  EXPECT_THROW(volren::quat_from_matrix(mirror), Error);
  Mat3 skew;
  skew.m[0][1] = 0.5f;
  EXPECT_THROW(volren::quat_from_matrix(skew), Error);
}

TEST(Quaternion, SlerpAgainstHandValues) {
  const volren::Quat id{};
  const volren::Quat q90 = volren::quat_from_matrix(rz(90));  // (cos 45, 0, 0, sin 45)
  EXPECT_NEAR(q90.w, std::sqrt(0.5), 1e-7);
  EXPECT_NEAR(q90.z, std::sqrt(0.5), 1e-7);
  // A third of the way from 0 to 90 degrees about z is 30 degrees: (cos 15, 0, 0, sin 15).
  const volren::Quat third = volren::slerp(id, q90, 1.0 / 3.0);
  EXPECT_NEAR(third.w, std::cos(15.0 * kPi / 180.0), 1e-7);
  EXPECT_NEAR(third.z, std::sin(15.0 * kPi / 180.0), 1e-7);
  expect_mat_near(volren::matrix_from_quat(volren::slerp(id, q90, 0.5)), rz(45), 1e-6, "45");
  // Shorter arc: from 0 to 350 degrees (= -10) the halfway rotation is -5, not 175.
  expect_mat_near(
      volren::matrix_from_quat(volren::slerp(id, volren::quat_from_matrix(rz(350)), 0.5)), rz(-5),
      1e-6, "shorter arc");
  // -q is the same rotation.
  const volren::Quat neg{-q90.w, -q90.x, -q90.y, -q90.z};
  expect_mat_near(volren::matrix_from_quat(volren::slerp(id, neg, 0.5)), rz(45), 1e-6, "-q");
}

TEST(Quaternion, RotationPowerMatchesTheTotalAngle) {
  // 240 steps of 5 degrees about z: 1200 = 3 * 360 + 120 degrees.
  expect_mat_near(volren::rotation_power(rz(5), 240), rz(120), 2e-6, "5^240");
  expect_mat_near(volren::rotation_power(rz(30), 0.5), rz(15), 1e-6, "sqrt");
  expect_mat_near(volren::rotation_power(Mat3::identity(), 17), Mat3::identity(), 0, "identity");
}

TEST(Interpolate, RotationTrackSlerpsAndKeysAreExact) {
  const std::vector<Key<Mat3>> keys{{0, Mat3::identity()}, {10, rz(90)}, {20, rz(-90)}};
  expect_mat_near(volren::interpolate(keys, 5, Mat3{}), rz(45), 1e-6, "frame 5");
  // 90 -> -90 is 180 degrees either way; the shorter-arc rule must still give a rotation
  // 90 degrees from both ends at the midpoint: 0 or 180 about z.
  const Mat3 mid = volren::interpolate(keys, 15, Mat3{});
  EXPECT_NEAR(std::abs(mid.m[0][0]), 1.0, 1e-6);
  EXPECT_NEAR(mid.m[2][2], 1.0, 1e-6);
  const Mat3 at = volren::interpolate(keys, 10, Mat3{});
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(at.m[i][j], rz(90).m[i][j]);
}

TEST(AnimateCamera, PerFrameRotationDistanceAndFocalLength) {
  Camera base;
  base.rotate(90, 0, 0).rotate(-15, 15, 15);
  Animation a;
  a.frames = 240;
  a.rotate_per_frame = {0, 5, 0};
  a.camera.distance = {{0, 6.0f}, {100, 8.0f}};
  a.camera.focal_length = {{50, 3.0f}, {150, 2.0f}};

  // Frame 18: R * Ry(90) with Ry(90) = [0 0 1; 0 1 0; -1 0 0] (SPEC §14's rotate(0, b, 0)).
  Mat3 ry90;
  ry90.m[0][0] = 0;
  ry90.m[0][2] = 1;
  ry90.m[2][0] = -1;
  ry90.m[2][2] = 0;
  const Camera c18 = volren::animate_camera(base, a, 18);
  expect_mat_near(c18.rotation, mul(base.rotation, ry90), 2e-6, "frame 18");
  EXPECT_FLOAT_EQ(c18.distance, 6.0f + 0.18f * 2.0f);
  EXPECT_FLOAT_EQ(c18.focal_length, 3.0f);  // held before its first key

  const Camera c0 = volren::animate_camera(base, a, 0);
  expect_mat_near(c0.rotation, base.rotation, 1e-6, "frame 0");
  EXPECT_EQ(c0.distance, 6.0f);
  // 1200 degrees after 240 frames: R * Ry(120).
  const double c = std::cos(120 * kPi / 180), s = std::sin(120 * kPi / 180);
  Mat3 ry120;
  ry120.m[0][0] = static_cast<float>(c);
  ry120.m[0][2] = static_cast<float>(s);
  ry120.m[2][0] = static_cast<float>(-s);
  ry120.m[2][2] = static_cast<float>(c);
  const Camera c240 = volren::animate_camera(base, a, 240);
  expect_mat_near(c240.rotation, mul(base.rotation, ry120), 5e-6, "frame 240");
  EXPECT_FLOAT_EQ(volren::animate_camera(base, a, 100).focal_length, 2.5f);
  EXPECT_NO_THROW(c240.validate());

  // Keyed rotation, then the per-frame turn on top: frame 5 is Rz(45) * Ry(25) about z first.
  Animation k;
  k.frames = 11;
  k.rotate_per_frame = {0, 0, 2};
  k.camera.rotation = {{0, Mat3::identity()}, {10, rz(90)}};
  expect_mat_near(volren::animate_camera(base, k, 5).rotation, rz(55), 1e-6, "keyed + turn");
}

TEST(AnimatePasses, KeyedFactorsColourThresholdAndMaskFactors) {
  volren::Pass p;
  p.emission = volren::Volume::constant(1.0f);
  p.absorption = p.emission;
  p.factors = {2.0f, 3.0f, 4.0f};
  p.masks.push_back({volren::Mask::threshold(volren::Volume::constant(1.0f), 0.5f), {}});
  volren::Pass q = p;
  q.masks.clear();
  const std::vector<volren::Pass> passes{p, q};

  Animation a;
  a.frames = 240;
  a.passes.resize(1);
  a.passes[0].mask_emission = {{29, 1.0f}, {209, 0.2f}};
  a.passes[0].opacity_threshold = {{0, 0.95f}, {100, 0.5f}};
  a.passes[0].color = {{0, {1, 1, 1}}, {200, {0, 1, 0}}};
  a.passes[0].absorption = {{10, 1.0f}};
  ASSERT_NO_THROW(volren::validate_animation(a, passes));

  const auto at = [&](int f) { return volren::animate_passes(passes, a, f); };
  EXPECT_EQ(at(0)[0].masks[0].factors.emission, 1.0f);
  EXPECT_EQ(at(29)[0].masks[0].factors.emission, 1.0f);
  EXPECT_FLOAT_EQ(at(119)[0].masks[0].factors.emission, 0.6f);  // 1 + (90/180)(0.2 - 1)
  EXPECT_EQ(at(209)[0].masks[0].factors.emission, 0.2f);
  EXPECT_EQ(at(239)[0].masks[0].factors.emission, 0.2f);
  EXPECT_EQ(at(119)[0].masks[0].factors.absorption, 1.0f);  // not keyed
  EXPECT_FLOAT_EQ(at(50)[0].opacity_threshold, 0.725f);
  EXPECT_FLOAT_EQ(at(50)[0].color.x, 0.75f);
  EXPECT_EQ(at(50)[0].factors.emission, 2.0f);  // not keyed: the pass's own value
  EXPECT_EQ(at(50)[0].factors.absorption, 1.0f);
  EXPECT_EQ(at(50)[0].factors.reflection, 4.0f);
  EXPECT_TRUE(at(50)[0].emission->same_as(*p.emission));  // no volume data is copied
  EXPECT_EQ(at(50)[1].factors.absorption, 3.0f);          // the second pass has no track

  Animation bad = a;
  bad.passes[0].opacity_threshold = {{0, 0.0f}};
  EXPECT_THROW(volren::validate_animation(bad, passes), Error);
  bad = a;
  bad.passes[0].mask_emission = {{30, 1.0f}, {30, 0.5f}};
  try {
    volren::validate_animation(bad, passes);
    ADD_FAILURE() << "repeated key frame accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.argument(), "animation.passes[0].mask_emission[1].frame");
  }
  bad = a;
  bad.passes[0].emission = {{240, 1.0f}};
  EXPECT_THROW(volren::validate_animation(bad, passes), Error);
  bad = a;
  bad.passes.resize(2);
  bad.passes[1].mask_emission = {{0, 1.0f}};  // passes[1] has no mask
  EXPECT_THROW(volren::validate_animation(bad, passes), Error);
  bad = a;
  bad.passes.resize(3);
  EXPECT_THROW(volren::validate_animation(bad, passes), Error);
  bad = a;
  bad.fps = 0.0;
  EXPECT_THROW(volren::validate_animation(bad, passes), Error);
}

// --- output post-processing ---

Image pixels(std::vector<std::vector<float>> rgb) {
  Image img(static_cast<int>(rgb.size()), 1);
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    for (int c = 0; c < 3; ++c) img.rgba[4 * i + c] = rgb[i][c];
    img.rgba[4 * i + 3] = 0.5f;
  }
  return img;
}

TEST(OutputOptions, SequenceNormalizationSqrtComplementOnKnownValues) {
  const Image a = pixels({{0.0f, 1.0f, 2.0f}});
  const Image b = pixels({{4.0f, 0.5f, 3.0f}});
  volren::ColorRange range;
  range.extend(a);
  range.extend(b);
  EXPECT_EQ(range.min, 0.0f);
  EXPECT_EQ(range.max, 4.0f);

  volren::OutputOptions paper{volren::Normalization::sequence, 0.5, true, {}, {}};
  const Image fa = volren::finish_frame(a, paper, range);
  // x/4, sqrt, 1 - : 0 -> 1; 1 -> 1 - 0.5; 2 -> 1 - sqrt(0.5).
  EXPECT_FLOAT_EQ(fa.rgba[0], 1.0f);
  EXPECT_FLOAT_EQ(fa.rgba[1], 0.5f);
  EXPECT_NEAR(fa.rgba[2], 1.0 - std::sqrt(0.5), 1e-7);
  EXPECT_EQ(fa.rgba[3], 0.5f);  // alpha untouched
  const Image fb = volren::finish_frame(b, paper, range);
  EXPECT_FLOAT_EQ(fb.rgba[0], 0.0f);
  EXPECT_NEAR(fb.rgba[1], 1.0 - std::sqrt(0.125), 1e-7);
  EXPECT_NEAR(fb.rgba[2], 1.0 - std::sqrt(0.75), 1e-7);

  // Per image instead: b's own max is 4, a's is 2.
  volren::OutputOptions per_image{volren::Normalization::image, 1.0, false, {}, {}};
  EXPECT_FLOAT_EQ(volren::finish_frame(a, per_image).rgba[1], 0.5f);
  // none + complement: 1 - x as rendered; gamma 2 squares.
  volren::OutputOptions raw{volren::Normalization::none, 2.0, true, {}, {}};
  const Image fr = volren::finish_frame(pixels({{0.5f, 0.25f, 1.0f}}), raw);
  EXPECT_FLOAT_EQ(fr.rgba[0], 0.75f);
  EXPECT_FLOAT_EQ(fr.rgba[1], 1.0f - 0.0625f);
  EXPECT_FLOAT_EQ(fr.rgba[2], 0.0f);

  // A negative minimum shifts: (x - m)/(M - m) with m = -1, M = 3.
  volren::ColorRange shifted;
  shifted.extend(pixels({{-1.0f, 0.0f, 3.0f}}));
  const Image n = volren::normalize_with_range(pixels({{1.0f, -1.0f, 3.0f}}), shifted);
  EXPECT_FLOAT_EQ(n.rgba[0], 0.5f);
  EXPECT_FLOAT_EQ(n.rgba[1], 0.0f);
  EXPECT_FLOAT_EQ(n.rgba[2], 1.0f);
  // M == m: zeros, never NaN.
  volren::ColorRange flat;
  flat.extend(pixels({{2.0f, 2.0f, 2.0f}}));
  EXPECT_EQ(volren::normalize_with_range(pixels({{2.0f, 2.0f, 2.0f}}), flat).rgba[0], 0.0f);

  // An empty range for sequence normalization is a caller error, as are NaN colours.
  EXPECT_THROW(volren::finish_frame(a, paper, volren::ColorRange{}), Error);
  volren::ColorRange r;
  EXPECT_THROW(r.extend(pixels({{NAN, 0.0f, 0.0f}})), Error);
}

// --- scene files ---

using volren::test::ScratchDir;

std::string scene_json(const std::string& extra, const std::string& pass_extra = "") {
  return R"({
    "image": {"width": 8, "height": 6}, "backend": "cpu",
    "volumes": {"v": {"constant": 1.0}, "w": {"constant": 0.25}},
    "masks": {
      "a": {"threshold": {"volume": "v", "above": 0.5}},
      "b": {"threshold": {"volume": "w"}},
      "ab": {"subtract": ["a", "b"]},
      "fade": {"union": ["ab", {"half_space": {"axis": "y", "side": "-", "at": 0.5}}]}
    },
    "passes": [{"emission": "v", "absorption": "v")" +
         pass_extra + R"(}, {"emission": "w", "absorption": "w"}])" + extra + "}";
}

void expect_error_at(const std::string& json, const std::string& path, const std::string& part) {
  try {
    (void)volren::parse_scene(json, ".");
    ADD_FAILURE() << "no error; expected one at " << path;
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::invalid_argument);
    EXPECT_EQ(e.argument(), path) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(SceneAnimation, KeysFillTracksMasksAndOutput) {
  const std::string json =
      scene_json(R"(,
    "animation": {"frames": 240, "fps": 30, "rotate_per_frame": [0, 5, 0],
      "keyframes": [
        {"frame": 29, "passes": [{"mask_factors": {"emission": 1.0}, "color": [1, 1, 1]}]},
        {"frame": 209, "passes": [{"mask_factors": {"emission": 0.2}}, {"factors": {"absorption": 2}}]}],
      "camera_keyframes": [{"frame": 0, "distance": 6}, {"frame": 100, "distance": 8,
                            "rotate": [[0, 0, 90]], "focal_length": 2}]},
    "output": {"normalize": "sequence", "sqrt": true, "complement": true, "fps": 12,
               "png_frames": [0, 239]})",
                 R"(, "mask": {"mask": "fade", "factors": {"emission": 0.5}})");
  const volren::Scene s = volren::parse_scene(json, ".");
  ASSERT_TRUE(s.animation.has_value());
  const Animation& a = *s.animation;
  EXPECT_EQ(a.frames, 240);
  EXPECT_EQ(a.fps, 30.0);
  EXPECT_EQ(a.rotate_per_frame, (Vec3{0, 5, 0}));
  ASSERT_EQ(a.passes.size(), 2u);
  ASSERT_EQ(a.passes[0].mask_emission.size(), 2u);
  EXPECT_EQ(a.passes[0].mask_emission[1].frame, 209);
  EXPECT_FLOAT_EQ(a.passes[0].mask_emission[1].value, 0.2f);
  EXPECT_EQ(a.passes[0].color.size(), 1u);
  EXPECT_TRUE(a.passes[0].emission.empty());
  ASSERT_EQ(a.passes[1].absorption.size(), 1u);
  EXPECT_EQ(a.camera.distance.size(), 2u);
  ASSERT_EQ(a.camera.rotation.size(), 1u);
  expect_mat_near(a.camera.rotation[0].value, rz(90), 1e-6, "camera key");
  ASSERT_EQ(a.camera.focal_length.size(), 1u);

  EXPECT_EQ(s.output.normalize, volren::Normalization::sequence);
  EXPECT_EQ(s.output.gamma, 0.5);
  EXPECT_TRUE(s.output.complement);
  EXPECT_EQ(s.output.fps, 12.0);
  EXPECT_EQ(s.output.png_frames, (std::vector<int>{0, 239}));

  // fade = union(subtract(a, b), half): three leaves in postfix order.
  ASSERT_EQ(s.masks.size(), 4u);
  ASSERT_EQ(s.passes[0].masks.size(), 1u);
  const volren::Mask& m = s.passes[0].masks[0].mask;
  ASSERT_EQ(m.leaves().size(), 3u);
  EXPECT_EQ(m.program(),
            (std::vector<int>{0, 1, volren::Mask::kSubtract, 2, volren::Mask::kUnite}));
  EXPECT_TRUE(m.leaves()[0].volume.same_as(s.volumes.at("v")));
  EXPECT_FLOAT_EQ(m.leaves()[1].threshold, 0.5f);  // default "above"
  // The half-space "-" at y = 0.5 (box units): inside where q_y < 0.75, i.e. ramp 1 - q > 0.25.
  EXPECT_EQ(m.leaves()[2].volume.dims(), (volren::Dims{1, 256, 1}));
  EXPECT_FLOAT_EQ(m.leaves()[2].threshold, 0.25f);
  EXPECT_FLOAT_EQ(s.passes[0].masks[0].factors.emission, 0.5f);
  EXPECT_EQ(s.passes[0].masks[0].factors.absorption, 1.0f);
  EXPECT_TRUE(s.passes[1].masks.empty());

  // Without "output", an animated scene normalizes as a sequence and a still per image.
  EXPECT_EQ(
      volren::parse_scene(scene_json(R"(, "animation": {"frames": 2})"), ".").output.normalize,
      volren::Normalization::sequence);
  EXPECT_EQ(volren::parse_scene(scene_json(""), ".").output.normalize,
            volren::Normalization::image);
}

TEST(SceneAnimation, ErrorsNameTheKeyPath) {
  expect_error_at(scene_json(R"(, "animation": {"frames": 10, "spin": 1})"), "animation.spin",
                  "unknown key");
  expect_error_at(scene_json(R"(, "animation": {"fps": 10})"), "animation.frames", "missing");
  expect_error_at(scene_json(R"(, "animation": {"frames": 10, "keyframes": [
      {"frame": 5, "passes": []}, {"frame": 5, "passes": []}]})"),
                  "animation.keyframes[1].frame", "increasing");
  expect_error_at(scene_json(R"(, "animation": {"frames": 10, "keyframes": [
      {"frame": 10, "passes": []}]})"),
                  "animation.keyframes[0].frame", "0-based");
  expect_error_at(scene_json(R"(, "animation": {"frames": 10, "keyframes": [
      {"frame": 1, "passes": [{"mask_factors": {"emission": 0}}]}]})"),
                  "animation.keyframes[0].passes[0].mask_factors", "no \"mask\"");
  expect_error_at(scene_json(R"(, "animation": {"frames": 10, "keyframes": [
      {"frame": 1, "passes": [{}, {}, {}]}]})"),
                  "animation.keyframes[0].passes", "2 passes");
  expect_error_at(scene_json(R"(, "animation": {"frames": 10, "keyframes": [
      {"frame": 1, "passes": [{"opacity_threshold": 1.5}]}]})"),
                  "animation.keyframes[0].passes[0].opacity_threshold", "(0, 1]");
  expect_error_at(scene_json(R"(, "animation": {"frames": 10, "camera_keyframes": [
      {"frame": 1, "focal_length": -1}]})"),
                  "animation.camera_keyframes[0].focal_length", "> 0");
  expect_error_at(scene_json(R"(, "output": {"sqrt": true, "gamma": 0.5})"), "output.gamma",
                  "either");
  expect_error_at(scene_json(R"(, "output": {"normalize": "movie"})"), "output.normalize",
                  "sequence");
  expect_error_at(scene_json(R"(, "output": {"png_frames": [0]})"), "output.png_frames[0]",
                  "animation");
  expect_error_at(scene_json(R"(, "animation": {"frames": 3}, "output": {"png_frames": [1, 3]})"),
                  "output.png_frames[1]", "< animation.frames");
  expect_error_at(scene_json("", R"(, "mask": {"mask": "nope"})"), "passes[0].mask.mask",
                  "unknown mask");
  expect_error_at(scene_json("", R"(, "mask": {"mask": "fade", "factors": {"emision": 1}})"),
                  "passes[0].mask.factors.emision", "unknown key");
  expect_error_at(scene_json("", R"(, "mask": {"mask": {"threshold": {"volume": "zz"}}})"),
                  "passes[0].mask.mask.threshold.volume", "unknown volume");
  expect_error_at(scene_json(R"(, "variants": {"big": 3})"), "variants.big", "object");
}

TEST(SceneAnimation, MaskDefinitionErrors) {
  const auto with_masks = [](const std::string& masks) {
    return R"({"image": {"width": 4, "height": 4}, "volumes": {"v": {"constant": 1}},
      "masks": )" +
           masks + R"(, "passes": [{"emission": "v", "absorption": "v"}]})";
  };
  expect_error_at(with_masks(R"({"m": {"union": ["m", "m"]}})"), "masks.m.union[0]", "itself");
  expect_error_at(with_masks(R"({"m": {"union": ["x", "y"]}})"), "masks.m.union[0]",
                  "unknown mask");
  expect_error_at(with_masks(R"({"m": {"union": [{"threshold": {"volume": "v"}}]}})"),
                  "masks.m.union", "at least 2");
  expect_error_at(with_masks(R"({"m": {"threshold": {"volume": "v"}, "union": []}})"), "masks.m",
                  "exactly one");
  expect_error_at(with_masks(R"({"m": {"half_space": {"axis": "w"}}})"), "masks.m.half_space.axis",
                  "\"x\"");
  expect_error_at(with_masks(R"({"m": {"half_space": {"axis": "x", "at": 2}}})"),
                  "masks.m.half_space.at", "[-1, 1]");
  expect_error_at(with_masks(R"({"m": {"intersect": [
      {"threshold": {"volume": "v"}}, {"threshold": {"volume": "v"}}, {"threshold": {"volume": "v"}},
      {"threshold": {"volume": "v"}}, {"threshold": {"volume": "v"}}]}})"),
                  "masks.m.intersect", "at most 4");
}

// The half-space ramp end to end: a constant cube seen along +z with emission 0 inside
// "x > 0". Every ray right of the centre column stays in x > 0 (x has the sign of u along the
// ray), so those pixels lose their colour and keep their alpha; the left half is unchanged.
TEST(SceneAnimation, HalfSpaceMaskCutsTheImageAtTheCentre) {
  const std::string base = R"({"image": {"width": 16, "height": 8}, "backend": "cpu",
    "volumes": {"v": {"constant": 1.0}},
    "masks": {"right": {"half_space": {"axis": "x", "side": "+"}}},
    "passes": [{"emission": "v", "absorption": "v")";
  const volren::Scene plain = volren::parse_scene(base + "}]}", ".");
  const volren::Scene masked = volren::parse_scene(
      base + R"(, "mask": {"mask": "right", "factors": {"emission": 0}}}]})", ".");
  volren::Renderer renderer({volren::Backend::cpu, 2, 0});
  const Image a = renderer.render(plain.passes, plain.camera, 16, 8);
  const Image b = renderer.render(masked.passes, masked.camera, 16, 8);
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 16; ++x) {
      const float* p = a.pixel(x, y);
      const float* q = b.pixel(x, y);
      // Equal up to float rounding: without the mask the constant cube is one
      // uniform cell, composited in closed form; with it, sample by sample.
      EXPECT_NEAR(q[3], p[3], 1e-5f) << x << "," << y;
      if (p[3] == 0.0f) continue;
      for (int c = 0; c < 3; ++c) {
        if (x < 8) {
          EXPECT_NEAR(q[c], p[c], 1e-5f * p[c]) << x << "," << y;
        } else {
          EXPECT_EQ(q[c], 0.0f) << x << "," << y;
        }
      }
    }
  }
  EXPECT_GT(a.pixel(10, 4)[0], 0.0f);  // there was colour to remove
}

}  // namespace
