// Scene files read once (SceneFile) and written back (scene_to_json, save_scene): variants,
// the new keys (camera.rotation, keyframe rotation), floats that read back as the same bits,
// one hand-checked output, and parse -> write -> parse round trips of every example and of a
// few hundred random scenes, compared field by field (tests/support/scene_compare.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "io/json_text.hpp"
#include "support/scene_compare.hpp"
#include "support/scratch_dir.hpp"
#include "volren/error.hpp"
#include "volren/formats.hpp"
#include "volren/io.hpp"
#include "volren/scene.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using volren::Error;
using volren::ErrorCategory;
using volren::Scene;
using volren::SceneFile;
using volren::test::scene_difference;
using volren::test::ScratchDir;

std::uint32_t bits(float v) { return std::bit_cast<std::uint32_t>(v); }

/// Expects `f` to throw volren::Error of `category` whose argument is `argument` and whose
/// message contains `part`.
template <class F>
void expect_error(F&& f, ErrorCategory category, const std::string& argument,
                  const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no error; expected " << argument << ": ..." << part;
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), category) << e.what();
    EXPECT_EQ(e.argument(), argument) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

void expect_scene_error(const std::string& text, const std::string& argument,
                        const std::string& part) {
  expect_error([&] { (void)volren::parse_scene(text, "."); }, ErrorCategory::invalid_argument,
               argument, part);
}

/// parse -> write -> parse gives an equal Scene, and writing that gives the same text again.
void expect_round_trip(const Scene& parsed, const fs::path& base_dir) {
  const std::string text = volren::scene_to_json(parsed);
  Scene again;
  try {
    again = volren::parse_scene(text, base_dir);
  } catch (const Error& e) {
    FAIL() << "the written scene does not parse: " << e.what() << "\n" << text;
  }
  EXPECT_EQ(scene_difference(parsed, again), "") << text;
  EXPECT_EQ(volren::scene_to_json(again), text);
}

constexpr const char* kMinimal = R"({"image": {"width": 8, "height": 6},
  "volumes": {"v": {"constant": 0.5}}, "passes": [{"emission": "v", "absorption": "v"}]})";

// ---------------------------------------------------------------------------------------------
// SceneFile

constexpr const char* kWithVariants = R"({
  "image": {"width": 8, "height": 6}, "backend": "cpu",
  "lights": [{"position": [1, 2, 3]}],
  "volumes": {"v": {"constant": 0.5}},
  "passes": [{"emission": "v", "absorption": "v"}],
  "variants": {
    "cuda": {"image": {"width": 80}, "backend": "cuda"},
    "dark": {"lights": null, "volumes": {"v": {"constant": 2}}}
  }
})";

TEST(SceneFile, VariantsAreMergePatchesOfOneDocument) {
  const SceneFile file = SceneFile::parse(kWithVariants, ".");
  EXPECT_EQ(file.backend(), volren::Backend::cpu);  // the file's, not the cuda variant's
  EXPECT_EQ(file.variant_names(), (std::vector<std::string>{"cuda", "dark"}));
  EXPECT_TRUE(file.has_variant("dark"));
  EXPECT_FALSE(file.has_variant("none"));
  EXPECT_EQ(file.default_variant(volren::Backend::cuda), "cuda");
  EXPECT_EQ(file.default_variant(volren::Backend::cpu), "");

  const Scene plain = file.scene();
  EXPECT_EQ(plain.width, 8);
  ASSERT_EQ(plain.passes[0].lights.size(), 1u);
  const Scene cuda = file.scene("cuda");
  EXPECT_EQ(cuda.width, 80);  // patched
  EXPECT_EQ(cuda.height, 6);  // merged: the patch does not name it
  EXPECT_EQ(cuda.backend, volren::Backend::cuda);
  // RFC 7386: null removes a key; objects merge member by member.
  const Scene dark = file.scene("dark");
  EXPECT_TRUE(dark.passes[0].lights.empty());
  EXPECT_EQ(dark.volumes.at("v").at(0, 0, 0), 2.0f);
  EXPECT_EQ(std::get<volren::ConstantSource>(dark.sources.at("v")).value, 2.0f);
  // The document itself is unchanged by building a variant.
  EXPECT_EQ(file.scene("none").width, 8);
  EXPECT_EQ(file.scene().volumes.at("v").at(0, 0, 0), 0.5f);
}

TEST(SceneFile, UnknownVariantListsTheScenesVariants) {
  const SceneFile file = SceneFile::parse(kWithVariants, ".");
  expect_error([&] { (void)file.scene("big"); }, ErrorCategory::invalid_argument, "variant",
               "the scene has no variant \"big\" (it has: cuda, dark)");
  const SceneFile none = SceneFile::parse(kMinimal, ".");
  EXPECT_TRUE(none.variant_names().empty());
  EXPECT_EQ(none.default_variant(volren::Backend::cuda), "");
  expect_error([&] { (void)none.scene("cuda"); }, ErrorCategory::invalid_argument, "variant",
               "(it has: none)");
}

TEST(SceneFile, BackendIsReadFromTheFile) {
  EXPECT_EQ(SceneFile::parse(kMinimal, ".").backend(), volren::Backend::automatic);
  const SceneFile bad = SceneFile::parse(
      R"({"backend": "gpu", "image": {"width": 1, "height": 1}, "volumes": {}, "passes": []})",
      ".");  // parse() reads only the JSON; the rest is checked when used
  expect_error([&] { (void)bad.backend(); }, ErrorCategory::invalid_argument, "backend", "gpu");
  expect_error([&] { (void)bad.scene(); }, ErrorCategory::invalid_argument, "backend", "gpu");
}

TEST(SceneFile, ParseChecksTheDocumentItself) {
  expect_error([] { (void)SceneFile::parse("{\"image\": ", "."); }, ErrorCategory::invalid_argument,
               "scene", "invalid JSON");
  expect_error([] { (void)SceneFile::parse(R"({"a": 1, "a": 2})", "."); },
               ErrorCategory::invalid_argument, "a", "duplicate key");
  expect_error([] { (void)SceneFile::parse("[1, 2]", "."); }, ErrorCategory::invalid_argument,
               "scene", "expected an object");
  expect_error([] { (void)SceneFile::parse(R"({"variants": 3})", "."); },
               ErrorCategory::invalid_argument, "variants", "expected an object");
  expect_error([] { (void)SceneFile::parse(R"({"variants": {"big": [1]}})", "."); },
               ErrorCategory::invalid_argument, "variants.big", "expected an object");
}

