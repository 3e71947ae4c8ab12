// CUDA backend vs CPU backend (SPEC §11): relative L2 < 1e-2 and no NaN/Inf,
// on seeded random scenes and on the case-study phantom. The CPU backend is
// itself held to 1e-4 of an independent float64 evaluation by
// tests/test_accuracy.cpp, so this bounds the CUDA error against the spec.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "gpu/gpu_scenes.hpp"
#include "volren/volren.hpp"

namespace volren::gpu_test {
namespace {

constexpr double kTolerance = 1e-2;

TEST(CudaSelection, AutomaticPicksCudaWhenADeviceExists) {
  VOLREN_REQUIRE_CUDA();
  Renderer r;  // automatic (unless VOLREN_BACKEND overrides)
  if (std::getenv("VOLREN_BACKEND") == nullptr) {
    EXPECT_EQ(r.backend(), Backend::cuda);
  }
  Renderer c = cuda_renderer();
  EXPECT_EQ(c.backend(), Backend::cuda);
  EXPECT_FALSE(c.device_name().empty());
  EXPECT_GE(c.max_image_dimension(), 8192);
  std::printf("CUDA device: %s, max image dimension %d\n", c.device_name().c_str(),
              c.max_image_dimension());
}

TEST(CudaSelection, DeviceOutOfRangeIsAnError) {
  VOLREN_REQUIRE_CUDA();
  RendererOptions o;
  o.backend = Backend::cuda;
  o.device = 1 << 20;
  EXPECT_THROW({ Renderer r(o); }, Error);
}

class CudaVsCpuRandom : public ::testing::TestWithParam<std::uint32_t> {};

TEST_P(CudaVsCpuRandom, RelativeL2Below1e2) {
  VOLREN_REQUIRE_CUDA();
  const RandomScene s = random_scene(GetParam());
  SCOPED_TRACE(s.description);
  Renderer gpu = cuda_renderer();
  Renderer cpu = cpu_renderer();
  const Image g = gpu.render(s.passes, s.camera, s.width, s.height);
  const Image c = cpu.render(s.passes, s.camera, s.width, s.height);
  ASSERT_EQ(g.rgba.size(), c.rgba.size());
  EXPECT_TRUE(all_finite(g));
  ASSERT_GT(l2_norm(c), 1e-3) << "scene renders (nearly) black: the comparison would be empty";
  const double err = relative_l2(g, c);
  std::printf("random scene %u: relative L2 %.3e (%s)\n", GetParam(), err, s.description.c_str());
  EXPECT_LT(err, kTolerance);
}

INSTANTIATE_TEST_SUITE_P(Seeds, CudaVsCpuRandom, ::testing::Range(1u, 21u));

// Masks are evaluated by the shared integrator on both backends: the random
// scenes again with a two-volume mask (union / intersection / difference).
class CudaVsCpuMasked : public ::testing::TestWithParam<std::uint32_t> {};

TEST_P(CudaVsCpuMasked, RelativeL2Below1e2) {
  VOLREN_REQUIRE_CUDA();
  RandomScene s = random_scene(GetParam() + 100);
  std::mt19937 rng(GetParam());
  const Volume m1 = make_volume({17, 13, 11}, SampleType::float32, BlobField(rng, 3, false));
  const Volume m2 = make_volume({9, 12, 7}, SampleType::uint8, BlobField(rng, 2, false));
  const Mask a = Mask::threshold(m1, 0.3f), b = Mask::threshold(m2, 0.4f);
  const Mask masks[3] = {a.unite(b), a.intersect(b), a.subtract(b)};
  s.passes[0].masks.push_back({masks[GetParam() % 3], Factors{0.2f, 0.5f, 1.5f}});
  Renderer gpu = cuda_renderer();
  Renderer cpu = cpu_renderer();
  const Image g = gpu.render(s.passes, s.camera, s.width, s.height);
  const Image c = cpu.render(s.passes, s.camera, s.width, s.height);
  EXPECT_TRUE(all_finite(g));
  ASSERT_GT(l2_norm(c), 1e-3);
  const double err = relative_l2(g, c);
  std::printf("masked scene %u: relative L2 %.3e\n", GetParam(), err);
  EXPECT_LT(err, kTolerance);
}

INSTANTIATE_TEST_SUITE_P(Seeds, CudaVsCpuMasked, ::testing::Range(1u, 7u));

// The SPEC §13 scene on the phantom at a quarter of the paper's size.
class CudaPhantom : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    PhantomOptions o;
    o.dims = {200, 125, 125};
    phantom_ = new Phantom(make_phantom(o));
  }
  static void TearDownTestSuite() {
    delete phantom_;
    phantom_ = nullptr;
  }

