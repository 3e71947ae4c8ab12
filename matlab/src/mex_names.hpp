// The names a VolumeRender user knows, in place of the library's: the one table from the
// argument paths of the scene the `render` command builds ("passes[0].opacity_threshold",
// "camera.x_offset", "width") to the VolumeRender properties they come from
// ("OpacityThreshold", "CameraXOffset", "ImageResolution(1)").
#pragma once

#include <cstddef>
#include <string>

#include "volren/error.hpp"

namespace volren::mex {

/// The property for a library argument path, or `argument` itself when the table has none.
std::string property_name(const std::string& argument);
/// `text` (a rule or a warning) with each library path in it (a word holding '.', '_' or '[',
/// e.g. allow_nonfinite) replaced by its property; a leading "argument: " is renamed whole.
std::string with_property_names(const std::string& text);
/// `e` with its argument and rule renamed.
Error with_property_names(const Error& e);
/// Renames the messages of the warnings collected (State::warnings) from index `first` on.
void rename_warnings(std::size_t first);

}  // namespace volren::mex
