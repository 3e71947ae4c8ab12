// Occupancy grid construction on the host: the rules of core/occupancy.hpp, evaluated per
// sub-cell or cell inside the caller's parallel loops (z-slabs of cells or sub-cells).
#include "render/occupancy_grid.hpp"

#include <cstddef>

#include "core/occupancy.hpp"
#include "core/shading.hpp"
#include "render/backend.hpp"

namespace volren::core {
namespace {

using ParallelFor = std::function<void(std::size_t, const std::function<void(std::size_t)>&)>;

/// Voxel (i, j, k) of a volume's raw samples (x fastest), compared as stored (every type samples
/// in its stored units, SPEC §1).
template <class T>
struct HostVoxels {
  const T* data;
  std::size_t nx, ny;
  T operator()(int i, int j, int k) const {
    return data[static_cast<std::size_t>(i) +
                nx * (static_cast<std::size_t>(j) + ny * static_cast<std::size_t>(k))];
  }
};

/// Element (x, y, z) of a per-cell (or per-sub-cell) array of an mx * my * ... grid.
template <class T>
struct GridAt {
  const T* data;
  std::size_t mx, my;
  T operator()(int x, int y, int z) const {
    return data[static_cast<std::size_t>(x) +
                mx * (static_cast<std::size_t>(y) + my * static_cast<std::size_t>(z))];
  }
};

/// Calls fn(HostVoxels<T>) for the volume's sample type T.
template <class Fn>
void with_voxels(const Volume& volume, Fn&& fn) {
  const Dims n = volume.dims();
  switch (volume.type()) {
    case SampleType::float32:
      fn(HostVoxels<float>{static_cast<const float*>(volume.data()), n.x, n.y});
      break;
    case SampleType::uint16:
      fn(HostVoxels<std::uint16_t>{static_cast<const std::uint16_t*>(volume.data()), n.x, n.y});
      break;
    case SampleType::uint8:
      fn(HostVoxels<std::uint8_t>{static_cast<const std::uint8_t*>(volume.data()), n.x, n.y});
      break;
  }
}

}  // namespace

OccupancyData build_occupancy(const Volume& volume, const ParallelFor& parallel_for) {
  constexpr int kSub = kCellVoxels / kDilation;
  const Dims n = volume.dims();
  const int nx = static_cast<int>(n.x), ny = static_cast<int>(n.y), nz = static_cast<int>(n.z);
  OccupancyData g;
  g.mx = (nx + kCellVoxels - 1) / kCellVoxels;
  g.my = (ny + kCellVoxels - 1) / kCellVoxels;
  g.mz = (nz + kCellVoxels - 1) / kCellVoxels;
  g.cells_per_q = {static_cast<float>(n.x) / kCellVoxels, static_cast<float>(n.y) / kCellVoxels,
                   static_cast<float>(n.z) / kCellVoxels};
  g.volume_id = volume.id();
  g.volume_version = volume.version();
  const std::size_t mx = g.mx, my = g.my, mz = g.mz;
  const std::size_t cells = mx * my * mz;
  const std::size_t slab = mx * my;

  // Sub-cell flags, then the dilation into cells.
  const int sx = g.mx * kSub, sy = g.my * kSub, sz = g.mz * kSub;
  const std::size_t sub_slab = static_cast<std::size_t>(sx) * sy;
  std::vector<std::uint8_t> sub(sub_slab * sz, 0);
  with_voxels(volume, [&](const auto voxel) {
    parallel_for(static_cast<std::size_t>(sz), [&](std::size_t z) {
      std::uint8_t* out = sub.data() + sub_slab * z;
      for (int y = 0; y < sy; ++y) {
        for (int x = 0; x < sx; ++x) {
          out[x + static_cast<std::size_t>(sx) * y] =
              sub_cell_occupied(voxel, x, y, static_cast<int>(z), nx, ny, nz);
        }
      }
    });
  });
  g.occupied.assign(cells, kEmptyCell);
  const GridAt<std::uint8_t> sub_at{sub.data(), static_cast<std::size_t>(sx),
                                    static_cast<std::size_t>(sy)};
  parallel_for(mz, [&](std::size_t cz) {
    for (int cy = 0; cy < g.my; ++cy) {
      for (int cx = 0; cx < g.mx; ++cx) {
        if (cell_occupied<kCellVoxels>(sub_at, cx, cy, static_cast<int>(cz), sx, sy, sz)) {
          g.occupied[cx + mx * cy + slab * cz] = kOccupiedCell;
        }
      }
    }
  });

  // Uniform cells: constant cells first, then the ring.
  std::vector<std::uint8_t> constant(cells, 0);
  std::vector<float> value(cells, 0.0f);
  with_voxels(volume, [&](const auto voxel) {
    parallel_for(mz, [&](std::size_t cz) {
      for (int cy = 0; cy < g.my; ++cy) {
        for (int cx = 0; cx < g.mx; ++cx) {
          const VoxelBlock b = voxel_block(cx, cy, static_cast<int>(cz), kCellVoxels, nx, ny, nz);
          const std::size_t c = cx + mx * cy + slab * cz;
          value[c] = stored_sample(voxel(b.x0, b.y0, b.z0));
          constant[c] = constant_cell(block_matches_first(voxel, b, 0, 1), value[c]);
        }
      }
    });
  });
  g.uniform.assign(cells, 0.0f);
  const GridAt<std::uint8_t> constant_at{constant.data(), mx, my};
  const GridAt<float> value_at{value.data(), mx, my};
  parallel_for(mz, [&](std::size_t cz) {
    for (int cy = 0; cy < g.my; ++cy) {
      for (int cx = 0; cx < g.mx; ++cx) {
        if (cell_uniform(constant_at, value_at, cx, cy, static_cast<int>(cz), g.mx, g.my, g.mz)) {
          const std::size_t c = cx + mx * cy + slab * cz;
          g.occupied[c] = kUniformCell;
          g.uniform[c] = value[c];
        }
      }
    }
  });
  return g;
}

UniformRuns uniform_runs_for(const Pass& pass, const PassParams& params, int cell_voxels) {
  UniformRuns runs;
  if (params.mask.program_length > 0 || !(params.f_a > 0.0f)) return runs;
  if (pass.interpolation != Interpolation::trilinear) return runs;  // (see may_skip_empty_cells)
  if (!transfer_keeps_uniform_runs(params.transfer)) return runs;
  const Volume& e = *pass.emission;
  const Volume& a = *pass.absorption;
  if (params.illuminate) {
    if (params.precomputed_gradient) return runs;
    // Blinn-Phong's ambient term lights samples without a normal (core/shading.hpp).
    if (params.shading == core::kShadingBlinnPhong && params.k_ambient != 0.0f) return runs;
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
    // The constant as the sampler reads it (its 1x1x1 case: the one voxel).
    runs.emission_constant = sample_trilinear(
        VolumeView{e.data(), e.type(), 1, 1, 1, detail::sample_window_of(e)}, Vec3{});
  }
  return runs;
}

const Volume& skip_volume(const Pass& pass) {
  return pass.mode == RenderMode::composite ? *pass.absorption : *pass.emission;
}

bool may_skip_empty_cells(const Pass& pass) {
  // A cubic sample reaches two voxels beyond its cell, and the B-spline's prefilter spreads every
  // voxel over the whole line: a cell of zeros need not sample to zero.
  if (pass.interpolation != Interpolation::trilinear) return false;
  if (pass.mode == RenderMode::composite) {
    // With an opacity curve the absorption comes from E's values, not from A (docs/transfer.md).
    return !pass.opacity.has_value();
  }
  return !(pass.mode == RenderMode::isosurface && !(pass.iso_level > 0.0f));
}

}  // namespace volren::core
