// Shading models (docs/shading.md) on CUDA vs the CPU backend (relative L2 < 1e-2, no NaN/Inf):
// every model with and without a headlight, 8-bit and float volumes, the isosurface and the
// combined march. The CPU backend is held to 1e-4 of the float64 reference by
// tests/test_shading.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

#include "gpu/gpu_scenes.hpp"
#include "volren/volren.hpp"

namespace volren::gpu_test {
namespace {

constexpr double kTolerance = 1e-2;

Pass shading_pass(SampleType type, ShadingModel model, bool headlight) {
  std::mt19937 rng(23);
  const BlobField f(rng, 4, false);
  const Volume v = make_volume({40, 32, 28}, type, f);
  Pass p;
  p.emission = v;
  p.absorption = v;
  p.element_size = {1.0f, 1.2f, 0.9f};
  p.illumination = henyey_greenstein(32, 0.6f);
  p.lights = {{{0.0f, 5.0f, -5.0f}, {1.0f, 0.9f, 0.8f}},
              {{-4.0f, 0.0f, -3.0f}, {0.3f, 0.3f, 0.5f}}};
  p.factors = {1.0f, 8.0f, 1.5f};
  p.shading.model = model;
  p.shading.blinn_phong = BlinnPhong{0.1f, 0.7f, 0.4f, 16.0f};
  if (headlight) p.shading.headlight = Vec3{0.6f, 0.6f, 0.6f};
  return p;
}

void expect_cuda_matches_cpu(std::vector<Pass> passes, PassCombine combine, const char* what) {
  Camera camera;
  camera.rotate(25, 35, 0);
  Renderer gpu = cuda_renderer();
  Renderer cpu = cpu_renderer();
  Image g = gpu.render(passes, camera, 96, 72, combine);
  Image c = cpu.render(passes, camera, 96, 72, combine);
  if (passes.front().mode == RenderMode::isosurface) {
    // A ray whose samples pass within the 8-bit filter weights' error of the level may hit on
    // one backend and miss on the other: at most 2 % of the hit pixels, left out of the
    // comparison.
    int hit = 0, flipped = 0;
    for (std::size_t i = 0; i < c.rgba.size(); i += 4) {
      hit += c.rgba[i + 3] > 0.0f;
      if (g.rgba[i + 3] == c.rgba[i + 3]) continue;
      ++flipped;
      for (int k = 0; k < 4; ++k) g.rgba[i + k] = c.rgba[i + k] = 0.0f;
    }
    EXPECT_GT(hit, 20);
    EXPECT_LE(flipped, std::max(2, hit / 50));
  }
  EXPECT_TRUE(all_finite(g));
  ASSERT_GT(l2_norm(c), 1e-3) << what << ": the scene renders (nearly) black";
  const double err = relative_l2(g, c);
  std::printf("%s: relative L2 %.3e\n", what, err);
  EXPECT_LT(err, kTolerance) << what;
}

TEST(CudaShading, EveryModelMatchesCpu) {
  VOLREN_REQUIRE_CUDA();
  for (const SampleType t : {SampleType::float32, SampleType::uint8}) {
    for (const ShadingModel m : {ShadingModel::table, ShadingModel::lambert,
                                 ShadingModel::blinn_phong, ShadingModel::none}) {
      for (const bool head : {false, true}) {
        const Pass p = shading_pass(t, m, head);
        expect_cuda_matches_cpu({p}, PassCombine::sum, to_string(m));
      }
    }
  }
}

TEST(CudaShading, LambertWithoutTableMatchesCpu) {
  VOLREN_REQUIRE_CUDA();
  Pass p = shading_pass(SampleType::float32, ShadingModel::lambert, true);
  p.illumination.reset();  // the analytic models need no table
  expect_cuda_matches_cpu({p}, PassCombine::sum, "lambert, no table");
}

TEST(CudaShading, IsosurfaceAndCombinedMatchCpu) {
  VOLREN_REQUIRE_CUDA();
  for (const ShadingModel m : {ShadingModel::lambert, ShadingModel::blinn_phong}) {
    Pass iso = shading_pass(SampleType::float32, m, true);
    iso.mode = RenderMode::isosurface;
    iso.iso_level = 0.3f;
    expect_cuda_matches_cpu({iso}, PassCombine::sum, "isosurface");
    Pass a = shading_pass(SampleType::float32, m, true);
    Pass b = shading_pass(SampleType::uint8, ShadingModel::table, false);
    b.color = {0.3f, 0.6f, 1.0f};
    expect_cuda_matches_cpu({a, b}, PassCombine::composite, "combined march");
  }
}

}  // namespace
}  // namespace volren::gpu_test
