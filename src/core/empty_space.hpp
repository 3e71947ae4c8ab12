// Exact empty-space skipping over a coarse occupancy grid of the absorption volume.
//
// Every term a sample adds is multiplied by alpha = 1 - exp(-a*Delta), so a
// sample with a == 0 changes nothing. The grid marks, per macro cell of
// kCellVoxels^3 absorption voxels, whether any voxel that a trilinear fetch
// inside the cell (or just outside it, by float rounding) can touch is
// non-zero. The iterator jumps over samples inside unoccupied cells; it visits
// exactly the same t_k = t0 + k*Delta otherwise, so images are bit-identical to
// the plain iteration.
#pragma once

#include <cstdint>

#include "core/ray.hpp"
#include "core/sampler.hpp"

namespace volren::core {

constexpr int kCellVoxels = 4;

/// Non-owning view of an occupancy grid: occupied[cx + mx*(cy + my*cz)] != 0
/// when the cell may hold absorption.
struct OccupancyGrid {
  const std::uint8_t* occupied = nullptr;
  int mx = 0, my = 0, mz = 0;
  Vec3 cells_per_q;  ///< cells per unit of normalized coordinate: n_A / kCellVoxels per axis
};

/// Sample iterator for integrate_ray() that skips unoccupied cells. It keeps
/// per-ray state (the occupied cell the ray is in and where it leaves it), so
/// integrate_ray() uses a copy per ray.
struct SkipEmptySpace {
  OccupancyGrid grid;
  Vec3 box_half;  ///< b of the pass
  float occupied_until = -1.0f;  ///< samples with t < this lie in a known occupied cell

  VOLREN_HD_INLINE int next(int k, const Ray& ray, float t0, float dt, int count) {
    const Vec3 b = box_half;
    while (k < count) {
      const float t = t0 + static_cast<float>(k) * dt;
      if (t < occupied_until) return k;
      const Vec3 p = ray.origin + t * ray.dir;
      const Vec3 q = box_from_world(p, b);
      int c[3];
      const int m[3] = {grid.mx, grid.my, grid.mz};
      for (int axis = 0; axis < 3; ++axis) {
        float f = q[axis] * grid.cells_per_q[axis];
        f = f < 0.0f ? 0.0f : (f > static_cast<float>(m[axis] - 1) ? static_cast<float>(m[axis] - 1) : f);
        c[axis] = floor_to_int(f);
      }
      // Leave the cell: the smallest t at which the ray crosses one of its far
      // planes. Edge cells extend to infinity (clamped lookups land in them).
      float t_exit = 3.402823466e+38f;
      for (int axis = 0; axis < 3; ++axis) {
        const float d = ray.dir[axis];
        if (d == 0.0f) continue;
        int plane_cell;
        if (d > 0.0f) {
          if (c[axis] == m[axis] - 1) continue;
          plane_cell = c[axis] + 1;
        } else {
          if (c[axis] == 0) continue;
          plane_cell = c[axis];
        }
        const float qp = static_cast<float>(plane_cell) / grid.cells_per_q[axis];
        const float world = qp * 2.0f * b[axis] - b[axis];
        const float te = (world - ray.origin[axis]) / d;
        t_exit = te < t_exit ? te : t_exit;
      }
#if defined(__CUDA_ARCH__)
      const bool occupied = __ldg(grid.occupied + (c[0] + grid.mx * (c[1] + grid.my * c[2]))) != 0;
#else
      const bool occupied = grid.occupied[c[0] + grid.mx * (c[1] + grid.my * c[2])] != 0;
#endif
      if (occupied) {
        // Samples before t_exit are in this cell (up to rounding, which the
        // grid's dilation absorbs): no lookup needed for them.
        occupied_until = t_exit;
        return k;
      }
      if (t_exit >= 3.402823466e+38f) return count;  // the rest of the ray stays in this cell
      const float kf = (t_exit - t0) / dt;
      const int k_next = kf >= static_cast<float>(count) ? count : -floor_to_int(-kf);  // ceil
      k = k_next > k ? k_next : k + 1;
    }
    return count;
  }
};

}  // namespace volren::core