TEST(SceneFile, ErrorsOfALoadedFileNameTheFile) {
  ScratchDir dir;
  const fs::path path = dir.write("s.json", R"({"image": {"width": 8, "height": 6},
      "backend": "fast", "volumes": {"v": {"constant": 0.5}},
      "passes": [{"emission": "v", "absorption": "w"}], "variants": {"small": {}}})");
  const SceneFile file = SceneFile::load(path);
  expect_error([&] { (void)file.backend(); }, ErrorCategory::invalid_argument, path.string(),
               "backend: must be one of auto, cpu, cuda");
  expect_error([&] { (void)file.scene("tiny"); }, ErrorCategory::invalid_argument, path.string(),
               "variant: the scene has no variant \"tiny\" (it has: small)");

  const fs::path bad_pass = dir.write("p.json", R"({"image": {"width": 8, "height": 6},
      "volumes": {"v": {"constant": 0.5}}, "passes": [{"emission": "v", "absorption": "w"}]})");
  expect_error([&] { (void)SceneFile::load(bad_pass).scene(); }, ErrorCategory::invalid_argument,
               bad_pass.string(), "passes[0].absorption: unknown volume \"w\"");
  // load_scene keeps naming the key path alone.
  expect_error([&] { (void)volren::load_scene(bad_pass); }, ErrorCategory::invalid_argument,
               "passes[0].absorption", "unknown volume");

  const fs::path broken = dir.write("b.json", "{\"image\": [");
  expect_error([&] { (void)SceneFile::load(broken); }, ErrorCategory::invalid_argument,
               broken.string(), "scene: invalid JSON");
  // A missing file is read_text_file's error, naming the file once.
  const fs::path missing = dir / "none.json";
  try {
    (void)SceneFile::load(missing);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::io);
    EXPECT_EQ(e.argument(), missing.string());
    const std::string what = e.what();
    EXPECT_EQ(what.find(missing.string()), what.rfind(missing.string())) << what;
  }
}

TEST(SceneFile, RelativeFilesResolveAgainstTheSceneFile) {
  ScratchDir dir;
  fs::create_directories(dir / "sub");
  dir.write("sub/v.raw", std::string("\x10\x20", 2));
  const fs::path path = dir.write("sub/s.json", R"({"image": {"width": 2, "height": 2},
      "volumes": {"v": {"raw": "v.raw", "dims": [2, 1, 1], "type": "uint8"}},
      "passes": [{"emission": "v", "absorption": "v"}]})");
  const Scene s = SceneFile::load(path).scene();
  EXPECT_FLOAT_EQ(s.volumes.at("v").at(1, 0, 0), 32.0f);
  const volren::RawSource expected{
      "v.raw", {2, 1, 1}, volren::SampleType::uint8, volren::Endian::little};
  EXPECT_EQ(std::get<volren::RawSource>(s.sources.at("v")), expected);  // as written
}

// ---------------------------------------------------------------------------------------------
// Mask::half_space, which scene files' half_space builds and the writer writes back

TEST(MaskHalfSpace, IsAThresholdedRampThatRemembersItsPlane) {
  // y, negative side, at 0.5 box units: inside where q_y < 0.75, i.e. where 1 - q_y > 0.25.
  const volren::Mask m = volren::Mask::half_space(1, false, 0.5f);
  ASSERT_EQ(m.leaves().size(), 1u);
  EXPECT_EQ(m.program(), (std::vector<int>{0}));
  const volren::Mask::Leaf& leaf = m.leaves()[0];
  EXPECT_EQ(leaf.volume.dims(), (volren::Dims{1, 256, 1}));
  EXPECT_FLOAT_EQ(leaf.threshold, 0.25f);
  EXPECT_FLOAT_EQ(leaf.volume.at(0, 0, 0), 1.0f - 0.5f / 256.0f);
  EXPECT_FLOAT_EQ(leaf.volume.at(0, 255, 0), 0.5f / 256.0f);
  ASSERT_TRUE(leaf.half_space.has_value());
  EXPECT_EQ(*leaf.half_space, (volren::Mask::HalfSpace{1, false, 0.5f}));

  // x, positive side, at -0.5: inside where q_x > 0.25.
  const volren::Mask mx = volren::Mask::half_space(0, true, -0.5f);
  const volren::Mask::Leaf& x = mx.leaves()[0];
  EXPECT_EQ(x.volume.dims(), (volren::Dims{256, 1, 1}));
  EXPECT_FLOAT_EQ(x.threshold, 0.25f);
  EXPECT_FLOAT_EQ(x.volume.at(100, 0, 0), 100.5f / 256.0f);
  EXPECT_FALSE(volren::Mask::threshold(x.volume, 0.25f).leaves()[0].half_space.has_value());

  expect_error([] { (void)volren::Mask::half_space(3, true); }, ErrorCategory::invalid_argument,
               "axis", "0 (x), 1 (y) or 2 (z)");
  expect_error([] { (void)volren::Mask::half_space(2, true, 1.5f); },
               ErrorCategory::invalid_argument, "at", "[-1, 1]");
  expect_error([] { (void)volren::Mask::half_space(2, true, std::nanf("")); },
               ErrorCategory::invalid_argument, "at", "[-1, 1]");
}

// ---------------------------------------------------------------------------------------------
// New keys

std::string with_camera(const std::string& camera, const std::string& animation = "") {
  return R"({"image": {"width": 8, "height": 6}, "camera": )" + camera +
         R"(, "volumes": {"v": {"constant": 0.5}}, "passes": [{"emission": "v", "absorption": "v"}])" +
         (animation.empty() ? "" : ", \"animation\": " + animation) + "}";
}

TEST(SceneKeys, CameraRotationIsTheMatrixByRows) {
  // Rz(90): the camera's x axis is world y, its y axis world -x (columns are the axes).
  const Scene s =
      volren::parse_scene(with_camera(R"({"rotation": [[0, -1, 0], [1, 0, 0], [0, 0, 1]]})"), ".");
  const float expected[3][3] = {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(s.camera.rotation.m[r][c], expected[r][c]);
  EXPECT_EQ(s.camera.rotation.column(0), (volren::Vec3{0, 1, 0}));

  expect_scene_error(with_camera(R"({"rotate": [[90, 0, 0]], "rotation": [[1, 0, 0], [0, 1, 0],
      [0, 0, 1]]})"),
                     "camera.rotation", "not both");
  expect_scene_error(with_camera(R"({"rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1.01]]})"),
                     "camera.rotation", "orthonormal");
  expect_scene_error(with_camera(R"({"rotation": [[1, 0, 0], [0, 1], [0, 0, 1]]})"),
                     "camera.rotation[1]", "3 elements");
  expect_scene_error(with_camera(R"({"rotation": [[1, 0, 0], [0, 1, 0], [0, "0", 1]]})"),
                     "camera.rotation[2][1]", "number");
}

