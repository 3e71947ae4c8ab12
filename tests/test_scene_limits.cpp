// Scene files at their limits: how deep JSON may nest (64 levels) and masks may nest (3
// operations), files of hundreds of thousands of objects, and the error messages a hostile or
// mistyped file gets -- values cut to 80 bytes, control characters escaped, the keys the file
// uses rather than C++ names -- plus output names with a stray '%'.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "support/cli_run.hpp"
#include "support/scratch_dir.hpp"
#include "volren/error.hpp"
#include "volren/frames.hpp"
#include "volren/limits.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"

namespace {

namespace fs = std::filesystem;
using volren::Error;
using volren::ErrorCategory;
using volren::SceneFile;
using volren::test::ScratchDir;

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

/// "s" repeated n times.
std::string repeat(const std::string& s, std::size_t n) {
  std::string out;
  out.reserve(s.size() * n);
  for (std::size_t i = 0; i < n; ++i) out += s;
  return out;
}

/// A scene around `extra_top` (top-level members, each followed by a comma) and `extra_pass`
/// (pass members, each preceded by a comma).
std::string scene_with(const std::string& extra_top, const std::string& extra_pass = "") {
  return R"({"image": {"width": 4, "height": 3}, "volumes": {"v": {"constant": 0.5}},)" +
         extra_top + R"("passes": [{"emission": "v", "absorption": "v")" + extra_pass + "}]}";
}

/// A scene whose volumes are "v" and `volumes` (members, without a trailing comma).
std::string scene_with_volumes(const std::string& volumes) {
  return R"({"image": {"width": 4, "height": 3}, "volumes": {"v": {"constant": 0.5}, )" + volumes +
         R"(}, "passes": [{"emission": "v", "absorption": "v"}]})";
}

/// The error `f` throws (a failure when it throws none or another type).
template <class F>
Error error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a volren::Error: " << e.what();
    return Error(ErrorCategory::internal, "", "");
  }
  ADD_FAILURE() << "no error";
  return Error(ErrorCategory::internal, "", "");
}

Error parse_error(const std::string& text) {
  return error_of([&] { (void)volren::parse_scene(text, "."); });
}

/// No control character (C0, DEL, C1) and nothing but well-formed UTF-8: text a terminal shows
/// as it is.
void expect_printable(const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto b = static_cast<unsigned char>(text[i]);
    ASSERT_FALSE(b < 0x20 || b == 0x7F) << "control byte " << int(b) << " at " << i;
    if (b < 0x80) continue;
    std::size_t n = b >= 0xF0 ? 4 : b >= 0xE0 ? 3 : b >= 0xC2 ? 2 : 0;
    ASSERT_NE(n, 0u) << "not UTF-8 at " << i;
    ASSERT_LE(i + n, text.size()) << "truncated UTF-8 at " << i;
    for (std::size_t k = 1; k < n; ++k) {
      ASSERT_EQ(static_cast<unsigned char>(text[i + k]) & 0xC0, 0x80) << "not UTF-8 at " << i;
    }
    ASSERT_FALSE(b == 0xC2 && static_cast<unsigned char>(text[i + 1]) <= 0x9F)
        << "C1 control at " << i;
    i += n - 1;
  }
}

// ---------------------------------------------------------------------------------------------
// Nesting

TEST(SceneNesting, DeeplyNestedMaskIsAnErrorNamingWhereAndTheLimit) {
  // 25,000 nested intersections (2.8 MB): the mask builder used to recurse 25,000 times.
  const std::string mask = repeat(R"({"intersect": [)", 25000) +
                           R"({"half_space": {"axis": "x"}})" +
                           repeat(R"(, {"half_space": {"axis": "y"}}]})", 25000);
  const Error e = parse_error(scene_with(R"("masks": {"m": )" + mask + "},"));
  EXPECT_EQ(e.category(), ErrorCategory::invalid_argument);
  // Levels: the scene, "masks", "m", then an object and an array per intersection: level 65
  // is the object inside the 31st intersection's array.
  EXPECT_EQ(e.argument(), "masks.m" + repeat(".intersect[0]", 31)) << e.what();
  EXPECT_TRUE(contains(e.rule(), "is nested 65 levels deep")) << e.what();
  EXPECT_TRUE(contains(e.rule(), "at most 64 levels")) << e.what();
}

