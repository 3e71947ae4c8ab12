// Tricubic interpolation (docs/interpolation.md): the B-spline prefilter and both cubic filters
// against closed forms and the float64 reference (support/reference_interpolation.hpp); CPU
// renders in every mode that samples E against that reference; the coefficient cache's memory.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/interpolation.hpp"
#include "support/blobs.hpp"
#include "support/reference.hpp"
#include "support/reference_interpolation.hpp"
#include "volren/camera.hpp"
#include "volren/error.hpp"
#include "volren/illumination.hpp"
#include "volren/interpolation.hpp"
#include "volren/limits.hpp"
#include "volren/pass.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"
#include "volren/volume.hpp"

namespace {

using volren::Dims;
using volren::Interpolation;
using volren::Pass;
using volren::Vec3;
using volren::Volume;

template <class F>
Volume volume_of(Dims d, F f) {
  std::vector<float> v(d.count());
  for (std::size_t k = 0; k < d.z; ++k)
    for (std::size_t j = 0; j < d.y; ++j)
      for (std::size_t i = 0; i < d.x; ++i)
        v[i + d.x * (j + d.y * k)] = static_cast<float>(f(double(i), double(j), double(k)));
  return Volume::from_vector(d, std::move(v));
}

Volume random_volume(Dims d, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 2.0);
  return volume_of(d, [&](double, double, double) { return u(rng); });
}

volren::core::VolumeView view_of(const Volume& v) {
  const Dims d = v.dims();
  return {v.data(), v.type(), int(d.x), int(d.y), int(d.z), {}};
}

// q of voxel coordinate g along an axis of n voxels (SPEC §2: g = q*n - 0.5).
float q_of(double g, std::size_t n) { return static_cast<float>((g + 0.5) / double(n)); }

TEST(Interpolation, NamesRoundTripAndBadNameIsAnError) {
  for (Interpolation i : {Interpolation::trilinear, Interpolation::cubic_bspline,
                          Interpolation::catmull_rom}) {
    EXPECT_EQ(volren::parse_interpolation(volren::to_string(i)), i);
  }
  try {
    volren::parse_interpolation("tricubic", "passes[0].interpolation");
    FAIL() << "no error";
  } catch (const volren::Error& e) {
    EXPECT_EQ(e.category(), volren::ErrorCategory::invalid_argument);
    EXPECT_EQ(e.argument(), "passes[0].interpolation");
    EXPECT_NE(e.rule().find("\"catmull_rom\""), std::string::npos) << e.rule();
  }
}

TEST(Interpolation, UnknownCodeInAPassIsAnError) {
  const Volume v = random_volume({4, 4, 4}, 1);
  Pass pass;
  pass.emission = v;
  pass.absorption = v;
  pass.interpolation = static_cast<Interpolation>(9);
  volren::Renderer r({volren::Backend::cpu, 1});
  try {
    r.render(pass, volren::Camera{}, 4, 4);
    FAIL() << "no error";
  } catch (const volren::Error& e) {
    EXPECT_EQ(e.argument(), "passes[0].interpolation");
  }
}

// The recursive prefilter against the tridiagonal solve of the interpolation conditions, for
// every sample type and for axes of 1, 2 and many voxels.
TEST(Interpolation, PrefilterSolvesTheInterpolationConditions) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> u(0, 60000);
  std::vector<std::uint16_t> data(9 * 7 * 5);
  for (auto& x : data) x = static_cast<std::uint16_t>(u(rng));
  for (const Volume& v : {Volume::from_vector<std::uint16_t>({9, 7, 5}, data),
                          random_volume({1, 2, 13}, 3), random_volume({30, 3, 1}, 4)}) {
    const Volume c = volren::bspline_coefficients(v);
    ASSERT_EQ(c.dims(), v.dims());
    ASSERT_EQ(c.type(), volren::SampleType::float32);
    const std::vector<double> ref = volren::test::reference_bspline_coefficients(v);
    const std::span<const float> got = c.view<float>();
    double scale = 0.0;
    for (double x : ref) scale = std::max(scale, std::abs(x));
    for (std::size_t i = 0; i < ref.size(); ++i) ASSERT_NEAR(got[i], ref[i], 1e-6 * scale) << i;
  }
}

