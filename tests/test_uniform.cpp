// Uniform cells (core/empty_space.hpp): where the absorption volume is one
// constant over a cell and its neighbours, the integrator composites the
// cell's samples in closed form. Checked here against plain loops: the grid
// against a brute-force scan of the voxels, the closed form against step by
// step compositing in double, and whole images against the float64
// reference evaluator (SPEC §11: relative L2 < 1e-4).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/empty_space.hpp"
#include "core/integrator.hpp"
#include "render/occupancy_grid.hpp"
#include "core/sampler.hpp"
#include "render/prepare.hpp"
#include "support/blobs.hpp"
#include "support/reference.hpp"
#include "volren/illumination.hpp"
#include "volren/renderer.hpp"

namespace volren {
namespace {

void serial_for(std::size_t n, const std::function<void(std::size_t)>& fn) {
  for (std::size_t i = 0; i < n; ++i) fn(i);
}

/// Blobs over a constant background `floor`: uniform away from the blobs.
Volume floor_volume(Dims d, std::uint32_t seed, int blobs, float floor) {
  return test::blob_volume(d, seed, blobs, {2.0f, 3.0f, 0.6f, floor});
}

TEST(UniformCells, MarkedExactlyWhereTheCellAndItsNeighboursHoldOneValue) {
  const Dims d{41, 30, 23};  // not multiples of the cell size: partial edge cells
  for (const float floor : {0.0f, 0.05f}) {
    const Volume a = floor_volume(d, 3, 4, floor);
    const core::OccupancyData g = core::build_occupancy(a, serial_for);
    const auto v = a.view<float>();
    const long K = core::kCellVoxels;
    int uniform = 0, others = 0;
    for (int cz = 0; cz < g.mz; ++cz)
      for (int cy = 0; cy < g.my; ++cy)
        for (int cx = 0; cx < g.mx; ++cx) {
          // Brute force: every voxel of the 3x3x3 block of cells around this one.
          const float first = v[cx * K + d.x * (cy * K + d.y * (cz * K))];
          bool same = first > 0.0f;
          for (long k = (cz - 1) * K; k < (cz + 2) * K && same; ++k)
            for (long j = (cy - 1) * K; j < (cy + 2) * K && same; ++j)
              for (long i = (cx - 1) * K; i < (cx + 2) * K; ++i) {
                if (i < 0 || j < 0 || k < 0 || i >= long(d.x) || j >= long(d.y) || k >= long(d.z))
                  continue;
                if (v[i + d.x * (j + d.y * k)] != first) {
                  same = false;
                  break;
                }
              }
          const std::size_t c = cx + g.mx * (cy + std::size_t(g.my) * cz);
          ASSERT_EQ(g.occupied[c] == core::kUniformCell, same) << cx << "," << cy << "," << cz;
          if (same) {
            EXPECT_EQ(g.uniform[c], first);
            ++uniform;
          } else {
            ++others;
          }
        }
    if (floor > 0.0f) {
      EXPECT_GT(uniform, 0) << "the floor volume must have uniform cells";
      EXPECT_GT(others, 0) << "and cells that are not";
    } else {
      EXPECT_EQ(uniform, 0) << "zero is empty space, not a uniform cell";
    }
  }
}

TEST(UniformCells, Uint16ValuesAreNormalizedAsSampled) {
  const Dims d{12, 12, 12};
  std::vector<std::uint16_t> raw(d.count(), 1000);
  raw[0] = 2000;  // one corner cell (and its neighbours) is not uniform
  const Volume a = Volume::from_vector(d, std::move(raw));
  const core::OccupancyData g = core::build_occupancy(a, serial_for);
  const std::size_t last = g.occupied.size() - 1;
  ASSERT_EQ(g.occupied[0], core::kOccupiedCell);
  ASSERT_EQ(g.occupied[last], core::kUniformCell);
  EXPECT_EQ(g.uniform[last], 1000.0f);  // stored units (SPEC §1)
}

TEST(UniformCells, NaNIsNeverUniform) {
  const Dims d{12, 12, 12};
  std::vector<float> v(d.count(), 0.5f);
  v[d.count() - 1] = std::nanf("");
  const core::OccupancyData g =
      core::build_occupancy(Volume::from_vector(d, std::move(v)), serial_for);
  EXPECT_NE(g.occupied.back(), core::kUniformCell);
  EXPECT_EQ(g.occupied.front(), core::kUniformCell);
}

/// Step-by-step compositing of n equal samples in double (SPEC §6), as the
/// closed form's ground truth; returns the number of samples taken.
int composite_steps(double x, const double s[3], double tau, int n, double acc[4]) {
  const double alpha = 1.0 - std::exp(-x);
  for (int j = 1; j <= n; ++j) {
    const double w = (1.0 - acc[3]) * alpha;
    for (int c = 0; c < 3; ++c) acc[c] += w * s[c];
    acc[3] += w;
    if (acc[3] > tau) return j;
  }
  return n;
}

TEST(UniformCells, ClosedFormRunMatchesCompositingStepByStep) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int stopped = 0, ran_through = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double x = std::exp(std::log(1e-5) + u(rng) * (std::log(2.0) - std::log(1e-5)));
    const int n = 1 + static_cast<int>(u(rng) * 3000);
    const double tau = trial % 5 == 0 ? 1.0 : 0.5 + 0.49 * u(rng);
    const double a0 = trial % 3 == 0 ? 0.0 : u(rng) * tau;
    const double s[3] = {u(rng), 2.0 * u(rng), 0.0};
    double ref[4] = {0.1, 0.2, 0.3, a0};
    const int taken = composite_steps(x, s, tau, n, ref);
    const bool ref_stop = ref[3] > tau;

