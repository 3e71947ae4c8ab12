// Shading models (docs/shading.md): the CPU backend against the float64 reference of
// tests/support/reference_shading.cpp for every model, closed forms (Lambert on a linear ramp at
// anisotropic spacing, the Blinn-Phong highlight of a plane facing a headlight, ambient light in
// a uniform slab), `none` against the render without lights, the isosurface and the combined
// march through the same models, and every rule of bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "support/cli_run.hpp"
#include "support/reference.hpp"
#include "support/reference_shading.hpp"
#include "support/scratch_dir.hpp"
#include "volren/camera.hpp"
#include "volren/error.hpp"
#include "volren/illumination.hpp"
#include "volren/io.hpp"
#include "volren/pass.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"
#include "volren/shading.hpp"
#include "volren/volume.hpp"

namespace {

using volren::BlinnPhong;
using volren::Camera;
using volren::Dims;
using volren::Image;
using volren::Pass;
using volren::ShadingModel;
using volren::Vec3;
using volren::Volume;

volren::Renderer cpu_renderer() {
  volren::RendererOptions options;
  options.backend = volren::Backend::cpu;
  options.threads = 2;
  return volren::Renderer(options);
}

// Two smooth blobs over a gentle ramp along x, so that the gradient (and the normal) is well
// defined everywhere: where |grad v| is at float rounding's level, the normal is rounding noise.
Volume blobs(Dims d) {
  std::vector<float> v(d.count());
  for (std::size_t k = 0; k < d.z; ++k)
    for (std::size_t j = 0; j < d.y; ++j)
      for (std::size_t i = 0; i < d.x; ++i) {
        const double x = (i + 0.5) / d.x, y = (j + 0.5) / d.y, z = (k + 0.5) / d.z;
        const double r1 = (x - 0.4) * (x - 0.4) + (y - 0.45) * (y - 0.45) + (z - 0.5) * (z - 0.5);
        const double r2 = (x - 0.65) * (x - 0.65) + (y - 0.6) * (y - 0.6) + (z - 0.4) * (z - 0.4);
        v[i + d.x * (j + d.y * k)] = static_cast<float>(
            0.02 + 0.1 * x + 0.8 * std::exp(-r1 / 0.03) + 0.6 * std::exp(-r2 / 0.02));
      }
  return Volume::from_vector(d, std::move(v));
}

Pass blob_pass(ShadingModel model) {
  const Volume e = blobs(Dims{20, 18, 16});
  Pass p;
  p.emission = e;
  p.absorption = e;
  p.factors = {1.5f, 6.0f, 2.0f};
  p.element_size = {1.0f, 1.3f, 0.8f};
  p.color = {0.9f, 0.7f, 0.5f};
  p.opacity_threshold = 1.0f;  // no early termination: no decision that float may take otherwise
  p.illumination = volren::henyey_greenstein(16);
  p.lights = {{{3.0f, -2.0f, -4.0f}, {1.0f, 0.9f, 0.8f}},
              {{-4.0f, 1.0f, -2.0f}, {0.3f, 0.4f, 0.6f}}};
  p.shading.model = model;
  p.shading.blinn_phong = BlinnPhong{0.15f, 0.6f, 0.5f, 12.0f};
  return p;
}

Camera tilted_camera() {
  Camera c;
  c.rotate(20, -30, 10);
  return c;
}

struct ModelCase {
  const char* name;
  ShadingModel model;
  bool headlight;
  bool lights;
};

class ShadingReference : public ::testing::TestWithParam<ModelCase> {};

TEST_P(ShadingReference, CpuMatchesFloat64Reference) {
  const ModelCase c = GetParam();
  Pass p = blob_pass(c.model);
  if (c.headlight) p.shading.headlight = Vec3{0.7f, 0.8f, 1.0f};
  if (!c.lights) p.lights.clear();
  const Camera cam = tilted_camera();
  volren::Renderer r = cpu_renderer();
  const Image img = r.render(p, cam, 40, 36);
  const std::vector<double> ref = volren::test::reference_render_shading({&p, 1}, cam, 40, 36);
  // On this scene the float integrator and the float64 evaluation differ by up to 2e-3 for
  // every lit model, the unchanged table included (tests/support/reference.cpp's evaluation
  // gives the same gap), and by < 1e-4 for `none`: the gap is in the shared gradient/normal,
  // not in a model.
  EXPECT_LT(volren::test::relative_l2(img, ref), c.model == ShadingModel::none ? 1e-4 : 5e-3);
  // The models differ from each other (the reflected light is a visible part of the image).
  Pass plain = p;
  plain.shading.model = ShadingModel::none;
  const std::vector<double> unlit =
      volren::test::reference_render_shading({&plain, 1}, cam, 40, 36);
  if (c.model != ShadingModel::none) {
    EXPECT_GT(volren::test::relative_l2(img, unlit), 0.05);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Models, ShadingReference,
    ::testing::Values(ModelCase{"table", ShadingModel::table, false, true},
                      ModelCase{"table_headlight", ShadingModel::table, true, true},
                      ModelCase{"lambert", ShadingModel::lambert, false, true},
                      ModelCase{"lambert_headlight_only", ShadingModel::lambert, true, false},
                      ModelCase{"blinn_phong", ShadingModel::blinn_phong, false, true},
                      ModelCase{"blinn_phong_headlight", ShadingModel::blinn_phong, true, true},
                      ModelCase{"none", ShadingModel::none, true, true}),
    [](const auto& info) { return std::string(info.param.name); });

// E = g . p, linear in world coordinates p, on a box of anisotropic spacing; A nonzero only at
// least two voxels from the z faces, so every sample that counts has the exact gradient g.
struct Ramp {
  Volume e, a;
  Vec3 g;
};

Ramp linear_ramp(Dims d, Vec3 spacing, Vec3 g, float absorption) {
  const double bx = 1.0, by = spacing.y * d.y / (spacing.x * d.x),
               bz = spacing.z * d.z / (spacing.x * d.x);
  std::vector<float> e(d.count()), a(d.count());
  for (std::size_t k = 0; k < d.z; ++k)
    for (std::size_t j = 0; j < d.y; ++j)
      for (std::size_t i = 0; i < d.x; ++i) {
        const double x = -bx + (i + 0.5) * 2 * bx / d.x, y = -by + (j + 0.5) * 2 * by / d.y,
                     z = -bz + (k + 0.5) * 2 * bz / d.z;
        const std::size_t at = i + d.x * (j + d.y * k);
        e[at] = static_cast<float>(0.5 + g.x * x + g.y * y + g.z * z);
        a[at] = (k >= 3 && k + 3 < d.z) ? absorption : 0.0f;
      }
  return {Volume::from_vector(d, std::move(e)), Volume::from_vector(d, std::move(a)), g};
}

// The central pixel of a 1x1 image: the ray along +z through the box's centre from the eye.
std::vector<float> centre_ray(const Pass& p) {
  volren::Renderer r = cpu_renderer();
  const Image img = r.render(p, Camera{}, 1, 1);
  return {img.rgba[0], img.rgba[1], img.rgba[2], img.rgba[3]};
}

TEST(ShadingClosedForm, LambertOnLinearRampAtAnisotropicSpacing) {
  const Vec3 spacing{1.0f, 2.0f, 0.5f};
  const Ramp ramp = linear_ramp(Dims{16, 8, 40}, spacing, {0.3f, -0.5f, 0.8f}, 3.0f);
  for (bool headlight : {true, false}) {
    Pass p;
    p.emission = ramp.e;
    p.absorption = ramp.a;
    p.element_size = spacing;
    p.factors = {0.0f, 1.0f, 0.7f};  // no emission: every sample is its reflected light
    p.opacity_threshold = 1.0f;
    p.color = {1.0f, 0.5f, 0.25f};
    p.shading.model = ShadingModel::lambert;
    const Vec3 K{0.9f, 0.6f, 0.3f};
    if (headlight) {
      p.shading.headlight = K;
    } else {
      p.lights = {{Camera{}.eye(), K}};  // the same light, placed at the eye by hand
    }
    // n = -g/|g|, L = (0, 0, -1) (towards the eye) on the whole ray: |n.L| = |g_z| / |g|.
    const double gl = std::sqrt(0.3 * 0.3 + 0.5 * 0.5 + 0.8 * 0.8);
    const double nl = 0.8 / gl;
    const std::vector<float> px = centre_ray(p);
    ASSERT_GT(px[3], 0.1f);
    // Every sample has the same colour s, so the premultiplied pixel is s times its alpha.
    const double C[3] = {1.0, 0.5, 0.25}, k[3] = {0.9, 0.6, 0.3};
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_NEAR(px[ch] / px[3], 0.7 * k[ch] * nl * C[ch], 1e-5) << ch << " " << headlight;
    }
  }
}

TEST(ShadingClosedForm, BlinnPhongHighlightOfPlaneFacingHeadlight) {
  // E = 0.5 + 0.8 z: n = (0, 0, -1) faces the eye, L = V = H = (0, 0, -1) on the central ray.
  const Vec3 spacing{1.0f, 1.0f, 1.5f};
  const Ramp ramp = linear_ramp(Dims{12, 12, 24}, spacing, {0.0f, 0.0f, 0.8f}, 2.0f);
  Pass p;
  p.emission = ramp.e;
  p.absorption = ramp.a;
  p.element_size = spacing;
  p.factors = {0.0f, 1.0f, 1.0f};
  p.opacity_threshold = 1.0f;
  p.color = {1.0f, 0.5f, 0.25f};
  p.shading.model = ShadingModel::blinn_phong;
  p.shading.blinn_phong = BlinnPhong{0.1f, 0.6f, 0.3f, 20.0f};
  p.shading.headlight = Vec3{1.0f, 1.0f, 1.0f};
  const std::vector<float> px = centre_ray(p);
  ASSERT_GT(px[3], 0.1f);
  // (k_a + k_d) C + k_s: the highlight is white, not times C.
  const double C[3] = {1.0, 0.5, 0.25};
  for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(px[ch] / px[3], 0.7 * C[ch] + 0.3, 1e-5) << ch;
  EXPECT_NEAR(px[0] / px[3], 0.1 + 0.6 + 0.3, 1e-5);  // k_a + k_d + k_s with C = 1

  // The isosurface of the same plane: the colour of the level is level * C.
  p.mode = volren::RenderMode::isosurface;
  p.iso_level = 0.5f;
  p.factors.emission = 1.0f;  // the value u = f_e * E crosses the level at z = 0
  const std::vector<float> iso = centre_ray(p);
  ASSERT_EQ(iso[3], 1.0f);
  for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(iso[ch], 0.7 * 0.5 * C[ch] + 0.3, 1e-5) << ch;
}

TEST(ShadingClosedForm, BlinnPhongAmbientLightsUniformSlab) {
  // Zero gradient: no normal, so only the ambient term k_a C is reflected (uniform runs must not
  // drop it).
  const Dims d{16, 16, 16};
  const Volume e = Volume::from_vector(d, std::vector<float>(d.count(), 0.5f));
  Pass p;
  p.emission = e;
  p.absorption = e;
  p.factors = {1.0f, 2.0f, 0.8f};
  p.opacity_threshold = 1.0f;
  p.color = {0.2f, 0.4f, 1.0f};
  p.step = 0.01f;
  p.shading.model = ShadingModel::blinn_phong;
  p.shading.blinn_phong.ambient = 0.25f;
  const std::vector<float> px = centre_ray(p);
  const double C[3] = {0.2, 0.4, 1.0};
  for (int ch = 0; ch < 3; ++ch) {
    EXPECT_NEAR(px[ch] / px[3], 0.01 * 0.5 * C[ch] + 0.8 * 0.25 * C[ch], 1e-5) << ch;
  }
}

TEST(Shading, NoneEqualsTheRenderWithoutLights) {
  Pass lit = blob_pass(ShadingModel::none);
  lit.shading.headlight = Vec3{1.0f, 1.0f, 1.0f};
  Pass dark = blob_pass(ShadingModel::table);
  dark.lights.clear();
  dark.illumination.reset();
  volren::Renderer r = cpu_renderer();
  const Camera cam = tilted_camera();
  const Image a = r.render(lit, cam, 32, 32);
  const Image b = r.render(dark, cam, 32, 32);
  EXPECT_EQ(a.rgba, b.rgba);
  // `none` is deliberate: no warning that reflected light is missing.
  volren::Renderer quiet = cpu_renderer();
  (void)quiet.render(lit, cam, 8, 8);
  for (const volren::Warning& w : quiet.take_warnings()) EXPECT_NE(w.code, "no_reflected_light");
}

TEST(Shading, LambertWithoutLightsWarns) {
  Pass p = blob_pass(ShadingModel::lambert);
  p.lights.clear();
  volren::Renderer r = cpu_renderer();
  (void)r.render(p, tilted_camera(), 8, 8);
  bool warned = false;
  for (const volren::Warning& w : r.take_warnings()) warned |= w.code == "no_reflected_light";
  EXPECT_TRUE(warned);
}

TEST(Shading, TableWithHeadlightEqualsTableWithALightAtTheEye) {
  Pass head = blob_pass(ShadingModel::table);
  head.shading.headlight = Vec3{0.5f, 0.6f, 0.7f};
  Pass manual = blob_pass(ShadingModel::table);
  manual.lights.push_back({Camera{}.eye(), {0.5f, 0.6f, 0.7f}});
  volren::Renderer r = cpu_renderer();
  const Image a = r.render(head, Camera{}, 24, 24);
  const Image b = r.render(manual, Camera{}, 24, 24);
  double diff = 0.0, norm = 0.0;
  for (std::size_t i = 0; i < a.rgba.size(); ++i) {
    diff += (a.rgba[i] - b.rgba[i]) * double(a.rgba[i] - b.rgba[i]);
    norm += b.rgba[i] * double(b.rgba[i]);
  }
  EXPECT_LT(std::sqrt(diff / norm), 1e-6);
}

TEST(Shading, CombinedMarchShadesWithTheModel) {
  // One pass composited in the combined march is that pass's composite.
  for (ShadingModel m : {ShadingModel::lambert, ShadingModel::blinn_phong}) {
    Pass p = blob_pass(m);
    p.shading.headlight = Vec3{0.4f, 0.4f, 0.4f};
    const Camera cam = tilted_camera();
    volren::Renderer r = cpu_renderer();
    const Image img = r.render({&p, 1}, cam, 32, 28, volren::PassCombine::composite);
    const std::vector<double> ref = volren::test::reference_render_shading({&p, 1}, cam, 32, 28);
    EXPECT_LT(volren::test::relative_l2(img, ref), 5e-3) << volren::to_string(m);  // as above
  }
}

void expect_error(const Pass& p, const std::string& argument) {
  volren::Renderer r = cpu_renderer();
  try {
    (void)r.render(p, Camera{}, 4, 4);
    ADD_FAILURE() << "no error for " << argument;
  } catch (const volren::Error& e) {
    EXPECT_EQ(e.argument(), argument);
  }
}

TEST(ShadingBadInput, EachRuleNamesItsArgument) {
  const std::pair<float BlinnPhong::*, const char*> terms[] = {
      {&BlinnPhong::ambient, "ambient"},
      {&BlinnPhong::diffuse, "diffuse"},
      {&BlinnPhong::specular, "specular"},
      {&BlinnPhong::shininess, "shininess"}};
  for (const auto& [member, name] : terms) {
    for (float bad : {-0.5f, NAN, INFINITY}) {
      Pass p = blob_pass(ShadingModel::blinn_phong);
      p.shading.blinn_phong.*member = bad;
      expect_error(p, std::string("passes[0].shading.blinn_phong.") + name);
    }
  }
  Pass dull = blob_pass(ShadingModel::blinn_phong);
  dull.shading.blinn_phong.shininess = 0.5f;  // below 1
  expect_error(dull, "passes[0].shading.blinn_phong.shininess");
  Pass head = blob_pass(ShadingModel::lambert);
  head.shading.headlight = Vec3{1.0f, NAN, 1.0f};
  expect_error(head, "passes[0].shading.headlight");
  // The material is only checked in the model that uses it.
  Pass unused = blob_pass(ShadingModel::lambert);
  unused.shading.blinn_phong.ambient = -1.0f;
  volren::Renderer r = cpu_renderer();
  EXPECT_NO_THROW((void)r.render(unused, Camera{}, 4, 4));
}

TEST(ShadingBadInput, ModelNames) {
  for (ShadingModel m : {ShadingModel::table, ShadingModel::lambert, ShadingModel::blinn_phong,
                         ShadingModel::none}) {
    EXPECT_EQ(volren::parse_shading_model(volren::to_string(m)), m);
  }
  try {
    (void)volren::parse_shading_model("phong", "passes[2].shading");
    ADD_FAILURE() << "no error";
  } catch (const volren::Error& e) {
    EXPECT_EQ(e.argument(), "passes[2].shading");
    EXPECT_NE(std::string(e.what()).find("\"blinn_phong\""), std::string::npos) << e.what();
  }
}

std::string scene_with_pass_keys(const std::string& keys) {
  return R"({"image": {"width": 8, "height": 6},
    "volumes": {"v": {"constant": 0.5}},
    "passes": [{"emission": "v", "absorption": "v")" +
         keys + "}]}";
}

void expect_scene_error(const std::string& keys, const std::string& argument) {
  try {
    (void)volren::parse_scene(scene_with_pass_keys(keys), ".");
    ADD_FAILURE() << "no error for " << keys;
  } catch (const volren::Error& e) {
    EXPECT_EQ(e.argument(), argument) << keys << ": " << e.what();
  }
}

// passes[i].shading and passes[i].headlight are read, written back unchanged, and checked.
TEST(ShadingScene, KeysParseAndRoundTrip) {
  const volren::Scene s = volren::parse_scene(
      scene_with_pass_keys(R"(, "shading": {"blinn_phong": {"ambient": 0.05, "specular": 0.6,
                              "shininess": 8}}, "headlight": [0.5, 0.25, 1])"),
      ".");
  ASSERT_EQ(s.passes.size(), 1u);
  const volren::Shading& sh = s.passes[0].shading;
  EXPECT_EQ(sh.model, ShadingModel::blinn_phong);
  EXPECT_EQ(sh.blinn_phong, (BlinnPhong{0.05f, 0.7f, 0.6f, 8.0f}));  // diffuse keeps its default
  ASSERT_TRUE(sh.headlight.has_value());
  EXPECT_EQ(sh.headlight->y, 0.25f);
  const std::string text = volren::scene_to_json(s);
  const volren::Scene again = volren::parse_scene(text, ".");
  EXPECT_EQ(again.passes[0].shading.model, ShadingModel::blinn_phong);
  EXPECT_EQ(again.passes[0].shading.blinn_phong, sh.blinn_phong);
  EXPECT_EQ(again.passes[0].shading.headlight->z, 1.0f);
  EXPECT_EQ(volren::scene_to_json(again), text);
  for (const char* name : {"table", "lambert", "blinn_phong", "none"}) {
    const volren::Scene m = volren::parse_scene(
        scene_with_pass_keys(std::string(R"(, "shading": ")") + name + "\""), ".");
    EXPECT_EQ(volren::to_string(m.passes[0].shading.model), std::string(name));
    EXPECT_EQ(volren::parse_scene(volren::scene_to_json(m), ".").passes[0].shading.model,
              m.passes[0].shading.model);
  }
  // The default pass writes neither key (files from before shading models stay as they were).
  const std::string plain =
      volren::scene_to_json(volren::parse_scene(scene_with_pass_keys(""), "."));
  EXPECT_EQ(plain.find("\"shading\""), std::string::npos);
  EXPECT_EQ(plain.find("\"headlight\""), std::string::npos);