TEST(SceneKeys, KeyframeRotationIsExact) {
  const std::string anim = R"({"frames": 4, "camera_keyframes": [
      {"frame": 1, "rotation": [[1, 0, 0], [0, 0.6, -0.8], [0, 0.8, 0.6]]},
      {"frame": 3, "rotate": [[0, 90, 0]]}]})";
  const Scene s = volren::parse_scene(with_camera("{}", anim), ".");
  const auto& keys = s.animation->camera.rotation;
  ASSERT_EQ(keys.size(), 2u);
  EXPECT_EQ(keys[0].frame, 1);
  EXPECT_EQ(keys[0].value.m[1][1], 0.6f);
  EXPECT_EQ(keys[0].value.m[1][2], -0.8f);
  EXPECT_EQ(keys[0].value.m[2][1], 0.8f);
  EXPECT_NEAR(keys[1].value.m[0][2], 1.0f, 1e-7);  // Ry(90): [0 0 1; 0 1 0; -1 0 0]

  expect_scene_error(with_camera("{}", R"({"frames": 4, "camera_keyframes": [{"frame": 1,
      "rotate": [], "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}]})"),
                     "animation.camera_keyframes[0].rotation", "not both");
  expect_scene_error(with_camera("{}", R"({"frames": 4, "camera_keyframes": [{"frame": 1,
      "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, -1]]}]})"),
                     "animation.camera_keyframes[0].rotation", "determinant");
  expect_scene_error(with_camera("{}", R"({"frames": 4, "camera_keyframes": [{"frame": 1,
      "rotation": [[2, 0, 0], [0, 1, 0], [0, 0, 1]]}]})"),
                     "animation.camera_keyframes[0].rotation", "orthonormal");
}

TEST(SceneKeys, FloatLimitsReadBack) {
  const auto factor = [](const std::string& value) {
    return volren::parse_scene(R"({"image": {"width": 8, "height": 6},
        "volumes": {"v": {"constant": 0.5}},
        "passes": [{"emission": "v", "absorption": "v", "factors": {"emission": )" +
                                   value + "}}]}",
                               ".")
        .passes[0]
        .factors.emission;
  };
  // FLT_MAX's shortest decimal is a little above FLT_MAX and rounds to it.
  EXPECT_EQ(factor("3.4028235e+38"), std::numeric_limits<float>::max());
  EXPECT_EQ(factor("-3.4028235e+38"), -std::numeric_limits<float>::max());
  EXPECT_EQ(factor("1e-45"), std::numeric_limits<float>::denorm_min());
  // Halfway between FLT_MAX and 2^128 and beyond rounds to infinity: rejected.
  expect_scene_error(R"({"image": {"width": 8, "height": 6}, "volumes": {"v": {"constant": 0.5}},
      "passes": [{"emission": "v", "absorption": "v", "factors": {"emission": 3.40282357e38}}]})",
                     "passes[0].factors.emission", "float range");
}

// ---------------------------------------------------------------------------------------------
// Floats

TEST(SceneWriter, FloatsAreTheShortestDecimals) {
  using volren::json_text::number;
  EXPECT_EQ(number(0.1f), "0.1");
  EXPECT_EQ(number(0.95f), "0.95");
  EXPECT_EQ(number(0.3f), "0.3");
  EXPECT_EQ(number(1.0f / 3.0f), "0.33333334");
  EXPECT_EQ(number(2.0f), "2");
  EXPECT_EQ(number(16777216.0f), "16777216");
  EXPECT_EQ(number(-0.0f), "-0.0");
  EXPECT_EQ(number(std::numeric_limits<float>::max()), "3.4028235e+38");
  EXPECT_EQ(number(std::numeric_limits<float>::denorm_min()), "1e-45");
  EXPECT_EQ(number(std::numeric_limits<float>::min()), "1.1754944e-38");
  EXPECT_EQ(number(24.0), "24");
  EXPECT_EQ(number(0.1), "0.1");
  EXPECT_EQ(number(1.0 / 3.0), "0.3333333333333333");
}

/// The scene parser reads a number as nlohmann does (a double), then rounds it to float.
float read_back(const std::string& text) {
  return static_cast<float>(json::parse(text).get<double>());
}

TEST(SceneWriter, FloatsReadBackBitForBit) {
  std::mt19937 rng(20261217);
  std::vector<float> values = {0.0f,
                               -0.0f,
                               std::numeric_limits<float>::max(),
                               -std::numeric_limits<float>::max(),
                               std::numeric_limits<float>::min(),
                               std::numeric_limits<float>::denorm_min(),
                               -std::numeric_limits<float>::denorm_min(),
                               std::nextafter(std::numeric_limits<float>::min(), 0.0f),
                               std::nextafter(std::numeric_limits<float>::max(), 0.0f),
                               1.0f,
                               std::nextafter(1.0f, 2.0f),
                               std::nextafter(1.0f, 0.0f)};
  for (int i = 0; i < 400000; ++i) {
    const float v = std::bit_cast<float>(static_cast<std::uint32_t>(rng()));
    if (std::isfinite(v)) values.push_back(v);
  }
  for (int i = 0; i < 50000; ++i) {  // subnormals: exponent bits 0
    values.push_back(std::bit_cast<float>(static_cast<std::uint32_t>(rng()) & 0x807fffffu));
  }
  std::size_t failures = 0;
  for (const float v : values) {
    const std::string text = volren::json_text::number(v);
    const float back = read_back(text);
    if (bits(back) != bits(v) && ++failures <= 10) {
      ADD_FAILURE() << std::hexfloat << v << " written as " << text << " reads back as " << back;
    }
    // No more characters than a float's scientific form can need ("-1.17549435e-38"); and
    // where the text is not a whole number, at most the 9 significant digits a float needs
    // (leading zeros do not count: 0.0008074274 has 7).
    if (text.size() > 15 && ++failures <= 10) ADD_FAILURE() << text;
    if (text.find_first_of(".e") == std::string::npos) continue;
    std::string digits;
    for (char c : text.substr(0, text.find('e'))) {
      if (c >= '0' && c <= '9') digits += c;
    }
    const std::size_t first = digits.find_first_not_of('0');
    const std::size_t count =
        first == std::string::npos ? 0 : digits.find_last_not_of('0') - first + 1;
    if (count > 9 && ++failures <= 10) ADD_FAILURE() << text << " has " << count << " digits";
  }
  EXPECT_EQ(failures, 0u) << "of " << values.size();

  // The same through whole scenes: light positions and colours written, then parsed.
  Scene s = volren::parse_scene(kMinimal, ".");
  for (int scene = 0; scene < 8; ++scene) {
    std::vector<volren::Light> lights;
    for (int i = 0; i < 2000; ++i) {
      float f[6];
      for (float& v : f) {
        do v = std::bit_cast<float>(static_cast<std::uint32_t>(rng()));
        while (!std::isfinite(v));
      }
      lights.push_back({{f[0], f[1], f[2]}, {f[3], f[4], f[5]}});
    }
    s.passes[0].lights = lights;
    const Scene back = volren::parse_scene(volren::scene_to_json(s), ".");
    ASSERT_EQ(scene_difference(s, back), "");
  }
}

