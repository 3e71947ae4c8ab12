// Rays cut into segments (the CUDA backend integrates a long ray's parts in
// different warps, src/cuda/cuda_backend.cu) and put together again by
// core::combine_segments give the ray integrated in one piece: the same
// opacity as the closed form of a homogeneous box, stopping at the same
// sample, and the same image up to float rounding on textured scenes, with and
// without early termination and empty-space skipping.
#include <gtest/gtest.h>

#include <cmath>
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

core::VolumeView view(const Volume& v) {
  return {v.data(), v.type(), int(v.dims().x), int(v.dims().y), int(v.dims().z)};
}

/// The ray from its parts, each integrated from S = 0. `redone` counts the
/// rays that stop past their first segment, where combine_segments()
/// integrates that segment again from the state the earlier ones left.
template <class Sampler, class Iterator>
core::Rgba segmented(const core::PassParams& p, const Sampler& s, const core::Ray& ray,
                     int segments, Iterator iter, int* redone = nullptr) {
  const core::RaySamples span = core::ray_samples(p, ray);
  std::vector<core::Rgba> parts;
  for (int k = 0; k < segments; ++k) {
    parts.push_back(core::integrate_samples(
        p, s, ray, span, core::segment_begin(span.count, k, segments),
        core::segment_begin(span.count, k + 1, segments), core::Rgba{}, iter));
  }
  core::Rgba front;
  for (int k = 0; k < segments; ++k) {
    if (core::composite_segment(front, parts[k], p.tau)) continue;
    if (redone && k > 0) ++*redone;
    break;
  }
  return core::combine_segments(
      p, s, ray, segments, [&](int k) { return parts[k]; }, iter);
}

TEST(Segments, SegmentBoundsCoverTheRayOnce) {
  for (int count : {0, 1, 2, 7, 255, 256, 1000, 4151}) {
    for (int segments : {1, 2, 3, 16}) {
      EXPECT_EQ(core::segment_begin(count, 0, segments), 0);
      EXPECT_EQ(core::segment_begin(count, segments, segments), count);
      for (int k = 0; k < segments; ++k) {
        EXPECT_LE(core::segment_begin(count, k, segments),
                  core::segment_begin(count, k + 1, segments));
      }
    }
  }
}

// A homogeneous box seen along its axis: every sample has alpha = 1 - exp(-a
// Delta), so the ray stops after the first K with 1 - (1 - alpha)^K > tau.
// Cut into any number of segments, the ray must stop there too -- the
// terminating segment is integrated again from the state in front of it.
TEST(Segments, TerminationMatchesTheClosedFormForAnyCut) {
  Pass pass;
  pass.emission = Volume::constant(0.7f);
  pass.absorption = Volume::constant(3.0f);
  pass.step = 0.01f;
  pass.opacity_threshold = 0.9f;
  Camera cam;  // looks along +z at the box centre
  const auto scene =
      detail::prepare_scene(std::span<const Pass>(&pass, 1), cam, 5, 5, 1 << 16, [](Warning) {});
  core::PassParams p = scene.passes[0].params;
  p.lights = scene.passes[0].lights.data();
  core::SoftwareSampler s;
  s.emission = {static_cast<const float*>(pass.emission->data()), 1, 1, 1};
  s.absorption = view(*pass.absorption);
  s.reflection = view(pass.reflection);
  const core::Ray ray = core::camera_ray(scene.camera, 2, 2);
  const core::RaySamples span = core::ray_samples(p, ray);
  const double alpha = 1.0 - std::exp(-3.0 * 0.01);
  int stop = 0;  // samples taken: the first K with 1 - (1 - alpha)^K > tau
  while (1.0 - std::pow(1.0 - alpha, stop) <= 0.9) ++stop;
  ASSERT_LT(stop, span.count / 2) << "the ray must stop well inside the box";
  const double expected_a = 1.0 - std::pow(1.0 - alpha, stop);
  const double expected_r = 0.7 * 0.01 * expected_a;  // e * Delta * C * S_a
  int redone = 0;
  for (int segments : {1, 2, 3, 5, 8, 16, 64}) {
    const core::Rgba c = segmented(p, s, ray, segments, core::AllSamples{}, &redone);
    EXPECT_NEAR(c.a, expected_a, 1e-5) << segments << " segments";
    EXPECT_NEAR(c.r, expected_r, 1e-6) << segments << " segments";
  }
  // With 3 or more segments the ray stops past the first one.
  EXPECT_GE(redone, 5);
}

TEST(Segments, CutRaysGiveTheWholeRayImage) {
  const Volume hg = henyey_greenstein(16, 0.5f);
  for (int variant = 0; variant < 4; ++variant) {
    SCOPED_TRACE("variant " + std::to_string(variant));
    // Blobs over a faint background (no empty space) or in zero (sparse).
    const Volume e = test::blob_volume({61, 47, 39}, 20 + variant, 14,
                                       {3.0f, 6.0f, 2.0f, variant % 2 ? 0.0f : 0.02f});
    Pass pass = test::lit_pass(e, e, hg);
    // Variants 0, 1: many rays stop (dense); 2, 3: none reaches tau.
    pass.factors.absorption = variant < 2 ? 150.0f : 0.3f;
    pass.opacity_threshold = 0.95f;
    Camera cam;
    cam.rotate(25.0 * variant, 35.0, -10.0);
    const int W = 40, H = 30;
    const auto scene =
        detail::prepare_scene(std::span<const Pass>(&pass, 1), cam, W, H, 1 << 16, [](Warning) {});
    core::PassParams p = scene.passes[0].params;
    p.lights = scene.passes[0].lights.data();
    core::SoftwareSampler s;
    s.emission = {static_cast<const float*>(e.data()), int(e.dims().x), int(e.dims().y),
                  int(e.dims().z)};
    s.absorption = view(e);
    s.absorption_is_emission = true;
    s.reflection = view(pass.reflection);
    s.illumination = view(hg);
    const core::OccupancyData g = core::build_occupancy(e, serial_for);
    const core::SkipEmptySpace skip{g.view(), p.box_half};
    double diff2 = 0.0, norm2 = 0.0;
    int stopped = 0, redone = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const core::Ray ray = core::camera_ray(scene.camera, x, y);
        const core::Rgba whole = core::integrate_ray(p, s, ray);
        stopped += whole.a > p.tau;
        norm2 += double(whole.r) * whole.r + double(whole.a) * whole.a;
        for (int segments : {2, 7, 16}) {
          const core::Rgba a = segmented(p, s, ray, segments, core::AllSamples{}, &redone);
          const core::Rgba b = segmented(p, s, ray, segments, skip);
          for (const core::Rgba& c : {a, b}) {
            diff2 += (double(c.r) - whole.r) * (double(c.r) - whole.r) +
                     (double(c.a) - whole.a) * (double(c.a) - whole.a);
            ASSERT_NEAR(c.a, whole.a, 1e-4) << "pixel " << x << "," << y << ", " << segments;
            ASSERT_NEAR(c.g, whole.g, 1e-4 * (1.0 + std::fabs(whole.g)));
          }
        }
      }
    EXPECT_GT(norm2, 0.1) << "the image must not be empty";
    EXPECT_LT(std::sqrt(diff2 / (6.0 * norm2)), 1e-5);
    if (variant < 2) {
      EXPECT_GT(stopped, W * H / 10) << "the dense variants must stop many rays";
      EXPECT_GT(redone, 0) << "some rays must stop past their first segment";
    } else {
      EXPECT_EQ(stopped, 0);
    }
  }
}

}  // namespace
}  // namespace volren
