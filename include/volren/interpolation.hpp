// How a pass interpolates its volumes between voxel centres (docs/interpolation.md): SPEC §2's
// trilinear filter, or a tricubic one (the interpolating cubic B-spline or Catmull-Rom).
#pragma once

#include <cstdint>
#include <string>

#include "volren/volume.hpp"

namespace volren {

/// The filter a pass samples its emission and absorption volumes with (values and on-the-fly
/// gradients). Every filter interpolates: at a voxel centre the sample is the voxel's value.
enum class Interpolation : std::uint8_t {
  trilinear,      ///< SPEC §2: 8 voxels, continuous, kinked at voxel centres (the default)
  cubic_bspline,  ///< the cubic B-spline through the voxel values (prefiltered): C2, 64 voxels
  catmull_rom,    ///< the Catmull-Rom cubic: C1, 64 voxels, no prefilter
};

/// The scene-file name: "trilinear", "cubic_bspline", "catmull_rom".
const char* to_string(Interpolation interpolation) noexcept;
/// Parses a name of to_string(); throws Error(invalid_argument) naming `argument` otherwise.
Interpolation parse_interpolation(const std::string& name,
                                  const std::string& argument = "interpolation");

/// The cubic B-spline coefficients c of `volume` (float32, same dims): the spline
/// sum_ijk c[i,j,k] beta3(x - i) beta3(y - j) beta3(z - k) takes the voxel value at every voxel
/// centre. Computed in double by the recursive prefilter along x, y and z with the volume
/// mirrored about its faces (half-sample symmetric, the extension clamp-to-edge sampling
/// implies). Values are in stored units, before any window. Throws Error(out_of_host_memory,
/// "volume") when the result would exceed the host-memory limit.
Volume bspline_coefficients(const Volume& volume);

}  // namespace volren