TEST(SceneNesting, DeeplyNestedVariantIsAnErrorWhenTheFileIsParsed) {
  // 75,000 nested objects in a variant (525 KB): applying it as a merge patch used to recurse
  // once per level.
  const std::string patch = repeat(R"({"a": )", 75000) + "1" + repeat("}", 75000);
  const std::string text = scene_with(R"("variants": {"x": )" + patch + "},");
  const Error e = error_of([&] { (void)SceneFile::parse(text, "."); });
  EXPECT_EQ(e.argument(), "variants.x" + repeat(".a", 62)) << e.what();
  EXPECT_TRUE(contains(e.rule(), "at most 64 levels")) << e.what();
}

TEST(SceneNesting, SixtyFourLevelsParseAndSixtyFiveDoNot) {
  // The scene and "variants" are levels 1 and 2; a patch of n nested objects makes 2 + n.
  const auto with_variant_depth = [](int n) {
    return scene_with(R"("variants": {"v": )" + repeat(R"({"a": )", n) + "1" + repeat("}", n) +
                      "},");
  };
  const SceneFile file = SceneFile::parse(with_variant_depth(62), ".");
  EXPECT_EQ(file.variant_names(), std::vector<std::string>{"v"});
  const Error e = error_of([&] { (void)SceneFile::parse(with_variant_depth(63), "."); });
  EXPECT_EQ(e.argument(), "variants.v" + repeat(".a", 62)) << e.what();
  EXPECT_TRUE(contains(e.rule(), "is nested 65 levels deep")) << e.what();
}

TEST(SceneNesting, AnyJsonIsLimitedAndTheRootIsNamedScene) {
  // Arrays under a key the scene does not know: the limit is the reader's, before any rule.
  const std::string deep = repeat("[", 100000) + repeat("]", 100000);
  Error e = parse_error(scene_with(R"("x": )" + deep + ","));
  EXPECT_EQ(e.argument(), "x" + repeat("[0]", 63)) << e.what();
  e = parse_error(deep);
  EXPECT_EQ(e.argument(), repeat("[0]", 64)) << e.what();
  e = parse_error(repeat(R"({"a": )", 64) + "1" + repeat("}", 64));
  EXPECT_EQ(e.argument(), "a") << e.what();  // read, then checked as a scene
  EXPECT_TRUE(contains(e.rule(), "unknown key")) << e.what();
  e = parse_error(repeat(R"({"a": )", 65) + "1" + repeat("}", 65));
  EXPECT_EQ(e.argument(), repeat("a.", 63) + "a") << e.what();
}

TEST(SceneNesting, TheKeyPathOfATooDeepDocumentIsBounded) {
  // 64 keys of 1000 bytes each: every key in the path is cut to 80 bytes.
  const std::string key(1000, 'k');
  const Error e = parse_error(repeat("{\"" + key + "\": ", 70) + "1" + repeat("}", 70));
  EXPECT_LT(std::string(e.what()).size(), 64u * 100u) << e.what();
  EXPECT_TRUE(contains(e.argument(), std::string(80, 'k') + "... (1000 bytes)")) << e.what();
}

