// The rules of the empty-space occupancy grid (core/empty_space.hpp), written once for the
// host builder (render/occupancy_grid.cpp) and the GPU builder (cuda/occupancy.cu).
//
// A grid of cells of C voxels a side (C is the builder's: 4 on the host, 16 on the GPU) is built
// in four steps, each a function here evaluated for one sub-cell or cell, so the builders only
// decide what runs in parallel and where the voxels come from:
//   1. sub_cell_occupied: a sub-cell of kDilation voxels a side holds a non-zero voxel;
//   2. cell_occupied: the dilation -- a cell is occupied when a sub-cell in it or in the ring of
//      one sub-cell around it is, so every voxel within kDilation voxels of the cell counts;
//   3. block_matches_first and constant_cell: a cell is constant when all its voxels hold the
//      value of its first one and that value, as sampled, is finite;
//   4. cell_uniform: the uniform-cell ring -- a cell is uniform when it and every cell around it
//      (one each way, clipped to the grid) are constant with one positive value.
//
// Voxels, sub-cells and cells are read through small accessor functors (`voxel(i, j, k)`,
// `sub(x, y, z)`, `constant(x, y, z)`, `value(x, y, z)`), so that host vectors and device
// buffers or textures both fit.
#pragma once

#include <cmath>
#include <cstdint>
#include <type_traits>

#include "volren/config.hpp"

namespace volren::core {

/// Cell codes of OccupancyGrid::occupied.
constexpr std::uint8_t kEmptyCell = 0;     ///< no fetch in the cell can see a non-zero voxel
constexpr std::uint8_t kOccupiedCell = 1;  ///< it may
/// Every voxel of the cell and of the cells around it (one cell each way) has
/// the same non-zero, finite value, OccupancyGrid::uniform[cell].
constexpr std::uint8_t kUniformCell = 2;

/// How far (in voxels) the occupancy of a cell reaches beyond it. A trilinear fetch inside a cell
/// touches voxels up to one voxel outside it; one more absorbs float rounding at the cell planes.
/// It is also the side of a sub-cell, so a cell's side must be a multiple of it.
constexpr int kDilation = 2;

/// The voxels [x0, x0 + ex) x [y0, y0 + ey) x [z0, z0 + ez) of a volume; an extent may be <= 0
/// (a block past the volume's end holds no voxel).
struct VoxelBlock {
  int x0, y0, z0;
  int ex, ey, ez;
};

/// Block (bx, by, bz) of `side` voxels a side of an nx * ny * nz volume, clipped to the volume.
VOLREN_HD_INLINE VoxelBlock voxel_block(int bx, int by, int bz, int side, int nx, int ny, int nz) {
  const int x0 = bx * side, y0 = by * side, z0 = bz * side;
  const int x1 = x0 + side < nx ? x0 + side : nx;
  const int y1 = y0 + side < ny ? y0 + side : ny;
  const int z1 = z0 + side < nz ? z0 + side : nz;
  return {x0, y0, z0, x1 - x0, y1 - y0, z1 - z0};
}

/// Step 1: whether sub-cell (x, y, z) -- kDilation voxels a side -- of an nx * ny * nz volume holds
/// a voxel != 0. NaN counts as non-zero; -0 does not.
template <class Voxel>
VOLREN_HD_INLINE bool sub_cell_occupied(const Voxel& voxel, int x, int y, int z, int nx, int ny,
                                        int nz) {
  const VoxelBlock b = voxel_block(x, y, z, kDilation, nx, ny, nz);
  using V = std::decay_t<decltype(voxel(0, 0, 0))>;
  for (int k = b.z0; k < b.z0 + b.ez; ++k) {
    for (int j = b.y0; j < b.y0 + b.ey; ++j) {
      for (int i = b.x0; i < b.x0 + b.ex; ++i) {
        if (voxel(i, j, k) != V(0)) return true;
      }
    }
  }
  return false;
}

/// Step 2, the dilation: whether cell (cx, cy, cz) of kCell voxels a side is occupied, given the
/// sub-cell flags sub(x, y, z) of an sx * sy * sz sub-cell grid (kCell / kDilation sub-cells per
/// cell side): any flagged sub-cell in the cell or in the ring of one sub-cell around it. The ring
/// is clipped to the sub-cell grid.
template <int kCell, class SubCell>
VOLREN_HD_INLINE bool cell_occupied(const SubCell& sub, int cx, int cy, int cz, int sx, int sy,
                                    int sz) {
  static_assert(kCell % kDilation == 0, "a cell is a whole number of sub-cells");
  constexpr int kSub = kCell / kDilation;
  const int z0 = cz * kSub - 1 > 0 ? cz * kSub - 1 : 0;
  const int y0 = cy * kSub - 1 > 0 ? cy * kSub - 1 : 0;
  const int x0 = cx * kSub - 1 > 0 ? cx * kSub - 1 : 0;
  const int z1 = (cz + 1) * kSub < sz - 1 ? (cz + 1) * kSub : sz - 1;
  const int y1 = (cy + 1) * kSub < sy - 1 ? (cy + 1) * kSub : sy - 1;
  const int x1 = (cx + 1) * kSub < sx - 1 ? (cx + 1) * kSub : sx - 1;
  for (int z = z0; z <= z1; ++z) {
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        if (sub(x, y, z)) return true;
      }
    }
  }
  return false;
}

