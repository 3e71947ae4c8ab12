// The combine mode "composite" (docs/combine.md): every pass composited in one march, checked
// against the float64 reference of the combined march, closed forms and the single-pass render.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "render/prepare.hpp"
#include "support/blobs.hpp"
#include "support/cli_run.hpp"
#include "support/reference.hpp"
#include "support/reference_combine.hpp"
#include "support/scratch_dir.hpp"
#include "volren/error.hpp"
#include "volren/frames.hpp"
#include "volren/illumination.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"
#include "volren/stereo.hpp"

namespace {

using namespace volren;
namespace fs = std::filesystem;

Renderer cpu_renderer() { return Renderer(RendererOptions{Backend::cpu, 2}); }

// A volume of dims d that is `inside` where z index lies in [z_lo, z_hi] and 0 elsewhere.
Volume z_block(Dims d, std::size_t z_lo, std::size_t z_hi, float inside) {
  std::vector<float> v(d.count(), 0.0f);
  for (std::size_t k = z_lo; k <= z_hi; ++k)
    for (std::size_t j = 0; j < d.y; ++j)
      for (std::size_t i = 0; i < d.x; ++i) v[i + d.x * (j + d.y * k)] = inside;
  return Volume::from_vector(d, std::move(v));
}

Pass plain_pass(const Volume& e, const Volume& a, Vec3 color) {
  Pass p;
  p.emission = e;
  p.absorption = a;
  p.color = color;
  return p;
}

double rel_diff(const Image& a, const Image& b) {
  double d2 = 0.0, n2 = 0.0;
  for (std::size_t i = 0; i < a.rgba.size(); ++i) {
    d2 += (double(a.rgba[i]) - b.rgba[i]) * (double(a.rgba[i]) - b.rgba[i]);
    n2 += double(b.rgba[i]) * b.rgba[i];
  }
  return std::sqrt(d2 / n2);
}

// Two lit blob channels of different dims, spacings, steps, thresholds and sample types, one
// with a mask: the CPU combined march against the float64 reference (SPEC §11: < 1e-4).
TEST(Combine, MatchesFloat64Reference) {
  const Volume hg = henyey_greenstein(16, 0.6f);
  const Volume a0 = test::blob_volume({20, 16, 12}, 3, 5, {2.0f, 3.0f, 1.5f, 0.0f});
  const Volume a1 = test::blob_volume({14, 18, 16}, 9, 4, {2.5f, 2.0f, 2.0f, 0.0f});
  std::vector<float> u8_raw(a1.dims().count());
  std::vector<std::uint8_t> bytes(u8_raw.size());
  const auto a1f = a1.view<float>();
  for (std::size_t i = 0; i < bytes.size(); ++i)
    bytes[i] = static_cast<std::uint8_t>(std::min(255.0f, a1f[i] * 100.0f));
  const Volume a1_u8 = Volume::from_vector(a1.dims(), std::move(bytes));
  std::vector<Pass> passes(2);
  passes[0] = test::lit_pass(a0, a0, hg);
  passes[0].color = {1.0f, 0.3f, 0.2f};
  passes[0].opacity_threshold = 0.9f;
  passes[1] = test::lit_pass(a1_u8, a1_u8, hg);
  passes[1].factors = {0.01f, 0.02f, 1.0f};
  passes[1].element_size = {1.4f, 1.0f, 1.1f};
  passes[1].color = {0.2f, 1.0f, 0.4f};
  passes[1].step = 0.021f;
  passes[1].opacity_threshold = 0.97f;
  passes[1].masks.push_back({Mask::half_space(0, true, 0.1f), {0.3f, 0.5f, 1.0f}});
  Camera cam;
  cam.rotate(20, -30, 10);
  Renderer r = cpu_renderer();
  const Image img = r.render(passes, cam, 32, 24, PassCombine::composite);
  const std::vector<double> ref = test::reference_render_combined(passes, cam, 32, 24);
  ASSERT_TRUE(test::all_finite(img));
  EXPECT_LT(test::relative_l2(img, ref), 1e-4);
  // The passes occlude each other: the combined image is not the sum.
  const Image sum = r.render(passes, cam, 32, 24);
  EXPECT_GT(rel_diff(img, sum), 1e-2);
}

// Two overlapping uniform slabs (the same box) combined equal one slab whose absorption is the
// sum and whose colour is the absorption-weighted mix; the centre pixel in closed form.
TEST(Combine, UniformSlabsInClosedForm) {
  const float a1 = 0.8f, a2 = 2.4f, e1 = 1.5f, e2 = 0.5f;
  const Vec3 c1{1.0f, 0.2f, 0.0f}, c2{0.0f, 0.5f, 1.0f};
  const double dt = 0.3;
  std::vector<Pass> passes = {plain_pass(Volume::constant(e1), Volume::constant(a1), c1),
                              plain_pass(Volume::constant(e2), Volume::constant(a2), c2)};
  for (Pass& p : passes) {
    p.step = static_cast<float>(dt);
    p.opacity_threshold = 1.0f;
  }
  Camera cam;  // eye at (0, 0, -6) looking along +z: the centre ray crosses z in [-1, 1]
  Renderer r = cpu_renderer();
  const Image img = r.render(passes, cam, 5, 5, PassCombine::composite);
  // 2 / 0.3 = 6.67: samples t0 + k*dt, k = 0..6.
  const int n = 7;
  const double a = a1 + a2;
  const double opacity = 1.0 - std::exp(-n * a * dt);
  const double mix[3] = {(a1 * e1 * c1.x + a2 * e2 * c2.x) * dt / a,
                         (a1 * e1 * c1.y + a2 * e2 * c2.y) * dt / a,
                         (a1 * e1 * c1.z + a2 * e2 * c2.z) * dt / a};
  const float* px = img.pixel(2, 2);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(px[c], mix[c] * opacity, 1e-6 * (1 + mix[c])) << c;
  EXPECT_NEAR(px[3], opacity, 1e-6);
  // The whole image equals one slab of absorption a1 + a2 and emission colour `mix`.
  Pass one = plain_pass(Volume::constant(1.0f), Volume::constant(a),
                        {float(mix[0] / dt), float(mix[1] / dt), float(mix[2] / dt)});
  one.step = static_cast<float>(dt);
  one.opacity_threshold = 1.0f;
  const Image single = r.render(one, cam, 5, 5);
  EXPECT_LT(rel_diff(img, single), 1e-6);
}

// A clip plane on one pass removes that pass from the common samples it cuts away, and only
// from those: the centre ray's samples z = -1 + 0.3k, k = 0..6, keep pass 2 for z <= 0 (k <= 3).
TEST(Combine, ClippingCutsOnlyThePassItBelongsTo) {
  const float a1 = 0.8f, a2 = 2.4f, e1 = 1.5f, e2 = 0.5f;
  const Vec3 c1{1.0f, 0.2f, 0.0f}, c2{0.0f, 0.5f, 1.0f};
  const double dt = 0.3;
  std::vector<Pass> passes = {plain_pass(Volume::constant(e1), Volume::constant(a1), c1),
                              plain_pass(Volume::constant(e2), Volume::constant(a2), c2)};
  for (Pass& p : passes) {
    p.step = static_cast<float>(dt);
    p.opacity_threshold = 1.0f;
  }
  passes[1].clipping.planes.push_back({{0.0f, 0.0f, -1.0f}, 0.0f});  // keeps z <= 0
  Renderer r = cpu_renderer();
  const Image img = r.render(passes, Camera{}, 5, 5, PassCombine::composite);
  const double a = a1 + a2;
  const double both = 1.0 - std::exp(-4 * a * dt);    // k = 0..3: both passes, mixed
  const double alone = 1.0 - std::exp(-3 * a1 * dt);  // k = 4..6: pass 1 alone
  const double c1v[3] = {c1.x, c1.y, c1.z}, c2v[3] = {c2.x, c2.y, c2.z};
  const float* px = img.pixel(2, 2);
  for (int c = 0; c < 3; ++c) {
    const double mix = (a1 * e1 * c1v[c] + a2 * e2 * c2v[c]) * dt / a;
    const double expected = mix * both + (1.0 - both) * alone * e1 * c1v[c] * dt;
    EXPECT_NEAR(px[c], expected, 1e-6 * (1 + expected)) << c;
  }
  EXPECT_NEAR(px[3], both + (1.0 - both) * alone, 1e-6);
}

// The combined march composites: a pass in another rendering mode is an error naming its mode.
TEST(Combine, APassInAnotherModeIsAnErrorNamingIt) {
  std::vector<Pass> passes = {plain_pass(Volume::constant(1.0f), Volume::constant(1.0f), {1, 1, 1}),
                              plain_pass(Volume::constant(1.0f), Volume::constant(1.0f), {1, 1, 1})};
  passes[1].mode = RenderMode::mip;
  Renderer r = cpu_renderer();
  try {
    (void)r.render(passes, Camera{}, 4, 4, PassCombine::composite);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.argument(), "passes[1].mode");
    EXPECT_NE(std::string(e.what()).find("\"mip\""), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW((void)r.render(passes, Camera{}, 4, 4, PassCombine::sum));
}

// One pass combined is the single-pass composite.
TEST(Combine, OnePassEqualsPlainRender) {
  const Volume hg = henyey_greenstein(16, 0.8f);
  const Volume a = test::blob_volume({24, 20, 16}, 5, 6, {2.0f, 3.0f, 1.0f, 0.05f});
  Pass p = test::lit_pass(a, a, hg);
  p.color = {0.9f, 0.7f, 0.3f};
  Camera cam;
  cam.rotate(10, 40, 0);
  Renderer r = cpu_renderer();
  const Image plain = r.render(p, cam, 40, 30);
  const Image combined =
      r.render(std::span<const Pass>(&p, 1), cam, 40, 30, PassCombine::composite);
  EXPECT_LT(rel_diff(combined, plain), 1e-5);
}

// The march stops at the largest threshold: two slabs of a = 1 (a = 2 together) with tau 0.5
// and 0.995; the centre ray's 7 samples reach S_a = 1 - exp(-14 step) = 0.989 without stopping.
TEST(Combine, ThresholdIsTheLargest) {
  const Volume one = Volume::constant(1.0f);
  std::vector<Pass> passes = {plain_pass(one, one, {1, 0, 0}), plain_pass(one, one, {0, 1, 0})};
  passes[0].opacity_threshold = 0.5f;
  passes[1].opacity_threshold = 0.995f;
  Renderer r = cpu_renderer();
  const double step = 1.0 / (2.2 * std::sqrt(2.0));
  const Image img = r.render(passes, Camera{}, 5, 5, PassCombine::composite);
  EXPECT_NEAR(img.pixel(2, 2)[3], 1.0 - std::exp(-14.0 * step), 1e-6);
  // Each pass alone stops at its own threshold: the first after 3 samples (0.28, 0.47, 0.62).
  const Image first = r.render(passes[0], Camera{}, 5, 5);
  EXPECT_NEAR(first.pixel(2, 2)[3], 1.0 - std::exp(-3.0 * step), 1e-6);
}

// A red opaque block in front of a green block: composite hides the green, sum shows both.
TEST(Combine, FrontBlockHidesTheOneBehind) {
  const Dims d{8, 8, 16};
  const Volume red = z_block(d, 0, 6, 40.0f);     // z in box units [-1, -0.125]: nearer the eye
  const Volume green = z_block(d, 9, 15, 40.0f);  // [0.125, 1]
  std::vector<Pass> passes = {plain_pass(red, red, {1, 0, 0}), plain_pass(green, green, {0, 1, 0})};
  for (Pass& p : passes) p.opacity_threshold = 1.0f;
  Camera front;  // looks along +z: red is in front
  Renderer r = cpu_renderer();
  const Image red_alone = r.render(passes[0], front, 5, 5);
  const Image green_alone = r.render(passes[1], front, 5, 5);
  const Image sum = r.render(passes, front, 5, 5);
  const Image comp = r.render(passes, front, 5, 5, PassCombine::composite);
  const float* s = sum.pixel(2, 2);
  const float* c = comp.pixel(2, 2);
  const float* ra = red_alone.pixel(2, 2);
  const float* ga = green_alone.pixel(2, 2);
  // Each block alone is opaque along the centre ray: 1 - exp(-40 * length) is 1 in float.
  EXPECT_GT(ra[3], 0.999f);
  EXPECT_GT(ga[3], 0.999f);
  EXPECT_GT(ga[1], 0.1f * ra[0]);
  // Sum: both colours, exactly the two renders added.
  EXPECT_NEAR(s[0], ra[0], 1e-6f);
  EXPECT_NEAR(s[1], ga[1], 1e-6f);
  // Composite: the red block's light as it is alone, the green one's hidden.
  EXPECT_NEAR(c[0], ra[0], 1e-3f * ra[0]);
  EXPECT_LT(c[1], 1e-6f * ga[1]);
  EXPECT_NEAR(c[3], 1.0f, 1e-6f);
  // From behind the green block hides the red one.
  Camera back;
  back.rotate(0, 180, 0);
  const Image comp_back = r.render(passes, back, 5, 5, PassCombine::composite);
  const Image green_back = r.render(passes[1], back, 5, 5);
  EXPECT_NEAR(comp_back.pixel(2, 2)[1], green_back.pixel(2, 2)[1],
              1e-3f * green_back.pixel(2, 2)[1]);
  EXPECT_LT(comp_back.pixel(2, 2)[0], 1e-6f * ra[0]);
}

// Pass i takes part only inside its own box: boxes of different shapes and default steps.
TEST(Combine, PassesWithDifferentBoxesMatchReference) {
  const Volume big = test::blob_volume({16, 16, 16}, 11, 5, {3.0f, 2.0f, 0.6f, 0.02f});
  const Volume small = test::blob_volume({6, 6, 6}, 12, 2, {2.0f, 1.0f, 3.0f, 0.0f});
  std::vector<Pass> passes = {plain_pass(big, big, {0.3f, 0.3f, 1.0f}),
                              plain_pass(small, small, {1.0f, 0.8f, 0.1f})};
  passes[1].element_size = {1.0f, 1.5f, 0.7f};  // box (1, 1.5, 0.7): crosses the box (1, 1, 1)
  Camera cam;
  cam.rotate(-25, 35, 0);
  Renderer r = cpu_renderer();
  const Image img = r.render(passes, cam, 30, 30, PassCombine::composite);
  EXPECT_LT(test::relative_l2(img, test::reference_render_combined(passes, cam, 30, 30)), 1e-4);
}

TEST(Combine, ParseNamesTheKey) {
  EXPECT_EQ(parse_pass_combine("sum"), PassCombine::sum);
  EXPECT_EQ(parse_pass_combine("composite"), PassCombine::composite);
  EXPECT_STREQ(to_string(PassCombine::composite), "composite");
  try {
    parse_pass_combine("mix", "--combine");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.argument(), "--combine");
    EXPECT_NE(std::string(e.what()).find("\"sum\" or \"composite\""), std::string::npos);
  }
}

TEST(Combine, TooManyPassesIsAnError) {
  const Volume v = Volume::constant(0.5f);
  std::vector<Pass> passes(17, plain_pass(v, v, {1, 1, 1}));
  Renderer r = cpu_renderer();
  try {
    r.render(passes, Camera{}, 4, 4, PassCombine::composite);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.argument(), "passes");
    EXPECT_NE(std::string(e.what()).find("at most 16"), std::string::npos);
  }
  EXPECT_NO_THROW(r.render(passes, Camera{}, 4, 4));  // the sum takes any number
}

