// Rendering modes on CUDA vs the CPU backend (relative L2 < 1e-2, no NaN/Inf): every mode on
// the random scenes, with empty-space skipping over E and without, masks, windows and integer
// types. The CPU backend is held to 1e-4 of the float64
// reference of the modes by tests/test_modes.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "gpu/gpu_scenes.hpp"
#include "volren/volren.hpp"

namespace volren::gpu_test {
namespace {

constexpr double kTolerance = 1e-2;

struct ModeSeed {
  RenderMode mode;
  std::uint32_t seed;
};

// An isosurface ray whose samples pass within the 8-bit filter weights' error of the level may
// hit on one backend and miss on the other: at most 2 % of the hit pixels may differ in coverage
// (alpha summed over the passes); such pixels are then left out of the comparison (set to 0).
void expect_few_coverage_flips(Image& g, Image& c) {
  int hit = 0, flipped = 0;
  for (std::size_t i = 0; i < c.rgba.size(); i += 4) {
    hit += c.rgba[i + 3] > 0.0f;
    if (g.rgba[i + 3] == c.rgba[i + 3]) continue;
    ++flipped;
    for (int k = 0; k < 4; ++k) g.rgba[i + k] = c.rgba[i + k] = 0.0f;
  }
  std::printf("isosurface: %d of %d hit pixels flipped\n", flipped, hit);
  EXPECT_GT(hit, 20);
  EXPECT_LE(flipped, std::max(2, hit / 50));
}

class CudaVsCpuModes : public ::testing::TestWithParam<ModeSeed> {};

TEST_P(CudaVsCpuModes, RelativeL2Below1e2) {
  VOLREN_REQUIRE_CUDA();
  const ModeSeed p = GetParam();
  RandomScene s = random_scene(p.seed + 300);
  std::mt19937 rng(p.seed);
  if (p.seed % 2 == 0) {
    const Volume m = make_volume({13, 11, 9}, SampleType::float32, BlobField(rng, 2, false));
    s.passes[0].masks.push_back({Mask::threshold(m, 0.3f), Factors{0.4f, 1.0f, 0.7f}});
  }
  Renderer cpu = cpu_renderer();
  for (Pass& pass : s.passes) {
    // The isosurface level: half the pass's largest value (its MIP on the CPU), so that rays
    // hit and miss.
    Pass mip = pass;
    mip.mode = RenderMode::mip;
    mip.color = {1.0f, 1.0f, 1.0f};
    const Image m = cpu.render(mip, s.camera, s.width, s.height);
    float peak = 0.0f;
    for (std::size_t i = 0; i < m.rgba.size(); i += 4) peak = std::max(peak, m.rgba[i]);
    pass.mode = p.mode;
    pass.attenuation = 0.8f;
    pass.iso_level = 0.5f * peak;
  }
  SCOPED_TRACE(std::string(to_string(p.mode)) + " " + s.description);
  // Odd seeds without empty-space skipping (the AllSamples instance of the modes' kernel).
  if (p.seed % 2 == 1) setenv("VOLREN_CUDA_EMPTY_SPACE", "0", 1);
  Renderer gpu = cuda_renderer();
  unsetenv("VOLREN_CUDA_EMPTY_SPACE");
  Image g = gpu.render(s.passes, s.camera, s.width, s.height);
  Image c = cpu.render(s.passes, s.camera, s.width, s.height);
  ASSERT_EQ(g.rgba.size(), c.rgba.size());
  EXPECT_TRUE(all_finite(g));
  if (p.mode == RenderMode::isosurface) expect_few_coverage_flips(g, c);
  ASSERT_GT(l2_norm(c), 1e-3) << "scene renders (nearly) black: the comparison would be empty";
  const double err = relative_l2(g, c);
  std::printf("%s seed %u: relative L2 %.3e\n", to_string(p.mode), p.seed, err);
  EXPECT_LT(err, kTolerance);
}

std::vector<ModeSeed> cases() {
  std::vector<ModeSeed> out;
  for (RenderMode m : {RenderMode::mip, RenderMode::minip, RenderMode::average,
                       RenderMode::attenuated_mip, RenderMode::isosurface}) {
    for (std::uint32_t seed = 1; seed <= 4; ++seed) out.push_back({m, seed});
  }
  return out;
}

INSTANTIATE_TEST_SUITE_P(Modes, CudaVsCpuModes, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<ModeSeed>& info) {
                           return std::string(to_string(info.param.mode)) + "_" +
                                  std::to_string(info.param.seed);
                         });

// The example scenes of the modes on both backends.
TEST(CudaModes, ExampleScenesMatchCpu) {
  VOLREN_REQUIRE_CUDA();
  Renderer gpu = cuda_renderer();
  Renderer cpu = cpu_renderer();
  for (const char* name : {"mip_phantom.json", "minip_phantom.json", "average_phantom.json",
                           "attenuated_mip_phantom.json", "isosurface_phantom.json"}) {
    SCOPED_TRACE(name);
    const Scene s = load_scene(std::string(VOLREN_SOURCE_DIR) + "/examples/scenes/" + name);
    Image g = gpu.render(s.passes, s.camera, s.width, s.height);
    Image c = cpu.render(s.passes, s.camera, s.width, s.height);
    EXPECT_TRUE(all_finite(g));
    if (s.passes[0].mode == RenderMode::isosurface) expect_few_coverage_flips(g, c);
    EXPECT_LT(relative_l2(g, c), kTolerance);
  }
}

}  // namespace
}  // namespace volren::gpu_test
