// Random scenes and comparison helpers for the CUDA tests.
//
// Scenes are drawn from a seeded generator so a failure names a reproducible
// scene. They cover what the CUDA backend treats specially: every sample type
// (uint8/uint16 use normalized-float textures), roles sharing one volume or
// having their own dims, 1x1x1 constants (no texture), precomputed gradients,
// illumination tables, several lights and several passes.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "volren/volren.hpp"

namespace volren::gpu_test {

/// Skips the current test when this build or machine has no CUDA device.
#define VOLREN_REQUIRE_CUDA()                                                 \
  do {                                                                        \
    if (!::volren::cuda_available()) GTEST_SKIP() << "no usable CUDA device"; \
  } while (0)

inline Renderer cuda_renderer() {
  RendererOptions o;
  o.backend = Backend::cuda;
  return Renderer(o);
}

inline Renderer cpu_renderer() {
  RendererOptions o;
  o.backend = Backend::cpu;
  return Renderer(o);
}

/// ||a - b|| / ||b|| over all channels, in double.
inline double relative_l2(const Image& a, const Image& b) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < b.rgba.size(); ++i) {
    const double d = static_cast<double>(a.rgba[i]) - b.rgba[i];
    num += d * d;
    den += static_cast<double>(b.rgba[i]) * b.rgba[i];
  }
  return den > 0.0 ? std::sqrt(num / den) : std::sqrt(num);
}

inline bool all_finite(const Image& img) {
  return std::all_of(img.rgba.begin(), img.rgba.end(), [](float v) { return std::isfinite(v); });
}

inline double l2_norm(const Image& img) {
  double s = 0.0;
  for (float v : img.rgba) s += static_cast<double>(v) * v;
  return std::sqrt(s);
}

/// A smooth non-negative density in [0, 1): a few Gaussian blobs through
/// 1 - exp(-sum). Smooth data keeps the hardware's 8-bit filter weights far
/// inside the SPEC §11 tolerance; white noise would test the weights, not us.
class BlobField {
 public:
  BlobField(std::mt19937& rng, int blobs, bool signed_values) : signed_(signed_values) {
    std::uniform_real_distribution<double> centre(0.2, 0.8), sigma(0.1, 0.28),
        amp(signed_values ? -1.0 : 0.5, 2.0);
    for (int i = 0; i < blobs; ++i)
      blobs_.push_back({centre(rng), centre(rng), centre(rng), sigma(rng), amp(rng)});
  }
  double operator()(double x, double y, double z) const {
    double s = 0.0;
    for (const Blob& b : blobs_) {
      const double r2 = (x - b.x) * (x - b.x) + (y - b.y) * (y - b.y) + (z - b.z) * (z - b.z);
      s += b.a * std::exp(-r2 / (2.0 * b.s * b.s));
    }
    return signed_ ? s : 1.0 - std::exp(-std::max(0.0, s));
  }

 private:
  struct Blob {
    double x, y, z, s, a;
  };
  std::vector<Blob> blobs_;
  bool signed_;
};

inline Volume make_volume(Dims n, SampleType type, const BlobField& f) {
  const std::size_t count = n.count();
  std::vector<double> v(count);
  std::size_t i = 0;
  for (std::size_t z = 0; z < n.z; ++z)
    for (std::size_t y = 0; y < n.y; ++y)
      for (std::size_t x = 0; x < n.x; ++x)
        v[i++] = f((x + 0.5) / n.x, (y + 0.5) / n.y, (z + 0.5) / n.z);
  switch (type) {
    case SampleType::uint8: {
      std::vector<std::uint8_t> d(count);
      for (std::size_t k = 0; k < count; ++k)
        d[k] = static_cast<std::uint8_t>(std::lround(std::clamp(v[k], 0.0, 1.0) * 255.0));
      // Integer volumes sample in stored units (SPEC §1); the window [0, 255] brings them back
      // to the field's [0, 1] (and puts windows through both backends).
      Volume u = Volume::from_vector(n, std::move(d));
      u.set_window(Window{0.0, 255.0});
      return u;
    }
    case SampleType::uint16: {
      std::vector<std::uint16_t> d(count);
      for (std::size_t k = 0; k < count; ++k)
        d[k] = static_cast<std::uint16_t>(std::lround(std::clamp(v[k], 0.0, 1.0) * 65535.0));
      Volume u = Volume::from_vector(n, std::move(d));
      u.set_window(Window{0.0, 65535.0});
      return u;
    }
    case SampleType::float32:
    default: {
      std::vector<float> d(count);
      for (std::size_t k = 0; k < count; ++k) d[k] = static_cast<float>(v[k]);
      return Volume::from_vector(n, std::move(d));
    }
  }
}

struct RandomScene {
  std::vector<Pass> passes;
  Camera camera;
  int width = 64;
  int height = 48;
  std::string description;
};

