// The published tables of the built-in colormaps (colormap_data.cpp says where they come from).
#pragma once

namespace volren::detail {

extern const float kViridisTable[256][3];
extern const float kMagmaTable[256][3];
extern const float kInfernoTable[256][3];
extern const float kPlasmaTable[256][3];
extern const float kCividisTable[256][3];

}  // namespace volren::detail
