// An independent float64 evaluation of one pass with transfer functions (docs/transfer.md):
// its own sampling (SPEC §2), gradients (§5), shading and compositing (§5-6) in double, the
// colormap and opacity curves evaluated directly from their control points (never from the
// baked tables the backends use).
#pragma once

#include <vector>

#include "volren/camera.hpp"
#include "volren/pass.hpp"

namespace volren::test {

/// Renders one pass (no masks, gradient on the fly) as H*W*4 doubles, row 0 first, in the
/// layout of reference_render().
std::vector<double> reference_render_transfer(const Pass& pass, const Camera& camera, int width,
                                              int height);

/// Piecewise-linear interpolation through a colormap's points, clamped, in double.
void reference_colormap(const Colormap& map, double t, double rgb[3]);
/// The same for an opacity curve.
double reference_curve(const OpacityCurve& curve, double x);

}  // namespace volren::test