/// Scene `seed`: 1-3 passes with random roles, types, dims, tables, lights
/// and a random camera looking at the box.
inline RandomScene random_scene(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uni = [&](double lo, double hi) { return static_cast<float>(lo + (hi - lo) * unit(rng)); };
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
  auto dims = [&](int lo, int hi) {
    return Dims{static_cast<std::size_t>(lo + pick(hi - lo + 1)),
                static_cast<std::size_t>(lo + pick(hi - lo + 1)),
                static_cast<std::size_t>(lo + pick(hi - lo + 1))};
  };
  const SampleType types[] = {SampleType::float32, SampleType::uint16, SampleType::uint8};
  std::ostringstream desc;
  desc << "seed " << seed << ":";

  RandomScene s;
  const int pass_count = 1 + (pick(4) == 0 ? 1 + pick(2) : 0);
  // Several passes share one table object, as a scene file would.
  const Volume shared_table = henyey_greenstein(8 + pick(25), uni(-0.9, 0.9));
  for (int pi = 0; pi < pass_count; ++pi) {
    Pass p;
    const Dims ed = dims(6, 36);
    const SampleType et = types[pick(3)];
    p.emission = make_volume(ed, et, BlobField(rng, 2 + pick(4), false));
    desc << " [E " << ed.x << "x" << ed.y << "x" << ed.z << " " << to_string(et);
    switch (pick(3)) {
      case 0:
      case 1:
        p.absorption = p.emission;
        desc << ", A=E";
        break;
      default: {
        const Dims ad = dims(4, 30);
        const SampleType at = types[pick(3)];
        p.absorption = make_volume(ad, at, BlobField(rng, 2 + pick(3), false));
        desc << ", A " << ad.x << "x" << ad.y << "x" << ad.z << " " << to_string(at);
      }
    }
    switch (pick(3)) {
      case 0:
        p.reflection = Volume::constant(uni(0.3, 1.5));
        desc << ", Rf const";
        break;
      case 1:
        p.reflection = *p.emission;
        desc << ", Rf=E";
        break;
      default: {
        const Dims rd = dims(3, 20);
        p.reflection = make_volume(rd, types[pick(3)], BlobField(rng, 2, false));
        desc << ", Rf own";
      }
    }
    if (pick(3) == 0) {
      const Dims gd = dims(5, 24);
      p.gradient_x = make_volume(gd, SampleType::float32, BlobField(rng, 2, true));
      p.gradient_y = make_volume(gd, SampleType::float32, BlobField(rng, 2, true));
      p.gradient_z = make_volume(gd, SampleType::float32, BlobField(rng, 2, true));
      desc << ", G precomputed";
    }
    switch (pick(5)) {
      case 0:
        desc << ", no table";
        break;
      case 1:
        p.illumination = henyey_greenstein_physical(8 + pick(25), uni(-0.9, 0.9));
        desc << ", HG physical";
        break;
      case 2: {
        const int n = 4 + pick(12);
        const Dims td{static_cast<std::size_t>(n), static_cast<std::size_t>(n),
                      static_cast<std::size_t>(n)};
        p.illumination = make_volume(td, SampleType::float32, BlobField(rng, 3, false));
        desc << ", table random";
        break;
      }
      default:
        p.illumination = shared_table;
        desc << ", HG shared";
    }
    const int lights = pick(4);
    for (int l = 0; l < lights; ++l) {
      std::normal_distribution<double> g(0.0, 1.0);
      double d[3] = {g(rng), g(rng), g(rng)};
      const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) + 1e-9;
      const double r = uni(3.0, 15.0);
      p.lights.push_back({{static_cast<float>(r * d[0] / len), static_cast<float>(r * d[1] / len),
                           static_cast<float>(r * d[2] / len)},
                          {uni(0.2, 1.0), uni(0.2, 1.0), uni(0.2, 1.0)}});
    }
    desc << ", " << lights << " light(s)";
    p.factors.emission = uni(0.5, 3.0);
    p.factors.absorption = uni(2.0, 10.0);
    p.factors.reflection = uni(0.5, 2.0);
    p.color = {uni(0.3, 1.0), uni(0.3, 1.0), uni(0.3, 1.0)};
    // Termination thresholds near 1: where S_a passes tau within rounding of a
    // sample, the backends may stop one sample apart, and a low tau makes
    // that sample weigh (1 - tau) -- a legitimate difference, not an error.
    p.opacity_threshold = uni(0.85, 1.0);
    p.element_size = {uni(0.6, 1.6), uni(0.6, 1.6), uni(0.6, 1.6)};
    if (pick(3) == 0) {
      p.step = uni(0.004f, 0.02f);
      desc << ", step " << *p.step;
    }
    desc << "]";
    s.passes.push_back(std::move(p));
  }
  s.camera.rotate(uni(-180, 180), uni(-180, 180), uni(-180, 180));
  s.camera.distance = uni(4.0, 6.0);
  s.camera.focal_length = uni(2.5, 4.0);
  if (pick(4) == 0) s.camera.x_offset = uni(-0.3, 0.3);
  s.width = 48 + pick(40);
  s.height = 32 + pick(40);
  desc << " image " << s.width << "x" << s.height;
  s.description = desc.str();
  return s;
}

}  // namespace volren::gpu_test
