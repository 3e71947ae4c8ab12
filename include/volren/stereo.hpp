// Off-axis stereo (SPEC §8, paper §2.2, Eq. 8-9).
#pragma once

#include <span>

#include "volren/camera.hpp"
#include "volren/image.hpp"
#include "volren/pass.hpp"
#include "volren/renderer.hpp"

namespace volren {

/// delta = round(b*W / (2 f tan(phi/2))), phi = 2 atan(1/f), b = x_offset/2.
int stereo_delta(float x_offset, float focal_length, int width);

/// The two eye images, each W x H after cropping (left keeps columns
/// [delta, W+delta) of its (W+delta) x H render, right keeps [0, W)).
struct StereoPair {
  Image left;
  Image right;
};

/// Each eye is rendered with the passes combined as `combine` says (Renderer::render).
StereoPair render_stereo_pair(Renderer& renderer, std::span<const Pass> passes,
                              const Camera& camera, int width, int height, float x_offset,
                              PassCombine combine = PassCombine::sum);

/// Anaglyph: R from the left eye, G and B from the right (W x H); side by side:
/// left | right (2W x H). Alpha: the mean of the eyes (anaglyph), as rendered (side by side).
Image compose_stereo(const StereoPair& pair, StereoMode mode);

Image render_stereo(Renderer& renderer, std::span<const Pass> passes, const Camera& camera,
                    int width, int height, const StereoOptions& options,
                    PassCombine combine = PassCombine::sum);

}  // namespace volren