  expect_scene_error(R"(, "shading": "phong")", "passes[0].shading");
  expect_scene_error(R"(, "shading": 2)", "passes[0].shading");
  expect_scene_error(R"(, "shading": {})", "passes[0].shading");
  expect_scene_error(R"(, "shading": {"lambert": {}})", "passes[0].shading.lambert");
  expect_scene_error(R"(, "shading": {"blinn_phong": {"glossy": 1}})",
                     "passes[0].shading.blinn_phong.glossy");
  expect_scene_error(R"(, "shading": {"blinn_phong": {"ambient": -1}})",
                     "passes[0].shading.blinn_phong.ambient");
  expect_scene_error(R"(, "shading": {"blinn_phong": {"shininess": 0.5}})",
                     "passes[0].shading.blinn_phong.shininess");
  expect_scene_error(R"(, "shading": {"blinn_phong": {"diffuse": "a"}})",
                     "passes[0].shading.blinn_phong.diffuse");
  expect_scene_error(R"(, "headlight": [1, 2])", "passes[0].headlight");
}

// examples/scenes/shading_phantom.json renders: finite, and lit (brighter than without light).
TEST(ShadingScene, ExampleSceneRenders) {
  volren::Scene s =
      volren::load_scene(std::string(VOLREN_SOURCE_DIR) + "/examples/scenes/shading_phantom.json");
  ASSERT_EQ(s.passes.size(), 1u);
  EXPECT_EQ(s.passes[0].shading.model, ShadingModel::blinn_phong);
  volren::Renderer r = cpu_renderer();
  const Image img = r.render(s.passes, s.camera, 64, 40);
  ASSERT_TRUE(volren::test::all_finite(img));
  s.passes[0].shading.model = ShadingModel::none;
  const Image dark = r.render(s.passes, s.camera, 64, 40);
  double lit = 0.0, unlit = 0.0;
  for (std::size_t i = 0; i < img.rgba.size(); i += 4) lit += img.rgba[i], unlit += dark.rgba[i];
  EXPECT_GT(lit, 1.2 * unlit);
}

