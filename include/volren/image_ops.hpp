// Image utilities of SPEC §9: normalization, complement, gamma and sums of passes.
//
// All of them work on the colour channels R, G, B and leave alpha alone: alpha is coverage
// (how opaque the volume is along the ray), not colour, and normalizing or complementing it
// would give it a meaning it does not have. Inputs are validated (rgba.size() must be
// width*height*4) and errors are volren::Error(invalid_argument).
#pragma once

#include <span>
#include <vector>

#include "volren/image.hpp"

namespace volren {

/// m = min, M = max over R, G, B of all pixels. m >= 0: img / M; otherwise (img - m) / (M - m).
/// M == m gives zeros (never NaN). Alpha unchanged.
Image normalize_image(Image image);

/// As normalize_image with m and M taken over all frames together (so a fade stays a fade).
std::vector<Image> normalize_sequence(std::vector<Image> frames);

/// 1 - x on R, G, B (white backgrounds as in the paper's figures). Alpha unchanged.
Image complement(Image image);

/// x^gamma on R, G, B (gamma = 0.5 is the paper's sqrt). gamma must be finite and > 0 and the
/// colour values >= 0 (normalize first). Alpha unchanged.
Image apply_gamma(Image image, double gamma);

/// Sum of images of equal size, all four channels (passes rendered separately and summed).
Image add_images(const Image& a, const Image& b);
Image add_images(std::span<const Image> images);

/// Throws Error(invalid_argument) naming `argument` unless width, height >= 1 and
/// rgba.size() == width*height*4.
void validate_image(const Image& image, const char* argument = "image");

}  // namespace volren
