// Transfer functions (docs/transfer.md): the built-in colormaps against their published tables,
// validation of points, the table sampling, and CPU renders against the float64 reference.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/transfer.hpp"
#include "support/blobs.hpp"
#include "support/cli_run.hpp"
#include "support/reference.hpp"
#include "support/reference_transfer.hpp"
#include "volren/error.hpp"
#include "volren/illumination.hpp"
#include "volren/io.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"
#include "volren/transfer.hpp"

namespace volren {
namespace {

constexpr int kW = 36;
constexpr int kH = 30;

Renderer cpu() {
  RendererOptions o;
  o.backend = Backend::cpu;
  o.threads = 2;
  return Renderer(o);
}

Camera view() {
  Camera c;
  c.rotate(20, 30, 0);
  return c;
}

void expect_rgb(const Colormap& m, double t, Vec3 want, double tol = 1e-6) {
  const Vec3 got = m.at(t);
  EXPECT_NEAR(got.x, want.x, tol) << m.name() << " at " << t;
  EXPECT_NEAR(got.y, want.y, tol) << m.name() << " at " << t;
  EXPECT_NEAR(got.z, want.z, tol) << m.name() << " at " << t;
}

std::string error_argument(const auto& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.argument();
  }
  return "(no error)";
}

// Published entries of matplotlib's 256-entry tables (entry k at k/255) and ImageJ's fire.
TEST(Colormaps, MatchPublishedReferenceValues) {
  const Colormap viridis = Colormap::named("viridis");
  expect_rgb(viridis, 0.0, {0.267004f, 0.004874f, 0.329415f});
  expect_rgb(viridis, 128.0 / 255.0, {0.127568f, 0.566949f, 0.550556f});
  expect_rgb(viridis, 1.0, {0.993248f, 0.906157f, 0.143936f});
  const Colormap magma = Colormap::named("magma");
  expect_rgb(magma, 0.0, {0.001462f, 0.000466f, 0.013866f});
  expect_rgb(magma, 128.0 / 255.0, {0.716387f, 0.214982f, 0.475290f});
  expect_rgb(magma, 1.0, {0.987053f, 0.991438f, 0.749504f});
  expect_rgb(Colormap::named("inferno"), 128.0 / 255.0, {0.735683f, 0.215906f, 0.330245f});
  expect_rgb(Colormap::named("inferno"), 1.0, {0.988362f, 0.998364f, 0.644924f});
  expect_rgb(Colormap::named("plasma"), 0.0, {0.050383f, 0.029803f, 0.527975f});
  expect_rgb(Colormap::named("plasma"), 1.0, {0.940015f, 0.975158f, 0.131326f});
  expect_rgb(Colormap::named("cividis"), 0.0, {0.0f, 0.135112f, 0.304751f});
  expect_rgb(Colormap::named("cividis"), 1.0, {0.995737f, 0.909344f, 0.217772f});
  // ImageJ fire: control j = 8 is entry 64 (146, 0, 210); the last control (255, 255, 255).
  const Colormap fire = Colormap::named("fire");
  expect_rgb(fire, 0.0, {0, 0, 0});
  expect_rgb(fire, 64.0 / 255.0, {146 / 255.0f, 0.0f, 210 / 255.0f});
  // ImageJ's entry 68 is halfway between controls 8 and 9: (154, 0, 195.5) before rounding.
  expect_rgb(fire, 68.0 / 255.0, {154 / 255.0f, 0.0f, 195.5f / 255.0f}, 1e-5);
  expect_rgb(fire, 1.0, {1, 1, 1});
  // Between two published entries the map is their linear blend.
  const double mid = 128.5 / 255.0;
  const Vec3 a = viridis.at(128.0 / 255.0), b = viridis.at(129.0 / 255.0), m = viridis.at(mid);
  EXPECT_NEAR(m.y, 0.5 * (a.y + b.y), 1e-6);
}

TEST(Colormaps, GreyAndSingleHueMapsRampFromBlack) {
  expect_rgb(Colormap::named("grey"), 0.25, {0.25f, 0.25f, 0.25f});
  expect_rgb(Colormap::named("gray"), 0.75, {0.75f, 0.75f, 0.75f});
  EXPECT_EQ(Colormap::named("gray").name(), "grey");
  expect_rgb(Colormap::named("green"), 0.5, {0.0f, 0.5f, 0.0f});
  expect_rgb(Colormap::named("magenta"), 0.5, {0.5f, 0.0f, 0.5f});
  expect_rgb(Colormap::named("cyan"), 1.0, {0.0f, 1.0f, 1.0f});
  expect_rgb(Colormap::named("red"), 0.2, {0.2f, 0.0f, 0.0f});
  expect_rgb(Colormap::named("blue"), 0.2, {0.0f, 0.0f, 0.2f});
  expect_rgb(Colormap::named("yellow"), 0.4, {0.4f, 0.4f, 0.0f});
  for (const std::string& n : Colormap::names()) EXPECT_EQ(Colormap::named(n).name(), n);
}

TEST(Colormaps, PointsInterpolateLinearlyAndClamp) {
  const Colormap m = Colormap::from_points(
      {{0.2f, {1.0f, 0.0f, 0.0f}}, {0.6f, {0.0f, 1.0f, 0.0f}}, {1.0f, {0.0f, 0.0f, 2.0f}}});
  expect_rgb(m, 0.0, {1, 0, 0});  // clamped below the first point
  expect_rgb(m, 0.3, {0.75f, 0.25f, 0.0f});
  expect_rgb(m, 0.8, {0.0f, 0.5f, 1.0f});
  const OpacityCurve c = OpacityCurve::from_points({{0.1f, 0.0f}, {0.5f, 2.0f}});
  EXPECT_NEAR(c.at(0.0), 0.0, 1e-12);
  EXPECT_NEAR(c.at(0.2), 0.5, 1e-6);
  EXPECT_NEAR(c.at(0.9), 2.0, 1e-12);  // clamped above the last point
}

TEST(Colormaps, BadInputNamesTheArgumentAndTheRule) {
  EXPECT_EQ(error_argument([] { Colormap::named("jet", "passes[0].colormap"); }),
            "passes[0].colormap");
  EXPECT_EQ(error_argument([] { Colormap::from_points({{0.0f, {1, 1, 1}}}, "cm"); }), "cm");
  EXPECT_EQ(error_argument([] {
              Colormap::from_points({{0.5f, {1, 1, 1}}, {0.5f, {0, 0, 0}}}, "cm");
            }),
            "cm[1].position");  // not strictly increasing
  EXPECT_EQ(error_argument([] {
              Colormap::from_points({{0.0f, {1, 1, 1}}, {1.5f, {0, 0, 0}}}, "cm");
            }),
            "cm[1].position");  // outside [0, 1]
  EXPECT_EQ(error_argument([] {
              Colormap::from_points({{NAN, {1, 1, 1}}, {1.0f, {0, 0, 0}}}, "cm");
            }),
            "cm[0].position");
  EXPECT_EQ(error_argument([] {
              Colormap::from_points({{0.0f, {1, -1, 1}}, {1.0f, {0, 0, 0}}}, "cm");
            }),
            "cm[0].color");
  EXPECT_EQ(error_argument([] { OpacityCurve::from_points({{0.0f, 1.0f}}, "op"); }), "op");
  EXPECT_EQ(error_argument([] {
              OpacityCurve::from_points({{0.5f, 1.0f}, {0.2f, 1.0f}}, "op");
            }),
            "op[1].value");
  EXPECT_EQ(error_argument([] {
              OpacityCurve::from_points({{-0.1f, 1.0f}, {1.0f, 1.0f}}, "op");
            }),
            "op[0].value");
  EXPECT_EQ(error_argument([] {
              OpacityCurve::from_points({{0.0f, -1.0f}, {1.0f, 1.0f}}, "op");
            }),
            "op[0].opacity");
  EXPECT_EQ(error_argument([] {
              OpacityCurve::from_points({{0.0f, INFINITY}, {1.0f, 1.0f}}, "op");
            }),
            "op[0].opacity");
  try {
    Colormap::named("jet", "colormap");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("viridis"), std::string::npos) << e.what();
  }
}

