// Host-side construction of the empty-space occupancy grid (see empty_space.hpp).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "core/empty_space.hpp"
#include "volren/volume.hpp"

namespace volren::core {

/// An owned occupancy grid for one (volume id, version).
struct OccupancyData {
  std::vector<std::uint8_t> occupied;
  int mx = 0, my = 0, mz = 0;
  Vec3 cells_per_q;
  std::uint64_t volume_id = 0;
  std::uint64_t volume_version = 0;

  OccupancyGrid view() const { return {occupied.data(), mx, my, mz, cells_per_q}; }
};

/// Builds the grid of `volume` (absorption). `parallel_for(n, fn)` runs fn(i)
/// for i in [0, n) (possibly in parallel); the result does not depend on how.
OccupancyData build_occupancy(
    const Volume& volume,
    const std::function<void(std::size_t, const std::function<void(std::size_t)>&)>& parallel_for);

}  // namespace volren::core