    core::Rgba acc{0.1f, 0.2f, 0.3f, static_cast<float>(a0)};
    const bool stop = core::composite_uniform_run(static_cast<float>(x),
                                                  {float(s[0]), float(s[1]), float(s[2])},
                                                  static_cast<float>(tau), n, acc);
    // The decision S_a > tau may go the other way only where S_a lands within
    // float rounding of tau.
    const double margin = std::abs(ref[3] - tau);
    if (stop != ref_stop && margin < 1e-5) continue;
    ASSERT_EQ(stop, ref_stop) << "trial " << trial << " x " << x << " n " << n << " taken "
                              << taken;
    (stop ? stopped : ran_through) += 1;
    const double got[4] = {acc.r, acc.g, acc.b, acc.a};
    for (int c = 0; c < 4; ++c) {
      // A one-sample difference in where it stops moves S by at most alpha.
      const double tol = 2e-6 * (1.0 + std::abs(ref[c])) + (margin < 1e-4 ? 1.0 - std::exp(-x) : 0.0);
      ASSERT_NEAR(got[c], ref[c], tol) << "trial " << trial << " channel " << c << " x " << x
                                       << " n " << n << " taken " << taken;
    }
  }
  EXPECT_GT(stopped, 200);
  EXPECT_GT(ran_through, 200);
}

Pass floor_pass(const Volume& v, const Volume& hg) {
  Pass pass = test::lit_pass(v, v, hg);
  pass.factors = {20.0f, 20.0f, 1.0f};
  return pass;
}