// The baked tables read as a CUDA 1-D linear texture would: every x_i = i/(n-1) falls on entry i,
// and between entries the read is the linear blend of the two.
TEST(TransferTables, CellCentredReadsReproduceTheMap) {
  const Colormap m = Colormap::named("magma");
  core::TransferTables t;
  t.colormap = m.table().data();
  t.n = kTransferTableSize;
  ASSERT_EQ(m.table().size(), 4u * kTransferTableSize);
  for (const double x : {0.0, 0.1, 17.0 / 255.0, 0.5, 0.77, 1.0}) {
    const Vec3 got = t.colormap_at(core::table_coordinate(static_cast<float>(x), 1.0f, t.n));
    double want[3];
    test::reference_colormap(m, x, want);
    EXPECT_NEAR(got.x, want[0], 2e-6) << x;
    EXPECT_NEAR(got.y, want[1], 2e-6) << x;
    EXPECT_NEAR(got.z, want[2], 2e-6) << x;
  }
  // Clamped outside [0, 1].
  EXPECT_NEAR(t.colormap_at(core::table_coordinate(-3.0f, 1.0f, t.n)).x, m.at(0.0).x, 1e-7);
  EXPECT_NEAR(t.colormap_at(core::table_coordinate(5.0f, 1.0f, t.n)).x, m.at(1.0).x, 1e-7);
  // An opacity curve over [0, end].
  const OpacityCurve c = OpacityCurve::from_points({{0.0f, 0.0f}, {3.0f, 6.0f}, {8.0f, 1.0f}});
  core::TransferTables o;
  o.opacity = c.table().data();
  o.n = kTransferTableSize;
  for (const double x : {0.0, 1.0, 3.0, 5.5, 8.0, 12.0}) {
    EXPECT_NEAR(o.opacity_at(core::table_coordinate(static_cast<float>(x), 1.0f / 8.0f, o.n)),
                test::reference_curve(c, x), 2e-5)
        << x;
  }
  EXPECT_NE(c.content_hash(),
            OpacityCurve::from_points({{0.0f, 0.0f}, {3.0f, 6.0f}, {9.0f, 1.0f}}).content_hash());
}

