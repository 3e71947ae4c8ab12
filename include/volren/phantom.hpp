// A deterministic look-alike of the paper's case-study data (SPEC §13).
#pragma once

#include <cstdint>

#include "volren/math.hpp"
#include "volren/volume.hpp"

namespace volren {

struct PhantomOptions {
  Dims dims{800, 500, 500};
  std::uint32_t seed = 1;
  /// Worker threads; 0 = all hardware threads. The output does not depend on it.
  int threads = 0;
};

struct Phantom {
  Volume anatomy;     ///< "/anatomy/average_brain": elongated body, bright shell, nucleus-like blobs
  Volume expression;  ///< "/expression/3A10": a smaller inner structure, same dims
  /// Voxel spacing in (x, y, z) micrometres; HDF5 stores it as (z, y, x).
  Vec3 element_size_um{1.0f, 1.0f, 1.0f};
};

/// Same options, same bytes, on every machine (no libm-dependent randomness).
Phantom make_phantom(const PhantomOptions& options = {});

}  // namespace volren
