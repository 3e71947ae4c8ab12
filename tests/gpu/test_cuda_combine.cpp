// The combined march (docs/combine.md) on CUDA vs the CPU backend (SPEC §11: relative L2 <
// 1e-2, no NaN/Inf). The CPU combined march is held to 1e-4 of the float64 reference by
// tests/test_combine.cpp.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "gpu/gpu_scenes.hpp"
#include "volren/volren.hpp"

namespace volren::gpu_test {
namespace {

// Two phantom channels of different sample types and boxes, lit, one with a mask.
std::vector<Pass> two_channels(const Phantom& ph, const Volume& hg) {
  std::vector<Pass> passes(2);
  passes[0].emission = ph.anatomy;
  passes[0].absorption = ph.anatomy;
  passes[0].illumination = hg;
  passes[0].lights = {{{0.0f, 5.0f, -5.0f}, {1.0f, 0.9f, 0.8f}}};
  passes[0].color = {1.0f, 0.4f, 0.3f};
  passes[0].opacity_threshold = 0.9f;
  passes[0].masks.push_back({Mask::half_space(0, true, 0.0f), {0.3f, 0.3f, 1.0f}});
  passes[1].emission = ph.expression;
  passes[1].absorption = ph.expression;
  passes[1].illumination = hg;
  passes[1].lights = passes[0].lights;
  passes[1].color = {0.2f, 1.0f, 0.3f};
  passes[1].factors.absorption = 3.0f;
  passes[1].element_size = {1.0f, 1.2f, 0.9f};
  return passes;
}

TEST(CudaCombine, MatchesCpu) {
  VOLREN_REQUIRE_CUDA();
  PhantomOptions o;
  o.dims = {64, 40, 40};
  const Phantom ph = make_phantom(o);
  const std::vector<Pass> passes = two_channels(ph, henyey_greenstein(32, 0.8f));
  Camera cam;
  cam.rotate(90, 0, 0).rotate(-15, 15, 15);
  Renderer gpu = cuda_renderer();
  Renderer cpu = cpu_renderer();
  const Image g = gpu.render(passes, cam, 96, 64, PassCombine::composite);
  const Image c = cpu.render(passes, cam, 96, 64, PassCombine::composite);
  EXPECT_TRUE(all_finite(g));
  ASSERT_GT(l2_norm(c), 1e-3);
  const double err = relative_l2(g, c);
  std::printf("combined phantom: relative L2 %.3e\n", err);
  EXPECT_LT(err, 1e-2);
  // The sum differs from the combined image (the channels occlude each other), on both.
  const Image g_sum = gpu.render(passes, cam, 96, 64);
  EXPECT_GT(relative_l2(g_sum, g), 1e-2);
}

TEST(CudaCombine, OnePassEqualsPlainRender) {
  VOLREN_REQUIRE_CUDA();
  PhantomOptions o;
  o.dims = {48, 32, 32};
  const Phantom ph = make_phantom(o);
  const std::vector<Pass> passes = two_channels(ph, henyey_greenstein(32, 0.8f));
  Camera cam;
  cam.rotate(20, 30, 0);
  Renderer gpu = cuda_renderer();
  const Image plain = gpu.render(passes[1], cam, 64, 48);
  const Image combined =
      gpu.render(std::span<const Pass>(passes.data() + 1, 1), cam, 64, 48, PassCombine::composite);
  EXPECT_LT(relative_l2(combined, plain), 1e-4);
}

}  // namespace
}  // namespace volren::gpu_test