TEST(Interpolation, BsplineReproducesTheVoxelValuesAtVoxelCentres) {
  const Dims d{8, 6, 5};
  const Volume v = random_volume(d, 11);
  const Volume c = volren::bspline_coefficients(v);
  for (std::size_t k = 0; k < d.z; ++k)
    for (std::size_t j = 0; j < d.y; ++j)
      for (std::size_t i = 0; i < d.x; ++i) {
        const Vec3 q{q_of(i, d.x), q_of(j, d.y), q_of(k, d.z)};
        EXPECT_NEAR(volren::core::sample_cubic(view_of(c), q, volren::core::kInterpBspline),
                    v.at(i, j, k), 2e-6)
            << i << " " << j << " " << k;
      }
}

TEST(Interpolation, CatmullRomReproducesTheVoxelValuesAtVoxelCentres) {
  const Dims d{7, 5, 6};
  const Volume v = random_volume(d, 12);
  for (std::size_t k = 0; k < d.z; ++k)
    for (std::size_t j = 0; j < d.y; ++j)
      for (std::size_t i = 0; i < d.x; ++i) {
        const Vec3 q{q_of(i, d.x), q_of(j, d.y), q_of(k, d.z)};
        EXPECT_NEAR(volren::core::sample_cubic(view_of(v), q, volren::core::kInterpCatmullRom),
                    v.at(i, j, k), 1e-6);
      }
}

TEST(Interpolation, BothFiltersReproduceAConstantEverywhere) {
  const Dims d{6, 5, 4};
  const Volume v = volume_of(d, [](double, double, double) { return 2.5; });
  const Volume c = volren::bspline_coefficients(v);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-0.2f, 1.2f);  // outside the box too (clamp to edge)
  for (int n = 0; n < 200; ++n) {
    const Vec3 q{u(rng), u(rng), u(rng)};
    EXPECT_NEAR(volren::core::sample_cubic(view_of(c), q, volren::core::kInterpBspline), 2.5,
                2e-6);
    EXPECT_NEAR(volren::core::sample_cubic(view_of(v), q, volren::core::kInterpCatmullRom), 2.5,
                2e-6);
  }
}

// A quadratic in voxel coordinates and its gradient.
double quadratic(double x, double y, double z) {
  return 1.0 + 0.3 * x - 0.2 * y + 0.05 * z + 0.01 * x * x - 0.02 * y * z + 0.015 * z * z;
}
Vec3 quadratic_gradient(double x, double y, double z) {
  return {float(0.3 + 0.02 * x), float(-0.2 - 0.02 * z), float(0.05 - 0.02 * y + 0.03 * z)};
}

// Away from the faces (the mirrored extension is not the quadratic) the interpolating B-spline
// is the quadratic itself, and so are its central differences of the on-the-fly gradient.
TEST(Interpolation, BsplineReproducesQuadraticDataInTheInterior) {
  const Dims d{40, 40, 40};
  const Volume v = volume_of(d, quadratic);
  volren::core::CubicSoftwareSampler s;
  const Volume c = volren::bspline_coefficients(v);
  s.cubic_emission = view_of(c);
  s.kind = volren::core::kInterpBspline;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(13.0, 26.0);
  const float dq = 0.5f / 40.0f;  // half a voxel, as h = 1/n world units in a cube
  for (int n = 0; n < 100; ++n) {
    const double x = u(rng), y = u(rng), z = u(rng);
    const Vec3 q{q_of(x, 40), q_of(y, 40), q_of(z, 40)};
    EXPECT_NEAR(s.sample_emission(q), quadratic(x, y, z), 2e-5 * 25.0);
    // Catmull-Rom reproduces quadratics too (its tangents are exact for them).
    EXPECT_NEAR(volren::core::sample_cubic(view_of(v), q, volren::core::kInterpCatmullRom),
                quadratic(x, y, z), 2e-5 * 25.0);
    // Differences over one voxel (2 dq * n) are the derivative along g.
    const Vec3 diff = s.emission_differences(q, {dq, dq, dq});
    const Vec3 g = quadratic_gradient(x, y, z);
    EXPECT_NEAR(diff.x, g.x, 2e-4);
    EXPECT_NEAR(diff.y, g.y, 2e-4);
    EXPECT_NEAR(diff.z, g.z, 2e-4);
  }
}