TEST(SceneNesting, MasksNestAtMostThreeOperationsCountingNames) {
  // A chain of 25,000 masks, each using the next by name: shallow JSON, deep recursion.
  std::string masks;
  for (int i = 0; i < 25000; ++i) {
    masks += "\"m" + std::to_string(i) + R"(": {"intersect": ["m)" + std::to_string(i + 1) +
             R"(", {"half_space": {"axis": "x"}}]}, )";
  }
  masks += R"("m25000": {"half_space": {"axis": "z"}})";
  Error e = parse_error(scene_with(R"("masks": {)" + masks + "},"));
  EXPECT_EQ(e.category(), ErrorCategory::invalid_argument);
  // Built in name order, m0 first: m0, m1, m2 are operations 1 to 3, m3 the 4th.
  EXPECT_EQ(e.argument(), "masks.m3.intersect") << e.what();
  EXPECT_TRUE(contains(e.rule(), "is operation 4 nested in one mask")) << e.what();
  EXPECT_TRUE(contains(e.rule(), "at most 3 operations can nest")) << e.what();

  // Three nested operations over four volumes, through names and inline, are a valid mask.
  const std::string hs = R"({"half_space": {"axis": "x", "at": )";
  const volren::Scene s =
      volren::parse_scene(scene_with(R"("masks": {"a": {"union": ["b", )" + hs + R"(0.5}}]},
                             "b": {"subtract": [{"intersect": [)" +
                                         hs + "-0.5}}, " + hs + R"(0}}]}, )" + hs + R"(0.25}}]}},)",
                                     R"(, "mask": {"mask": "a"})"),
                          ".");
  EXPECT_EQ(s.masks.at("a").leaves().size(), 4u);
  // Inline, a fourth operation is the same error.
  e = parse_error(scene_with("", R"(, "mask": {"mask": )" +
                                     repeat(R"({"union": [)" + hs + "0}}, ", 4) + hs + "0}}" +
                                     repeat("]}", 4) + "}"));
  EXPECT_EQ(e.argument(), "passes[0].mask.mask" + repeat(".union[1]", 3) + ".union") << e.what();
}

// ---------------------------------------------------------------------------------------------
// Size: parsing is linear in the text. tests/CMakeLists.txt gives this test a timeout that only
// linear parsing meets: on the 2-core development machine a release build runs it in 3 s, and
// took a minute when every object cost a scan of the array holding it.

TEST(SceneScale, FourHundredThousandLightsParse) {
  constexpr std::size_t kLights = 400000;
  std::string lights;
  lights.reserve(kLights * 40);
  for (std::size_t i = 0; i < kLights; ++i) {
    if (i > 0) lights += ", ";
    lights += R"({"position": [)" + std::to_string(i) + R"(, 1, 2], "color": [0.5, 0.5, 0.5]})";
  }
  const volren::Scene s = volren::parse_scene(scene_with(R"("lights": [)" + lights + "],"), ".");
  ASSERT_EQ(s.passes[0].lights.size(), kLights);
  EXPECT_EQ(s.passes[0].lights.back().position.x, static_cast<float>(kLights - 1));
  EXPECT_EQ(s.passes[0].lights.back().color.y, 0.5f);
  // A duplicate in the last light is found, and named, as in a small file.
  const Error e = parse_error(scene_with(R"("lights": [)" + lights +
                                         R"(, {"position": [1, 2, 3], "position": [0, 0, 0]}],)"));
  EXPECT_EQ(e.argument(), "lights[" + std::to_string(kLights) + "].position") << e.what();
  EXPECT_EQ(e.rule(), "duplicate key");
}

// ---------------------------------------------------------------------------------------------
// Messages

TEST(SceneMessages, LongValuesAreCutToEightyBytes) {
  const std::string big(10000000, 'x');  // 10 MB
  const Error e = parse_error(scene_with("", R"(, "reflection": ")" + big + "\""));
  EXPECT_EQ(e.argument(), "passes[0].reflection");
  EXPECT_EQ(e.rule(),
            "unknown volume \"" + std::string(80, 'x') + "...\" (10000000 bytes) (declared: v)");
  // A long key (an unknown one) is cut in the key path too.
  const Error k = parse_error(scene_with("\"" + big + "\": 1,"));
  EXPECT_EQ(k.argument(), std::string(80, 'x') + "... (10000000 bytes)");
  // Arrays and objects: the first 80 bytes of their compact JSON.
  const Error a = parse_error(scene_with(R"("camera": {"rotate": [[")" + big + "\"]]},"));
  EXPECT_EQ(a.argument(), "camera.rotate[0]") << a.what();
  EXPECT_EQ(a.rule(), "expected [a, b, c] in degrees, got [\"" + std::string(78, 'x') + "...");
  const Error g = parse_error(scene_with("", R"(, "gradient": ")" + big + "\""));
  EXPECT_TRUE(contains(g.rule(), "got \"" + std::string(80, 'x') + "...\" (10000000 bytes)"))
      << g.what();
  // An unterminated string: the parser's "last read" token is cut as well.
  const Error t = parse_error(scene_with(R"("x": ")" + big));
  EXPECT_EQ(t.argument(), "scene");
  EXPECT_LT(std::string(t.what()).size(), 400u) << t.what();
  EXPECT_TRUE(contains(t.rule(), "last read: '\"" + std::string(79, 'x') + "... (")) << t.what();
}