// ---------------------------------------------------------------------------------------------
// One scene, written out by hand from the rules in docs/parameters.md ("Reading and writing
// scene files").

constexpr const char* kHandScene = R"({
  "image": {"width": 8, "height": 6},
  "camera": {"rotation": [[1, 0, 0], [0, 0, -1], [0, 1, 0]], "distance": 5.5},
  "lights": [{"position": [0.1, 2, -3]}],
  "volumes": {
    "v": {"raw": "v.raw", "dims": [2, 1, 1], "type": "uint8"},
    "one": {"constant": 1},
    "hg": {"henyey_greenstein": {"size": 4}}
  },
  "masks": {
    "body": {"threshold": {"volume": "v", "above": 0.25}},
    "half": {"half_space": {"axis": "y", "side": "-", "at": 0.5}},
    "both": {"intersect": ["body", "half", {"threshold": {"volume": "v"}}]}
  },
  "passes": [
    {"emission": "v", "absorption": "v", "illumination": "hg", "factors": {"emission": 0.3},
     "mask": {"mask": "both", "factors": {"absorption": 0.5}}},
    {"emission": "one", "absorption": "v", "reflection": "one", "step": 0.01,
     "mask": {"mask": {"union": ["half", {"half_space": {"axis": "x"}}]}}}
  ],
  "animation": {"frames": 10, "keyframes": [
      {"frame": 2, "passes": [{}, {"color": [1, 0, 0]}]},
      {"frame": 7, "passes": [{"factors": {"emission": 2}, "mask_factors": {"emission": 0}}]}],
    "camera_keyframes": [{"frame": 9, "distance": 4}]},
  "output": {"sqrt": true}
})";

// Lights shared by all passes go to the top; the default reflection is left out; masks equal to
// a named one are written by name, nested operations of the same kind unfold into one list;
// keyframes hold only what is keyed at their frame; output only what differs from the default.
constexpr const char* kHandSceneWritten = R"({
  "image": {"width": 8, "height": 6},
  "backend": "auto",
  "camera": {
    "focal_length": 3,
    "distance": 5.5,
    "x_offset": 0,
    "rotation": [[1, 0, 0], [0, 0, -1], [0, 1, 0]]
  },
  "lights": [{"position": [0.1, 2, -3], "color": [1, 1, 1]}],
  "volumes": {
    "hg": {"henyey_greenstein": {"size": 4, "g": 0.8, "convention": "original"}},
    "one": {"constant": 1},
    "v": {"raw": "v.raw", "dims": [2, 1, 1], "type": "uint8", "endian": "little"}
  },
  "masks": {
    "body": {"threshold": {"volume": "v", "above": 0.25}},
    "both": {"intersect": ["body", "half", {"threshold": {"volume": "v", "above": 0.5}}]},
    "half": {"half_space": {"axis": "y", "side": "-", "at": 0.5}}
  },
  "passes": [
    {
      "emission": "v",
      "absorption": "v",
      "illumination": "hg",
      "factors": {"emission": 0.3, "absorption": 1, "reflection": 1},
      "color": [1, 1, 1],
      "opacity_threshold": 0.95,
      "element_size": [1, 1, 1],
      "gradient": "on_the_fly",
      "mask": {"mask": "both", "factors": {"emission": 1, "absorption": 0.5, "reflection": 1}}
    },
    {
      "emission": "one",
      "absorption": "v",
      "reflection": "one",
      "factors": {"emission": 1, "absorption": 1, "reflection": 1},
      "color": [1, 1, 1],
      "opacity_threshold": 0.95,
      "element_size": [1, 1, 1],
      "gradient": "on_the_fly",
      "step": 0.01,
      "mask": {
        "mask": {"union": ["half", {"half_space": {"axis": "x", "side": "+", "at": 0}}]},
        "factors": {"emission": 1, "absorption": 1, "reflection": 1}
      }
    }
  ],
  "animation": {
    "frames": 10,
    "fps": 24,
    "rotate_per_frame": [0, 0, 0],
    "keyframes": [
      {"frame": 2, "passes": [{}, {"color": [1, 0, 0]}]},
      {"frame": 7, "passes": [{"factors": {"emission": 2}, "mask_factors": {"emission": 0}}]}
    ],
    "camera_keyframes": [{"frame": 9, "distance": 4}]
  },
  "output": {"gamma": 0.5}
}
)";

TEST(SceneKeys, WindowsAndGradientModesRoundTrip) {
  ScratchDir dir;
  dir.write("v.raw", std::string("\x00\xff", 2));
  const Scene s = volren::parse_scene(R"({"image": {"width": 8, "height": 6},
    "volumes": {"v": {"raw": "v.raw", "dims": [2, 1, 1], "type": "uint8", "window": [10, 250.5]},
                "a": {"phantom": {"channel": "anatomy", "size": [8, 8, 8]}, "window": "auto"},
                "b": {"phantom": {"channel": "anatomy", "size": [8, 8, 8]}},
                "c": {"constant": 3000, "window": [1000, 5000]}},
    "passes": [{"emission": "v", "absorption": "a", "gradient": "on_the_fly_original"},
               {"emission": "b", "absorption": "c"}]})",
                                      dir.path());
  EXPECT_EQ(s.volumes.at("v").window(), (volren::Window{10.0, 250.5}));
  EXPECT_EQ(s.volumes.at("c").window(), (volren::Window{1000.0, 5000.0}));
  EXPECT_TRUE(s.volumes.at("a").window()->is_automatic);
  // The same phantom channel without a window keeps none: a window belongs to its entry.
  EXPECT_FALSE(s.volumes.at("b").window().has_value());
  EXPECT_EQ(s.passes[0].gradient_mode, volren::GradientMode::on_the_fly_original);
  EXPECT_EQ(s.passes[1].gradient_mode, volren::GradientMode::on_the_fly);
  const std::string text = volren::scene_to_json(s);
  EXPECT_NE(text.find(R"("window": [10, 250.5])"), std::string::npos) << text;
  EXPECT_NE(text.find(R"("window": "auto")"), std::string::npos) << text;
  EXPECT_NE(text.find(R"("gradient": "on_the_fly_original")"), std::string::npos) << text;
  expect_round_trip(s, dir.path());

  const std::string head =
      R"({"image": {"width": 8, "height": 6}, "volumes": {"v": {"constant": 1, "window": )";
  const std::string tail = R"(}}, "passes": [{"emission": "v", "absorption": "v"}]})";
  expect_scene_error(head + "[5, 5]" + tail, "volumes.v.window", "lo < hi");
  expect_scene_error(head + "[6, 5]" + tail, "volumes.v.window", "lo < hi");
  expect_scene_error(head + R"("automatic")" + tail, "volumes.v.window", "\"auto\"");
  expect_scene_error(head + "[1]" + tail, "volumes.v.window", "2");
  expect_scene_error(head + "{}" + tail, "volumes.v.window", "[lo, hi]");
  expect_scene_error(head + R"([0, "x"])" + tail, "volumes.v.window[1]", "");
  expect_scene_error(
      R"({"image": {"width": 8, "height": 6}, "volumes": {"v": {"constant": 1}},
          "passes": [{"emission": "v", "absorption": "v", "gradient": "original"}]})",
      "passes[0].gradient", "on_the_fly_original");
}

