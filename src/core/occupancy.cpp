// Occupancy grid construction: one pass over the volume, then a one-cell dilation.
#include "core/occupancy.hpp"

#include <algorithm>

namespace volren::core {
namespace {

/// Flags, for z-slab `sz_index` of sub-cells (S voxels a side), the sub-cells
/// holding a non-zero voxel. `row_cells` = sub-cells along x.
template <int S, class T>
void mark_raw_cells(const T* data, const Dims& n, int row_cells, int sz_index, std::uint8_t* raw) {
  const std::size_t z_begin = static_cast<std::size_t>(sz_index) * S;
  const std::size_t z_end = std::min<std::size_t>(z_begin + S, n.z);
  for (std::size_t z = z_begin; z < z_end; ++z) {
    for (std::size_t y = 0; y < n.y; ++y) {
      const T* row = data + n.x * (y + n.y * z);
      std::uint8_t* cells = raw + static_cast<std::size_t>(row_cells) * (y / S);
      for (std::size_t x = 0; x < n.x; ++x) {
        if (row[x] != T(0)) cells[x / S] = 1;
      }
    }
  }
}

}  // namespace

OccupancyData build_occupancy(
    const Volume& volume,
    const std::function<void(std::size_t, const std::function<void(std::size_t)>&)>& parallel_for) {
  // A trilinear fetch inside a cell touches voxels up to one voxel outside it;
  // allow one more for float rounding at the cell planes. Flags are first
  // gathered on sub-cells of kDilation voxels, dilated by one sub-cell, then
  // OR-reduced into cells, so the dilation is exactly kDilation voxels.
  constexpr int kDilation = 2;
  constexpr int kSub = kCellVoxels / kDilation;
  static_assert(kCellVoxels % kDilation == 0);
  const Dims n = volume.dims();
  OccupancyData g;
  g.mx = static_cast<int>((n.x + kCellVoxels - 1) / kCellVoxels);
  g.my = static_cast<int>((n.y + kCellVoxels - 1) / kCellVoxels);
  g.mz = static_cast<int>((n.z + kCellVoxels - 1) / kCellVoxels);
  g.cells_per_q = {static_cast<float>(n.x) / kCellVoxels, static_cast<float>(n.y) / kCellVoxels,
                   static_cast<float>(n.z) / kCellVoxels};
  g.volume_id = volume.id();
  g.volume_version = volume.version();

  const int sx = g.mx * kSub, sy = g.my * kSub, sz = g.mz * kSub;
  const std::size_t sub_slab = static_cast<std::size_t>(sx) * sy;
  std::vector<std::uint8_t> raw(sub_slab * sz, 0);
  parallel_for(static_cast<std::size_t>(sz), [&](std::size_t cz) {
    std::uint8_t* out = raw.data() + sub_slab * cz;
    const int icz = static_cast<int>(cz);
    switch (volume.type()) {
      case SampleType::float32:
        mark_raw_cells<kDilation>(static_cast<const float*>(volume.data()), n, sx, icz, out);
        break;
      case SampleType::uint16:
        mark_raw_cells<kDilation>(static_cast<const std::uint16_t*>(volume.data()), n, sx, icz, out);
        break;
      case SampleType::uint8:
        mark_raw_cells<kDilation>(static_cast<const std::uint8_t*>(volume.data()), n, sx, icz, out);
        break;
    }
  });
  auto raw_at = [&](int x, int y, int z) {
    if (x < 0 || y < 0 || z < 0 || x >= sx || y >= sy || z >= sz) return std::uint8_t{0};
    return raw[static_cast<std::size_t>(x) + sx * (static_cast<std::size_t>(y) + static_cast<std::size_t>(sy) * z)];
  };
  g.occupied.assign(static_cast<std::size_t>(g.mx) * g.my * g.mz, 0);
  parallel_for(static_cast<std::size_t>(g.mz), [&](std::size_t cz_u) {
    const int cz = static_cast<int>(cz_u);
    for (int cy = 0; cy < g.my; ++cy) {
      for (int cx = 0; cx < g.mx; ++cx) {
        // Sub-cells of this cell plus a ring of one sub-cell around it.
        std::uint8_t any = 0;
        for (int z = cz * kSub - 1; z <= (cz + 1) * kSub && !any; ++z) {
          for (int y = cy * kSub - 1; y <= (cy + 1) * kSub && !any; ++y) {
            for (int x = cx * kSub - 1; x <= (cx + 1) * kSub; ++x) {
              if (raw_at(x, y, z)) {
                any = 1;
                break;
              }
            }
          }
        }
        g.occupied[static_cast<std::size_t>(cx) + g.mx * (cy + static_cast<std::size_t>(g.my) * cz)] = any;
      }
    }
  });
  return g;
}

}  // namespace volren::core
