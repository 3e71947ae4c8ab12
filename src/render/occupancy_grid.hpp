// Host-side construction of the empty-space occupancy grid (see empty_space.hpp; the rules it
// evaluates are core/occupancy.hpp's).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "core/empty_space.hpp"
#include "core/kernel_params.hpp"
#include "volren/pass.hpp"
#include "volren/volume.hpp"

namespace volren::core {

/// An owned occupancy grid for one (volume id, version).
struct OccupancyData {
  std::vector<std::uint8_t> occupied;  ///< cell codes (kEmptyCell, ...)
  std::vector<float> uniform;          ///< per cell: the value of a kUniformCell, else 0
  int mx = 0, my = 0, mz = 0;
  Vec3 cells_per_q;
  std::uint64_t volume_id = 0;
  std::uint64_t volume_version = 0;

  OccupancyGrid view() const { return {occupied.data(), uniform.data(), mx, my, mz, cells_per_q}; }
};

/// Builds the grid of `volume` (absorption), uniform cells included.
/// `parallel_for(n, fn)` runs fn(i) for i in [0, n) (possibly in parallel);
/// the result does not depend on how.
OccupancyData build_occupancy(
    const Volume& volume,
    const std::function<void(std::size_t, const std::function<void(std::size_t)>&)>& parallel_for);

/// Whether, and with which emission, `pass` may composite the uniform cells
/// of its absorption grid (cells of `cell_voxels` voxels a side) in closed
/// form; `params` are the pass's prepared parameters. Runs need every sample
/// in a uniform cell to be alike: no mask (its leaves vary), a positive
/// absorption factor, emission that is the absorption volume or a constant,
/// and -- when lights shine -- a gradient taken from E whose central
/// differences reach no further than the ring of cells around the cell.
struct UniformRuns {
  UniformEmission emission = UniformEmission::off;
  float emission_constant = 0.0f;
};
UniformRuns uniform_runs_for(const Pass& pass, const PassParams& params, int cell_voxels);

/// The volume whose occupancy grid a pass's samples are skipped over: the absorption volume for
/// the composite (a sample with a = 0 adds nothing), the emission volume for the other modes
/// (a sample with E = 0 has the value u = 0, which core/render_mode.hpp folds in).
const Volume& skip_volume(const Pass& pass);

/// Whether skipping the empty cells of skip_volume(pass) is exact for the pass's mode: always,
/// except for a composite with an opacity curve (its absorption does not come from A) and an
/// isosurface whose level is <= 0 (a value 0 would be a crossing there); never for a pass with a
/// cubic interpolation (its samples reach beyond the cell).
bool may_skip_empty_cells(const Pass& pass);

}  // namespace volren::core
