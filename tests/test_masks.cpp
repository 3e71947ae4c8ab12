// Masks (Pass::masks): region-dependent factors evaluated per sample, against
// the float64 reference, plus the Boolean algebra and the validation rules.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "support/reference.hpp"
#include "volren/error.hpp"
#include "volren/illumination.hpp"
#include "volren/renderer.hpp"

namespace volren {
namespace {

/// A smooth random field in [0, scale]: a few gaussian bumps.
Volume smooth_volume(Dims d, std::uint32_t seed, float scale) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> v(d.count(), 0.0f);
  for (int b = 0; b < 4; ++b) {
    const float cx = u(rng), cy = u(rng), cz = u(rng), r = 0.2f + 0.3f * u(rng), amp = u(rng);
    for (std::size_t k = 0; k < d.z; ++k)
      for (std::size_t j = 0; j < d.y; ++j)
        for (std::size_t i = 0; i < d.x; ++i) {
          const float x = (i + 0.5f) / d.x - cx, y = (j + 0.5f) / d.y - cy, z = (k + 0.5f) / d.z - cz;
          v[i + d.x * (j + d.y * k)] += scale * amp * std::exp(-(x * x + y * y + z * z) / (r * r));
        }
  }
  return Volume::from_vector(d, std::move(v));
}

/// 1 on one side of a plane through the box (x > 0.5 in box coordinates), else 0.
Volume half_space(Dims d) {
  std::vector<std::uint8_t> v(d.count());
  for (std::size_t k = 0; k < d.z; ++k)
    for (std::size_t j = 0; j < d.y; ++j)
      for (std::size_t i = 0; i < d.x; ++i) v[i + d.x * (j + d.y * k)] = (i >= d.x / 2) ? 255 : 0;
  return Volume::from_vector(d, std::move(v));
}

Pass base_pass(const Volume& e) {
  Pass pass;
  pass.emission = e;
  pass.absorption = e;
  pass.illumination = henyey_greenstein(16, 0.6f);
  pass.lights = {{{2.0f, 5.0f, -6.0f}, {1.0f, 0.9f, 0.8f}}, {{-4.0f, -1.0f, -3.0f}, {0.3f, 0.3f, 0.6f}}};
  return pass;
}

Camera test_camera(int variant) {
  Camera cam;
  cam.rotate(25.0 + 40.0 * variant, -30.0 + 15.0 * variant, 10.0 * variant);
  return cam;
}

TEST(Masks, MatchFloat64Reference) {
  const Volume e = smooth_volume({22, 18, 16}, 3, 60.0f);
  const Volume inner = smooth_volume({12, 10, 9}, 4, 1.0f);  // another size: stretched over the box
  const Volume half = half_space({10, 6, 5});
  const Volume third = smooth_volume({16, 16, 16}, 5, 1.0f);
  std::vector<Mask> masks = {
      Mask::threshold(inner, 0.3f),
      Mask::threshold(inner, 0.3f).unite(Mask::threshold(half, 0.5f)),
      Mask::threshold(inner, 0.2f).intersect(Mask::threshold(half, 0.5f)),
      Mask::threshold(half, 0.5f).subtract(Mask::threshold(inner, 0.4f)),
      Mask::threshold(third, 0.3f).unite(Mask::threshold(inner, 0.3f).intersect(Mask::threshold(half, 0.5f))),
      // The case study's shape: leaves over the emission volume itself (they
      // read the sample's own e) and a half-space.
      Mask::threshold(e, 10.0f).subtract(Mask::threshold(e, 30.0f)).unite(Mask::threshold(half, 0.5f)),
  };
  std::vector<Factors> factors = {{0.2f, 1.0f, 1.0f}, {0.2f, 0.2f, 0.5f}, {3.0f, 0.0f, 1.0f},
                                  {1.0f, 2.5f, 0.0f}, {0.5f, 0.5f, 2.0f}, {0.2f, 0.2f, 1.0f}};
  Renderer renderer({.backend = Backend::cpu, .threads = 2});
  double worst = 0.0;
  for (std::size_t i = 0; i < masks.size(); ++i) {
    Pass pass = base_pass(e);
    pass.masks.push_back({masks[i], factors[i]});
    const Camera cam = test_camera(static_cast<int>(i));
    const Image img = renderer.render(pass, cam, 40, 30);
    const auto ref = test::reference_render(std::span<const Pass>(&pass, 1), cam, 40, 30);
    ASSERT_TRUE(test::all_finite(img));
    const double err = test::relative_l2(img, ref);
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-4) << "mask " << i;
    // The mask must matter: the same pass without it renders differently.
    Pass plain = base_pass(e);
    const auto ref_plain = test::reference_render(std::span<const Pass>(&plain, 1), cam, 40, 30);
    double diff = 0.0, norm = 0.0;
    for (std::size_t k = 0; k < ref.size(); ++k) {
      diff += (ref[k] - ref_plain[k]) * (ref[k] - ref_plain[k]);
      norm += ref[k] * ref[k];
    }
    EXPECT_GT(std::sqrt(diff / norm), 1e-2) << "mask " << i << " has no visible effect";
  }
  std::cout << "[ masks ] max relative L2 error " << worst << "\n";
}

