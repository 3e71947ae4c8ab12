// Gradients in world units (SPEC §5): central differences divided by 2h, so a linear ramp has its
// normal along the physical gradient whatever the dims and element sizes; the original toolbox's
// form (divided by 2) stays available as GradientMode::on_the_fly_original.
#include <gtest/gtest.h>

#include <cmath>
#include <span>
#include <vector>

#include "core/integrator.hpp"
#include "core/sampler.hpp"
#include "render/prepare.hpp"
#include "volren/error.hpp"
#include "volren/illumination.hpp"
#include "volren/volume_ops.hpp"

namespace volren {
namespace {

// World gradient of the ramp E(p) = c . p + 7.
constexpr double kC[3] = {0.8, -1.7, 2.3};

/// dims (12, 7, 5) with element size (1, 2.5, 0.6): the box is b = (1, 7*2.5/12, 5*0.6/12).
const Dims kDims{12, 7, 5};
const Vec3 kSpacing{1.0f, 2.5f, 0.6f};

/// The ramp sampled at the voxel centres of the box: p_a = -b_a + (i + 0.5) * 2 b_a / n_a.
Volume ramp() {
  const double n[3] = {double(kDims.x), double(kDims.y), double(kDims.z)};
  const double b[3] = {1.0, kSpacing.y * n[1] / (kSpacing.x * n[0]),
                       kSpacing.z * n[2] / (kSpacing.x * n[0])};
  std::vector<float> v(kDims.count());
  for (std::size_t k = 0; k < kDims.z; ++k)
    for (std::size_t j = 0; j < kDims.y; ++j)
      for (std::size_t i = 0; i < kDims.x; ++i) {
        const double idx[3] = {double(i), double(j), double(k)};
        double e = 7.0;
        for (int a = 0; a < 3; ++a) e += kC[a] * (-b[a] + (idx[a] + 0.5) * 2.0 * b[a] / n[a]);
        v[i + kDims.x * (j + kDims.y * k)] = static_cast<float>(e);
      }
  return Volume::from_vector(kDims, std::move(v));
}

/// core::gradient_at at the box centre for `mode` (far from the clamped borders, where the
/// trilinear interpolation of the ramp is the ramp itself).
Vec3 gradient_of(const Volume& e, GradientMode mode) {
  Pass pass;
  pass.emission = e;
  pass.absorption = e;
  pass.element_size = kSpacing;
  pass.gradient_mode = mode;
  Camera cam;
  const auto scene =
      detail::prepare_scene(std::span<const Pass>(&pass, 1), cam, 4, 4, 1 << 16, [](Warning) {});
  core::SoftwareSampler s;
  s.emission = {static_cast<const float*>(e.data()), int(kDims.x), int(kDims.y), int(kDims.z)};
  return core::gradient_at(scene.passes[0].params, s, Vec3{0.5f, 0.5f, 0.5f});
}

TEST(GradientUnits, RampNormalIsThePhysicalGradient) {
  const Vec3 g = gradient_of(ramp(), GradientMode::on_the_fly);
  EXPECT_NEAR(g.x, kC[0], 1e-4);
  EXPECT_NEAR(g.y, kC[1], 1e-4);
  EXPECT_NEAR(g.z, kC[2], 1e-4);
}

TEST(GradientUnits, OriginalModeIsTheOldForm) {
  // (E(p + h) - E(p - h)) / 2 = c_a * h_a with h = (1/nx, 1/ny, 1/nz): the normal leans.
  const Vec3 g = gradient_of(ramp(), GradientMode::on_the_fly_original);
  EXPECT_NEAR(g.x, kC[0] / kDims.x, 1e-5);
  EXPECT_NEAR(g.y, kC[1] / kDims.y, 1e-5);
  EXPECT_NEAR(g.z, kC[2] / kDims.z, 1e-5);
}

TEST(GradientUnits, PrecomputedGradientVolumesFollowTheSameRule) {
  const Volume e = ramp();
  const GradientVolumes world = gradient(e, kSpacing);
  const GradientVolumes voxels = gradient(e);
  // A voxel is 2 s_a / (s_x n_x) world units long along axis a.
  const double length[3] = {2.0 * kSpacing.x / (kSpacing.x * kDims.x),
                            2.0 * kSpacing.y / (kSpacing.x * kDims.x),
                            2.0 * kSpacing.z / (kSpacing.x * kDims.x)};
  const Volume* w[3] = {&world.x, &world.y, &world.z};
  const Volume* v[3] = {&voxels.x, &voxels.y, &voxels.z};
  for (std::size_t idx = 0; idx < kDims.count(); ++idx) {
    for (int a = 0; a < 3; ++a) {
      ASSERT_NEAR(w[a]->view<float>()[idx], kC[a], 2e-4) << "axis " << a << " voxel " << idx;
      ASSERT_NEAR(v[a]->view<float>()[idx], kC[a] * length[a], 2e-4) << "axis " << a;
    }
  }
  EXPECT_THROW(gradient(e, Vec3{1.0f, 0.0f, 1.0f}), Error);
}

}  // namespace
}  // namespace volren