Pass blob_pass() {
  const Volume e = test::blob_volume({20, 16, 14}, 7u, 5, {3.0f, 3.0f, 1.0f, 0.05f});
  Pass p = test::lit_pass(e, e, henyey_greenstein(16, 0.5f));
  p.factors.absorption = 6.0f;
  p.opacity_threshold = 1.0f;  // no early termination: no discrete decision near tau
  return p;
}

double check_against_reference(const Pass& pass, double tolerance = 1e-4) {
  Renderer r = cpu();
  const Image img = r.render(pass, view(), kW, kH);
  const std::vector<double> ref = test::reference_render_transfer(pass, view(), kW, kH);
  double ref2 = 0.0;
  for (const double v : ref) ref2 += v * v;
  EXPECT_GT(ref2, 1e-6) << "the scene renders black: the comparison would be empty";
  const double err = test::relative_l2(img, ref);
  EXPECT_LT(err, tolerance);
  return err;
}

TEST(TransferRender, ColormapMatchesTheReference) {
  Pass p = blob_pass();
  p.colormap = Colormap::named("viridis");
  p.color = {1.0f, 0.9f, 0.8f};  // C still multiplies
  check_against_reference(p);
  p.emission->set_window(Window{0.1, 0.9});  // t = v through E's own window
  check_against_reference(p);
  p.emission->set_window(std::nullopt);
}

TEST(TransferRender, OpacityCurveMatchesTheReference) {
  Pass p = blob_pass();
  p.colormap = Colormap::named("magma");
  p.opacity = OpacityCurve::from_points({{0.0f, 0.0f}, {0.3f, 0.5f}, {0.6f, 8.0f}, {1.0f, 2.0f}});
  check_against_reference(p);
}

TEST(TransferRender, OpacityCurveIgnoresAbsorptionVolumeAndItsEmptySpace) {
  // A is zero everywhere: its occupancy grid is empty, yet the opacity curve (non-zero at t = 0,
  // the background) gives every sample an absorption. Skipping must not drop them.
  Pass p = blob_pass();
  p.absorption = Volume::zeros({20, 16, 14}, SampleType::float32);
  p.opacity = OpacityCurve::from_points({{0.0f, 0.4f}, {1.0f, 6.0f}});
  check_against_reference(p);
}

TEST(TransferRender, GradientOpacityMatchesTheReference) {
  Pass p = blob_pass();
  p.gradient_opacity = OpacityCurve::from_points({{0.0f, 0.1f}, {2.0f, 1.0f}, {6.0f, 3.0f}});
  check_against_reference(p);
  p.colormap = Colormap::named("fire");
  p.opacity = OpacityCurve::from_points({{0.0f, 0.0f}, {1.0f, 8.0f}});
  check_against_reference(p);
}

