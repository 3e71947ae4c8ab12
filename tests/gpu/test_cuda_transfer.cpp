// CUDA vs CPU with transfer functions (docs/transfer.md): colormaps, opacity curves and the
// gradient term read from 1-D textures must give the CPU's image (relative L2 < 1e-2, SPEC §11),
// and changing a map must upload only that map.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "gpu/gpu_scenes.hpp"
#include "volren/volren.hpp"

namespace volren::gpu_test {
namespace {

constexpr double kTolerance = 1e-2;

Pass transfer_pass(SampleType type) {
  std::mt19937 rng(11);
  const BlobField f(rng, 4, false);
  const Volume v = make_volume({40, 32, 28}, type, f);
  Pass p;
  p.emission = v;
  p.absorption = v;
  p.illumination = henyey_greenstein(32, 0.6f);
  p.lights = {{{0.0f, 5.0f, -5.0f}, {1.0f, 0.9f, 0.8f}}};
  p.factors.absorption = 8.0f;
  return p;
}

void expect_cuda_matches_cpu(const Pass& pass, const char* what) {
  Camera camera;
  camera.rotate(25, 35, 0);
  Renderer gpu = cuda_renderer();
  Renderer cpu = cpu_renderer();
  const Image g = gpu.render(pass, camera, 96, 72);
  const Image c = cpu.render(pass, camera, 96, 72);
  EXPECT_TRUE(all_finite(g));
  ASSERT_GT(l2_norm(c), 1e-3) << what << ": the scene renders (nearly) black";
  const double err = relative_l2(g, c);
  std::printf("%s: relative L2 %.3e\n", what, err);
  EXPECT_LT(err, kTolerance) << what;
}

TEST(CudaTransfer, ColormapMatchesCpu) {
  VOLREN_REQUIRE_CUDA();
  for (const SampleType t : {SampleType::float32, SampleType::uint16, SampleType::uint8}) {
    Pass p = transfer_pass(t);
    p.colormap = Colormap::named("viridis");
    expect_cuda_matches_cpu(p, "viridis");
  }
}

TEST(CudaTransfer, OpacityCurvesMatchCpu) {
  VOLREN_REQUIRE_CUDA();
  Pass p = transfer_pass(SampleType::float32);
  p.colormap = Colormap::from_points({{0.0f, {0, 0, 1}}, {0.5f, {0, 1, 0}}, {1.0f, {1, 0, 0}}});
  p.opacity = OpacityCurve::from_points({{0.0f, 0.0f}, {0.2f, 0.0f}, {1.0f, 1.5f}});
  expect_cuda_matches_cpu(p, "opacity curve");
  p.gradient_opacity = OpacityCurve::from_points({{0.0f, 0.2f}, {3.0f, 1.0f}});
  expect_cuda_matches_cpu(p, "opacity and gradient curves");
  p.opacity.reset();
  expect_cuda_matches_cpu(p, "gradient curve");
}

TEST(CudaTransfer, ChangingAMapUploadsOnlyThatMap) {
  VOLREN_REQUIRE_CUDA();
  Pass p = transfer_pass(SampleType::float32);
  p.colormap = Colormap::named("magma");
  Camera camera;
  Renderer gpu = cuda_renderer();
  (void)gpu.render(p, camera, 32, 24);
  const MemoryReport first = gpu.memory_report();
  EXPECT_EQ(first.transfer_table_count, 1u);
  EXPECT_EQ(first.transfer_table_bytes, std::size_t{kTransferTableSize} * 4 * sizeof(float));
  (void)gpu.render(p, camera, 32, 24);  // nothing changed: nothing uploaded
  EXPECT_EQ(gpu.memory_report().upload_count, first.upload_count);
  EXPECT_EQ(gpu.memory_report().transfer_table_uploads, first.transfer_table_uploads);
  p.colormap = Colormap::named("fire");  // a new map: one table upload, no volume upload
  (void)gpu.render(p, camera, 32, 24);
  const MemoryReport second = gpu.memory_report();
  EXPECT_EQ(second.upload_count, first.upload_count);
  EXPECT_EQ(second.transfer_table_uploads, first.transfer_table_uploads + 1);
}

}  // namespace
}  // namespace volren::gpu_test
