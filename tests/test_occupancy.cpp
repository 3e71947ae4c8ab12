// The occupancy grid's cell codes (core/occupancy.hpp, built by core::build_occupancy) on small
// hand-made volumes, against a brute-force evaluation of the rules in voxel terms written here:
// a cell of C voxels is occupied when a non-zero voxel lies within kDilation voxels of it, and
// uniform when every voxel of the cell and of the cells around it (clipped to the volume) holds
// one value that, as sampled, is finite and positive.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "render/occupancy_grid.hpp"
#include "volren/volume.hpp"

namespace volren {
namespace {

constexpr int kC = 4;      // the host's cell size (core::kCellVoxels), restated
constexpr int kReach = 2;  // voxels a cell's occupancy reaches beyond it (core::kDilation)

void forward_for(std::size_t n, const std::function<void(std::size_t)>& fn) {
  for (std::size_t i = 0; i < n; ++i) fn(i);
}
void backward_for(std::size_t n, const std::function<void(std::size_t)>& fn) {
  for (std::size_t i = n; i-- > 0;) fn(i);
}

struct Expected {
  std::uint8_t code;
  float uniform;  ///< the uniform cell's value, else 0
};

/// Voxel (i, j, k) as stored, and as the sampler reads it (every type in its stored units,
/// SPEC §1).
struct Voxels {
  const Volume& v;
  Dims n;
  float sampled(long i, long j, long k) const { return static_cast<float>(stored(i, j, k)); }
  double stored(long i, long j, long k) const {
    const std::size_t idx = i + n.x * (j + n.y * static_cast<std::size_t>(k));
    switch (v.type()) {
      case SampleType::float32:
        return v.view<float>()[idx];
      case SampleType::uint16:
        return v.view<std::uint16_t>()[idx];
      case SampleType::uint8:
        break;
    }
    return v.view<std::uint8_t>()[idx];
  }
};

Expected brute_force(const Volume& volume, long cx, long cy, long cz) {
  const Dims n = volume.dims();
  const Voxels vox{volume, n};
  const long nx = static_cast<long>(n.x), ny = static_cast<long>(n.y), nz = static_cast<long>(n.z);
  // Occupied: a voxel != 0 (NaN is != 0, -0 is not) within kReach voxels of the cell.
  bool occupied = false;
  for (long k = std::max(0L, cz * kC - kReach); k < std::min(nz, (cz + 1) * kC + kReach); ++k)
    for (long j = std::max(0L, cy * kC - kReach); j < std::min(ny, (cy + 1) * kC + kReach); ++j)
      for (long i = std::max(0L, cx * kC - kReach); i < std::min(nx, (cx + 1) * kC + kReach); ++i)
        occupied = occupied || vox.stored(i, j, k) != 0.0;
  // Uniform: one value over the cell and its neighbour cells, finite and > 0 as sampled.
  const double first = vox.stored(cx * kC, cy * kC, cz * kC);
  const float value = vox.sampled(cx * kC, cy * kC, cz * kC);
  bool uniform = std::isfinite(value) && value > 0.0f;
  for (long k = std::max(0L, (cz - 1) * kC); k < std::min(nz, (cz + 2) * kC); ++k)
    for (long j = std::max(0L, (cy - 1) * kC); j < std::min(ny, (cy + 2) * kC); ++j)
      for (long i = std::max(0L, (cx - 1) * kC); i < std::min(nx, (cx + 2) * kC); ++i)
        uniform = uniform && vox.stored(i, j, k) == first;
  if (uniform) return {core::kUniformCell, value};
  return {occupied ? core::kOccupiedCell : core::kEmptyCell, 0.0f};
}

/// Builds the grid both ways round and compares every cell with the brute force; `codes` (if
/// given) receives how many cells of each code (empty, occupied, uniform) the grid has.
void expect_cells_match(const Volume& volume, const std::string& name,
                        std::array<int, 3>* codes = nullptr) {
  const Dims n = volume.dims();
  const long mx = static_cast<long>((n.x + kC - 1) / kC);
  const long my = static_cast<long>((n.y + kC - 1) / kC);
  const long mz = static_cast<long>((n.z + kC - 1) / kC);
  std::array<int, 3> counts = {0, 0, 0};
  for (const auto& loop : {forward_for, backward_for}) {
    const core::OccupancyData g = core::build_occupancy(volume, loop);
    ASSERT_EQ(g.mx, mx) << name;
    ASSERT_EQ(g.my, my) << name;
    ASSERT_EQ(g.mz, mz) << name;
    ASSERT_EQ(g.occupied.size(), static_cast<std::size_t>(mx * my * mz)) << name;
    ASSERT_EQ(g.uniform.size(), g.occupied.size()) << name;
    for (long cz = 0; cz < mz; ++cz)
      for (long cy = 0; cy < my; ++cy)
        for (long cx = 0; cx < mx; ++cx) {
          const std::size_t c = cx + mx * (cy + my * cz);
          const Expected e = brute_force(volume, cx, cy, cz);
          ASSERT_EQ(int(g.occupied[c]), int(e.code))
              << name << ": cell " << cx << "," << cy << "," << cz;
          ASSERT_EQ(g.uniform[c], e.uniform) << name << ": cell " << cx << "," << cy << "," << cz;
          ++counts[e.code];
        }
    if (codes) *codes = counts;
    counts = {0, 0, 0};
  }
}

template <class T>
Volume volume_of(Dims d, const std::function<T(long, long, long)>& f) {
  std::vector<T> v(d.count());
  for (std::size_t k = 0; k < d.z; ++k)
    for (std::size_t j = 0; j < d.y; ++j)
      for (std::size_t i = 0; i < d.x; ++i) v[i + d.x * (j + d.y * k)] = f(i, j, k);
  return Volume::from_vector(d, std::move(v));
}

TEST(OccupancyRules, IsolatedVoxelsOccupyTheCellsWithinTwoVoxels) {
  // Single voxels at cell corners, edges and centres, in a volume whose dims are no multiple
  // of the cell size; -0 is empty, NaN is not.
  const Dims d{13, 9, 7};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Volume v = volume_of<float>(d, [&](long i, long j, long k) -> float {
    if (i == 0 && j == 0 && k == 0) return 1.0f;
    if (i == 6 && j == 4 && k == 3) return 0.5f;
    if (i == 12 && j == 8 && k == 6) return -2.0f;
    if (i == 9 && j == 1 && k == 5) return nan;
    if (i == 2 && j == 7 && k == 1) return -0.0f;
    return 0.0f;
  });
  std::array<int, 3> codes;
  expect_cells_match(v, "isolated", &codes);
  EXPECT_GT(codes[0], 0);
  EXPECT_GT(codes[1], 0);
}

TEST(OccupancyRules, VoxelsAtEachDistanceFromACell) {
  // One voxel at every x in turn: cell c spans x in [4c, 4c + 4) and is occupied exactly when
  // the voxel lies in [4c - 2, 4c + 6).
  for (int x = 0; x < 16; ++x) {
    const Volume v = volume_of<std::uint8_t>(
        {16, 4, 4},
        [&](long i, long j, long k) -> std::uint8_t { return i == x && j == 1 && k == 2 ? 9 : 0; });
    expect_cells_match(v, "voxel at x = " + std::to_string(x));
    const core::OccupancyData g = core::build_occupancy(v, forward_for);
    ASSERT_EQ(g.occupied.size(), 4u);
    for (int c = 0; c < 4; ++c) {
      EXPECT_EQ(g.occupied[c] == core::kOccupiedCell, x >= 4 * c - 2 && x < 4 * c + 6)
          << "x = " << x << ", cell " << c;
    }
  }
}

TEST(OccupancyRules, UniformCellsNeedTheirWholeRingConstant) {
  // uint8 background 7 with a cube of 9, a zero hole and a thin slab of 0 at the far end: cells
  // next to a change are occupied, not uniform; cells whose ring is all 7 are uniform.
  const Dims d{25, 18, 15};
  const Volume v = volume_of<std::uint8_t>(d, [](long i, long j, long k) -> std::uint8_t {
    if (i >= 9 && i < 13 && j >= 8 && j < 12 && k >= 4 && k < 8) return 9;
    if (i == 20 && j == 3 && k == 10) return 0;
    if (k == 14) return 0;
    return 7;
  });
  std::array<int, 3> codes;
  expect_cells_match(v, "uint8 floor", &codes);
  EXPECT_GT(codes[1], 0);
  EXPECT_GT(codes[2], 0);
}

TEST(OccupancyRules, NonFiniteNegativeAndZeroConstantsAreNotUniform) {
  // Float slabs along z, each four cells thick: +Inf, -1, 0, 0.25, NaN, 0.25.
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float slab[6] = {inf, -1.0f, 0.0f, 0.25f, nan, 0.25f};
  const Volume v =
      volume_of<float>({12, 12, 96}, [&](long, long, long k) -> float { return slab[k / 16]; });
  std::array<int, 3> codes;
  expect_cells_match(v, "float slabs", &codes);
  EXPECT_GT(codes[0], 0);  // inside the zero slab
  EXPECT_GT(codes[2], 0);  // inside the first 0.25 slab
}

TEST(OccupancyRules, Uint16ConstantsAndSmallShapes) {
  // uint16 constant with one step, and volumes smaller than a cell or one voxel thick.
  expect_cells_match(
      volume_of<std::uint16_t>(
          {17, 11, 9}, [](long i, long, long) -> std::uint16_t { return i < 10 ? 65535 : 300; }),
      "uint16 step");
  expect_cells_match(
      volume_of<std::uint16_t>({1, 1, 1}, [](long, long, long) -> std::uint16_t { return 5; }),
      "1x1x1");
  expect_cells_match(volume_of<float>({3, 2, 1}, [](long, long, long) { return 0.0f; }), "3x2x1");
  expect_cells_match(
      volume_of<float>({1, 23, 1}, [](long, long j, long) { return j == 11 ? 1.0f : 0.5f; }),
      "1x23x1");
  expect_cells_match(volume_of<std::uint8_t>({30, 1, 9},
                                             [](long i, long, long k) -> std::uint8_t {
                                               return (i + k) % 13 == 0 ? 0 : 200;
                                             }),
                     "30x1x9");
}

}  // namespace
}  // namespace volren