// SPEC §5 with the grey map: f_e * grey(v) * C = f_e * v * C where E's window keeps v in [0, 1]:
// the image is the plain one.
TEST(TransferRender, GreyMapOnAWindowedVolumeIsThePlainRender) {
  Pass p = blob_pass();
  p.illumination.reset();  // reflected light is coloured by grey(t) = t instead of 1
  p.emission->set_window(Window{0.0, 1.2});
  p.color = {0.9f, 0.5f, 0.2f};
  Renderer r = cpu();
  const Image plain = r.render(p, view(), kW, kH);
  p.colormap = Colormap::named("grey");
  const Image grey = r.render(p, view(), kW, kH);
  ASSERT_EQ(plain.rgba.size(), grey.rgba.size());
  double d2 = 0.0, n2 = 0.0;
  for (std::size_t i = 0; i < plain.rgba.size(); ++i) {
    d2 += std::pow(double(plain.rgba[i]) - grey.rgba[i], 2);
    n2 += std::pow(double(plain.rgba[i]), 2);
  }
  ASSERT_GT(n2, 1e-6);
  EXPECT_LT(std::sqrt(d2 / n2), 1e-6);
  p.emission->set_window(std::nullopt);
}

// A constant-valued volume: every sample has t = window(c), so S_rgb / S_a = Delta f_e cmap(t) C
// (SPEC §6 with one colour s per sample), whatever the number of samples.
TEST(TransferRender, ConstantVolumeGivesTheMapsColourInClosedForm) {
  Volume e = Volume::from_vector({8, 8, 8}, std::vector<float>(512, 3.0f));
  e.set_window(Window{1.0, 5.0});  // t = 0.5
  Pass p;
  p.emission = e;
  p.absorption = e;
  p.factors = {2.0f, 4.0f, 1.0f};
  p.color = {1.0f, 0.5f, 0.25f};
  p.opacity_threshold = 1.0f;
  p.colormap = Colormap::from_points({{0.0f, {0, 0, 0}}, {1.0f, {0.2f, 0.6f, 1.0f}}});
  Renderer r = cpu();
  Camera c;
  const Image img = r.render(p, c, 8, 8);
  const float* px = img.pixel(4, 4);
  ASSERT_GT(px[3], 0.0f);
  const double step = test::reference_default_step({8, 8, 8});
  const double want[3] = {step * 2.0 * 0.1 * 1.0, step * 2.0 * 0.3 * 0.5, step * 2.0 * 0.5 * 0.25};
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(px[i] / px[3], want[i], 1e-6 * want[i] + 1e-9) << i;
  // S_a = 1 - (1 - alpha)^n for the n samples of pixel (4, 4)'s ray, which enters the cube
  // [-1, 1]^3 through z = -1 and leaves through z = 1: t in [5/w_z, 7/w_z].
  const double wz = 3.0 / std::sqrt(0.125 * 0.125 * 2.0 + 9.0);
  const double n = std::floor((7.0 - 5.0) / wz / step) + 1.0;
  const double alpha = 1.0 - std::exp(-4.0 * 0.5 * step);
  EXPECT_NEAR(px[3], 1.0 - std::pow(1.0 - alpha, n), 1e-5);
}

// The projection modes and the isosurface colour their value through the colormap
// (docs/modes.md): a 16^3 ramp along z, v(voxel k) = k, windowed [0, 20], seen along +z
// through the centre pixel of a 9 x 9 image. Its MIP is v = 15 (the far voxels), t = 0.75; its
// MinIP v = 0; the isosurface of t = 0.5 is drawn flat (no lights) in the colour of its level.
TEST(TransferRender, ModesColourTheirValueThroughTheColormap) {
  std::vector<float> data(16 * 16 * 16);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<float>(i / 256);
  Volume e = Volume::from_vector({16, 16, 16}, std::move(data));
  e.set_window(Window{0.0, 20.0});
  Pass p;
  p.emission = e;
  p.absorption = e;
  p.color = {1.0f, 0.5f, 1.0f};
  p.colormap = Colormap::from_points({{0.0f, {0, 0, 1}}, {1.0f, {1, 0, 0}}});
  Renderer r = cpu();
  const auto centre = [&](RenderMode mode) {
    Pass q = p;
    q.mode = mode;
    q.iso_level = 0.5f;
    const Image img = r.render(q, Camera{}, 9, 9);
    const float* px = img.pixel(4, 4);
    return std::vector<double>{px[0], px[1], px[2], px[3]};
  };
  const auto expect_rgba = [](const std::vector<double>& got, double t, const char* what) {
    // cmap(t) = (t, 0, 1 - t), times C = (1, 0.5, 1); alpha 1.
    EXPECT_NEAR(got[0], t, 1e-5) << what;
    EXPECT_NEAR(got[1], 0.0, 1e-6) << what;
    EXPECT_NEAR(got[2], 1.0 - t, 1e-5) << what;
    EXPECT_EQ(got[3], 1.0) << what;
  };
  expect_rgba(centre(RenderMode::mip), 0.75, "mip");
  expect_rgba(centre(RenderMode::minip), 0.0, "minip");
  expect_rgba(centre(RenderMode::isosurface), 0.5, "isosurface");
}

