// Scene-file keys of a pass's transfer functions (docs/transfer.md): "colormap", "opacity" and
// "gradient_opacity", read for src/io/scene.cpp and written for src/io/scene_writer.cpp.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>

#include "io/json_text.hpp"
#include "volren/pass.hpp"

namespace volren::scene_detail {

/// The pass keys handled here.
inline constexpr std::string_view kTransferKeys[] = {"colormap", "opacity", "gradient_opacity"};

/// Reads the transfer keys of pass object `j` at `path` into `pass`:
///   "colormap": a built-in name, or [[position, r, g, b], ...];
///   "opacity", "gradient_opacity": [[value, opacity], ...].
void parse_pass_transfer(const nlohmann::json& j, const std::string& path, Pass& pass);

/// Adds the transfer keys of `pass` to pass object `o` (a built-in colormap by its name).
void write_pass_transfer(const Pass& pass, const std::string& path, json_text::Value& o);

}  // namespace volren::scene_detail
