// Volume windows (SPEC §1): samples become clamp((v - lo)/(hi - lo), 0, 1) at sample time, an
// "auto" window takes lo and hi from the volume's percentiles, and empty-space skipping stays
// exact under any window.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <span>
#include <vector>

#include "core/empty_space.hpp"
#include "core/integrator.hpp"
#include "core/sampler.hpp"
#include "render/backend.hpp"
#include "render/occupancy_grid.hpp"
#include "render/prepare.hpp"
#include "support/blobs.hpp"
#include "support/reference.hpp"
#include "volren/error.hpp"
#include "volren/illumination.hpp"
#include "volren/renderer.hpp"

namespace volren {
namespace {

void serial_for(std::size_t n, const std::function<void(std::size_t)>& fn) {
  for (std::size_t i = 0; i < n; ++i) fn(i);
}

Camera test_camera(int variant) {
  Camera cam;
  cam.rotate(30.0 + 25.0 * variant, -20.0 + 10.0 * variant, 5.0 * variant);
  return cam;
}

Pass lit(const Volume& e) {
  Pass pass;
  pass.emission = e;
  pass.absorption = e;
  pass.illumination = henyey_greenstein(16, 0.5f);
  pass.lights = {{{1.0f, 4.0f, -5.0f}, {1.0f, 0.9f, 0.7f}}};
  pass.element_size = {1.0f, 1.3f, 0.7f};
  pass.factors = {2.0f, 4.0f, 1.0f};
  return pass;
}

bool same_bits(const Image& a, const Image& b) {
  return a.rgba.size() == b.rgba.size() &&
         std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)) == 0;
}

double max_abs_difference(const Image& a, const Image& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.rgba.size(); ++i) {
    m = std::max(m, std::abs(double(a.rgba[i]) - double(b.rgba[i])));
  }
  return m;
}

TEST(Windows, ConstantVolumeMapsToItsClosedForm) {
  // 3000 through [1000, 5000] is (3000 - 1000) / 4000 = 0.5 everywhere: the same image as a
  // volume holding 0.5 (constant volumes: no gradient, so only emission and absorption count).
  const Dims d{6, 5, 4};
  Volume windowed = Volume::from_vector(d, std::vector<std::uint16_t>(d.count(), 3000));
  windowed.set_window(Window{1000.0, 5000.0});
  const Volume half = Volume::from_vector(d, std::vector<float>(d.count(), 0.5f));
  Renderer renderer({.backend = Backend::cpu, .threads = 2});
  const Image a = renderer.render(lit(windowed), test_camera(0), 20, 16);
  const Image b = renderer.render(lit(half), test_camera(0), 20, 16);
  EXPECT_LE(max_abs_difference(a, b), 1e-6);
  double alpha = 0.0;
  for (std::size_t i = 3; i < b.rgba.size(); i += 4) alpha += b.rgba[i];
  EXPECT_GT(alpha, 1.0);

  // Clamped below lo (0: nothing is drawn) and above hi (1).
  Volume below = Volume::from_vector(d, std::vector<std::uint16_t>(d.count(), 700));
  below.set_window(Window{1000.0, 5000.0});
  for (float v : renderer.render(lit(below), test_camera(0), 20, 16).rgba) ASSERT_EQ(v, 0.0f);
  Volume above = Volume::from_vector(d, std::vector<float>(d.count(), 9000.0f));
  above.set_window(Window{1000.0, 5000.0});
  const Volume one = Volume::from_vector(d, std::vector<float>(d.count(), 1.0f));
  EXPECT_LE(max_abs_difference(renderer.render(lit(above), test_camera(1), 20, 16),
                               renderer.render(lit(one), test_camera(1), 20, 16)),
            1e-6);

  // A 1x1x1 constant goes through its window too.
  Volume c = Volume::constant(3000.0f);
  c.set_window(Window{1000.0, 5000.0});
  const core::SampleWindow w = detail::sample_window_of(c);
  EXPECT_EQ(core::apply_window(w, 3000.0f), 0.5f);
  EXPECT_EQ(core::apply_window(w, 0.0f), 0.0f);
  EXPECT_EQ(core::apply_window(w, 1e9f), 1.0f);
}

