// Empty-space skipping must be exact: the same image bits as visiting every sample.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "core/empty_space.hpp"
#include "core/integrator.hpp"
#include "render/occupancy_grid.hpp"
#include "core/sampler.hpp"
#include "render/prepare.hpp"
#include "support/blobs.hpp"
#include "volren/illumination.hpp"

namespace volren {
namespace {

void serial_for(std::size_t n, const std::function<void(std::size_t)>& fn) {
  for (std::size_t i = 0; i < n; ++i) fn(i);
}

/// Sparse blobs in an otherwise exactly-zero volume.
Volume sparse_volume(Dims d, std::uint32_t seed, int blobs) {
  return test::blob_volume(d, seed, blobs, {1.5f, 3.0f, 4.0f, 0.0f});
}

TEST(EmptySpace, OccupancyCoversEveryNonZeroVoxelWithinTwoVoxels) {
  const Dims d{37, 29, 21};
  const Volume a = sparse_volume(d, 7, 5);
  const core::OccupancyData g = core::build_occupancy(a, serial_for);
  const auto data = a.view<float>();
  for (int cz = 0; cz < g.mz; ++cz)
    for (int cy = 0; cy < g.my; ++cy)
      for (int cx = 0; cx < g.mx; ++cx) {
        if (g.occupied[cx + g.mx * (cy + g.my * cz)]) continue;
        // No non-zero voxel may lie within 2 voxels of an unoccupied cell.
        for (long k = cz * long(core::kCellVoxels) - 2; k < (cz + 1) * long(core::kCellVoxels) + 2;
             ++k)
          for (long j = cy * long(core::kCellVoxels) - 2;
               j < (cy + 1) * long(core::kCellVoxels) + 2; ++j)
            for (long i = cx * long(core::kCellVoxels) - 2;
                 i < (cx + 1) * long(core::kCellVoxels) + 2; ++i) {
              if (i < 0 || j < 0 || k < 0 || i >= long(d.x) || j >= long(d.y) || k >= long(d.z))
                continue;
              ASSERT_EQ(data[i + d.x * (j + d.y * k)], 0.0f) << cx << "," << cy << "," << cz;
            }
      }
}

TEST(EmptySpace, SkippingGivesBitIdenticalImages) {
  const Volume e = sparse_volume({72, 56, 48}, 11, 3);
  const Volume a_half = sparse_volume({64, 48, 40}, 12, 2);
  const Volume hg = henyey_greenstein(16, 0.5f);
  for (int variant = 0; variant < 4; ++variant) {
    Pass pass = test::lit_pass(e, variant % 2 == 0 ? e : a_half, hg);
    pass.opacity_threshold = variant < 2 ? 0.95f : 1.0f;
    Camera cam;
    cam.rotate(20.0 * variant, 35.0, -10.0 * variant);
    const int W = 48, H = 36;
    std::vector<Warning> warnings;
    const auto scene = detail::prepare_scene(std::span<const Pass>(&pass, 1), cam, W, H, 1 << 16,
                                             [&](Warning w) { warnings.push_back(w); });
    core::PassParams p = scene.passes[0].params;
    p.lights = scene.passes[0].lights.data();
    core::SoftwareSampler s;
    auto view = [](const Volume& v) {
      return core::VolumeView{v.data(), v.type(), int(v.dims().x), int(v.dims().y),
                              int(v.dims().z)};
    };
    s.emission = {static_cast<const float*>(e.data()), int(e.dims().x), int(e.dims().y),
                  int(e.dims().z)};
    s.absorption = view(*pass.absorption);
    s.absorption_is_emission = pass.absorption->same_as(e);
    s.reflection = view(pass.reflection);
    s.illumination = view(hg);
    const core::OccupancyData g = core::build_occupancy(*pass.absorption, serial_for);
    const core::SkipEmptySpace skip{g.view(), p.box_half};
    int skipped_cells = 0;
    for (auto o : g.occupied) skipped_cells += !o;
    ASSERT_GT(skipped_cells, 0) << "the test volume must have empty cells";
    double energy = 0.0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const core::Ray ray = core::camera_ray(scene.camera, x, y);
        const core::Rgba plain = core::integrate_ray(p, s, ray);
        const core::Rgba fast = core::integrate_ray(p, s, ray, skip);
        ASSERT_EQ(std::memcmp(&plain, &fast, sizeof plain), 0)
            << "pixel " << x << "," << y << " variant " << variant << ": " << plain.a << " vs "
            << fast.a;
        energy += plain.a;
      }
    EXPECT_GT(energy, 1.0) << "the image must not be empty";
  }
}

}  // namespace
}  // namespace volren