// The integrator with runs against the float64 reference, which knows nothing
// of cells: a background floor with blobs (most rays cross uniform cells, some
// stop in them), and a constant volume (the whole ray is one run).
TEST(UniformCells, FloorScenesMatchTheFloat64Reference) {
  const Volume hg = henyey_greenstein(16, 0.5f);
  const Volume blobs = floor_volume({48, 40, 36}, 5, 5, 0.05f);
  struct Case {
    const char* name;
    Volume volume;
    float f_a;
  };
  const Case cases[] = {{"floor", blobs, 20.0f},
                        {"dense floor", blobs, 60.0f},
                        {"constant", Volume::constant(0.7f), 3.0f}};
  for (const Case& c : cases) {
    Pass pass = floor_pass(c.volume, hg);
    pass.factors.absorption = c.f_a;
    Camera cam;
    cam.rotate(25.0, 35.0, -10.0);
    const int W = 40, H = 30;
    const auto scene = detail::prepare_scene(std::span<const Pass>(&pass, 1), cam, W, H, 1 << 16,
                                             [](Warning) {});
    const core::UniformRuns runs =
        core::uniform_runs_for(pass, scene.passes[0].params, core::kCellVoxels);
    ASSERT_EQ(runs.emission, core::UniformEmission::from_absorption) << c.name;
    const core::OccupancyData g = core::build_occupancy(c.volume, serial_for);
    int uniform = 0;
    for (auto o : g.occupied) uniform += o == core::kUniformCell;
    ASSERT_GT(uniform, 0) << c.name;

    Renderer renderer({.backend = Backend::cpu, .threads = 2});
    const Image img = renderer.render(std::span<const Pass>(&pass, 1), cam, W, H);
    const std::vector<double> ref = test::reference_render(std::span<const Pass>(&pass, 1), cam, W, H);
    int terminated = 0;
    for (int i = 0; i < W * H; ++i) terminated += ref[4 * i + 3] > pass.opacity_threshold;
    const double err = test::relative_l2(img, ref);
    EXPECT_LT(err, 1e-4) << c.name;
    std::printf("%-12s relative L2 %.2e, %d of %d pixels stop, %d uniform cells of %zu\n", c.name,
                err, terminated, W * H, uniform, g.occupied.size());
    if (c.f_a > 50.0f) {
      EXPECT_GT(terminated, W * H / 10) << c.name << ": rays must stop";
    }
  }
}

TEST(UniformCells, RunsOnlyWhereEverySampleOfACellIsAlike) {
  const Volume hg = henyey_greenstein(16, 0.5f);
  const Volume v = floor_volume({24, 24, 24}, 1, 2, 0.05f);
  auto runs_of = [&](const Pass& pass) {
    Camera cam;
    const auto scene =
        detail::prepare_scene(std::span<const Pass>(&pass, 1), cam, 8, 8, 1 << 16, [](Warning) {});
    return core::uniform_runs_for(pass, scene.passes[0].params, core::kCellVoxels);
  };
  EXPECT_EQ(runs_of(floor_pass(v, hg)).emission, core::UniformEmission::from_absorption);
  {
    Pass p = floor_pass(v, hg);  // E is another volume
    p.emission = floor_volume({24, 24, 24}, 2, 2, 0.05f);
    EXPECT_EQ(runs_of(p).emission, core::UniformEmission::off);
  }
  {
    Pass p = floor_pass(v, hg);  // E constant: e is known, the gradient is zero
    p.emission = Volume::constant(0.25f);
    const core::UniformRuns r = runs_of(p);
    EXPECT_EQ(r.emission, core::UniformEmission::constant);
    EXPECT_EQ(r.emission_constant, 0.25f);
  }
  {
    Pass p = floor_pass(v, hg);  // a mask: factors vary inside a cell
    p.masks.push_back({Mask::threshold(v, 0.5f), Factors{0.5f, 0.5f, 1.0f}});
    EXPECT_EQ(runs_of(p).emission, core::UniformEmission::off);
  }
  {
    Pass p = floor_pass(v, hg);  // precomputed gradients need not be zero
    p.gradient_x = p.gradient_y = p.gradient_z = Volume::constant(1.0f);
    EXPECT_EQ(runs_of(p).emission, core::UniformEmission::off);
    p.lights.clear();  // ... unless no light shines
    EXPECT_EQ(runs_of(p).emission, core::UniformEmission::from_absorption);
  }
  {
    Pass p = floor_pass(v, hg);  // no absorption: nothing to composite
    p.factors.absorption = 0.0f;
    EXPECT_EQ(runs_of(p).emission, core::UniformEmission::off);
  }
  {
    // Flat voxels along z: the central difference h_z = 1/n_z world units
    // spans 24*1/(2*24*0.05) = 10 voxels, beyond the ring of one 4-voxel cell.
    Pass p = floor_pass(v, hg);
    p.element_size = {1.0f, 1.0f, 0.05f};
    EXPECT_EQ(runs_of(p).emission, core::UniformEmission::off);
    p.lights.clear();  // without lights no gradient is taken
    EXPECT_EQ(runs_of(p).emission, core::UniformEmission::from_absorption);
  }
}

}  // namespace
}  // namespace volren