  static Pass channel(const Volume& v, Vec3 color) {
    Pass p;
    p.emission = v;
    p.absorption = v;
    p.reflection = Volume::constant(1.0f);
    p.illumination = henyey_greenstein(64, 0.8f);
    p.lights = {{{0.0f, 15.0f, -15.0f}, {1.0f, 1.0f, 1.0f}}};
    p.opacity_threshold = 0.95f;
    p.element_size = phantom_->element_size_um;
    p.color = color;
    return p;
  }

  static Camera camera(double extra_y_deg) {
    Camera c;
    c.focal_length = 3.0f;
    c.distance = 6.0f;
    c.rotate(90, 0, 0).rotate(-15, 15, 15).rotate(0, extra_y_deg, 0);
    return c;
  }

  static Phantom* phantom_;
};
Phantom* CudaPhantom::phantom_ = nullptr;

TEST_F(CudaPhantom, AnatomyMatchesCpu) {
  VOLREN_REQUIRE_CUDA();
  Renderer gpu = cuda_renderer();
  Renderer cpu = cpu_renderer();
  const Pass pass = channel(phantom_->anatomy, {1, 1, 1});
  for (double angle : {0.0, 70.0, 200.0}) {
    const Image g = gpu.render(pass, camera(angle), 200, 125);
    const Image c = cpu.render(pass, camera(angle), 200, 125);
    EXPECT_TRUE(all_finite(g));
    ASSERT_GT(l2_norm(c), 1e-3);
    const double err = relative_l2(g, c);
    std::printf("phantom 200x125x125, angle %.0f: relative L2 %.3e\n", angle, err);
    EXPECT_LT(err, kTolerance) << "angle " << angle;
  }
}

TEST_F(CudaPhantom, TwoChannelSumMatchesCpu) {
  VOLREN_REQUIRE_CUDA();
  Renderer gpu = cuda_renderer();
  Renderer cpu = cpu_renderer();
  const std::vector<Pass> passes = {channel(phantom_->anatomy, {1, 1, 1}),
                                    channel(phantom_->expression, {0.2f, 1.0f, 0.3f})};
  const Image g = gpu.render(passes, camera(35.0), 200, 125);
  const Image c = cpu.render(passes, camera(35.0), 200, 125);
  EXPECT_TRUE(all_finite(g));
  ASSERT_GT(l2_norm(c), 1e-3);
  const double err = relative_l2(g, c);
  std::printf("phantom two channels: relative L2 %.3e\n", err);
  EXPECT_LT(err, kTolerance);
}

// A pass split into many kernel launches (as on a card with a display
// watchdog, where each launch must stay short) gives the same bits as one
// launch; the split is forced with VOLREN_CUDA_TASKS_PER_LAUNCH, which the
// backend reads when it is created. Two passes, so the second launch series
// accumulates onto the first.
TEST_F(CudaPhantom, SplitLaunchesGiveTheSameImage) {
  VOLREN_REQUIRE_CUDA();
  const std::vector<Pass> passes = {channel(phantom_->anatomy, {1, 1, 1}),
                                    channel(phantom_->expression, {0.2f, 1.0f, 0.3f})};
  Renderer whole = cuda_renderer();
  const Image a = whole.render(passes, camera(35.0), 203, 127);  // not a multiple of 8x4
  ASSERT_EQ(setenv("VOLREN_CUDA_TASKS_PER_LAUNCH", "7", 1), 0);
  Renderer split = cuda_renderer();
  unsetenv("VOLREN_CUDA_TASKS_PER_LAUNCH");
  const Image b = split.render(passes, camera(35.0), 203, 127);
  ASSERT_GT(l2_norm(a), 1e-3);
  EXPECT_EQ(a.rgba, b.rgba);
}

