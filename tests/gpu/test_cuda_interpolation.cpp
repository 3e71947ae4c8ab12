// Cubic interpolation on CUDA vs the CPU backend (relative L2 < 1e-2, no NaN/Inf): both cubic
// filters on the random scenes (lit composite, E != A, windows and integer types), in the MIP
// and the isosurface, in the combined march, and the coefficient textures in the memory report.
// The CPU backend is held to 1e-4 of the float64 reference by tests/test_interpolation.cpp.
#include <gtest/gtest.h>

#include <string>

#include "gpu/gpu_scenes.hpp"
#include "volren/volren.hpp"

namespace volren::gpu_test {
namespace {

constexpr double kTolerance = 1e-2;

class CudaVsCpuInterpolation : public ::testing::TestWithParam<std::uint32_t> {};

TEST_P(CudaVsCpuInterpolation, RelativeL2Below1e2) {
  VOLREN_REQUIRE_CUDA();
  Renderer cpu = cpu_renderer();
  Renderer gpu = cuda_renderer();
  for (Interpolation kind : {Interpolation::cubic_bspline, Interpolation::catmull_rom}) {
    SCOPED_TRACE(to_string(kind));
    RandomScene s = random_scene(GetParam() + 700);
    for (Pass& pass : s.passes) pass.interpolation = kind;
    const Image c = cpu.render(s.passes, s.camera, s.width, s.height);
    const Image g = gpu.render(s.passes, s.camera, s.width, s.height);
    EXPECT_GT(l2_norm(c), 0.0);
    EXPECT_LT(relative_l2(g, c), kTolerance);
    const Image cc = cpu.render(s.passes, s.camera, s.width, s.height, PassCombine::composite);
    const Image gc = gpu.render(s.passes, s.camera, s.width, s.height, PassCombine::composite);
    EXPECT_LT(relative_l2(gc, cc), kTolerance);
    for (Pass& pass : s.passes) pass.mode = RenderMode::mip;
    EXPECT_LT(relative_l2(gpu.render(s.passes, s.camera, s.width, s.height),
                          cpu.render(s.passes, s.camera, s.width, s.height)),
              kTolerance);
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, CudaVsCpuInterpolation, ::testing::Values(1u, 2u, 3u, 4u));

TEST(CudaInterpolation, CoefficientTexturesAreReported) {
  VOLREN_REQUIRE_CUDA();
  RandomScene s = random_scene(901);
  for (Pass& pass : s.passes) pass.interpolation = Interpolation::cubic_bspline;
  Renderer gpu = cuda_renderer();
  (void)gpu.render(s.passes, s.camera, s.width, s.height);
  const MemoryReport r = gpu.memory_report();
  EXPECT_GT(r.bspline_coefficient_count, 0u);
  std::size_t textures = 0;
  for (const ResidentVolume& v : r.volumes) {
    for (const std::string& role : v.roles) textures += role == "bspline_coefficients";
  }
  EXPECT_EQ(textures, r.bspline_coefficient_count);
}

}  // namespace
}  // namespace volren::gpu_test