TEST(Windows, MatchFloat64Reference) {
  std::mt19937 rng(5);
  const Volume blobs = test::blob_volume({20, 16, 14}, 21, 6, {2.0f, 3.0f, 4000.0f, 200.0f});
  // The same field as uint16 (stored units), windowed differently.
  std::vector<std::uint16_t> u16;
  for (float v : blobs.view<float>()) u16.push_back(static_cast<std::uint16_t>(std::lround(v)));
  Volume e16 = Volume::from_vector(blobs.dims(), std::move(u16));
  Volume e32 = blobs.clone();
  const Window windows[] = {Window{500.0, 3500.0}, Window{-1000.0, 2000.0}, Window::automatic()};
  Renderer renderer({.backend = Backend::cpu, .threads = 2});
  int variant = 0;
  for (const Window& w : windows) {
    for (Volume* e : {&e16, &e32}) {
      e->set_window(w);
      Pass pass = lit(*e);
      pass.gradient_mode =
          variant % 2 == 0 ? GradientMode::on_the_fly : GradientMode::on_the_fly_original;
      const Camera cam = test_camera(variant);
      const Image img = renderer.render(pass, cam, 32, 24);
      const auto ref = test::reference_render(std::span<const Pass>(&pass, 1), cam, 32, 24);
      ASSERT_TRUE(test::all_finite(img));
      EXPECT_LT(test::relative_l2(img, ref), 1e-4) << "window " << variant;
      ++variant;
    }
  }
  // A window changes the image and not the volume's version.
  const std::uint64_t version = e32.version();
  e32.set_window(Window{500.0, 3500.0});
  const Image a = renderer.render(lit(e32), test_camera(0), 24, 18);
  e32.set_window(Window{100.0, 1500.0});
  const Image b = renderer.render(lit(e32), test_camera(0), 24, 18);
  EXPECT_EQ(e32.version(), version);
  EXPECT_GT(max_abs_difference(a, b), 1e-3);
  e32.set_window(std::nullopt);
  EXPECT_FALSE(e32.window().has_value());
}

TEST(Windows, SameNumbersInEveryTypeRenderAlike) {
  // Integers 0..255 stored as uint8, uint16 and float32 give the same image (SPEC §1).
  const Volume f = test::blob_volume({18, 14, 12}, 8, 5, {2.0f, 3.0f, 200.0f, 10.0f});
  std::vector<std::uint8_t> d8;
  std::vector<float> d32;
  for (float v : f.view<float>()) {
    const auto i = static_cast<std::uint8_t>(std::min(255.0f, std::round(v)));
    d8.push_back(i);
    d32.push_back(i);
  }
  const std::vector<std::uint16_t> d16(d8.begin(), d8.end());
  const Volume v8 = Volume::from_vector(f.dims(), d8);
  const Volume v16 = Volume::from_vector(f.dims(), d16);
  const Volume v32 = Volume::from_vector(f.dims(), d32);
  Renderer renderer({.backend = Backend::cpu, .threads = 2});
  for (int variant = 0; variant < 2; ++variant) {
    Pass p32 = lit(v32), p16 = lit(v16), p8 = lit(v8);
    for (Pass* p : {&p32, &p16, &p8}) p->factors = {0.02f, 0.05f, 1.0f};
    const Image i32 = renderer.render(p32, test_camera(variant), 24, 18);
    const Image i16 = renderer.render(p16, test_camera(variant), 24, 18);
    const Image i8 = renderer.render(p8, test_camera(variant), 24, 18);
    double peak = 0.0;
    for (float v : i32.rgba) peak = std::max(peak, double(v));
    ASSERT_GT(peak, 1e-3);
    EXPECT_LE(max_abs_difference(i16, i32), 1e-6 * peak);
    EXPECT_LE(max_abs_difference(i8, i32), 1e-6 * peak);
  }
}