// Long rays are cut into segments that different warps integrate
// (VOLREN_CUDA_SEGMENTS forces the count; the default here is 5). Cut or
// whole, the image is the same up to float rounding, also where rays stop
// early (the dense variant: the segment in which a ray passes tau is
// integrated again from the state in front of it), and it matches the CPU.
TEST_F(CudaPhantom, SegmentedRaysMatchWholeRays) {
  VOLREN_REQUIRE_CUDA();
  for (float density : {1.0f, 40.0f}) {
    SCOPED_TRACE("absorption factor " + std::to_string(density));
    std::vector<Pass> passes = {channel(phantom_->anatomy, {1, 1, 1}),
                                channel(phantom_->expression, {0.2f, 1.0f, 0.3f})};
    for (Pass& p : passes) p.factors.absorption = density;
    const Camera cam = camera(35.0);
    Renderer cpu = cpu_renderer();
    const Image reference = cpu.render(passes, cam, 203, 127);
    ASSERT_GT(l2_norm(reference), 1e-3);
    std::vector<Image> images;
    for (const char* segments : {"1", "", "16", "3"}) {
      if (*segments) ASSERT_EQ(setenv("VOLREN_CUDA_SEGMENTS", segments, 1), 0);
      Renderer gpu = cuda_renderer();
      unsetenv("VOLREN_CUDA_SEGMENTS");
      images.push_back(gpu.render(passes, cam, 203, 127));
      EXPECT_TRUE(all_finite(images.back()));
      const double err = relative_l2(images.back(), reference);
      std::printf("segments %s: relative L2 vs CPU %.3e, vs whole rays %.3e\n",
                  *segments ? segments : "default", err, relative_l2(images.back(), images[0]));
      EXPECT_LT(err, kTolerance);
      EXPECT_LT(relative_l2(images.back(), images[0]), 1e-4);
    }
    if (density > 1.0f) {
      const Image anatomy = cpu.render(passes[0], cam, 203, 127);
      std::size_t stopped = 0;
      for (std::size_t i = 3; i < anatomy.rgba.size(); i += 4) stopped += anatomy.rgba[i] > 0.95f;
      EXPECT_GT(stopped, anatomy.rgba.size() / 4 / 40) << "the dense variant must stop many rays";
    }
  }
}

// A background floor (every anatomy voxel >= 0.01, as bench --floor): away
// from the body the cells are uniform, and with VOLREN_CUDA_UNIFORM_RUNS=1
// composited in closed form. The image matches the CPU's (which has its own
// uniform cells, 4 voxels a side) and the GPU's default sample-by-sample
// image, also in the dense variant where rays stop inside the floor.
TEST_F(CudaPhantom, FloorRunsMatchSampleBySample) {
  VOLREN_REQUIRE_CUDA();
  const auto src = phantom_->anatomy.view<float>();
  std::vector<float> raised(src.begin(), src.end());
  for (float& v : raised) v = std::max(v, 0.01f);
  const Volume floored = Volume::from_vector(phantom_->anatomy.dims(), std::move(raised));
  for (float density : {1.0f, 60.0f}) {
    SCOPED_TRACE("absorption factor " + std::to_string(density));
    Pass pass = channel(floored, {1, 1, 1});
    pass.factors.absorption = density;
    const Camera cam = camera(35.0);
    const Image reference = cpu_renderer().render(pass, cam, 203, 127);
    ASSERT_GT(l2_norm(reference), 1e-3);
    Renderer steps = cuda_renderer();
    ASSERT_EQ(setenv("VOLREN_CUDA_UNIFORM_RUNS", "1", 1), 0);
    Renderer runs = cuda_renderer();
    unsetenv("VOLREN_CUDA_UNIFORM_RUNS");
    const Image a = runs.render(pass, cam, 203, 127);
    const Image b = steps.render(pass, cam, 203, 127);
    EXPECT_TRUE(all_finite(a));
    const double err_runs = relative_l2(a, reference), err_steps = relative_l2(b, reference);
    std::printf("floor 0.01, absorption x%.0f: relative L2 vs CPU %.3e (runs), %.3e (sample by "
                "sample); runs vs samples %.3e\n",
                density, err_runs, err_steps, relative_l2(a, b));
    EXPECT_LT(err_runs, kTolerance);
    EXPECT_LT(err_steps, kTolerance);
    EXPECT_LT(relative_l2(a, b), 1e-3);
  }
}