TEST(SceneWriter, WritesTheDocumentedForm) {
  ScratchDir dir;
  dir.write("v.raw", std::string("\x00\xff", 2));
  const Scene s = volren::parse_scene(kHandScene, dir.path());
  EXPECT_EQ(volren::scene_to_json(s), kHandSceneWritten);
  expect_round_trip(s, dir.path());

  // save_scene writes the same text, atomically, and load_scene reads it back.
  volren::save_scene(dir / "out.json", s);
  EXPECT_EQ(ScratchDir::read(dir / "out.json"), kHandSceneWritten);
  EXPECT_EQ(scene_difference(s, volren::load_scene(dir / "out.json")), "");
  expect_error([&] { volren::save_scene(dir / "no" / "out.json", s); }, ErrorCategory::io,
               (dir / "no" / "out.json").string(), "");
}

TEST(SceneWriter, PassLightsStayPerPassWhenTheyDiffer) {
  const Scene s = volren::parse_scene(R"({"image": {"width": 8, "height": 6},
      "lights": [{"position": [1, 2, 3]}], "volumes": {"v": {"constant": 0.5}},
      "passes": [{"emission": "v", "absorption": "v"},
                 {"emission": "v", "absorption": "v", "lights": []},
                 {"emission": "v", "absorption": "v", "lights": [{"position": [1, 2, 3]}]}]})",
                                      ".");
  const json written = json::parse(volren::scene_to_json(s));
  EXPECT_FALSE(written.contains("lights"));
  EXPECT_EQ(written["passes"][0]["lights"], json::parse(R"([{"position": [1, 2, 3],
      "color": [1, 1, 1]}])"));
  EXPECT_FALSE(written["passes"][1].contains("lights"));  // none, and no scene lights to replace
  EXPECT_EQ(written["passes"][2]["lights"], written["passes"][0]["lights"]);
  expect_round_trip(s, ".");
}

// ---------------------------------------------------------------------------------------------
// What a scene file cannot hold

Scene memory_scene() {
  Scene s = volren::parse_scene(kMinimal, ".");
  s.volumes.emplace("m", volren::Volume::from_vector<float>({2, 1, 1}, {0.25f, 0.75f}));
  return s;
}

TEST(SceneWriter, VolumesMadeInMemoryNeedASource) {
  Scene s = memory_scene();
  expect_error([&] { (void)volren::scene_to_json(s); }, ErrorCategory::invalid_argument,
               "volumes.m", "made in memory; write it to a file (write_raw) and give it a source");

  // Written to a raw file and given its source, it is written and reads back.
  ScratchDir dir;
  volren::write_raw(dir / "m.raw", s.volumes.at("m"));
  s.sources["m"] =
      volren::RawSource{"m.raw", {2, 1, 1}, volren::SampleType::float32, volren::Endian::little};
  s.passes[0].emission = s.volumes.at("m");
  volren::save_scene(dir / "m.json", s);
  const Scene back = volren::load_scene(dir / "m.json");
  EXPECT_EQ(scene_difference(s, back), "");
  EXPECT_EQ(back.passes[0].emission->at(1, 0, 0), 0.75f);

  // A source that does not describe the volume is an error rather than a file that misreads.
  s.sources["m"] =
      volren::RawSource{"m.raw", {1, 2, 1}, volren::SampleType::float32, volren::Endian::little};
  expect_error([&] { (void)volren::scene_to_json(s); }, ErrorCategory::invalid_argument,
               "volumes.m", "dims 1x2x1");
}

TEST(SceneWriter, WhatAFileCannotHoldIsAnError) {
  const volren::Volume loose = volren::Volume::constant(3.0f);
  {
    Scene s = volren::parse_scene(kMinimal, ".");
    s.passes[0].absorption = loose;
    expect_error([&] { (void)volren::scene_to_json(s); }, ErrorCategory::invalid_argument,
                 "passes[0].absorption", "not in the scene's volumes");
  }
  {
    Scene s = volren::parse_scene(kMinimal, ".");
    s.masks["k"] = volren::Mask::threshold(loose).unite(volren::Mask::half_space(0, true));
    expect_error([&] { (void)volren::scene_to_json(s); }, ErrorCategory::invalid_argument,
                 "masks.k.union[0].threshold.volume", "not in the scene's volumes");
  }
  {
    Scene s = volren::parse_scene(kMinimal, ".");
    s.passes[0].factors.emission = std::numeric_limits<float>::quiet_NaN();
    expect_error([&] { (void)volren::scene_to_json(s); }, ErrorCategory::invalid_argument,
                 "passes[0].factors.emission", "NaN");
    s.passes[0].factors.emission = 1.0f;
    s.camera.rotation.m[1][1] = std::numeric_limits<float>::infinity();
    expect_error([&] { (void)volren::scene_to_json(s); }, ErrorCategory::invalid_argument,
                 "camera.rotation[1][1]", "infinite");
  }
  {
    Scene s = volren::parse_scene(kMinimal, ".");
    const volren::Mask m = volren::Mask::half_space(2, false, 0.25f);
    s.passes[0].masks = {{m, {}}, {m, {}}};
    expect_error([&] { (void)volren::scene_to_json(s); }, ErrorCategory::invalid_argument,
                 "passes[0].mask", "one mask per pass");
    s.passes[0].masks = {{volren::Mask(), {}}};
    expect_error([&] { (void)volren::scene_to_json(s); }, ErrorCategory::invalid_argument,
                 "passes[0].mask.mask", "empty mask");
  }
  {
    Scene s = volren::parse_scene(kMinimal, ".");
    s.passes[0].gradient_x = s.volumes.at("v");
    expect_error([&] { (void)volren::scene_to_json(s); }, ErrorCategory::invalid_argument,
                 "passes[0].gradient", "all three or none");
  }
  {
    Scene s = volren::parse_scene(kMinimal, ".");
    s.animation = volren::Animation{};
    s.animation->frames = 3;
    s.animation->camera.distance = {{2, 1.0f}, {1, 2.0f}};  // not in frame order
    expect_error([&] { (void)volren::scene_to_json(s); }, ErrorCategory::invalid_argument,
                 "animation.camera.distance[1].frame", "increasing");
  }
}