TEST(TransferRender, SampleTypesRenderIdenticallyThroughAColormap) {
  std::vector<std::uint8_t> u8(18 * 14 * 12);
  for (std::size_t i = 0; i < u8.size(); ++i) u8[i] = static_cast<std::uint8_t>((i * 37) % 201);
  std::vector<std::uint16_t> u16(u8.begin(), u8.end());
  std::vector<float> f32(u8.begin(), u8.end());
  const Dims d{18, 14, 12};
  Renderer r = cpu();
  std::vector<Image> images;
  for (const Volume& v :
       {Volume::from_vector(d, u8), Volume::from_vector(d, u16), Volume::from_vector(d, f32)}) {
    Pass p;
    p.emission = v;
    p.absorption = v;
    p.factors.absorption = 0.02f;
    p.colormap = Colormap::named("inferno");
    p.opacity = OpacityCurve::from_points({{0.0f, 0.0f}, {1.0f, 5.0f}});
    images.push_back(r.render(p, view(), 24, 20));
  }
  double n2 = 0.0;
  for (const float x : images[2].rgba) n2 += double(x) * x;
  ASSERT_GT(n2, 1e-6);
  for (int k = 0; k < 2; ++k) {
    double d2 = 0.0;
    for (std::size_t i = 0; i < images[2].rgba.size(); ++i) {
      d2 += std::pow(double(images[k].rgba[i]) - images[2].rgba[i], 2);
    }
    EXPECT_LT(std::sqrt(d2 / n2), 1e-6) << "type " << k;
  }
}

TEST(TransferRender, OpacityValuesAboveOneAreAnError) {
  Pass p = blob_pass();
  p.opacity = OpacityCurve::from_points({{0.0f, 0.0f}, {2.0f, 1.0f}});
  Renderer r = cpu();
  try {
    r.render(p, view(), 8, 8);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.argument(), "passes[0].opacity[1].value");
  }
}

// ---- scene files, the command line, the example -----------------------------------------------

std::string scene_text(const std::string& pass_keys) {
  return R"({
  "image": {"width": 12, "height": 10},
  "volumes": {"v": {"constant": 0.5}},
  "passes": [{"emission": "v", "absorption": "v")" +
         pass_keys + R"(},
             {"emission": "v", "absorption": "v"}]
})";
}

std::string scene_error(const std::string& pass_keys) {
  try {
    parse_scene(scene_text(pass_keys), ".");
  } catch (const Error& e) {
    return e.argument();
  }
  return "(no error)";
}

TEST(TransferScene, KeysParseAndWriteBack) {
  const Scene s =
      parse_scene(scene_text(R"(, "colormap": "viridis", "opacity": [[0, 0], [0.5, 2], [1, 4]],
                     "gradient_opacity": [[0, 0.25], [3, 1]])"),
                  ".");
  ASSERT_TRUE(s.passes[0].colormap.has_value());
  EXPECT_EQ(s.passes[0].colormap->name(), "viridis");
  EXPECT_NEAR(s.passes[0].opacity->at(0.25), 1.0, 1e-12);
  EXPECT_NEAR(s.passes[0].gradient_opacity->at(1.5), 0.625, 1e-7);
  EXPECT_FALSE(s.passes[1].colormap.has_value());
  const Scene back = parse_scene(scene_to_json(s), ".");
  ASSERT_TRUE(back.passes[0].colormap && back.passes[0].opacity && back.passes[0].gradient_opacity)
      << scene_to_json(s);
  EXPECT_EQ(*back.passes[0].colormap, *s.passes[0].colormap);
  EXPECT_EQ(*back.passes[0].opacity, *s.passes[0].opacity);
  EXPECT_EQ(*back.passes[0].gradient_opacity, *s.passes[0].gradient_opacity);
  EXPECT_FALSE(back.passes[1].colormap.has_value());

  // A map of points is written as its points, to the float.
  const Scene p = parse_scene(scene_text(R"(, "colormap": [[0, 0, 0, 0], [0.3, 0.1, 0.2, 0.3],
                                                            [1, 1, 0.5, 0]])"),
                              ".");
  EXPECT_EQ(p.passes[0].colormap->name(), "");
  expect_rgb(*p.passes[0].colormap, 0.15, {0.05f, 0.1f, 0.15f});
  const Scene p_back = parse_scene(scene_to_json(p), ".");
  ASSERT_TRUE(p_back.passes[0].colormap.has_value()) << scene_to_json(p);
  EXPECT_EQ(*p_back.passes[0].colormap, *p.passes[0].colormap);
}