// Integer volumes are normalized-float textures whose reads are multiplied back
// by the type's maximum: the same numbers stored as uint8, uint16 and float32
// render alike (SPEC §1, stored units), lit, on the GPU and against the CPU.
TEST(CudaSampleTypes, SameNumbersInEveryTypeRenderAlike) {
  VOLREN_REQUIRE_CUDA();
  std::mt19937 rng(7);
  const Dims n{20, 17, 23};
  Volume u8 = make_volume(n, SampleType::uint8, BlobField(rng, 4, false));
  u8.set_window(std::nullopt);  // stored units: 0 .. 255
  const auto src = u8.view<std::uint8_t>();
  const Volume u16 = Volume::from_vector(n, std::vector<std::uint16_t>(src.begin(), src.end()));
  const Volume f32 = Volume::from_vector(n, std::vector<float>(src.begin(), src.end()));
  Pass p;
  p.factors = {1.0f / 255.0f, 6.0f / 255.0f, 1.0f};
  p.illumination = henyey_greenstein(16, 0.6f);
  p.lights = {{{2.0f, 5.0f, -6.0f}, {1.0f, 0.9f, 0.8f}}};
  Camera cam;
  cam.rotate(20, 30, 0);
  Renderer gpu = cuda_renderer();
  Renderer cpu = cpu_renderer();
  Pass q = p;
  q.absorption = q.emission = f32;
  const Image ref_gpu = gpu.render(q, cam, 50, 40);
  const Image ref_cpu = cpu.render(q, cam, 50, 40);
  ASSERT_GT(l2_norm(ref_cpu), 1e-3);
  EXPECT_LT(relative_l2(ref_gpu, ref_cpu), kTolerance);
  const Volume* integer_volumes[] = {&u8, &u16};
  for (const Volume* v : integer_volumes) {
    Pass r = p;
    r.absorption = r.emission = *v;
    const Image a = gpu.render(r, cam, 50, 40);
    EXPECT_TRUE(all_finite(a));
    EXPECT_LT(relative_l2(a, ref_gpu), kTolerance) << to_string(v->type());
    EXPECT_LT(relative_l2(a, ref_cpu), kTolerance) << to_string(v->type());
  }
}

// Windows are applied at sample time on the GPU too, with empty-space skipping
// exact under them: windows with lo >= 0 (empty cells skipped), lo < 0 (none
// skipped) and "auto", against the CPU.
TEST(CudaWindows, WindowedScenesMatchTheCpu) {
  VOLREN_REQUIRE_CUDA();
  std::mt19937 rng(11);
  const Dims n{40, 32, 28};
  const Volume base = make_volume(n, SampleType::float32, BlobField(rng, 4, false));
  const Window windows[] = {Window{0.1, 0.7}, Window{-0.5, 1.0}, Window::automatic()};
  Renderer gpu = cuda_renderer();
  Renderer cpu = cpu_renderer();
  for (const Window& w : windows) {
    Volume e = base.clone();
    e.set_window(w);
    Pass p;
    p.absorption = p.emission = e;
    p.factors = {1.0f, 6.0f, 1.0f};
    p.illumination = henyey_greenstein(16, 0.6f);
    p.lights = {{{2.0f, 5.0f, -6.0f}, {1.0f, 0.9f, 0.8f}}};
    Camera cam;
    cam.rotate(30, -20, 10);
    const Image g = gpu.render(p, cam, 48, 36);
    const Image c = cpu.render(p, cam, 48, 36);
    EXPECT_TRUE(all_finite(g));
    ASSERT_GT(l2_norm(c), 1e-3);
    EXPECT_LT(relative_l2(g, c), kTolerance) << w.lo << " " << w.hi;
  }
}

}  // namespace
}  // namespace volren::gpu_test