// A step each pass accepts alone may give too many samples across the larger box of another.
TEST(Combine, CommonStepIsCheckedAcrossTheBoxes) {
  const Volume v = Volume::constant(0.5f);
  std::vector<Pass> passes = {plain_pass(v, v, {1, 1, 1}), plain_pass(v, v, {1, 1, 1})};
  passes[0].step = 2.0f * std::sqrt(3.0f) / float(1 << 24) * 1.05f;  // fine in the unit box
  passes[1].element_size = {1.0f, 8.0f, 1.0f};                       // box (1, 8, 1)
  const auto ignore = [](Warning) {};
  EXPECT_NO_THROW(detail::prepare_scene(passes, Camera{}, 2, 2, 64, ignore));
  Renderer r = cpu_renderer();
  try {
    r.render(passes, Camera{}, 2, 2, PassCombine::composite);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.argument(), "passes[0].step");
  }
}

TEST(Combine, ProgressCountsOneMarch) {
  std::vector<RenderProgress> seen;
  RendererOptions o{Backend::cpu, 2};
  o.progress = [&seen](const RenderProgress& p) { seen.push_back(p); };
  Renderer r(o);
  const Volume v = Volume::constant(0.5f);
  std::vector<Pass> passes = {plain_pass(v, v, {1, 1, 1}), plain_pass(v, v, {1, 0, 0})};
  r.render(passes, Camera{}, 20, 20, PassCombine::composite);
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back().total, 400);
  EXPECT_EQ(seen.back().done, 400);
}