// ---------------------------------------------------------------------------------------------
// Round trips of the examples

/// Image and phantom sizes cut down so the examples' full-size variants build quickly.
void shrink(json& doc) {
  if (doc.contains("image") && doc["image"].is_object()) {
    doc["image"] = {{"width", 20}, {"height", 12}};
  }
  if (doc.contains("volumes") && doc["volumes"].is_object()) {
    for (auto& [name, v] : doc["volumes"].items()) {
      if (v.is_object() && v.contains("phantom")) v["phantom"]["size"] = {20, 12, 12};
    }
  }
}

TEST(SceneRoundTrip, EveryExampleWithEachVariant) {
  const fs::path root = VOLREN_SOURCE_DIR;
  std::vector<fs::path> files;
  for (const fs::path& dir : {root / "examples", root / "examples" / "scenes"}) {
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.path().extension() == ".json") files.push_back(entry.path());
    }
  }
  ASSERT_GE(files.size(), 4u);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    json doc = json::parse(ScratchDir::read(file));
    shrink(doc);
    if (doc.contains("variants")) {
      for (auto& [name, patch] : doc["variants"].items()) shrink(patch);
    }
    const SceneFile scene_file = SceneFile::parse(doc.dump(), file.parent_path());
    std::vector<std::string> variants{""};
    for (const std::string& v : scene_file.variant_names()) variants.push_back(v);
    for (const std::string& variant : variants) {
      SCOPED_TRACE("variant \"" + variant + "\"");
      expect_round_trip(scene_file.scene(variant), file.parent_path());
    }
  }
}

TEST(SceneRoundTrip, CaseStudyMasksKeepTheirForm) {
  const fs::path file = fs::path(VOLREN_SOURCE_DIR) / "examples" / "case_study.json";
  json doc = json::parse(ScratchDir::read(file));
  shrink(doc);
  const json written =
      json::parse(volren::scene_to_json(SceneFile::parse(doc.dump(), file.parent_path()).scene()));
  // As examples/case_study.json gives them, with the defaults made explicit.
  EXPECT_EQ(written["masks"]["interior"], json::parse(R"({"subtract": ["body", "shell"]})"));
  EXPECT_EQ(written["masks"]["fade"], json::parse(R"({"union": ["interior", "half"]})"));
  EXPECT_EQ(written["masks"]["half"],
            json::parse(R"({"half_space": {"axis": "z", "side": "+", "at": 0}})"));
  EXPECT_EQ(written["passes"][0]["mask"]["mask"], "fade");
  EXPECT_EQ(written["animation"]["keyframes"], json::parse(R"([
      {"frame": 29, "passes": [{"mask_factors": {"emission": 1, "absorption": 1}}]},
      {"frame": 209, "passes": [{"mask_factors": {"emission": 0.2, "absorption": 0.2}}]}])"));
  EXPECT_EQ(written["output"], json::parse(R"({"gamma": 0.5, "complement": true,
      "png_frames": [168, 177, 186, 195, 204, 213, 222, 231]})"));
}

// ---------------------------------------------------------------------------------------------
// Round trips of random scenes

/// stem + i (appended, not "stem" + std::to_string(i), which g++ 12 -O3 warns about wrongly).
std::string numbered(const char* stem, int i) {
  std::string s(stem);
  s += std::to_string(i);
  return s;
}

class RandomScene {
 public:
  RandomScene(std::uint32_t seed, const ScratchDir& dir) : rng_(seed), dir_(dir) {}

  json make(int index) {
    prefix_ = numbered("s", index) + "_";
    mask_leaves_.clear();
    json s = json::object();
    s["image"] = {{"width", range(1, 64)}, {"height", range(1, 64)}};
    if (coin()) s["backend"] = pick<std::string>({"auto", "cpu", "cuda"});
    volumes(s);
    const bool stereo = coin(0.2);
    camera(s, stereo);
    if (stereo) {
      json st = json::object();
      if (coin()) st["mode"] = pick<std::string>({"anaglyph", "side_by_side"});
      if (coin()) st["x_offset"] = std::abs(any_float());
      s["stereo"] = st;
    }
    if (coin()) s["lights"] = lights();
    if (coin()) masks(s);
    const int pass_count = range(1, 3);
    std::vector<bool> masked;
    for (int p = 0; p < pass_count; ++p) {
      json pass = this->pass();
      masked.push_back(pass.contains("mask"));
      s["passes"].push_back(pass);
    }
    int frames = 0;
    if (coin()) {
      frames = range(1, 300);
      s["animation"] = animation(frames, masked);
    }
    if (coin()) s["output"] = output(frames);
    return s;
  }