TEST(Interpolation, CatmullRomReproducesLinearDataInTheInterior) {
  const Dims d{12, 10, 9};
  auto linear = [](double x, double y, double z) { return 2.0 + 0.5 * x - 0.25 * y + 0.125 * z; };
  const Volume v = volume_of(d, linear);
  std::mt19937 rng(10);
  for (int n = 0; n < 200; ++n) {
    const double x = std::uniform_real_distribution<double>(1.0, 10.0)(rng);
    const double y = std::uniform_real_distribution<double>(1.0, 8.0)(rng);
    const double z = std::uniform_real_distribution<double>(1.0, 7.0)(rng);
    const Vec3 q{q_of(x, d.x), q_of(y, d.y), q_of(z, d.z)};
    EXPECT_NEAR(volren::core::sample_cubic(view_of(v), q, volren::core::kInterpCatmullRom),
                linear(x, y, z), 1e-5);
  }
}

// The kernel's sum against the reference's, at arbitrary points (faces and outside included).
TEST(Interpolation, CubicSamplesMatchTheReferenceEverywhere) {
  const Dims d{7, 6, 5};
  const Volume v = random_volume(d, 21);
  const Volume c = volren::bspline_coefficients(v);
  const std::vector<double> taps_b = volren::test::reference_bspline_coefficients(v);
  std::vector<double> taps_c(v.view<float>().begin(), v.view<float>().end());
  std::mt19937 rng(22);
  std::uniform_real_distribution<float> u(-0.1f, 1.1f);
  for (int n = 0; n < 300; ++n) {
    const Vec3 q{u(rng), u(rng), u(rng)};
    EXPECT_NEAR(volren::core::sample_cubic(view_of(c), q, volren::core::kInterpBspline),
                volren::test::reference_cubic_sample(taps_b, d, Interpolation::cubic_bspline, q.x,
                                                     q.y, q.z),
                1e-5);
    EXPECT_NEAR(volren::core::sample_cubic(view_of(v), q, volren::core::kInterpCatmullRom),
                volren::test::reference_cubic_sample(taps_c, d, Interpolation::catmull_rom, q.x,
                                                     q.y, q.z),
                1e-5);
  }
}

// A cubic filter rings below 0 next to a spike; a volume without negative voxels samples to
// >= 0 (no negative absorption or light), a signed one keeps the ringing.
TEST(Interpolation, NonNegativeVolumesSampleToAtLeastZero) {
  const Dims d{9, 9, 9};
  std::vector<float> spike(d.count(), 0.0f);
  spike[4 + 9 * (4 + 9 * 4)] = 1.0f;
  std::vector<float> signed_spike = spike;
  signed_spike[0] = -0.01f;  // one negative voxel, far away
  for (Interpolation kind : {Interpolation::cubic_bspline, Interpolation::catmull_rom}) {
    SCOPED_TRACE(volren::to_string(kind));
    const int code = kind == Interpolation::cubic_bspline ? volren::core::kInterpBspline
                                                          : volren::core::kInterpCatmullRom;
    for (bool non_negative : {true, false}) {
      const Volume v = Volume::from_vector(d, non_negative ? spike : signed_spike);
      const Volume c = kind == Interpolation::cubic_bspline ? volren::bspline_coefficients(v) : v;
      const std::vector<double> taps =
          kind == Interpolation::cubic_bspline
              ? volren::test::reference_bspline_coefficients(v)
              : std::vector<double>(v.view<float>().begin(), v.view<float>().end());
      // Between the spike's neighbours the raw cubic is negative (ringing).
      const Vec3 q{q_of(5.5, 9), q_of(4.0, 9), q_of(4.0, 9)};
      const double raw = volren::test::reference_cubic_sample(taps, d, kind, q.x, q.y, q.z);
      ASSERT_LT(raw, -1e-3);
      const float got = volren::core::sample_cubic(
          view_of(c), q, code, volren::core::cubic_floor(v.stats().negative == 0));
      if (non_negative) {
        EXPECT_EQ(got, 0.0f);
      } else {
        EXPECT_NEAR(got, raw, 1e-6);
      }
    }
  }
}

volren::Camera tilted() {
  volren::Camera cam;
  cam.rotate(20.0, -30.0, 10.0);
  cam.distance = 5.0f;
  return cam;
}

