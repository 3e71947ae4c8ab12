// An independent float64 evaluation of the cubic interpolations (docs/interpolation.md), used as
// ground truth by tests/test_interpolation.cpp. It shares no code with src/: the B-spline
// coefficients come from solving the interpolation conditions as a tridiagonal system per line
// (not from the recursive prefilter), the 64-tap sums and the SPEC §3-6 march are its own; the
// trilinear roles (reflection, illumination table) are reference.hpp's reference_sample.
#pragma once

#include <span>
#include <vector>

#include "volren/camera.hpp"
#include "volren/interpolation.hpp"
#include "volren/pass.hpp"
#include "volren/volume.hpp"

namespace volren::test {

/// The B-spline coefficients of `volume` (stored units): along each axis the solution of
/// (c[i-1] + 4 c[i] + c[i+1]) / 6 = f[i], i = 0..n-1, with c[-1] = c[0] and c[n] = c[n-1].
std::vector<double> reference_bspline_coefficients(const Volume& volume);

/// The cubic sample at normalized q of `taps` (dims d; B-spline coefficients or, for
/// Catmull-Rom, the voxels), g = q*n - 0.5 clamped to [0, n - 1], tap indices clamped. No
/// window.
double reference_cubic_sample(const std::vector<double>& taps, const Dims& d, Interpolation kind,
                              double qx, double qy, double qz);

/// Renders one composite pass (E, A cubic, at least 0 for a volume without negative voxels,
/// through their windows; on-the-fly gradient as central
/// differences of the cubic E; reflection and illumination table trilinear; no masks, clipping
/// or transfer functions) as H*W*4 doubles, row 0 first. With `mip` the pass's maximum
/// intensity projection max_k f_e * E(q_k) instead ((m C, 1) per pixel).
std::vector<double> reference_render_cubic(const Pass& pass, const Camera& camera, int width,
                                           int height, bool mip = false);

}  // namespace volren::test