// ---- scene key, frames layer, command line, example -----------------------------------------

// Two constant slabs filling the unit cube, red (e 2, a 1) and green (e 1, a 3).
constexpr const char* kSlabs = R"({
  "image": {"width": 5, "height": 5},
  "combine": "composite",
  "volumes": {"two": {"constant": 2.0}, "one": {"constant": 1.0}, "three": {"constant": 3.0}},
  "passes": [{"emission": "two", "absorption": "one", "color": [1, 0, 0], "opacity_threshold": 1},
             {"emission": "one", "absorption": "three", "color": [0, 1, 0], "opacity_threshold": 1}]
})";

// The centre pixel of kSlabs: the ray along +z through the unit cube, 7 samples of the default
// step (1 / (2.2 sqrt 2), SPEC §4); composite mixes red and green by absorption (1 : 3).
struct SlabCentre {
  double step = 1.0 / (2.2 * std::sqrt(2.0));
  double alpha = 1.0 - std::exp(-7.0 * 4.0 * step);
  double red = (1.0 * 2.0 * step / 4.0) * alpha;
  double green = (3.0 * 1.0 * step / 4.0) * alpha;
};

TEST(CombineScene, KeyParsesWritesAndNamesItself) {
  const Scene s = parse_scene(kSlabs, ".");
  EXPECT_EQ(s.combine, PassCombine::composite);
  const std::string json = scene_to_json(s);
  EXPECT_NE(json.find("\"combine\": \"composite\""), std::string::npos) << json;
  EXPECT_EQ(parse_scene(json, ".").combine, PassCombine::composite);
  std::string sum = kSlabs;
  sum.replace(sum.find("\"combine\": \"composite\","), 23, "");
  const Scene plain = parse_scene(sum, ".");
  EXPECT_EQ(plain.combine, PassCombine::sum);
  EXPECT_EQ(scene_to_json(plain).find("combine"), std::string::npos);
  for (const char* bad : {"\"mix\"", "1", "[\"sum\"]"}) {
    std::string text = kSlabs;
    text.replace(text.find("\"composite\""), 11, bad);
    try {
      parse_scene(text, ".");
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.argument(), "combine") << bad;
    }
  }
}

