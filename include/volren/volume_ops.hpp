// Whole-volume operations: resampling to other dims and gradient volumes.
//
// Both read a volume's samples as stored (uint8 and uint16 as their integer values, not
// normalized) and work on any Volume, owning or borrowed; the results are new owning volumes.
// Parameters and rules: docs/parameters.md, "Volume operations".
#pragma once

#include "volren/math.hpp"
#include "volren/volume.hpp"

namespace volren {

/// `volume` resampled to `dims` by cell-centred linear interpolation with clamp to edge (the
/// renderer's own sampling, docs/conventions.md): output voxel o along an axis of n input and m
/// output voxels samples the input at g = (o + 0.5)·n/m − 0.5, between voxels floor(g) and
/// floor(g) + 1 clamped to [0, n − 1]. The axes are resampled one after another (x, y, z) in
/// double precision; an output sample that lands on an input voxel centre takes that voxel's
/// value exactly (so dims equal to the volume's give the same samples). The result has the
/// input's sample type: float32 is rounded to float, uint8 and uint16 to the nearest integer,
/// clamped to the type's range.
/// Throws Error(invalid_argument, "dims") when an extent is 0 or their product overflows, and
/// Error(out_of_host_memory, "dims") when the working copies would exceed the host-memory limit.
Volume resize(const Volume& volume, Dims dims);

/// The derivatives of a volume along x, y and z.
struct GradientVolumes {
  Volume x, y, z;
};

/// Gradient volumes of `volume`, as MATLAB's gradient computes them for unit spacing: central
/// differences (f[i+1] − f[i−1])/2 inside, one-sided differences f[1] − f[0] and
/// f[n−1] − f[n−2] at the borders, and zero along an axis of one voxel. Computed in double,
/// stored as float32 volumes of the input's dims, in the units of its stored samples.
/// Throws Error(out_of_host_memory, "volume") when the three results would exceed the host-memory
/// limit.
GradientVolumes gradient(const Volume& volume);
/// The same differences in world units (SPEC §2, §5), as on-the-fly gradients are taken: each
/// axis divided by a voxel's world length 2 s_a / (s_x n_x) for element size s and dims n, so the
/// result is the gradient of the volume over the box it is rendered in with `element_size`.
/// Throws Error(invalid_argument, "element_size") unless each component is finite and > 0.
GradientVolumes gradient(const Volume& volume, Vec3 element_size);

}  // namespace volren
