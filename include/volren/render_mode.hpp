// Rendering modes of a pass (docs/modes.md): the SPEC §6 composite, or a projection of the
// pass's value along each ray (maximum, minimum, average, attenuated maximum), or the first
// crossing of a level (isosurface).
#pragma once

#include <cstdint>
#include <string>

namespace volren {

/// What a pass writes into a pixel from the samples along its ray (docs/modes.md states each
/// rule as a formula). The value of a sample is u = f_e * E(q) (times the mask's emission
/// factor inside a mask), E's window applied.
enum class RenderMode : std::uint8_t {
  composite,       ///< SPEC §6 emission-absorption compositing (the default)
  mip,             ///< maximum intensity projection: max_k u_k
  minip,           ///< minimum intensity projection: min_k u_k
  average,         ///< average intensity projection: (1/N) sum_k u_k
  attenuated_mip,  ///< max_k u_k * exp(-attenuation * accumulated value in front of sample k)
  isosurface,      ///< the first crossing of iso_level, shaded with the reflected light
};

/// The scene-file name of a mode: "composite", "mip", "minip", "average", "attenuated_mip",
/// "isosurface".
const char* to_string(RenderMode mode) noexcept;
/// Parses a name of to_string(); throws Error(invalid_argument) naming `argument` otherwise.
RenderMode parse_render_mode(const std::string& name, const std::string& argument = "mode");

}  // namespace volren