TEST(CombineScene, RenderFrameUsesTheScenesCombine) {
  Scene s = parse_scene(kSlabs, ".");
  Renderer r = cpu_renderer();
  const SlabCentre want;
  const Image img = render_frame(r, s, 0);
  EXPECT_NEAR(img.pixel(2, 2)[0], want.red, 1e-6);
  EXPECT_NEAR(img.pixel(2, 2)[1], want.green, 1e-6);
  EXPECT_NEAR(img.pixel(2, 2)[3], want.alpha, 1e-6);
  // Stereo frames combine each eye the same way.
  s.stereo = StereoOptions{};
  s.stereo->x_offset = 0.1f;
  const Image stereo = render_frame(r, s, 0);
  const Image eyes = render_stereo(r, s.passes, s.camera, 5, 5, *s.stereo, PassCombine::composite);
  ASSERT_EQ(stereo.rgba.size(), eyes.rgba.size());
  for (std::size_t i = 0; i < eyes.rgba.size(); ++i) EXPECT_EQ(stereo.rgba[i], eyes.rgba[i]);
  const Image summed = render_stereo(r, s.passes, s.camera, 5, 5, *s.stereo);
  EXPECT_GT(rel_diff(summed, eyes), 1e-2);
}

#if defined(VOLREN_CLI_PATH)
TEST(CombineCli, FlagOverridesTheScene) {
  test::ScratchDir dir;
  const fs::path scene = dir.write("slabs.json", kSlabs);
  const fs::path out = dir / "slabs.npy";
  const std::string base = "render " + test::shell_quote(scene.string()) + " --backend cpu -o " +
                           test::shell_quote(out.string());
  const SlabCentre want;
  test::CliRun r = test::run_cli(dir, base);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(read_npy(out).pixel(2, 2)[1], want.green, 1e-6);
  // --combine sum: each slab alone, added (red a = 1, green a = 3; 7 samples each).
  r = test::run_cli(dir, base + " --combine sum");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double step = want.step;
  EXPECT_NEAR(read_npy(out).pixel(2, 2)[0], 2.0 * step * (1.0 - std::exp(-7.0 * step)), 1e-6);
  EXPECT_NEAR(read_npy(out).pixel(2, 2)[1], 1.0 * step * (1.0 - std::exp(-21.0 * step)), 1e-6);
  r = test::run_cli(dir, base + " --combine mix");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--combine"), std::string::npos) << r.err;
}
#endif

