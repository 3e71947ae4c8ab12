// Rendering modes (docs/modes.md): the CPU backend against the float64 reference of
// tests/support/reference_modes.cpp, closed forms (the MIP of a blob is its maximum, the average
// of a uniform slab is its value, the isosurface of a sphere is the sphere), sample types, and
// every rule of bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "support/reference.hpp"
#include "support/reference_modes.hpp"
#include "volren/camera.hpp"
#include "volren/error.hpp"
#include "volren/illumination.hpp"
#include "volren/pass.hpp"
#include "volren/render_mode.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"
#include "volren/volume.hpp"

namespace {

using volren::Camera;
using volren::Dims;
using volren::Image;
using volren::Pass;
using volren::RenderMode;
using volren::Vec3;
using volren::Volume;

volren::Renderer cpu_renderer() {
  volren::RendererOptions options;
  options.backend = volren::Backend::cpu;
  options.threads = 2;
  return volren::Renderer(options);
}

// Gaussian blobs over a zero background (the corners' 4^3 cells stay exactly 0, so empty-space
// skipping has cells to skip), values in [0, `scale`).
Volume blobs(Dims d, float scale) {
  std::vector<float> v(d.count(), 0.0f);
  const double centres[3][4] = {
      {0.35, 0.45, 0.5, 0.16}, {0.65, 0.55, 0.45, 0.12}, {0.5, 0.6, 0.62, 0.1}};
  for (std::size_t k = 0; k < d.z; ++k) {
    for (std::size_t j = 0; j < d.y; ++j) {
      for (std::size_t i = 0; i < d.x; ++i) {
        const double x = (i + 0.5) / d.x, y = (j + 0.5) / d.y, z = (k + 0.5) / d.z;
        double s = 0.0;
        for (const auto& c : centres) {
          const double r2 =
              (x - c[0]) * (x - c[0]) + (y - c[1]) * (y - c[1]) + (z - c[2]) * (z - c[2]);
          s += std::exp(-r2 / (2.0 * c[3] * c[3]));
        }
        const double value = s < 0.05 ? 0.0 : std::min(s, 1.0);  // exact zeros outside
        v[i + d.x * (j + d.y * k)] = static_cast<float>(scale * value);
      }
    }
  }
  return Volume::from_vector(d, std::move(v));
}

Camera tilted_camera() {
  Camera c;
  c.rotate(20, -30, 10);
  return c;
}

double rel_l2(const Image& img, const std::vector<double>& ref) {
  return volren::test::relative_l2(img, ref);
}

struct ModeCase {
  const char* name;
  RenderMode mode;
  bool window;  // E carries a window (values 0..250 mapped to [0, 1])
  bool mask;    // a half-space mask with its own factors
  bool lights;  // an illumination table and a light
  float iso_level;
  // E = blobs - 0.3, except exact zeros where x < 0.4 (a slab of empty cells): with a level of 0
  // those zeros are a crossing, so empty-space skipping must be off.
  bool zero_slab = false;
  float factor = 1.3f;  // f_e
};

class ModesVsReference : public ::testing::TestWithParam<ModeCase> {};

TEST_P(ModesVsReference, CpuMatchesFloat64Reference) {
  const ModeCase c = GetParam();
  const Dims d{22, 18, 16};
  Volume e = blobs(d, c.window ? 250.0f : 1.0f);
  if (c.zero_slab) {
    std::vector<float> v(e.view<float>().begin(), e.view<float>().end());
    for (std::size_t i = 0; i < v.size(); ++i) {
      v[i] = (i % d.x) < 0.4 * d.x ? 0.0f : v[i] - 0.3f;
    }
    e = Volume::from_vector(d, std::move(v));
  }
  if (c.window) e.set_window(volren::Window{0.0, 250.0});
  Pass pass;
  pass.emission = e;
  pass.absorption = e;
  pass.mode = c.mode;
  pass.iso_level = c.iso_level;
  pass.attenuation = 0.7f;
  pass.color = {1.0f, 0.6f, 0.3f};
  pass.factors.emission = c.factor;
  pass.element_size = {1.0f, 1.1f, 0.9f};
  if (c.mask) {
    pass.masks.push_back({volren::Mask::half_space(0, true, 0.1f), {0.4f, 1.0f, 0.5f}});
  }
  if (c.lights) {
    pass.illumination = volren::henyey_greenstein(16, 0.6f);
    pass.lights = {{{0.0f, 5.0f, -5.0f}, {1.0f, 0.9f, 0.8f}}};
  }
  const Camera cam = tilted_camera();
  const int w = 36, h = 28;
  volren::Renderer r = cpu_renderer();
  const Image img = r.render(pass, cam, w, h);
  std::vector<double> margin;
  const std::vector<double> ref =
      volren::test::reference_render_modes(std::span(&pass, 1), cam, w, h, nullptr, &margin);
  ASSERT_TRUE(volren::test::all_finite(img));
  if (c.mode == RenderMode::isosurface) {
    // No sample may come so close to the level that float and double could decide differently.
    // (Exact ties, as samples of exact zeros at a level 0, are decided alike.)
    for (double m : margin) ASSERT_TRUE(m == 0.0 || m > 1e-5) << c.name << " margin " << m;
    double hits = 0;
    for (std::size_t i = 0; i < margin.size(); ++i) hits += ref[i * 4 + 3];
    ASSERT_GT(hits, 50) << c.name;
    ASSERT_LT(hits, w * h - 50) << c.name;
  }
  EXPECT_LT(rel_l2(img, ref), 1e-4) << c.name;
}

INSTANTIATE_TEST_SUITE_P(
    Modes, ModesVsReference,
    ::testing::Values(
        ModeCase{"mip", RenderMode::mip, false, false, false, 0.5f},
        ModeCase{"mip_windowed_mask", RenderMode::mip, true, true, false, 0.5f},
        // MinIP of blobs over zeros: the skipped empty cells make the minimum 0 where a ray
        // crosses them. Of the negated blobs: the minimum is the negated brightest sample, and
        // a windowed pass reaches its bound -1.3 (early termination).
        ModeCase{"minip", RenderMode::minip, false, false, false, 0.5f},
        ModeCase{"minip_negated", RenderMode::minip, false, false, false, 0.5f, false, -1.3f},
        ModeCase{"minip_negated_windowed_mask", RenderMode::minip, true, true, false, 0.5f, false,
                 -1.3f},
        ModeCase{"average", RenderMode::average, false, false, false, 0.5f},
        ModeCase{"average_mask", RenderMode::average, true, true, false, 0.5f},
        ModeCase{"attenuated_mip", RenderMode::attenuated_mip, false, false, false, 0.5f},
        ModeCase{"attenuated_mip_windowed", RenderMode::attenuated_mip, true, true, false, 0.5f},
        ModeCase{"isosurface_flat", RenderMode::isosurface, false, false, false, 0.55f},
        ModeCase{"isosurface_lit", RenderMode::isosurface, false, false, true, 0.55f},
        ModeCase{"isosurface_lit_mask", RenderMode::isosurface, true, true, true, 0.4f},
        ModeCase{"isosurface_level_zero", RenderMode::isosurface, false, false, true, 0.0f, true}),
    [](const ::testing::TestParamInfo<ModeCase>& info) { return std::string(info.param.name); });

// A MIP pass and a composite pass of the same volume are each rendered as their own mode and
// summed (docs/modes.md); the reference evaluates both separately.
TEST(Modes, PassesInDifferentModesSum) {
  const Dims d{20, 20, 20};
  const Volume e = blobs(d, 1.0f);
  Pass mip;
  mip.emission = e;
  mip.absorption = e;
  mip.mode = RenderMode::mip;
  mip.color = {0.0f, 1.0f, 0.0f};
  Pass comp = mip;
  comp.mode = RenderMode::composite;
  comp.color = {1.0f, 0.0f, 1.0f};
  comp.factors.absorption = 20.0f;
  const std::vector<Pass> passes{mip, comp};
  const Camera cam = tilted_camera();
  volren::Renderer r = cpu_renderer();
  const Image img = r.render(passes, cam, 30, 30);
  const std::vector<double> ref = volren::test::reference_render_modes(passes, cam, 30, 30);
  EXPECT_LT(rel_l2(img, ref), 1e-4);
}

// The MIP of a blob whose 3x3x3 core holds its maximum A: the ray through the box centre
// passes through the core, where trilinear samples are exactly A; no pixel exceeds A; rays
// that miss the box stay (0, 0, 0, 0). With a window [0, A] the maximum is 1 and the ray stops
// there (value_hi); the image is the same as without early termination would give.
TEST(Modes, MipOfBlobIsItsMaximum) {
  const int n = 15;
  const float A = 3.5f;
  std::vector<float> v(static_cast<std::size_t>(n) * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int di = i - 7, dj = j - 7, dk = k - 7;
        const bool core = std::abs(di) <= 1 && std::abs(dj) <= 1 && std::abs(dk) <= 1;
        const float r2 = static_cast<float>(di * di + dj * dj + dk * dk);
        v[i + n * (j + n * k)] = core ? A : A * 0.9f * std::exp(-r2 / 20.0f);
      }
  Volume e = Volume::from_vector(Dims{15, 15, 15}, v);
  Pass pass;
  pass.emission = e;
  pass.absorption = e;
  pass.mode = RenderMode::mip;
  pass.color = {1.0f, 0.5f, 0.25f};
  Camera cam;
  cam.rotate(0, 0, 0);
  volren::Renderer r = cpu_renderer();
  const int w = 41;  // odd: pixel 20 looks through the centre
  const Image img = r.render(pass, cam, w, w);
  const float* centre = img.pixel(20, 20);
  EXPECT_FLOAT_EQ(centre[0], A * 1.0f);
  EXPECT_FLOAT_EQ(centre[1], A * 0.5f);
  EXPECT_FLOAT_EQ(centre[2], A * 0.25f);
  EXPECT_FLOAT_EQ(centre[3], 1.0f);
  for (int y = 0; y < w; ++y)
    for (int x = 0; x < w; ++x) EXPECT_LE(img.pixel(x, y)[0], A);
  EXPECT_EQ(img.pixel(0, 0)[3], 0.0f);  // (u, v) = (-0.98, -0.98) at distance 6 misses the box

  e.set_window(volren::Window{0.0, A});
  pass.emission = e;
  pass.absorption = e;
  const Image windowed = r.render(pass, cam, w, w);
  EXPECT_FLOAT_EQ(windowed.pixel(20, 20)[0], 1.0f);
  const std::vector<double> ref =
      volren::test::reference_render_modes(std::span(&pass, 1), cam, w, w);
  EXPECT_LT(rel_l2(windowed, ref), 1e-4);
}

// The same integer values stored as uint8, uint16, float32 and int16 converted to float give
// the same MIP (SPEC §1: every type in its stored units).
TEST(Modes, MipIsTheSameForEverySampleType) {
  const Dims d{16, 12, 10};
  const Volume f = blobs(d, 200.0f);
  std::vector<std::uint8_t> u8;
  std::vector<std::uint16_t> u16;
  std::vector<float> f32, from_i16;
  for (float x : f.view<float>()) {
    const auto i = static_cast<int>(std::lround(x));
    u8.push_back(static_cast<std::uint8_t>(i));
    u16.push_back(static_cast<std::uint16_t>(i));
    f32.push_back(static_cast<float>(i));
    from_i16.push_back(static_cast<float>(static_cast<std::int16_t>(i)));
  }
  const Volume volumes[] = {Volume::from_vector(d, u8), Volume::from_vector(d, u16),
                            Volume::from_vector(d, f32), Volume::from_vector(d, from_i16)};
  const Camera cam = tilted_camera();
  volren::Renderer r = cpu_renderer();
  std::vector<Image> images;
  for (const Volume& v : volumes) {
    Pass pass;
    pass.emission = v;
    pass.absorption = v;
    pass.mode = RenderMode::mip;
    images.push_back(r.render(pass, cam, 24, 20));
  }
  Pass ref_pass;
  ref_pass.emission = volumes[2];
  ref_pass.absorption = volumes[2];
  ref_pass.mode = RenderMode::mip;
  const std::vector<double> ref =
      volren::test::reference_render_modes(std::span(&ref_pass, 1), cam, 24, 20);
  double peak = 0;
  for (double x : ref) peak = std::max(peak, x);
  EXPECT_GT(peak, 150.0);
  for (std::size_t t = 0; t < images.size(); ++t) {
    EXPECT_LT(rel_l2(images[t], ref), 1e-5) << "type " << t;
    for (std::size_t i = 0; i < images[t].rgba.size(); ++i) {
      ASSERT_NEAR(images[t].rgba[i], images[0].rgba[i], 1e-4f * 200.0f) << "type " << t;
    }
  }
}

// The average of a uniform slab (a volume of one value c in a box flat along z) is c for every
// ray that crosses it, seen from the front and at an angle; MinIP and MIP are c as well.
TEST(Modes, AverageOfUniformSlabIsItsValue) {
  const float c = 0.7f;
  const Volume e = Volume::from_vector(Dims{16, 16, 4}, std::vector<float>(16 * 16 * 4, c));
  for (RenderMode mode : {RenderMode::average, RenderMode::mip, RenderMode::minip}) {
    for (double tilt : {0.0, 35.0}) {
      Pass pass;
      pass.emission = e;
      pass.absorption = e;
      pass.mode = mode;
      Camera cam;
      cam.rotate(tilt, tilt, 0);
      volren::Renderer r = cpu_renderer();
      const Image img = r.render(pass, cam, 25, 25);
      int hit = 0;
      for (int y = 0; y < 25; ++y) {
        for (int x = 0; x < 25; ++x) {
          const float* p = img.pixel(x, y);
          if (p[3] == 0.0f) {
            EXPECT_EQ(p[0], 0.0f);
            continue;
          }
          ++hit;
          EXPECT_FLOAT_EQ(p[3], 1.0f);
          EXPECT_NEAR(p[0], c, 1e-5f) << volren::to_string(mode) << " tilt " << tilt;
        }
      }
      EXPECT_GT(hit, 100);
    }
  }
}

// The isosurface of a distance field is a sphere: with E(p) = R - |p| (world units, sampled at
// voxel centres) and level 0.05, every ray passing the centre closer than R - 0.05 - 0.1 voxel
// hits, every ray farther than R - 0.05 + 0.1 voxel misses. A flat (unlit) pass is drawn in the
// colour of the level; a lit one is not brighter than the light allows.
TEST(Modes, IsosurfaceOfSphereIsTheSphere) {
  const int n = 32;
  const double R = 0.6;
  const double voxel = 2.0 / n;
  std::vector<float> v(static_cast<std::size_t>(n) * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double x = -1 + (i + 0.5) * voxel, y = -1 + (j + 0.5) * voxel,
                     z = -1 + (k + 0.5) * voxel;
        v[i + n * (j + n * k)] = static_cast<float>(R - std::sqrt(x * x + y * y + z * z));
      }
  const Volume e = Volume::from_vector(Dims{32, 32, 32}, v);
  Pass pass;
  pass.emission = e;
  pass.absorption = e;
  pass.mode = RenderMode::isosurface;
  pass.iso_level = 0.05f;
  pass.color = {0.2f, 0.4f, 1.0f};
  Camera cam;
  cam.distance = 6.0f;
  cam.focal_length = 3.0f;
  const int w = 128;
  volren::Renderer r = cpu_renderer();
  const Image img = r.render(pass, cam, w, w);
  const double radius = R - pass.iso_level;  // world units
  int checked = 0;
  for (int y = 0; y < w; ++y) {
    for (int x = 0; x < w; ++x) {
      // Distance of the pixel's ray from the centre (eye at (0, 0, -6), direction (u, v, 3)).
      const double u = 2.0 * (x + 0.5) / w - 1.0, vv = 2.0 * (y + 0.5) / w - 1.0;
      const double dn = std::sqrt(u * u + vv * vv + 9.0);
      const double dist = 6.0 * std::sqrt(u * u + vv * vv) / dn;
      const float* p = img.pixel(x, y);
      if (dist < radius - 0.1 * voxel) {
        ASSERT_EQ(p[3], 1.0f) << x << "," << y;
        EXPECT_FLOAT_EQ(p[2], pass.iso_level * 1.0f);
        ++checked;
      } else if (dist > radius + 0.1 * voxel) {
        ASSERT_EQ(p[3], 0.0f) << x << "," << y;
      }
    }
  }
  EXPECT_GT(checked, 800);  // the disc of radius 0.5 * 0.55 in u units: ~970 pixels

  // The hit depth: the reference's bisected t agrees with the sphere's to 0.1 voxel, and the
  // lit image agrees with the reference that shades at that point.
  pass.illumination = volren::henyey_greenstein(16, 0.5f);
  pass.lights = {{{0.0f, 4.0f, -6.0f}, {1.0f, 1.0f, 1.0f}}};
  std::vector<double> t_hit;
  const std::vector<double> ref =
      volren::test::reference_render_modes(std::span(&pass, 1), cam, w, w, &t_hit);
  for (int y = 0; y < w; ++y) {
    for (int x = 0; x < w; ++x) {
      const double u = 2.0 * (x + 0.5) / w - 1.0, vv = 2.0 * (y + 0.5) / w - 1.0;
      const double dn = std::sqrt(u * u + vv * vv + 9.0);
      const double dz = 3.0 / dn;  // the direction's z; the ray is o + t*dir, o = (0, 0, -6)
      const double b = -6.0 * dz, cc = 36.0 - radius * radius;  // |o + t dir|^2 = radius^2
      const double disc = b * b - cc;
      if (disc <= 0.1) continue;  // grazing rays: the depth error grows as 1/cos
      const double t_sphere = -b - std::sqrt(disc);
      ASSERT_FALSE(std::isnan(t_hit[y * w + x]));
      EXPECT_NEAR(t_hit[y * w + x], t_sphere, 0.1 * voxel) << x << "," << y;
    }
  }
  const Image lit = r.render(pass, cam, w, w);
  EXPECT_LT(rel_l2(lit, ref), 1e-4);
}

TEST(Modes, NamesRoundTrip) {
  for (RenderMode m : {RenderMode::composite, RenderMode::mip, RenderMode::minip,
                       RenderMode::average, RenderMode::attenuated_mip, RenderMode::isosurface}) {
    EXPECT_EQ(volren::parse_render_mode(volren::to_string(m)), m);
  }
}

void expect_error(const std::function<void()>& fn, const std::string& argument,
                  const std::string& rule_part) {
  try {
    fn();
    ADD_FAILURE() << "no error for " << argument;
  } catch (const volren::Error& err) {
    EXPECT_EQ(err.argument(), argument);
    EXPECT_NE(std::string(err.what()).find(rule_part), std::string::npos) << err.what();
  }
}

TEST(Modes, BadInputNamesTheArgumentAndTheRule) {
  expect_error([] { (void)volren::parse_render_mode("maximum", "passes[0].mode"); },
               "passes[0].mode", "must be one of \"composite\", \"mip\"");
  const Volume e = Volume::from_vector(Dims{4, 4, 4}, std::vector<float>(64, 1.0f));
  Pass good;
  good.emission = e;
  good.absorption = e;
  const Camera cam;
  volren::Renderer r = cpu_renderer();
  {
    Pass p = good;
    p.mode = static_cast<RenderMode>(17);
    expect_error([&] { (void)r.render(p, cam, 4, 4); }, "passes[0].mode",
                 "is not a rendering mode");
  }
  {
    Pass p = good;
    p.iso_level = NAN;
    expect_error([&] { (void)r.render(p, cam, 4, 4); }, "passes[0].iso_level", "must be finite");
  }
  for (float a : {-0.5f, INFINITY, NAN}) {
    Pass p = good;
    p.attenuation = a;
    expect_error([&] { (void)r.render(p, cam, 4, 4); }, "passes[0].attenuation",
                 "must be finite and >= 0");
  }
  // The renderer stays usable.
  good.mode = RenderMode::mip;
  EXPECT_FLOAT_EQ(r.render(good, cam, 4, 4).pixel(2, 2)[0], 1.0f);
}

std::string scene_with_pass_keys(const std::string& keys) {
  return R"({"image": {"width": 8, "height": 6},
    "volumes": {"v": {"constant": 0.5}},
    "passes": [{"emission": "v", "absorption": "v")" +
         keys + "}]}";
}

// passes[i].mode, iso_level and attenuation are read, written back unchanged, and checked.
TEST(Modes, SceneKeysParseAndRoundTrip) {
  const volren::Scene s = volren::parse_scene(
      scene_with_pass_keys(R"(, "mode": "isosurface", "iso_level": 0.25, "attenuation": 2.5)"),
      ".");
  ASSERT_EQ(s.passes.size(), 1u);
  EXPECT_EQ(s.passes[0].mode, RenderMode::isosurface);
  EXPECT_FLOAT_EQ(s.passes[0].iso_level, 0.25f);
  EXPECT_FLOAT_EQ(s.passes[0].attenuation, 2.5f);
  const std::string text = volren::scene_to_json(s);
  const volren::Scene again = volren::parse_scene(text, ".");
  EXPECT_EQ(again.passes[0].mode, RenderMode::isosurface);
  EXPECT_FLOAT_EQ(again.passes[0].iso_level, 0.25f);
  EXPECT_FLOAT_EQ(again.passes[0].attenuation, 2.5f);
  EXPECT_EQ(volren::scene_to_json(again), text);
  // A composite pass writes none of the keys (files from before modes stay as they were).
  const volren::Scene plain = volren::parse_scene(scene_with_pass_keys(""), ".");
  EXPECT_EQ(volren::scene_to_json(plain).find("\"mode\""), std::string::npos);

  expect_error([] { (void)volren::parse_scene(scene_with_pass_keys(R"(, "mode": "max")"), "."); },
               "passes[0].mode", "must be one of");
  expect_error([] { (void)volren::parse_scene(scene_with_pass_keys(R"(, "mode": 1)"), "."); },
               "passes[0].mode", "expected a mode name");
  expect_error(
      [] { (void)volren::parse_scene(scene_with_pass_keys(R"(, "attenuation": -1)"), "."); },
      "passes[0].attenuation", "must be >= 0");
  expect_error(
      [] { (void)volren::parse_scene(scene_with_pass_keys(R"(, "iso_level": "high")"), "."); },
      "passes[0].iso_level", "");
}

// The example scene of each mode renders (finite, something in it) and matches the reference.
TEST(Modes, ExampleScenesRender) {
  const std::pair<const char*, RenderMode> scenes[] = {
      {"mip_phantom.json", RenderMode::mip},
      {"minip_phantom.json", RenderMode::minip},
      {"average_phantom.json", RenderMode::average},
      {"attenuated_mip_phantom.json", RenderMode::attenuated_mip},
      {"isosurface_phantom.json", RenderMode::isosurface}};
  volren::Renderer r = cpu_renderer();
  for (const auto& [name, mode] : scenes) {
    SCOPED_TRACE(name);
    const volren::Scene s =
        volren::load_scene(std::string(VOLREN_SOURCE_DIR) + "/examples/scenes/" + name);
    ASSERT_EQ(s.passes.size(), 1u);
    EXPECT_EQ(s.passes[0].mode, mode);
    Image img = r.render(s.passes, s.camera, s.width, s.height);
    ASSERT_TRUE(volren::test::all_finite(img));
    double colour = 0.0;
    for (std::size_t i = 0; i < img.rgba.size(); i += 4) colour += std::abs(img.rgba[i]);
    EXPECT_GT(colour, 1.0);
    std::vector<double> margin;
    std::vector<double> ref = volren::test::reference_render_modes(s.passes, s.camera, s.width,
                                                                   s.height, nullptr, &margin);
    // An isosurface ray with a sample within 1e-5 of the level may decide hit or miss
    // differently in float and in double: such pixels (few) are left out of the comparison.
    int left_out = 0;
    for (std::size_t i = 0; i < margin.size(); ++i) {
      if (margin[i] >= 1e-5) continue;
      ++left_out;
      for (int c = 0; c < 4; ++c) img.rgba[i * 4 + c] = 0.0f, ref[i * 4 + c] = 0.0;
    }
    EXPECT_LT(left_out, 20);
    EXPECT_LT(rel_l2(img, ref), 1e-4);
  }
}

}  // namespace
