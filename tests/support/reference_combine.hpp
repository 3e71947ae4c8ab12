// An independent float64 evaluation of the combined march (docs/combine.md): all passes
// composited in one march, absorptions added and colours mixed by absorption.
//
// Like reference.hpp it shares no code with src/core/: its own sampling, shading and
// compositing in double, from the public API types and the rule as docs/combine.md states it.
#pragma once

#include <span>
#include <vector>

#include "volren/camera.hpp"
#include "volren/pass.hpp"

namespace volren::test {

/// Renders `passes` combined (PassCombine::composite) as H*W*4 doubles, row 0 first: one
/// common step Delta = the smallest pass step, threshold tau = the largest pass threshold,
/// samples t_k = T0 + k*Delta with T0 the earliest box entry, pass i taking part where
/// t0_i <= t_k <= t0_i + (n_i - 1)*Delta (n_i = floor((t1_i - t0_i)/Delta) + 1).
std::vector<double> reference_render_combined(std::span<const Pass> passes, const Camera& camera,
                                              int width, int height);

}  // namespace volren::test