// `volren render --shading NAME --headlight R G B` (every pass): the isosurface of a constant 2
// at level 1.5 is hit at the box face, where the gradient is 0: no normal, so the reflected
// light is Blinn-Phong's ambient k_a * 1.5 * C alone, 0 for Lambert, and `none` is the flat
// colour 1.5 * C of a pass without reflected light.
TEST(ShadingCli, ShadingAndHeadlightApplyToEveryPass) {
  volren::test::ScratchDir dir;
  const auto scene = dir.write("c.json", R"({
    "image": {"width": 9, "height": 7},
    "volumes": {"glow": {"constant": 2.0}},
    "passes": [{"emission": "glow", "absorption": "glow", "color": [1, 0.5, 0],
                "mode": "isosurface", "iso_level": 1.5}]
  })");
  const auto out = dir / "s.npy";
  const std::pair<const char*, float> cases[] = {
      {"blinn_phong", 0.1f * 1.5f}, {"lambert", 0.0f}, {"none", 1.5f}};
  for (const auto& [model, red] : cases) {
    SCOPED_TRACE(model);
    const volren::test::CliRun r = volren::test::run_cli(
        dir, "render " + volren::test::shell_quote(scene.string()) + " -o " +
                 volren::test::shell_quote(out.string()) +
                 " --backend cpu --quiet --headlight 1 1 1 --shading " + model);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Image img = volren::read_npy(out);
    EXPECT_NEAR(img.pixel(4, 3)[0], red, 1e-6);
    EXPECT_NEAR(img.pixel(4, 3)[1], 0.5f * red, 1e-6);
    EXPECT_EQ(img.pixel(4, 3)[3], 1.0f);
  }
  const volren::test::CliRun bad =
      volren::test::run_cli(dir, "render " + volren::test::shell_quote(scene.string()) + " -o " +
                                     volren::test::shell_quote(out.string()) + " --shading phong");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("--shading"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("\"blinn_phong\""), std::string::npos) << bad.err;
  const volren::test::CliRun nan = volren::test::run_cli(
      dir, "render " + volren::test::shell_quote(scene.string()) + " -o " +
               volren::test::shell_quote(out.string()) + " --headlight 1 nan 1");
  EXPECT_NE(nan.exit_code, 0);
  EXPECT_NE(nan.err.find("--headlight"), std::string::npos) << nan.err;
}

}  // namespace
