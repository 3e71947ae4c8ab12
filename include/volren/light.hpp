// A point light: plain data, shared by the object model (Pass::lights) and the kernel.
#pragma once

#include "volren/math.hpp"

namespace volren {

/// A point light in world coordinates (x, y, z) with an RGB colour.
struct Light {
  Vec3 position;
  Vec3 color{1.0f, 1.0f, 1.0f};
};

}  // namespace volren