TEST(Masks, Uint8LabelsThresholdInStoredUnits) {
  // A uint8 label volume of 0s and 1s with threshold 0.5 selects the 1s (SPEC §1: the label 1
  // samples as 1, not 1/255): it renders as the same labels stored as float32 do.
  const Dims d{10, 6, 5};
  std::vector<std::uint8_t> labels(d.count());
  for (std::size_t k = 0; k < d.z; ++k)
    for (std::size_t j = 0; j < d.y; ++j)
      for (std::size_t i = 0; i < d.x; ++i) labels[i + d.x * (j + d.y * k)] = i >= d.x / 2;
  const std::vector<float> labels_f(labels.begin(), labels.end());
  const Volume e = smooth_volume({16, 14, 12}, 11, 50.0f);
  Pass u8 = base_pass(e), f32 = base_pass(e), plain = base_pass(e);
  u8.masks.push_back({Mask::threshold(Volume::from_vector(d, labels), 0.5f), {0.0f, 0.0f, 1.0f}});
  f32.masks.push_back(
      {Mask::threshold(Volume::from_vector(d, labels_f), 0.5f), {0.0f, 0.0f, 1.0f}});
  Renderer renderer({.backend = Backend::cpu});
  const Image a = renderer.render(u8, test_camera(0), 24, 18);
  const Image b = renderer.render(f32, test_camera(0), 24, 18);
  const Image c = renderer.render(plain, test_camera(0), 24, 18);
  EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)), 0);
  // The 1s are removed (factors 0 inside): less light than without the mask.
  double sum_a = 0.0, sum_c = 0.0;
  for (std::size_t k = 0; k < a.rgba.size(); k += 4) sum_a += a.rgba[k + 3], sum_c += c.rgba[k + 3];
  EXPECT_LT(sum_a, 0.8 * sum_c);
}

TEST(Masks, UnitFactorsChangeNothing) {
  const Volume e = smooth_volume({20, 16, 14}, 8, 50.0f);
  Pass plain = base_pass(e);
  Pass masked = base_pass(e);
  masked.masks.push_back({Mask::threshold(smooth_volume({8, 8, 8}, 9, 1.0f), 0.3f), Factors{}});
  Renderer renderer({.backend = Backend::cpu});
  const Image a = renderer.render(plain, test_camera(1), 32, 24);
  const Image b = renderer.render(masked, test_camera(1), 32, 24);
  EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)), 0);
}