TEST(TransferScene, BadKeysNameThePath) {
  EXPECT_EQ(scene_error(R"(, "colormap": "jet")"), "passes[0].colormap");
  EXPECT_EQ(scene_error(R"(, "colormap": 3)"), "passes[0].colormap");
  EXPECT_EQ(scene_error(R"(, "colormap": [[0, 1, 1]])"), "passes[0].colormap[0]");
  EXPECT_EQ(scene_error(R"(, "colormap": [[0, 1, 1, 1], [0, 0, 0, "x"]])"),
            "passes[0].colormap[1][3]");
  EXPECT_EQ(scene_error(R"(, "colormap": [[0.5, 1, 1, 1], [0.2, 0, 0, 0]])"),
            "passes[0].colormap[1].position");
  EXPECT_EQ(scene_error(R"(, "opacity": [[0, 1]])"), "passes[0].opacity");
  EXPECT_EQ(scene_error(R"(, "opacity": [[0, 1], [1, -2]])"), "passes[0].opacity[1].opacity");
  EXPECT_EQ(scene_error(R"(, "gradient_opacity": [[0, 1], [0, 2]])"),
            "passes[0].gradient_opacity[1].value");
}

TEST(TransferChoice, NameForEveryPassOrIndexForOne) {
  std::vector<Pass> passes(3);
  apply_colormap_choice(passes, "magma", "--colormap");
  for (const Pass& p : passes) EXPECT_EQ(p.colormap->name(), "magma");
  apply_colormap_choice(passes, "1:green", "--colormap");
  EXPECT_EQ(passes[0].colormap->name(), "magma");
  EXPECT_EQ(passes[1].colormap->name(), "green");
  EXPECT_EQ(passes[2].colormap->name(), "magma");
  for (const char* bad : {"3:green", "x:green", ":green", "1:jet", "jet"}) {
    EXPECT_EQ(error_argument([&] { apply_colormap_choice(passes, bad, "--colormap"); }),
              "--colormap")
        << bad;
  }
}

TEST(TransferExample, ColormapPhantomSceneRenders) {
  const Scene s = load_scene(std::filesystem::path(VOLREN_SOURCE_DIR) /
                             "examples/scenes/colormap_phantom.json");
  ASSERT_EQ(s.passes.size(), 1u);
  EXPECT_EQ(s.passes[0].colormap->name(), "magma");
  Renderer r = cpu();
  const Image img = r.render(s.passes, s.camera, s.width, s.height);
  double sum = 0.0;
  for (const float v : img.rgba) {
    ASSERT_TRUE(std::isfinite(v));
    sum += v;
  }
  EXPECT_GT(sum, 1.0);
}

#if defined(VOLREN_CLI_PATH)
// --colormap I:NAME on the command line is the same image as the scene's colormap key.
TEST(TransferCli, ColormapFlagEqualsTheSceneKey) {
  test::ScratchDir dir;
  const std::filesystem::path plain = dir.write("plain.json", scene_text(""));
  const std::filesystem::path keyed =
      dir.write("keyed.json", scene_text(R"(, "colormap": "cyan")"));
  const test::CliRun a = test::run_cli(dir, "render " + test::shell_quote(plain.string()) +
                                                " --backend cpu --quiet --colormap 0:cyan -o " +
                                                test::shell_quote((dir / "a.npy").string()));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const test::CliRun b = test::run_cli(dir, "render " + test::shell_quote(keyed.string()) +
                                                " --backend cpu --quiet -o " +
                                                test::shell_quote((dir / "b.npy").string()));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const Image ia = read_npy(dir / "a.npy"), ib = read_npy(dir / "b.npy");
  ASSERT_EQ(ia.rgba.size(), ib.rgba.size());
  EXPECT_EQ(ia.rgba, ib.rgba);
  const test::CliRun bad = test::run_cli(
      dir, "render " + test::shell_quote(plain.string()) + " --colormap 5:cyan -o x.npy");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--colormap"), std::string::npos) << bad.err;
}
#endif

}  // namespace
}  // namespace volren
