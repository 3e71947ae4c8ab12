// Occupancy grid construction: one pass over the volume, then a one-cell dilation.
#include "render/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>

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

/// For z-slab `cz` of cells (K voxels a side, mx * my cells per slab): whether
/// each cell's voxels all hold one finite value (constant[cell]), and that
/// value as the sampler reads it (value[cell]).
template <int K, class T>
void constant_cells(const T* data, const Dims& n, int mx, int my, int cz, std::uint8_t* constant,
                    float* value) {
  const std::size_t z_begin = static_cast<std::size_t>(cz) * K;
  const std::size_t z_end = std::min<std::size_t>(z_begin + K, n.z);
  std::vector<T> first(static_cast<std::size_t>(mx) * my);
  for (int cy = 0; cy < my; ++cy) {
    for (int cx = 0; cx < mx; ++cx) {
      first[cx + static_cast<std::size_t>(mx) * cy] =
          data[static_cast<std::size_t>(cx) * K + n.x * (static_cast<std::size_t>(cy) * K + n.y * z_begin)];
    }
  }
  std::fill(constant, constant + first.size(), std::uint8_t{1});
  for (std::size_t z = z_begin; z < z_end; ++z) {
    for (std::size_t y = 0; y < n.y; ++y) {
      const T* row = data + n.x * (y + n.y * z);
      const std::size_t row_cells = static_cast<std::size_t>(mx) * (y / K);
      for (std::size_t x = 0; x < n.x; ++x) {
        // != is true for NaN, so a cell holding one is never constant.
        if (row[x] != first[row_cells + x / K]) constant[row_cells + x / K] = 0;
      }
    }
  }
  for (std::size_t c = 0; c < first.size(); ++c) {
    value[c] = normalized_sample(first[c]);
    if (!std::isfinite(value[c])) constant[c] = 0;
  }
}

/// Marks kUniformCell where a cell and every cell around it (one cell each
/// way, as far as the grid goes) are constant with one positive value. A
/// fetch from inside the cell (trilinear, or central differences reaching at
/// most cell voxels - 2 voxels away) then reads that value only.
void mark_uniform_cells(OccupancyData& g, const std::vector<std::uint8_t>& constant,
                        const std::vector<float>& value,
                        const std::function<void(std::size_t, const std::function<void(std::size_t)>&)>& parallel_for) {
  const int mx = g.mx, my = g.my, mz = g.mz;
  auto at = [&](int x, int y, int z) {
    return static_cast<std::size_t>(x) + mx * (static_cast<std::size_t>(y) + static_cast<std::size_t>(my) * z);
  };
  parallel_for(static_cast<std::size_t>(mz), [&](std::size_t cz_u) {
    const int cz = static_cast<int>(cz_u);
    for (int cy = 0; cy < my; ++cy) {
      for (int cx = 0; cx < mx; ++cx) {
        const std::size_t c = at(cx, cy, cz);
        const float v = value[c];
        if (!constant[c] || !(v > 0.0f)) continue;
        bool uniform = true;
        for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, mz - 1) && uniform; ++z) {
          for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, my - 1) && uniform; ++y) {
            for (int x = std::max(cx - 1, 0); x <= std::min(cx + 1, mx - 1); ++x) {
              const std::size_t o = at(x, y, z);
              if (!constant[o] || value[o] != v) {
                uniform = false;
                break;
              }
            }
          }
        }
        if (uniform) {
          g.occupied[c] = kUniformCell;
          g.uniform[c] = v;
        }
      }
    }
  });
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

  // Uniform cells: constant cells first, then the ring test.
  const std::size_t cells = g.occupied.size();
  const std::size_t slab = static_cast<std::size_t>(g.mx) * g.my;
  std::vector<std::uint8_t> constant(cells, 0);
  std::vector<float> value(cells, 0.0f);
  parallel_for(static_cast<std::size_t>(g.mz), [&](std::size_t cz) {
    const int icz = static_cast<int>(cz);
    std::uint8_t* k = constant.data() + slab * cz;
    float* v = value.data() + slab * cz;
    switch (volume.type()) {
      case SampleType::float32:
        constant_cells<kCellVoxels>(static_cast<const float*>(volume.data()), n, g.mx, g.my, icz, k, v);
        break;
      case SampleType::uint16:
        constant_cells<kCellVoxels>(static_cast<const std::uint16_t*>(volume.data()), n, g.mx, g.my, icz, k, v);
        break;
      case SampleType::uint8:
        constant_cells<kCellVoxels>(static_cast<const std::uint8_t*>(volume.data()), n, g.mx, g.my, icz, k, v);
        break;
    }
  });
  g.uniform.assign(cells, 0.0f);
  mark_uniform_cells(g, constant, value, parallel_for);
  return g;
}

UniformRuns uniform_runs_for(const Pass& pass, const PassParams& params, int cell_voxels) {
  UniformRuns runs;
  if (params.mask.program_length > 0 || !(params.f_a > 0.0f)) return runs;
  const Volume& e = *pass.emission;
  const Volume& a = *pass.absorption;
  if (params.illuminate) {
    if (params.precomputed_gradient) return runs;
    if (!e.is_constant()) {
      // Central differences at q +- grad_dq reach grad_dq * n voxels away,
      // plus one voxel of the trilinear footprint and one of rounding.
      const Dims n = e.dims();
      const float reach[3] = {params.grad_dq.x * static_cast<float>(n.x),
                              params.grad_dq.y * static_cast<float>(n.y),
                              params.grad_dq.z * static_cast<float>(n.z)};
      for (const float r : reach) {
        if (!(r + 2.0f <= static_cast<float>(cell_voxels))) return runs;
      }
    }
  }
  if (e.same_as(a)) {
    runs.emission = UniformEmission::from_absorption;
  } else if (e.is_constant()) {
    runs.emission = UniformEmission::constant;
    // The constant as the sampler reads it (its 1x1x1 case: the one voxel, normalized).
    runs.emission_constant = sample_trilinear(VolumeView{e.data(), e.type(), 1, 1, 1}, Vec3{});
  }
  return runs;
}

}  // namespace volren::core