TEST(Masks, ZeroAbsorptionInsideRemovesTheRegion) {
  // A mask covering everything with absorption factor 0: nothing is left.
  const Volume e = smooth_volume({16, 16, 16}, 10, 50.0f);
  Pass pass = base_pass(e);
  pass.masks.push_back({Mask::threshold(Volume::constant(1.0f), 0.5f), Factors{1.0f, 0.0f, 1.0f}});
  Renderer renderer({.backend = Backend::cpu});
  const Image img = renderer.render(pass, test_camera(0), 24, 18);
  for (float v : img.rgba) ASSERT_EQ(v, 0.0f);
}

TEST(Masks, ProgramsFollowTheBooleanAlgebra) {
  const Volume a = Volume::constant(1.0f), b = Volume::constant(0.0f);
  const Mask A = Mask::threshold(a), B = Mask::threshold(b);
  EXPECT_EQ(A.unite(B).program(), (std::vector<int>{0, 1, Mask::kUnite}));
  EXPECT_EQ(A.subtract(B.intersect(A)).program(),
            (std::vector<int>{0, 1, 2, Mask::kIntersect, Mask::kSubtract}));
  EXPECT_EQ(A.subtract(B.intersect(A)).leaves().size(), 3u);
  // Rendering a constant-emission box with each combination: inside iff the
  // expression is true (emission factor 0 inside removes the colour).
  struct Case { Mask m; bool inside; };
  const std::vector<Case> cases = {{A, true},           {B, false},          {A.unite(B), true},
                                   {A.intersect(B), false}, {A.subtract(B), true}, {B.subtract(A), false},
                                   {A.subtract(B.intersect(A)), true}};
  Renderer renderer({.backend = Backend::cpu});
  for (std::size_t i = 0; i < cases.size(); ++i) {
    Pass pass;
    pass.emission = Volume::constant(1.0f);
    pass.absorption = Volume::constant(2.0f);
    pass.masks.push_back({cases[i].m, Factors{0.0f, 1.0f, 1.0f}});
    const Image img = renderer.render(pass, Camera{}, 4, 4);
    const float red = img.pixel(2, 2)[0];
    if (cases[i].inside) {
      EXPECT_EQ(red, 0.0f) << "case " << i;
    } else {
      EXPECT_GT(red, 0.0f) << "case " << i;
    }
    EXPECT_GT(img.pixel(2, 2)[3], 0.0f) << "absorption is unchanged, case " << i;
  }
}

TEST(Masks, Validation) {
  const Volume v = Volume::constant(1.0f);
  EXPECT_THROW(Mask().unite(Mask::threshold(v)), Error);
  const Mask four = Mask::threshold(v).unite(Mask::threshold(v)).unite(Mask::threshold(v)).unite(Mask::threshold(v));
  try {
    (void)four.unite(Mask::threshold(v));
    FAIL() << "a fifth leaf must be rejected";
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::invalid_argument);
    EXPECT_NE(std::string(e.what()).find("mask"), std::string::npos);
  }
  Renderer renderer({.backend = Backend::cpu});
  Pass pass;
  pass.emission = v;
  pass.absorption = v;
  pass.masks.push_back({Mask{}, Factors{}});
  try {
    renderer.render(pass, Camera{}, 4, 4);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("passes[0].masks[0].mask"), std::string::npos) << e.what();
  }
  pass.masks = {{Mask::threshold(v), Factors{NAN, 1.0f, 1.0f}}};
  try {
    renderer.render(pass, Camera{}, 4, 4);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("passes[0].masks[0].factors.emission"), std::string::npos);
  }
  pass.masks = {{Mask::threshold(v), Factors{}}, {Mask::threshold(v), Factors{}}};
  try {
    renderer.render(pass, Camera{}, 4, 4);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("passes[0].masks"), std::string::npos);
  }
  pass.masks.clear();
  EXPECT_NO_THROW(renderer.render(pass, Camera{}, 4, 4));  // still usable
}

}  // namespace
}  // namespace volren