TEST(SceneMessages, ManyDeclaredNamesAreListedUpToTwenty) {
  std::string volumes;
  for (int i = 0; i < 1000; ++i)
    volumes += "\"w" + std::to_string(1000 + i) + R"(": {"constant": 1}, )";
  const Error e =
      parse_error(R"({"image": {"width": 4, "height": 3}, "volumes": {)" + volumes +
                  R"("v": {"constant": 0.5}}, "passes": [{"emission": "v", "absorption": "u"}]})");
  EXPECT_EQ(e.argument(), "passes[0].absorption");
  std::string expected = "unknown volume \"u\" (declared: v";  // sorted: v, w1000, w1001, ...
  for (int i = 0; i < 19; ++i) expected += ", w" + std::to_string(1000 + i);
  EXPECT_EQ(e.rule(), expected + ", ... (1001 in all))");
}

TEST(SceneMessages, ControlCharactersAreEscaped) {
  // ESC sequences in a value and in a key, DEL and the C1 control CSI (U+009B).
  Error e =
      parse_error(scene_with("", R"(, "reflection": "\u001b[31mred\u001b[0m\u007f\u009b2J")"));
  EXPECT_EQ(e.rule(), R"(unknown volume "\u001b[31mred\u001b[0m\u007f\u009b2J" (declared: v))");
  expect_printable(e.what());
  e = parse_error(scene_with(R"("\u001b]0;title\u0007": 1,)"));
  EXPECT_EQ(e.argument(), R"(\u001b]0;title\u0007)");
  expect_printable(e.what());
  // Quotes and backslashes in a quoted value are escaped as in JSON.
  e = parse_error(scene_with(R"("backend": "a\"b\\c",)"));
  EXPECT_EQ(e.rule(), R"(must be one of auto, cpu, cuda, got "a\"b\\c")");
  // A file name reaches the message through the reader's error.
  e = parse_error(
      scene_with_volumes(R"("w": {"raw": "\u001b[2J.raw", "dims": [1, 1, 1], "type": "uint8"})"));
  EXPECT_TRUE(contains(e.what(), R"(\u001b[2J.raw)")) << e.what();
  expect_printable(e.what());
  // Bytes that are not UTF-8 stop the parser; its message shows them escaped.
  e = parse_error(scene_with("\"\xff\": 1,"));
  EXPECT_EQ(e.argument(), "scene");
  expect_printable(e.what());
}

TEST(SceneMessages, NanVoxelsNameThePassKeyAndHowAFileAllowsThem) {
  ScratchDir dir;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float values[2] = {nan, 1.0f};
  std::string bytes(sizeof values, '\0');
  std::memcpy(bytes.data(), values, sizeof values);
  dir.write("nan.raw", bytes);
  const std::string gradient = R"({"image": {"width": 4, "height": 3},
    "volumes": {"v": {"constant": 0.5}, "g": {"raw": "nan.raw", "dims": [2, 1, 1],
                "type": "float32"}},
    "passes": [{"emission": "v", "absorption": "v", "gradient": {"x": "v", "y": "g", "z": "v"})";
  const fs::path path = dir.write("s.json", gradient + "}]}");
  Error e = error_of([&] { (void)SceneFile::load(path).scene(); });
  EXPECT_EQ(e.argument(), path.string());
  EXPECT_EQ(e.rule(),
            "passes[0].gradient.y: has 1 NaN/Inf voxels (volume \"g\"); give the pass "
            "\"allow_nonfinite\": true to render anyway");

  const std::string masked = R"({"image": {"width": 4, "height": 3},
    "volumes": {"v": {"constant": 0.5}, "g": {"raw": "nan.raw", "dims": [2, 1, 1],
                "type": "float32"}},
    "passes": [{"emission": "v", "absorption": "v",
                "mask": {"mask": {"threshold": {"volume": "g"}}})";
  e = error_of([&] { (void)volren::parse_scene(masked + "}]}", dir.path()); });
  EXPECT_EQ(e.argument(), "passes[0].mask");
  EXPECT_TRUE(contains(e.rule(), "has 1 NaN/Inf voxels in threshold volume \"g\"")) << e.what();

  // With the key, the scene is built and renders with the renderer's warning.
  const volren::Scene s =
      volren::parse_scene(masked + R"(, "allow_nonfinite": true}]})", dir.path());
  EXPECT_TRUE(s.passes[0].allow_nonfinite);
  volren::Renderer r(volren::RendererOptions{volren::Backend::cpu, 1, 0});
  (void)r.render(s.passes, s.camera, s.width, s.height);
  bool warned = false;
  for (const volren::Warning& w : r.take_warnings())
    warned = warned || w.code == "nonfinite_voxels";
  EXPECT_TRUE(warned);
  // The writer writes it back, and only when it is set.
  const std::string text = volren::scene_to_json(s);
  EXPECT_TRUE(contains(text, R"("allow_nonfinite": true)")) << text;
  EXPECT_TRUE(volren::parse_scene(text, dir.path()).passes[0].allow_nonfinite);
  volren::Scene off = s;
  off.passes[0].allow_nonfinite = false;
  EXPECT_FALSE(contains(volren::scene_to_json(off), "allow_nonfinite"));
  e = parse_error(scene_with("", R"(, "allow_nonfinite": 1)"));
  EXPECT_EQ(e.argument(), "passes[0].allow_nonfinite");
}

TEST(SceneMessages, LibraryParametersAreNamedByTheFilesKeys) {
  volren::set_max_host_bytes(std::size_t{1} << 20);
  struct Restore {
    ~Restore() { volren::set_max_host_bytes(0); }
  } restore;
  Error e = parse_error(
      scene_with_volumes(R"("p": {"phantom": {"channel": "anatomy", "size": [256, 256, 64]}})"));
  EXPECT_EQ(e.category(), ErrorCategory::out_of_host_memory);
  EXPECT_EQ(e.argument(), "volumes.p.phantom.size") << e.what();
  e = parse_error(scene_with_volumes(R"("h": {"henyey_greenstein": {"size": 100}})"));
  EXPECT_EQ(e.category(), ErrorCategory::out_of_host_memory);
  EXPECT_EQ(e.argument(), "volumes.h.henyey_greenstein.size") << e.what();
  // Combining masks: the rule without Mask's own parameter name in front.
  const std::string hs = R"({"half_space": {"axis": "x"}})";
  e = parse_error(scene_with(R"("masks": {"m": {"union": [)" + repeat(hs + ", ", 4) + hs + "]}},"));
  EXPECT_EQ(e.argument(), "masks.m.union");
  EXPECT_EQ(e.rule(), "a mask combines at most 4 volumes, got 5");
}

TEST(SceneMessages, AReflectedCameraThatAnAnimationTurnsIsNamedWhenParsed) {
  const std::string mirror = R"("camera": {"rotation": [[-1, 0, 0], [0, 1, 0], [0, 0, 1]]},)";
  // Rendered still, a mirrored camera is valid.
  (void)volren::parse_scene(scene_with(mirror), ".");
  const Error e = parse_error(
      scene_with(mirror + R"("animation": {"frames": 2, "rotate_per_frame": [0, 1, 0]},)"));
  EXPECT_EQ(e.argument(), "camera.rotation");
  EXPECT_TRUE(contains(e.rule(), "determinant +1")) << e.what();
  EXPECT_TRUE(contains(e.rule(), "as the animation turns the camera")) << e.what();
}

// ---------------------------------------------------------------------------------------------
// Output names

TEST(OutputNames, PercentMustBeOneIntegerConversion) {
  using volren::OutputKind;
  EXPECT_EQ(volren::output_kind("f_%04d.png"), OutputKind::png_sequence);
  EXPECT_EQ(volren::output_kind("dir%x/f.png"), OutputKind::png);  // only the file name counts
  for (const char* name :
       {"f_%04.png", "100%.png", "f_%%d.png", "f_%s.png", "f_%d_%d.png", "f_%04d.npy%"}) {
    const Error e = error_of([&] { (void)volren::output_kind(name); });
    EXPECT_EQ(e.category(), ErrorCategory::invalid_argument) << name;
    EXPECT_EQ(e.argument(), "output") << name;
    EXPECT_TRUE(contains(e.rule(), "exactly one integer conversion")) << e.what();
  }
}

#if defined(VOLREN_CLI_PATH)
TEST(OutputNames, CliRejectsAMalformedPatternAndWritesNothing) {
  ScratchDir dir;
  const fs::path scene = dir.write("s.json", scene_with(""));
  const volren::test::CliRun r =
      volren::test::run_cli(dir, "render " + volren::test::shell_quote(scene.string()) + " -o " +
                                     volren::test::shell_quote((dir / "f_%04.png").string()));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err,
                       "--output: '%' in a file name must be exactly one integer "
                       "conversion"))
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "f_%04.png"));
}
#endif

}  // namespace