// examples/scenes/occlusion_phantom.json: two phantom channels combined; the shell hides part
// of the inner structure that the sum shows.
TEST(CombineScene, OcclusionExampleRenders) {
  const Scene s =
      load_scene(fs::path(VOLREN_SOURCE_DIR) / "examples/scenes/occlusion_phantom.json");
  ASSERT_EQ(s.combine, PassCombine::composite);
  ASSERT_EQ(s.passes.size(), 2u);
  Renderer r = cpu_renderer();
  const Image comp = render_frame(r, s, 0);
  ASSERT_TRUE(test::all_finite(comp));
  const Image sum = r.render(s.passes, s.camera, s.width, s.height);
  const Image inner = r.render(s.passes[1], s.camera, s.width, s.height);
  double green_comp = 0.0, green_sum = 0.0, green_inner = 0.0;
  for (std::size_t i = 1; i < comp.rgba.size(); i += 4) {
    green_comp += comp.rgba[i];
    green_sum += sum.rgba[i];
    green_inner += inner.rgba[i];
  }
  // The sum holds all of the green structure's light; composite loses a good part of it
  // behind the shell (and the shell loses some behind the structure).
  EXPECT_GT(green_sum - green_comp, 0.25 * green_inner);
  EXPECT_GT(green_comp, 0.0);
}

}  // namespace