Pass lit_blob_pass(Interpolation kind, bool separate_absorption) {
  const Volume e = volren::test::blob_volume({20, 18, 16}, 3, 6, {3.0f, 3.0f, 1.0f, 0.0f});
  const Volume a =
      separate_absorption ? volren::test::blob_volume({20, 18, 16}, 4, 5, {3.0f, 4.0f, 2.0f, 0.0f})
                          : e;
  Pass pass = volren::test::lit_pass(e, a, volren::henyey_greenstein(16));
  if (separate_absorption) {
    // A absorbs where E is about 0: there the normal of E's cubic gradient (tiny ringing) is
    // float noise, so the separate-A renders are unlit (E == A covers the reflected light).
    pass.lights.clear();
  }
  pass.factors = {1.5f, 3.0f, 0.8f};
  pass.interpolation = kind;
  return pass;
}

// CPU renders against the float64 reference: the composite with reflected light (the cubic
// values, absorption and gradient), the MIP and the combined march.
TEST(Interpolation, CpuRenderMatchesTheReference) {
  volren::Renderer r({volren::Backend::cpu, 2});
  const volren::Camera cam = tilted();
  for (Interpolation kind : {Interpolation::cubic_bspline, Interpolation::catmull_rom}) {
    for (bool separate : {false, true}) {
      SCOPED_TRACE(std::string(volren::to_string(kind)) + (separate ? " E != A" : " E == A"));
      Pass pass = lit_blob_pass(kind, separate);
      const auto ref = volren::test::reference_render_cubic(pass, cam, 32, 24);
      EXPECT_LT(volren::test::relative_l2(r.render(pass, cam, 32, 24), ref), 1e-4);
      const Pass one[] = {pass};
      EXPECT_LT(volren::test::relative_l2(
                    r.render(one, cam, 32, 24, volren::PassCombine::composite), ref),
                1e-4);
      // The cubic image is not the trilinear one (the filter is really applied).
      Pass tri = pass;
      tri.interpolation = Interpolation::trilinear;
      EXPECT_GT(volren::test::relative_l2(r.render(tri, cam, 32, 24), ref), 1e-3);
      pass.mode = volren::RenderMode::mip;
      EXPECT_LT(volren::test::relative_l2(r.render(pass, cam, 32, 24),
                                          volren::test::reference_render_cubic(pass, cam, 32, 24,
                                                                               true)),
                1e-4);
    }
  }
}

// A uint16 volume through a window, cubic before the window.
TEST(Interpolation, CpuRenderOfAWindowedIntegerVolumeMatchesTheReference) {
  std::mt19937 rng(31);
  const Volume blobs = volren::test::blob_volume({14, 12, 10}, 8, 5, {2.5f, 2.0f, 1.0f, 0.0f});
  std::vector<std::uint16_t> data;
  for (float x : blobs.view<float>()) data.push_back(static_cast<std::uint16_t>(x * 20000.0f));
  Volume v = Volume::from_vector<std::uint16_t>(blobs.dims(), std::move(data));
  v.set_window(volren::Window{2000.0, 30000.0});
  volren::Renderer r({volren::Backend::cpu, 1});
  for (Interpolation kind : {Interpolation::cubic_bspline, Interpolation::catmull_rom}) {
    Pass pass;
    pass.emission = v;
    pass.absorption = v;
    pass.factors.absorption = 4.0f;
    pass.interpolation = kind;
    EXPECT_LT(volren::test::relative_l2(r.render(pass, tilted(), 24, 20),
                                        volren::test::reference_render_cubic(pass, tilted(), 24,
                                                                             20)),
              1e-4)
        << volren::to_string(kind);
  }
}