/// The SPEC rule for "auto", evaluated on a sorted copy.
Window expected_auto(std::vector<double> values) {
  std::vector<double> finite;
  for (double v : values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  if (finite.empty()) return {0.0, 1.0};
  std::sort(finite.begin(), finite.end());
  const double n1 = static_cast<double>(finite.size() - 1);
  double lo = finite[static_cast<std::size_t>(std::floor(0.005 * n1))];
  double hi = finite[static_cast<std::size_t>(std::ceil(0.995 * n1))];
  if (lo == hi) {
    lo = finite.front();
    hi = finite.back();
  }
  if (lo == hi) return lo > 0.0 ? Window{lo - 1.0, lo} : Window{lo, lo + 1.0};
  return {lo, hi};
}

TEST(Windows, AutoIsThePercentilesOfTheValues) {
  std::mt19937 rng(17);
  std::normal_distribution<float> gauss(100.0f, 30.0f);
  const Dims d{23, 17, 11};  // 4301 voxels, 4299 finite: the ranks are 21 and 4277
  std::vector<float> f(d.count());
  for (float& v : f) v = gauss(rng);
  f[7] = std::numeric_limits<float>::quiet_NaN();  // non-finite voxels do not count
  f[99] = std::numeric_limits<float>::infinity();
  const Volume vf = Volume::from_vector(d, f);
  const Window wf = vf.auto_window();
  const Window ef = expected_auto(std::vector<double>(f.begin(), f.end()));
  EXPECT_EQ(wf.lo, ef.lo);
  EXPECT_EQ(wf.hi, ef.hi);
  EXPECT_FALSE(wf.is_automatic);
  EXPECT_LT(wf.lo, 100.0 - 60.0);  // about 2.6 sigma below the mean
  EXPECT_GT(wf.hi, 100.0 + 60.0);

  std::uniform_int_distribution<int> ints(0, 60000);
  std::vector<std::uint16_t> u(d.count());
  for (auto& v : u) v = static_cast<std::uint16_t>(ints(rng));
  const Volume vu = Volume::from_vector(d, u);
  const Window eu = expected_auto(std::vector<double>(u.begin(), u.end()));
  EXPECT_EQ(vu.auto_window().lo, eu.lo);
  EXPECT_EQ(vu.auto_window().hi, eu.hi);

  // Fallbacks: few distinct values (the percentiles agree: min and max), all equal.
  std::vector<std::uint8_t> mostly(1000, 7);
  mostly[3] = 2;
  mostly[500] = 9;
  EXPECT_EQ(Volume::from_vector({1000, 1, 1}, mostly).auto_window(), (Window{2.0, 9.0}));
  EXPECT_EQ(Volume::from_vector({4, 1, 1}, std::vector<float>(4, 5.0f)).auto_window(),
            (Window{4.0, 5.0}));
  EXPECT_EQ(Volume::from_vector({4, 1, 1}, std::vector<float>(4, 0.0f)).auto_window(),
            (Window{0.0, 1.0}));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(Volume::from_vector({2, 1, 1}, std::vector<float>{nan, nan}).auto_window(),
            (Window{0.0, 1.0}));

  // An automatic window renders as its resolved [lo, hi] does.
  Volume a = vf.clone();
  a.set_window(Window::automatic());
  EXPECT_TRUE(a.window()->is_automatic);
  EXPECT_EQ(*a.effective_window(), wf);
  // Cached per version: a change of the data is seen.
  a.edit<float>()[0] = 1e6f;
  a.edit<float>()[1] = 1e6f;
  std::vector<float> f2 = f;
  f2[0] = f2[1] = 1e6f;
  const Window e2 = expected_auto(std::vector<double>(f2.begin(), f2.end()));
  EXPECT_EQ(a.auto_window().hi, e2.hi);
}

TEST(Windows, BadWindowsAreRejected) {
  Volume v = Volume::zeros({2, 2, 2}, SampleType::float32);
  for (const Window& w :
       {Window{5.0, 5.0}, Window{6.0, 5.0}, Window{std::numeric_limits<double>::quiet_NaN(), 1.0},
        Window{0.0, std::numeric_limits<double>::infinity()}}) {
    try {
      v.set_window(w);
      FAIL() << "accepted [" << w.lo << ", " << w.hi << "]";
    } catch (const Error& e) {
      EXPECT_EQ(e.argument(), "window");
      EXPECT_NE(std::string(e.what()).find("lo < hi"), std::string::npos) << e.what();
    }
  }
  EXPECT_FALSE(v.window().has_value());
}

TEST(Windows, MaskThresholdsTheWindowedValue) {
  // A mask volume 0 .. 4096 along x with window [0, 4096] and threshold 0.5 selects the samples
  // above 2048 (1/4096 is exact in float, so the two cuts agree bit for bit).
  const Dims d{16, 4, 4};
  std::vector<float> ramp(d.count());
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = 4096.0f * ((i % d.x) + 0.5f) / d.x;
  Volume m = Volume::from_vector(d, ramp);
  m.set_window(Window{0.0, 4096.0});
  const Volume raw_half = Volume::from_vector(d, ramp);  // the same cut as raw threshold 2048
  const Volume e = test::blob_volume({16, 12, 10}, 3, 5, {2.0f, 3.0f, 3.0f, 0.2f});
  Pass windowed = lit(e), raw = lit(e);
  windowed.masks.push_back({Mask::threshold(m, 0.5f), {0.0f, 0.0f, 1.0f}});
  raw.masks.push_back({Mask::threshold(raw_half, 2048.0f), {0.0f, 0.0f, 1.0f}});
  Renderer renderer({.backend = Backend::cpu});
  EXPECT_TRUE(same_bits(renderer.render(windowed, test_camera(0), 24, 18),
                        renderer.render(raw, test_camera(0), 24, 18)));
}

TEST(Windows, SkippingStaysExact) {
  // Sparse blobs over an exact-zero background, and a floor of uniform cells; windows with
  // lo >= 0 (empty cells stay empty), lo < 0 (the background is not empty any more) and one
  // below the floor's value (uniform cells of windowed value 0).
  const Volume sparse = test::blob_volume({40, 32, 28}, 11, 3, {1.5f, 3.0f, 4.0f, 0.0f});
  const Volume floor = test::blob_volume({40, 32, 28}, 12, 3, {1.5f, 3.0f, 4.0f, 0.5f});
  const Volume hg = henyey_greenstein(16, 0.5f);
  const Window windows[] = {Window{0.2, 3.0}, Window{-1.0, 3.0}, Window{0.6, 2.0},
                            Window{0.0, 0.8}};
  int variant = 0;
  for (const Volume* source : {&sparse, &floor}) {
    for (const Window& w : windows) {
      Volume e = source->clone();
      e.set_window(w);
      Pass pass = test::lit_pass(e, e, hg);
      pass.factors.absorption = 3.0f;
      Camera cam;
      cam.rotate(20.0 * variant, 35.0, -10.0 * variant);
      const int W = 40, H = 30;
      const auto scene = detail::prepare_scene(std::span<const Pass>(&pass, 1), cam, W, H, 1 << 16,
                                               [](Warning) {});
      core::PassParams p = scene.passes[0].params;
      p.lights = scene.passes[0].lights.data();
      const core::SampleWindow sw = detail::sample_window_of(e);
      core::SoftwareSampler s;
      const auto view = [&](const Volume& v) {
        return core::VolumeView{v.data(),        v.type(),        int(v.dims().x),
                                int(v.dims().y), int(v.dims().z), detail::sample_window_of(v)};
      };
      s.emission = {static_cast<const float*>(e.data()), int(e.dims().x), int(e.dims().y),
                    int(e.dims().z), sw};
      s.absorption = view(e);
      s.absorption_is_emission = true;
      s.reflection = view(pass.reflection);
      s.illumination = view(hg);
      const core::OccupancyData g = core::build_occupancy(e, serial_for);
      const core::UniformRuns runs = core::uniform_runs_for(pass, p, core::kCellVoxels);
      const core::SkipEmptySpace skip = core::skip_empty_space(g.view(), p.box_half, sw);
      const core::SkipWithRuns with_runs =
          core::skip_with_runs(g.view(), p.box_half, runs.emission, runs.emission_constant, sw);
      double energy = 0.0;
      for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
          const core::Ray ray = core::camera_ray(scene.camera, x, y);
          const core::Rgba plain = core::integrate_ray(p, s, ray);
          const core::Rgba fast = core::integrate_ray(p, s, ray, skip);
          ASSERT_EQ(std::memcmp(&plain, &fast, sizeof plain), 0)
              << "pixel " << x << "," << y << " variant " << variant;
          // Closed-form runs through uniform cells agree up to float rounding.
          const core::Rgba run = core::integrate_ray(p, s, ray, with_runs);
          ASSERT_NEAR(plain.a, run.a, 1e-5f) << "pixel " << x << "," << y << " variant " << variant;
          ASSERT_NEAR(plain.r, run.r, 1e-5f * (1.0f + std::abs(plain.r)));
          energy += plain.a;
        }
      EXPECT_GT(energy, 1.0) << "variant " << variant << ": the image must not be empty";
      ++variant;
    }
  }
}

}  // namespace
}  // namespace volren
