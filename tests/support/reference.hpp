// An independent float64 evaluator of SPEC §2-6, used as ground truth by the accuracy tests.
//
// It deliberately shares no code with src/core/: it reads only the public API types (Volume
// data, dims and type; Pass; Camera; Light) and evaluates the specification with plain loops
// over doubles, so that a mistake in the integrator cannot be repeated here by construction.
#pragma once

#include <span>
#include <vector>

#include "volren/camera.hpp"
#include "volren/image.hpp"
#include "volren/pass.hpp"
#include "volren/volume.hpp"

namespace volren::test {

/// SPEC §2 cell-centred trilinear sample with clamp-to-edge of `volume` at normalized
/// coordinates q, in double precision (every type in its stored units).
double reference_sample(const Volume& volume, double qx, double qy, double qz);

/// SPEC §4 default step for emission dims n.
double reference_default_step(const Dims& n);

/// Renders `passes` (summed) as H*W*4 doubles: (R, G, B, A) per pixel, row 0 first.
///
/// When `margins` is given it receives one value per pixel: how close the double evaluation
/// came to a discrete decision (S_a > tau after a sample, t_k <= t1 for the last sample, hit
/// or miss of the box), as a fraction of the quantity compared (opacity, steps, world units).
/// A float evaluation may legitimately take the other branch where the margin is tiny; tests
/// use it to explain, never to excuse, a mismatch.
std::vector<double> reference_render(std::span<const Pass> passes, const Camera& camera, int width,
                                     int height, std::vector<double>* margins = nullptr);

/// ||image - ref|| / ||ref|| over all channels; `ref` as returned by reference_render.
/// When ||ref|| is 0 the absolute norm ||image|| is returned.
double relative_l2(const Image& image, const std::vector<double>& ref);

/// True when every channel of every pixel is finite.
bool all_finite(const Image& image);

}  // namespace volren::test