// The coefficients are computed once per volume version, reported, counted against the
// host-memory limit, and dropped when no pass uses them any more.
TEST(Interpolation, CoefficientCacheIsCountedAndRefreshedPerVersion) {
  volren::Renderer r({volren::Backend::cpu, 1});
  Pass pass = lit_blob_pass(Interpolation::cubic_bspline, true);
  const std::size_t one = pass.emission->voxel_count() * sizeof(float);
  const std::size_t before = volren::host_bytes_in_use();
  r.render(pass, tilted(), 16, 12);
  EXPECT_EQ(r.memory_report().bspline_coefficient_count, 2u);
  EXPECT_EQ(r.memory_report().bspline_coefficient_bytes, 2 * one);
  EXPECT_EQ(volren::host_bytes_in_use(), before + 2 * one);
  // A new version of E: its coefficients are computed again (the image follows the data).
  for (float& x : pass.emission->edit<float>()) x *= 2.0f;
  const volren::Image second = r.render(pass, tilted(), 16, 12);
  EXPECT_LT(volren::test::relative_l2(second,
                                      volren::test::reference_render_cubic(pass, tilted(), 16, 12)),
            1e-4);
  EXPECT_EQ(r.memory_report().bspline_coefficient_count, 2u);
  pass.interpolation = Interpolation::catmull_rom;  // no coefficients
  r.render(pass, tilted(), 16, 12);
  EXPECT_EQ(r.memory_report().bspline_coefficient_count, 0u);
  EXPECT_EQ(r.memory_report().bspline_coefficient_bytes, 0u);
}

TEST(Interpolation, CoefficientsBeyondTheHostMemoryLimitAreAnError) {
  const Volume v = random_volume({64, 64, 64}, 2);  // 1 MiB
  struct Restore {
    ~Restore() { volren::set_max_host_bytes(0); }
  } restore;
  volren::set_max_host_bytes(volren::host_bytes_in_use() + (3u << 20) / 2);
  try {
    volren::bspline_coefficients(v);
    FAIL() << "no error";
  } catch (const volren::Error& e) {
    EXPECT_EQ(e.category(), volren::ErrorCategory::out_of_host_memory);
    EXPECT_EQ(e.argument(), "volume");
  }
}

}  // namespace

namespace {

std::string scene_with_pass_keys(const std::string& keys) {
  return R"({"image": {"width": 8, "height": 6},
    "volumes": {"v": {"constant": 0.5}},
    "passes": [{"emission": "v", "absorption": "v")" +
         keys + "}]}";
}

TEST(Interpolation, SceneKeyParsesRoundTripsAndIsChecked) {
  for (const char* name : {"cubic_bspline", "catmull_rom", "trilinear"}) {
    const volren::Scene s = volren::parse_scene(
        scene_with_pass_keys(std::string(R"(, "interpolation": ")") + name + "\""), ".");
    ASSERT_EQ(s.passes.size(), 1u);
    EXPECT_EQ(s.passes[0].interpolation, volren::parse_interpolation(name));
    const volren::Scene back = volren::parse_scene(volren::scene_to_json(s), ".");
    EXPECT_EQ(back.passes[0].interpolation, s.passes[0].interpolation);
  }
  // The default is not written.
  const volren::Scene plain = volren::parse_scene(scene_with_pass_keys(""), ".");
  EXPECT_EQ(plain.passes[0].interpolation, Interpolation::trilinear);
  EXPECT_EQ(volren::scene_to_json(plain).find("interpolation"), std::string::npos);
  for (const auto& [keys, rule] :
       {std::pair<std::string, std::string>{R"(, "interpolation": "cubic")", "must be one of"},
        {R"(, "interpolation": 3)", "expected an interpolation name"}}) {
    try {
      (void)volren::parse_scene(scene_with_pass_keys(keys), ".");
      ADD_FAILURE() << "no error for " << keys;
    } catch (const volren::Error& e) {
      EXPECT_EQ(e.argument(), "passes[0].interpolation");
      EXPECT_NE(e.rule().find(rule), std::string::npos) << e.rule();
    }
  }
}

// The example scene (a lit B-spline phantom) renders and matches the reference.
TEST(Interpolation, ExampleSceneMatchesTheReference) {
  const volren::Scene s =
      volren::load_scene(std::string(VOLREN_SOURCE_DIR) + "/examples/scenes/cubic_phantom.json");
  ASSERT_EQ(s.passes.size(), 1u);
  EXPECT_EQ(s.passes[0].interpolation, Interpolation::cubic_bspline);
  volren::Renderer r({volren::Backend::cpu, 2});
  const volren::Image img = r.render(s.passes, s.camera, s.width, s.height);
  double colour = 0.0;
  for (std::size_t i = 0; i < img.rgba.size(); i += 4) colour += img.rgba[i];
  EXPECT_GT(colour, 1.0);
  EXPECT_LT(volren::test::relative_l2(img, volren::test::reference_render_cubic(
                                               s.passes[0], s.camera, s.width, s.height)),
            1e-4);
}

}  // namespace