/// Step 3, one lane's share: whether the rows of block `b` (a cell, clipped to the volume) that
/// lane `lane` of `lanes` checks -- rows lane, lane + lanes, lane + 2 lanes, ... of its ey * ez
/// rows of ex voxels, y fastest -- all equal the block's first voxel. A cell's voxels all match
/// when every lane of [0, lanes) returns true (the host runs one lane, a GPU block one lane per
/// thread). A NaN voxel compares unequal, the first one too (lane 0 compares it with itself), so
/// a cell holding a NaN never matches.
template <class Voxel>
VOLREN_HD_INLINE bool block_matches_first(const Voxel& voxel, const VoxelBlock& b, int lane,
                                          int lanes) {
  const int rows = b.ey * b.ez;
  if (b.ex <= 0 || lane >= rows) return true;
  const auto first = voxel(b.x0, b.y0, b.z0);
  // Step (j, k) by `lanes` rows at a time without a division per row.
  int j = lane % b.ey, k = lane / b.ey;
  const int dj = lanes % b.ey, dk = lanes / b.ey;
  for (int r = lane; r < rows; r += lanes) {
    for (int i = 0; i < b.ex; ++i) {
      if (!(voxel(b.x0 + i, b.y0 + j, b.z0 + k) == first)) return false;
    }
    j += dj;
    k += dk;
    if (j >= b.ey) {
      j -= b.ey;
      ++k;
    }
  }
  return true;
}

VOLREN_HD_INLINE bool is_finite(float v) {
#if defined(__CUDA_ARCH__)
  return isfinite(v);
#else
  return std::isfinite(v);
#endif
}

/// Step 3: a cell is constant when all its voxels match its first one (block_matches_first over
/// every lane) and that voxel, as the sampler reads it (`first_as_sampled`), is finite.
VOLREN_HD_INLINE bool constant_cell(bool voxels_match_first, float first_as_sampled) {
  return voxels_match_first && is_finite(first_as_sampled);
}

/// Step 4, the uniform-cell ring: whether cell (cx, cy, cz) of an mx * my * mz grid is a
/// kUniformCell, given per cell whether it is constant (constant(x, y, z)) and its first voxel as
/// sampled (value(x, y, z)): the cell and every cell around it (one cell each way, as far as the
/// grid goes) are constant with one positive value. A fetch from inside the cell (trilinear, or
/// central differences reaching at most cell voxels - 2 voxels away) then reads that value only.
template <class Constant, class Value>
VOLREN_HD_INLINE bool cell_uniform(const Constant& constant, const Value& value, int cx, int cy,
                                   int cz, int mx, int my, int mz) {
  const float v = value(cx, cy, cz);
  if (!constant(cx, cy, cz) || !(v > 0.0f)) return false;
  const int z1 = cz + 1 < mz - 1 ? cz + 1 : mz - 1;
  const int y1 = cy + 1 < my - 1 ? cy + 1 : my - 1;
  const int x1 = cx + 1 < mx - 1 ? cx + 1 : mx - 1;
  for (int z = cz > 0 ? cz - 1 : 0; z <= z1; ++z) {
    for (int y = cy > 0 ? cy - 1 : 0; y <= y1; ++y) {
      for (int x = cx > 0 ? cx - 1 : 0; x <= x1; ++x) {
        if (!constant(x, y, z) || !(value(x, y, z) == v)) return false;
      }
    }
  }
  return true;
}

}  // namespace volren::core
