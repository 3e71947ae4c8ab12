// Occupancy grid construction: one pass over the volume, then a one-cell dilation.
#include "core/occupancy.hpp"

#include <algorithm>

namespace volren::core {
namespace {

template <class T>
void mark_raw_cells(const T* data, const Dims& n, int mx, int my, int cz,
                    std::uint8_t* raw /* mx*my cells of slab cz */) {
  const std::size_t z_begin = static_cast<std::size_t>(cz) * kCellVoxels;
  const std::size_t z_end = std::min<std::size_t>(z_begin + kCellVoxels, n.z);
  for (std::size_t z = z_begin; z < z_end; ++z) {
    for (std::size_t y = 0; y < n.y; ++y) {
      const T* row = data + n.x * (y + n.y * z);
      std::uint8_t* cells = raw + static_cast<std::size_t>(mx) * (y / kCellVoxels);
      for (int cx = 0; cx < mx; ++cx) {
        if (cells[cx]) continue;
        const std::size_t x0 = static_cast<std::size_t>(cx) * kCellVoxels;
        const std::size_t x1 = std::min<std::size_t>(x0 + kCellVoxels, n.x);
        bool any = false;
        for (std::size_t x = x0; x < x1; ++x) any |= (row[x] != T(0));
        cells[cx] = any;
      }
    }
  }
  (void)my;
}

}  // namespace

OccupancyData build_occupancy(
    const Volume& volume,
    const std::function<void(std::size_t, const std::function<void(std::size_t)>&)>& parallel_for) {
  const Dims n = volume.dims();
  OccupancyData g;
  g.mx = static_cast<int>((n.x + kCellVoxels - 1) / kCellVoxels);
  g.my = static_cast<int>((n.y + kCellVoxels - 1) / kCellVoxels);
  g.mz = static_cast<int>((n.z + kCellVoxels - 1) / kCellVoxels);
  g.cells_per_q = {static_cast<float>(n.x) / kCellVoxels, static_cast<float>(n.y) / kCellVoxels,
                   static_cast<float>(n.z) / kCellVoxels};
  g.volume_id = volume.id();
  g.volume_version = volume.version();
  const std::size_t slab = static_cast<std::size_t>(g.mx) * g.my;
  std::vector<std::uint8_t> raw(slab * g.mz, 0);
  parallel_for(static_cast<std::size_t>(g.mz), [&](std::size_t cz) {
    std::uint8_t* out = raw.data() + slab * cz;
    const int icz = static_cast<int>(cz);
    switch (volume.type()) {
      case SampleType::float32:
        mark_raw_cells(static_cast<const float*>(volume.data()), n, g.mx, g.my, icz, out);
        break;
      case SampleType::uint16:
        mark_raw_cells(static_cast<const std::uint16_t*>(volume.data()), n, g.mx, g.my, icz, out);
        break;
      case SampleType::uint8:
        mark_raw_cells(static_cast<const std::uint8_t*>(volume.data()), n, g.mx, g.my, icz, out);
        break;
    }
  });
  // A fetch inside a cell touches voxels up to one voxel outside it (two with
  // float rounding), which is less than a cell: dilating by one cell covers it.
  g.occupied.assign(raw.size(), 0);
  parallel_for(static_cast<std::size_t>(g.mz), [&](std::size_t cz_u) {
    const int cz = static_cast<int>(cz_u);
    for (int cy = 0; cy < g.my; ++cy) {
      for (int cx = 0; cx < g.mx; ++cx) {
        std::uint8_t any = 0;
        for (int dz = -1; dz <= 1 && !any; ++dz) {
          const int z = cz + dz;
          if (z < 0 || z >= g.mz) continue;
          for (int dy = -1; dy <= 1 && !any; ++dy) {
            const int y = cy + dy;
            if (y < 0 || y >= g.my) continue;
            for (int dx = -1; dx <= 1; ++dx) {
              const int x = cx + dx;
              if (x < 0 || x >= g.mx) continue;
              if (raw[static_cast<std::size_t>(x) + g.mx * (y + static_cast<std::size_t>(g.my) * z)]) {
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
