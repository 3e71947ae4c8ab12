// Test volumes made of spherical blobs: value += amplitude * (1 - d²/r²) inside
// each blob over a constant background, blob centres and radii drawn from a
// seeded generator (so every run sees the same volume).
#pragma once

#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "volren/pass.hpp"
#include "volren/volume.hpp"

namespace volren::test {

struct BlobShape {
  float r_min;  ///< radius, voxels: r_min + r_span * U(0, 1)
  float r_span;
  float amplitude;   ///< value added at a blob's centre
  float background;  ///< value outside every blob
};

inline Volume blob_volume(Dims d, std::uint32_t seed, int blobs, BlobShape shape) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> v(d.count(), shape.background);
  for (int b = 0; b < blobs; ++b) {
    const float cx = u(rng) * d.x, cy = u(rng) * d.y, cz = u(rng) * d.z;
    const float r = shape.r_min + shape.r_span * u(rng);
    for (std::size_t k = 0; k < d.z; ++k)
      for (std::size_t j = 0; j < d.y; ++j)
        for (std::size_t i = 0; i < d.x; ++i) {
          const float dx = i - cx, dy = j - cy, dz = k - cz;
          const float q = 1.0f - (dx * dx + dy * dy + dz * dz) / (r * r);
          if (q > 0.0f) v[i + d.x * (j + d.y * k)] += shape.amplitude * q;
        }
  }
  return Volume::from_vector(d, std::move(v));
}

/// The blob tests' lit pass: emission e, absorption a, illumination table hg,
/// one light above and in front of the box, a non-cubic voxel spacing.
inline Pass lit_pass(const Volume& e, const Volume& a, const Volume& hg) {
  Pass pass;
  pass.emission = e;
  pass.absorption = a;
  pass.illumination = hg;
  pass.lights = {{{0.0f, 5.0f, -5.0f}, {1.0f, 0.8f, 0.6f}}};
  pass.element_size = {1.0f, 1.2f, 0.8f};
  return pass;
}

}  // namespace volren::test
