// An independent float64 evaluation of clipped passes (docs/clipping.md) for the clipping tests.
//
// It shares no code with src/: every sample t_k = t0 + k*Delta of the unclipped ray (SPEC §4) is
// tested on its own against every clip plane and box, in double, and kept or dropped; the kept
// samples are shaded (emission and absorption, SPEC §5 without reflected light) and composited
// (SPEC §6). Volumes are sampled through reference_sample (tests/support/reference.hpp).
#pragma once

#include <span>
#include <vector>

#include "volren/camera.hpp"
#include "volren/pass.hpp"

namespace volren::test {

/// Whether the world point (x, y, z) of `pass`'s box lies in its clip region (every plane and
/// box of pass.clipping; everywhere when there are none).
bool reference_inside_clipping(const Pass& pass, double x, double y, double z);

/// Renders `passes` (summed) as H*W*4 doubles like reference_render, with every pass clipped.
/// Passes must have no illumination table or no lights, and no masks.
std::vector<double> reference_render_clipped(std::span<const Pass> passes, const Camera& camera,
                                             int width, int height);

}  // namespace volren::test
