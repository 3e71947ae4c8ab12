// Exact empty-space skipping over a coarse occupancy grid of the absorption volume.
//
// Every term a sample adds is multiplied by alpha = 1 - exp(-a*Delta), so a
// sample with a == 0 changes nothing. The grid marks, per macro cell of
// kCellVoxels^3 absorption voxels, whether any voxel that a trilinear fetch
// inside the cell (or just outside it, by float rounding) can touch is
// non-zero. The iterator jumps over samples inside unoccupied cells; it visits
// exactly the same t_k = t0 + k*Delta otherwise, so images are bit-identical to
// the plain iteration.
//
// Uniform cells: where the absorption volume holds one non-zero value v over
// a cell and the cells around it, and the pass's emission is that same
// volume (or a constant), every sample in the cell has the same a, the same e
// and a zero gradient (no reflected light): the iterator hands the
// integrator the whole run of samples in the cell, which it composites in
// closed form (core::composite_uniform_run) instead of sample by sample. This
// is what keeps a background floor -- space that is not empty but constant --
// from costing a full shading per sample (docs/conventions.md).
//
// Windows (SPEC §1): the grid describes the absorption volume's raw voxels, so a window changes
// nothing in it; the iterator maps what it reads through the window instead. The window is
// monotone non-decreasing and maps a raw 0 to clamp(-lo / (hi - lo), 0, 1), so an empty cell
// stays empty exactly when lo >= 0 (otherwise the iterator treats it as occupied), and a uniform
// cell of raw value v is a uniform cell of the windowed value window(v).
#pragma once

#include <cstdint>
#include <type_traits>

#include "core/occupancy.hpp"
#include "core/ray.hpp"
#include "core/sampler.hpp"

namespace volren::core {

constexpr int kCellVoxels = 4;

/// Non-owning view of an occupancy grid: occupied[cx + mx*(cy + my*cz)] is the
/// cell's code (kEmptyCell, kOccupiedCell, kUniformCell).
struct OccupancyGrid {
  const std::uint8_t* occupied = nullptr;
  const float* uniform = nullptr;  ///< per cell: a kUniformCell's value as sampled (raw)
  int mx = 0, my = 0, mz = 0;
  Vec3 cells_per_q;  ///< cells per unit of normalized coordinate: n_A / cell voxels per axis
};

/// Where a uniform cell's emission comes from (UniformRunState::emission).
enum class UniformEmission : int {
  off = 0,              ///< no uniform runs (the pass's samples may differ inside a uniform cell)
  from_absorption = 1,  ///< E is the absorption volume: e = the cell's value
  constant = 2,         ///< E is a constant volume: e = UniformRunState::emission_constant
};

/// The index of the first sample t_k = t0 + k*dt with t_k >= t (k <= count).
VOLREN_HD_INLINE int first_sample_at_or_after(float t, float t0, float dt, int count) {
  const float kf = (t - t0) / dt;
  return kf >= static_cast<float>(count) ? count : -floor_to_int(-kf);  // ceil
}

/// Per-ray state of uniform runs (SkipCells<true>): where the emission comes
/// from, and the run next() found last.
struct UniformRunState {
  UniformEmission emission = UniformEmission::off;
  float emission_constant = 0.0f;  ///< E's value when emission == constant
  int run_end = -1;                ///< see SkipCells; <= k when next() returned no run
  float run_a = 0.0f;
  float run_e = 0.0f;
};
struct NoUniformRuns {};

/// Sample iterator for integrate_ray() that skips unoccupied cells. It keeps
/// per-ray state (the occupied cell the ray is in and where it leaves it), so
/// integrate_ray() uses a copy per ray. With kUniformRuns, when next()
/// returns k inside a uniform cell (and runs.emission allows runs),
/// runs.run_end > k: samples k <= j < run_end all lie in that cell and have
/// absorption runs.run_a and emission runs.run_e (unscaled, as sampled) and
/// no reflected light. Without it the iterator is what it was before uniform
/// cells existed (the GPU keeps that kernel where runs are off: fewer
/// registers).
template <bool kUniformRuns>
struct SkipCells {
  OccupancyGrid grid;
  Vec3 box_half;                 ///< b of the pass
  float occupied_until = -1.0f;  ///< samples with t < this lie in a known occupied cell
  SampleWindow window{};         ///< the absorption volume's window
  bool skip_empty = true;        ///< false when the window maps a raw 0 to a non-zero sample
  using RunState = std::conditional_t<kUniformRuns, UniformRunState, NoUniformRuns>;
  RunState runs{};

