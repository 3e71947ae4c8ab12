// Clip planes and boxes on the CUDA backend against the CPU backend (SPEC §11: relative L2 <
// 1e-2, no NaN/Inf): the random scenes cut by planes and oriented boxes in both units, several
// passes with different clip lists (one device buffer of slabs for all), long rays cut into
// segments, and a clip region that holds the whole box (bit for bit the unclipped CUDA image).
// The CPU backend's clipping is held to 1e-4 of a float64 evaluation by tests/test_clipping.cpp.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>

#include "gpu/gpu_scenes.hpp"
#include "volren/volren.hpp"

namespace volren::gpu_test {
namespace {

constexpr double kTolerance = 1e-2;

Clipping random_clipping(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Clipping c;
  const int planes = 1 + static_cast<int>(rng() % 2);
  for (int i = 0; i < planes; ++i) c.planes.push_back({{u(rng), u(rng), u(rng)}, 0.3f * u(rng)});
  if (rng() % 2 == 0) {
    ClipBox box;
    box.center = {0.2f * u(rng), 0.2f * u(rng), 0.2f * u(rng)};
    box.size = {1.0f + 0.5f * u(rng), 1.2f + 0.5f * u(rng), 1.0f + 0.5f * u(rng)};
    box.rotation = rotation_x(40.0 * u(rng)) * rotation_z(40.0 * u(rng));
    c.boxes.push_back(box);
  }
  return c;
}

class CudaVsCpuClipped : public ::testing::TestWithParam<std::uint32_t> {};

TEST_P(CudaVsCpuClipped, RelativeL2Below1e2) {
  VOLREN_REQUIRE_CUDA();
  RandomScene s = random_scene(GetParam() + 300);
  std::mt19937 rng(GetParam());
  for (Pass& p : s.passes) p.clipping = random_clipping(rng);
  Renderer gpu = cuda_renderer();
  Renderer cpu = cpu_renderer();
  const Image g = gpu.render(s.passes, s.camera, s.width, s.height);
  const Image c = cpu.render(s.passes, s.camera, s.width, s.height);
  ASSERT_EQ(g.rgba.size(), c.rgba.size());
  EXPECT_TRUE(all_finite(g));
  ASSERT_GT(l2_norm(c), 1e-3) << "the clipped scene renders (nearly) black";
  const double err = relative_l2(g, c);
  std::printf("clipped scene %u: relative L2 %.3e (%s)\n", GetParam(), err, s.description.c_str());
  EXPECT_LT(err, kTolerance);
}

INSTANTIATE_TEST_SUITE_P(Seeds, CudaVsCpuClipped, ::testing::Range(1u, 11u));

TEST(CudaClipping, PhysicalUnitsAndSegmentedRaysMatchTheCpu) {
  VOLREN_REQUIRE_CUDA();
  RandomScene s = random_scene(77);
  Pass& p = s.passes[0];
  p.element_size = {2.0f, 2.5f, 1.5f};
  // The box's x extent in physical units is s_x * n_x.
  const float extent = p.element_size.x * static_cast<float>(p.emission->dims().x);
  ClipBox box;
  box.size = {0.8f * extent, 0.7f * extent, 0.6f * extent};
  box.rotation = rotation_y(30.0);
  box.units = ClipUnits::physical;
  p.clipping.boxes.push_back(box);
  p.clipping.planes.push_back({{0.0f, 1.0f, 0.2f}, -0.1f * extent, ClipUnits::physical});
  p.step = 2e-3f;  // long rays: the backend cuts them into segments
  p.opacity_threshold = 1.0f;
  Renderer gpu = cuda_renderer();
  Renderer cpu = cpu_renderer();
  const Image g = gpu.render(s.passes, s.camera, s.width, s.height);
  const Image c = cpu.render(s.passes, s.camera, s.width, s.height);
  EXPECT_TRUE(all_finite(g));
  ASSERT_GT(l2_norm(c), 1e-3);
  EXPECT_LT(relative_l2(g, c), kTolerance);
}

TEST(CudaClipping, ARegionHoldingTheBoxChangesNothing) {
  VOLREN_REQUIRE_CUDA();
  RandomScene s = random_scene(5);
  Renderer gpu = cuda_renderer();
  const Image plain = gpu.render(s.passes, s.camera, s.width, s.height);
  for (Pass& p : s.passes) {
    p.clipping.planes.push_back({{0.3f, -0.5f, 0.8f}, -10.0f});
    ClipBox box;
    box.size = {10.0f, 10.0f, 10.0f};
    p.clipping.boxes.push_back(box);
  }
  const Image clipped = gpu.render(s.passes, s.camera, s.width, s.height);
  ASSERT_EQ(plain.rgba.size(), clipped.rgba.size());
  EXPECT_EQ(std::memcmp(plain.rgba.data(), clipped.rgba.data(), plain.rgba.size() * sizeof(float)),
            0);
}

}  // namespace
}  // namespace volren::gpu_test