 private:
  int range(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  bool coin(double p = 0.5) { return std::bernoulli_distribution(p)(rng_); }
  template <class T>
  T pick(const std::vector<T>& options) {
    return options[static_cast<std::size_t>(range(0, static_cast<int>(options.size()) - 1))];
  }
  const std::string& any_of(const std::vector<std::string>& names) {
    return names[static_cast<std::size_t>(range(0, static_cast<int>(names.size()) - 1))];
  }

  /// Decimals the parser rounds to floats: ordinary, exact, extreme and subnormal values.
  double any_float() {
    switch (range(0, 5)) {
      case 0:
        return uniform(-10.0, 10.0);
      case 1:
        return range(-4, 4) * 0.25;
      case 2: {
        float v;
        do v = std::bit_cast<float>(static_cast<std::uint32_t>(rng_()));
        while (!std::isfinite(v));
        return v;
      }
      case 3:
        return std::ldexp(uniform(-1.0, 1.0), range(-149, -120));  // subnormal floats
      case 4:
        return pick<double>({0.0, -0.0, std::numeric_limits<float>::max(),
                             -std::numeric_limits<float>::max(),
                             std::numeric_limits<float>::denorm_min(), 1e30, 0.1});
      default:
        return uniform(-1e6, 1e6);
    }
  }
  double positive() {
    double v;
    do v = std::abs(any_float());
    while (!(static_cast<float>(v) > 0.0f));
    return v;
  }
  json vec3() { return {any_float(), any_float(), any_float()}; }

  /// A random rotation matrix from a random unit quaternion, by rows.
  json rotation() {
    std::normal_distribution<double> n;
    double w = n(rng_), x = n(rng_), y = n(rng_), z = n(rng_);
    const double len = std::sqrt(w * w + x * x + y * y + z * z);
    w /= len, x /= len, y /= len, z /= len;
    return {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
            {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
            {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  }
  json rotate_list() {
    json list = json::array();
    for (int i = range(0, 3); i > 0; --i) {
      list.push_back({uniform(-360, 360), uniform(-360, 360), range(-2, 2) * 45});
    }
    return list;
  }

  void raw_volume(json& volumes, const std::string& name) {
    const volren::Dims d{static_cast<std::size_t>(range(1, 4)),
                         static_cast<std::size_t>(range(1, 4)),
                         static_cast<std::size_t>(range(1, 4))};
    const auto type = pick<volren::SampleType>(
        {volren::SampleType::float32, volren::SampleType::uint16, volren::SampleType::uint8});
    const bool big = coin();
    std::string bytes;
    for (std::size_t i = 0; i < d.count(); ++i) {
      std::string sample;
      if (type == volren::SampleType::float32) {
        const auto u = std::bit_cast<std::uint32_t>(static_cast<float>(uniform(-2.0, 2.0)));
        for (int b = 0; b < 4; ++b) sample += static_cast<char>(u >> (8 * b));
      } else {
        for (std::size_t b = 0; b < volren::bytes_per_sample(type); ++b) {
          sample += static_cast<char>(range(0, 255));
        }
      }
      if (big) std::reverse(sample.begin(), sample.end());
      bytes += sample;
    }
    const std::string file = (coin() ? "sub/" : "") + prefix_ + name + ".raw";
    fs::create_directories(dir_ / "sub");
    dir_.write(file, bytes);
    json entry = {{"raw", file}, {"dims", {d.x, d.y, d.z}}, {"type", volren::to_string(type)}};
    if (big || coin()) entry["endian"] = big ? "big" : "little";
    volumes[name] = entry;
  }

  /// A small float volume written in a format this build has; false when it has none.
  bool file_volume(json& volumes, const std::string& name) {
    std::vector<std::string> kinds;
    if (volren::have_nrrd()) kinds.push_back("nrrd");
    if (volren::have_tiff()) kinds.push_back("tiff");
    if (volren::have_hdf5()) kinds.push_back("hdf5");
    if (kinds.empty()) return false;
    const volren::Dims d{static_cast<std::size_t>(range(1, 3)),
                         static_cast<std::size_t>(range(1, 3)),
                         static_cast<std::size_t>(range(1, 3))};
    std::vector<float> samples(d.count());
    for (float& v : samples) v = static_cast<float>(uniform(0.0, 1.0));
    const volren::Volume v = volren::Volume::from_vector(d, std::move(samples));
    const volren::Vec3 spacing{static_cast<float>(uniform(0.5, 2)),
                               static_cast<float>(uniform(0.5, 2)), 1.0f};
    const std::string kind = any_of(kinds);
    json entry;
    if (kind == "nrrd") {
      const std::string file = prefix_ + name + ".nrrd";
      volren::write_nrrd(dir_ / file, v, &spacing);
      entry = {{"nrrd", file}};
    } else if (kind == "tiff") {
      const std::string file = prefix_ + name + ".tif";
      volren::write_tiff_stack(dir_ / file, v, &spacing);
      entry = {{"tiff", file}};
    } else {
      const std::string file = prefix_ + name + ".h5";
      volren::write_hdf5(dir_ / file, "/group/" + name, v, &spacing);
      entry = {{"hdf5", file}};
      if (coin()) entry["dataset"] = "/group/" + name;  // else the file's only dataset
    }
    if (coin()) entry["dims"] = {d.x, d.y, d.z};
    volumes[name] = entry;
    return true;
  }

  void volumes(json& s) {
    json volumes = json::object();
    names_.clear();
    for (int i = range(1, 3); i > 0; --i) {
      const std::string name = numbered("c", i);
      volumes[name] = {{"constant", any_float()}};
      names_.push_back(name);
    }
    for (int i = range(0, 2); i > 0; --i) {
      const std::string name = numbered("r", i);
      raw_volume(volumes, name);
      names_.push_back(name);
    }
    if (coin()) {
      json hg = {{"size", range(2, 4)}};
      if (coin()) hg["g"] = uniform(-1.0, 1.0);
      if (coin()) hg["convention"] = pick<std::string>({"original", "physical"});
      volumes["hg"] = {{"henyey_greenstein", hg}};
      names_.push_back("hg");
    }
    if (coin(0.3)) {
      json ph = {{"size", {range(2, 8), range(2, 6), range(2, 6)}}};
      if (coin()) ph["seed"] = static_cast<std::uint32_t>(rng_());
      for (const std::string channel : {"anatomy", "expression"}) {
        if (channel == "anatomy" || coin()) {
          ph["channel"] = channel;
          volumes["p_" + channel] = {{"phantom", ph}};
          names_.push_back("p_" + channel);
        }
      }
    }
    if (coin(0.3) && file_volume(volumes, "f")) names_.push_back("f");
    s["volumes"] = volumes;
  }

  void camera(json& s, bool stereo) {
    if (coin(0.2)) return;
    json c = json::object();
    if (coin()) c["focal_length"] = std::min(positive(), 1e18);  // Camera::kMaxFocalLength
    if (coin()) c["distance"] = any_float();
    if (coin()) c["x_offset"] = stereo ? 0.0 : any_float();
    const int r = range(0, 2);
    if (r == 1) c["rotate"] = rotate_list();
    if (r == 2) c["rotation"] = rotation();
    s["camera"] = c;
  }

  json lights() {
    json list = json::array();
    for (int i = range(0, 3); i > 0; --i) {
      json l = {{"position", vec3()}};
      if (coin()) l["color"] = vec3();
      list.push_back(l);
    }
    return list;
  }

  json factors() {
    json f = json::object();
    for (const char* key : {"emission", "absorption", "reflection"}) {
      if (coin()) f[key] = any_float();
    }
    return f;
  }

  /// A mask expression of at most `budget` leaves (Mask::kMaxLeaves in all); `used` is set to
  /// the leaves it has.
  json mask_expression(int budget, int depth, int& used) {
    std::vector<std::string> fitting;
    for (const auto& [name, leaves] : mask_leaves_) {
      if (leaves <= budget) fitting.push_back(name);
    }
    if (budget >= 2 && depth < 3 && coin(0.5)) {
      const int n = range(2, std::min(3, budget));
      json list = json::array();
      used = 0;
      for (int k = 0; k < n; ++k) {
        int u = 0;
        list.push_back(mask_expression(budget - used - (n - k - 1), depth + 1, u));
        used += u;
      }
      return {{pick<std::string>({"union", "intersect", "subtract"}), list}};
    }
    if (depth > 0 && !fitting.empty() && coin(0.3)) {
      const std::string& name = any_of(fitting);
      used = mask_leaves_.at(name);
      return name;
    }
    used = 1;
    if (coin()) {
      json t = {{"volume", any_of(names_)}};
      if (coin()) t["above"] = any_float();
      return {{"threshold", t}};
    }
    json h = {{"axis", pick<std::string>({"x", "y", "z"})}};
    if (coin()) h["side"] = pick<std::string>({"+", "-"});
    if (coin()) h["at"] = coin() ? uniform(-1.0, 1.0) : range(-1, 1) * 1.0;
    return {{"half_space", h}};
  }

  void masks(json& s) {
    json masks = json::object();
    mask_leaves_.clear();
    for (int i = range(1, 3); i > 0; --i) {
      const std::string name = numbered("m", i);
      int used = 0;
      masks[name] = mask_expression(volren::Mask::kMaxLeaves, 0, used);
      mask_leaves_[name] = used;
    }
    s["masks"] = masks;
  }

  json pass() {
    json p = {{"emission", any_of(names_)}, {"absorption", any_of(names_)}};
    if (coin()) p["reflection"] = any_of(names_);
    if (coin()) p["illumination"] = any_of(names_);
    if (coin(0.7)) p["factors"] = factors();
    if (coin()) p["color"] = vec3();
    if (coin()) p["opacity_threshold"] = coin() ? 1.0 : uniform(1e-6, 1.0);
    if (coin()) p["element_size"] = {positive(), positive(), positive()};
    if (coin(0.3)) {
      p["gradient"] =
          coin() ? json("on_the_fly")
                 : json{{"x", any_of(names_)}, {"y", any_of(names_)}, {"z", any_of(names_)}};
    }
    if (coin(0.3)) p["step"] = positive();
    if (coin(0.3)) p["lights"] = lights();
    if (coin(0.4)) {
      int used = 0;
      json m = {{"mask", !mask_leaves_.empty() && coin()
                             ? json(any_of(keys(mask_leaves_)))
                             : mask_expression(volren::Mask::kMaxLeaves, 0, used)}};
      if (coin()) m["factors"] = factors();
      p["mask"] = m;
    }
    if (coin(0.2)) p["allow_nonfinite"] = coin();
    return p;
  }

  static std::vector<std::string> keys(const std::map<std::string, int>& m) {
    std::vector<std::string> k;
    for (const auto& [name, value] : m) k.push_back(name);
    return k;
  }

  /// Distinct frames in [0, frames), increasing.
  std::vector<int> frame_list(int frames, int most) {
    std::set<int> chosen;
    for (int i = range(0, most); i > 0; --i) chosen.insert(range(0, frames - 1));
    return {chosen.begin(), chosen.end()};
  }

  json animation(int frames, const std::vector<bool>& masked) {
    json a = {{"frames", frames}};
    if (coin()) a["fps"] = uniform(0.01, 1000.0);
    if (coin()) a["rotate_per_frame"] = {uniform(-10, 10), uniform(-10, 10), uniform(-10, 10)};
    if (coin()) {
      json keys = json::array();
      for (int f : frame_list(frames, 4)) {
        json passes = json::array();
        for (int p = range(0, static_cast<int>(masked.size())); p > 0; --p) {
          const std::size_t i = passes.size();
          json key = json::object();
          if (coin()) key["factors"] = factors();
          if (coin()) key["color"] = vec3();
          if (coin()) key["opacity_threshold"] = uniform(1e-6, 1.0);
          if (masked[i] && coin()) key["mask_factors"] = factors();
          passes.push_back(key);
        }
        keys.push_back({{"frame", f}, {"passes", passes}});
      }
      a["keyframes"] = keys;
    }
    if (coin()) {
      json keys = json::array();
      for (int f : frame_list(frames, 3)) {
        json key = {{"frame", f}};
        const int r = range(0, 2);
        if (r == 1) key["rotate"] = rotate_list();
        if (r == 2) key["rotation"] = rotation();
        if (coin()) key["distance"] = any_float();
        if (coin()) key["focal_length"] = std::min(positive(), 1e18);
        keys.push_back(key);
      }
      a["camera_keyframes"] = keys;
    }
    return a;
  }

  json output(int frames) {
    json o = json::object();
    if (coin()) o["normalize"] = pick<std::string>({"image", "sequence", "none"});
    const int g = range(0, 2);
    if (g == 1) o["sqrt"] = coin();
    if (g == 2) o["gamma"] = uniform(0.01, 5.0);
    if (coin()) o["complement"] = coin();
    if (coin()) o["fps"] = uniform(0.01, 1000.0);
    if (frames > 0 && coin()) {
      json list = json::array();
      for (int i = range(0, 3); i > 0; --i) list.push_back(range(0, frames - 1));
      o["png_frames"] = list;
    }
    return o;
  }

  std::mt19937 rng_;
  const ScratchDir& dir_;
  std::string prefix_;
  std::vector<std::string> names_;
  std::map<std::string, int> mask_leaves_;
};

TEST(SceneRoundTrip, RandomScenes) {
  ScratchDir dir;
  RandomScene generate(7, dir);
  int animated = 0, masked = 0, half_spaces = 0, files = 0;
  for (int i = 0; i < 300; ++i) {
    const json doc = generate.make(i);
    SCOPED_TRACE("scene " + std::to_string(i) + ": " + doc.dump());
    Scene s;
    try {
      s = volren::parse_scene(doc.dump(), dir.path());
    } catch (const Error& e) {
      FAIL() << "the generator made a scene the parser rejects: " << e.what();
    }
    animated += s.animation.has_value();
    masked += !s.masks.empty();
    for (const auto& [name, m] : s.masks) {
      for (const volren::Mask::Leaf& l : m.leaves()) half_spaces += l.half_space.has_value();
    }
    files += s.sources.count("f") > 0;
    expect_round_trip(s, dir.path());
    if (HasFailure()) break;
  }
  // The generator reaches what it is meant to.
  EXPECT_GT(animated, 100);
  EXPECT_GT(masked, 100);
  EXPECT_GT(half_spaces, 50);
  if (volren::have_nrrd() || volren::have_tiff() || volren::have_hdf5()) {
    EXPECT_GT(files, 30);
  }
}

}  // namespace
