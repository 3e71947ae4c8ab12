// How the passes of one frame are combined (docs/combine.md).
#pragma once

#include <string>
#include <string_view>

namespace volren {

/// sum: each pass is rendered on its own and the images are added (SPEC §14, the paper's case
/// study), so a channel behind another shows through it. composite: all passes are composited
/// in one ray march as one medium -- absorptions add, colours mix by absorption -- so a pass in
/// front hides what lies behind it, whichever pass that is.
enum class PassCombine { sum, composite };

const char* to_string(PassCombine combine) noexcept;
/// Parses "sum" | "composite"; throws Error naming `argument`.
PassCombine parse_pass_combine(std::string_view name, const std::string& argument = "combine");

}  // namespace volren