  VOLREN_HD_INLINE int next(int k, const Ray& ray, float t0, float dt, int count) {
    const Vec3 b = box_half;
    while (k < count) {
      const float t = t0 + static_cast<float>(k) * dt;
      if (t < occupied_until) return k;  // (runs.run_end is not reset: it is < k here)
      const Vec3 p = ray.origin + t * ray.dir;
      const Vec3 q = box_from_world(p, b);
      int c[3];
      const int m[3] = {grid.mx, grid.my, grid.mz};
      for (int axis = 0; axis < 3; ++axis) {
        float f = q[axis] * grid.cells_per_q[axis];
        f = f < 0.0f ? 0.0f
                     : (f > static_cast<float>(m[axis] - 1) ? static_cast<float>(m[axis] - 1) : f);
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
      const int cell = c[0] + grid.mx * (c[1] + grid.my * c[2]);
#if defined(__CUDA_ARCH__)
      const std::uint8_t code = __ldg(grid.occupied + cell);
#else
      const std::uint8_t code = grid.occupied[cell];
#endif
      // Samples before t_exit are in this cell (up to rounding, which the
      // grid's dilation, and for uniform cells the ring of cells around it,
      // absorbs).
      bool run = false;
      if constexpr (kUniformRuns)
        run = code == kUniformCell && runs.emission != UniformEmission::off;
      if ((code != kEmptyCell || !skip_empty) && !run) {
        occupied_until = t_exit;  // no lookup needed for the samples before t_exit
        return k;
      }
      const int k_exit = t_exit >= 3.402823466e+38f
                             ? count  // the rest of the ray stays here
                             : first_sample_at_or_after(t_exit, t0, dt, count);
      if constexpr (kUniformRuns) {
        if (run) {
#if defined(__CUDA_ARCH__)
          runs.run_a = apply_window(window, __ldg(grid.uniform + cell));
#else
          runs.run_a = apply_window(window, grid.uniform[cell]);
#endif
          runs.run_e = runs.emission == UniformEmission::from_absorption ? runs.run_a
                                                                         : runs.emission_constant;
          runs.run_end = k_exit > k ? k_exit : k + 1;
          occupied_until = -1.0f;  // the run is consumed whole: look the next sample up
          return k;
        }
      }
      if (k_exit >= count) return count;
      k = k_exit > k ? k_exit : k + 1;
    }
    return count;
  }
};

/// Empty-space skipping alone, and with uniform runs.
using SkipEmptySpace = SkipCells<false>;
using SkipWithRuns = SkipCells<true>;

/// Whether the empty cells of a grid are empty under `window` (it maps a raw 0 to 0).
VOLREN_HD_INLINE bool window_keeps_zero(const SampleWindow& window) {
  return apply_window(window, 0.0f) == 0.0f;
}

/// The skipping iterator over `grid` for an absorption volume seen through `window`.
VOLREN_HD_INLINE SkipEmptySpace skip_empty_space(OccupancyGrid grid, Vec3 box_half,
                                                 SampleWindow window) {
  SkipEmptySpace s{grid, box_half};
  s.window = window;
  s.skip_empty = window_keeps_zero(window);
  return s;
}

/// The iterator with uniform runs for a pass whose runs are `emission`
/// (UniformEmission::off: cells are only skipped) with E's `constant` (as
/// sampled, windowed), over an absorption volume seen through `window`.
VOLREN_HD_INLINE SkipWithRuns skip_with_runs(OccupancyGrid grid, Vec3 box_half,
                                             UniformEmission emission, float constant,
                                             SampleWindow window = {}) {
  SkipWithRuns s{grid, box_half};
  s.window = window;
  s.skip_empty = window_keeps_zero(window);
  s.runs.emission = emission;
  s.runs.emission_constant = constant;
  return s;
}

}  // namespace volren::core
