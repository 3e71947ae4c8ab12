// Closed-form checks of the CPU renderer on a homogeneous box (SPEC §3, §4, §6).
//
// With constant absorption a and emission e and no illumination, every sample has the same
// alpha = 1 - exp(-a*Delta) and colour s = e*Delta*C, so after K samples
//   S_a = 1 - (1 - alpha)^K,   S_rgb = e*Delta*C * alpha * sum_{k<K} (1 - alpha)^k = e*Delta*C *
//   S_a,
// and K follows from the box geometry of the central, axis-aligned ray alone.
#include <gtest/gtest.h>

#include <cmath>

#include "volren/camera.hpp"
#include "volren/image.hpp"
#include "volren/pass.hpp"
#include "volren/renderer.hpp"
#include "volren/volume.hpp"

namespace {

using volren::Camera;
using volren::Image;
using volren::Pass;
using volren::Vec3;
using volren::Volume;

// An odd image size so that the centre pixel's ray has u = v = 0 exactly.
constexpr int kSize = 5;
constexpr int kCentre = kSize / 2;

Pass homogeneous_box(float e, float a, float step, float tau = 1.0f, Vec3 color = {1, 1, 1}) {
  Pass p;
  p.emission = Volume::constant(e);
  p.absorption = Volume::constant(a);
  p.step = step;
  p.opacity_threshold = tau;
  p.color = color;
  return p;
}

Image render(const Pass& pass, const Camera& camera, int w = kSize, int h = kSize) {
  volren::Renderer renderer({.backend = volren::Backend::cpu});
  return renderer.render(pass, camera, w, h);
}

struct Expected {
  double r, g, b, a;
};

// K samples at t0 + k*Delta <= t1 with no early termination, for a segment of length `len`.
int sample_count(double len, double step) { return static_cast<int>(std::floor(len / step)) + 1; }

Expected closed_form(double e, double a, double step, int samples, Vec3 color) {
  const double alpha = 1.0 - std::exp(-a * step);
  double s_a = 0.0;
  double geometric = 0.0;  // alpha * sum_{k<K} (1-alpha)^k, summed term by term
  for (int k = 0; k < samples; ++k) geometric += alpha * std::pow(1.0 - alpha, k);
  s_a = 1.0 - std::pow(1.0 - alpha, samples);
  EXPECT_NEAR(geometric, s_a, 1e-12);  // the two closed forms agree
  const double c = e * step;
  return {c * color.x * geometric, c * color.y * geometric, c * color.z * geometric, s_a};
}

void expect_pixel(const Image& img, int x, int y, const Expected& want, double rel = 1e-5) {
  const float* px = img.pixel(x, y);
  EXPECT_NEAR(px[0], want.r, rel * std::abs(want.r) + 1e-9) << "R at " << x << "," << y;
  EXPECT_NEAR(px[1], want.g, rel * std::abs(want.g) + 1e-9) << "G at " << x << "," << y;
  EXPECT_NEAR(px[2], want.b, rel * std::abs(want.b) + 1e-9) << "B at " << x << "," << y;
  EXPECT_NEAR(px[3], want.a, rel * std::abs(want.a) + 1e-9) << "A at " << x << "," << y;
}

TEST(ClosedForm, CentralRayThroughUnitBox) {
  // Constant volumes are 1x1x1: b = (1, 1, 1); the eye at (0, 0, -6) sees z in [5, 7].
  const float step = 0.15f;  // 2 / 0.15 = 13.33: K = 14, far from a boundary
  const float e = 0.8f, a = 0.9f;
  const Vec3 color{1.0f, 0.5f, 0.25f};
  const Image img = render(homogeneous_box(e, a, step, 1.0f, color), Camera{});
  const int K = sample_count(2.0, step);
  ASSERT_EQ(K, 14);
  expect_pixel(img, kCentre, kCentre, closed_form(e, a, step, K, color));
  // A sample more or less would be visible at this tolerance.
  EXPECT_GT(std::abs(closed_form(e, a, step, K + 1, color).a - closed_form(e, a, step, K, color).a),
            1e-3);
}

TEST(ClosedForm, DefaultStepFromEmissionDims) {
  // Emission 1x1x1: Delta = 1 / (2.2 * sqrt(2)); 2 / Delta = 6.22, so K = 7.
  Pass p = homogeneous_box(0.6f, 0.7f, 1.0f);
  p.step.reset();
  const double step = 1.0 / (2.2 * std::sqrt(2.0));
  const int K = sample_count(2.0, step);
  ASSERT_EQ(K, 7);
  const Image img = render(p, Camera{});
  expect_pixel(img, kCentre, kCentre, closed_form(0.6, 0.7, step, K, {1, 1, 1}));
}

TEST(ClosedForm, DefaultStepOfNonCubicEmission) {
  // A homogeneous 8x6x11 volume: the box is b = (1, 0.75, 1.375), the default step uses the
  // shortest face diagonal sqrt(8^2 + 6^2) = 10: Delta = 1/22. The z extent 2.75 gives K = 61.
  const volren::Dims dims{8, 6, 11};
  Pass p;
  p.emission = Volume::from_vector(dims, std::vector<float>(dims.count(), 0.5f));
  p.absorption = Volume::from_vector(dims, std::vector<float>(dims.count(), 0.4f));
  p.opacity_threshold = 1.0f;
  const double step = 1.0 / 22.0;
  const int K = sample_count(2.75, step);
  ASSERT_EQ(K, 61);
  const Image img = render(p, Camera{});
  expect_pixel(img, kCentre, kCentre, closed_form(0.5, 0.4, step, K, {1, 1, 1}));
}

TEST(ClosedForm, ElementSizeStretchesTheBox) {
  // b = (1, sy/sx, sz/sx) = (1, 0.5, 2) for a 1x1x1 volume: z in [4, 8] along the axis.
  Pass p = homogeneous_box(1.2f, 0.5f, 0.15f);
  p.element_size = {1.0f, 0.5f, 2.0f};
  const Image img = render(p, Camera{});
  const int K = sample_count(4.0, 0.15f);
  ASSERT_EQ(K, 27);
  expect_pixel(img, kCentre, kCentre, closed_form(1.2, 0.5, 0.15f, K, {1, 1, 1}));

  // Seen along +x (rotate about y by 90 degrees: z^ = world x): x in [-1, 1], z in [5, 7].
  Camera side;
  side.rotate(0, 90, 0);
  const Image img2 = render(p, side);
  expect_pixel(img2, kCentre, kCentre, closed_form(1.2, 0.5, 0.15f, 14, {1, 1, 1}));
}

TEST(ClosedForm, CameraInsideTheBoxStartsAtTheEye) {
  // Eye at the origin: t0 = max(-1, 0) = 0, t1 = 1, K = floor(1 / 0.15) + 1 = 7.
  Camera inside;
  inside.distance = 0.0f;
  const Image img = render(homogeneous_box(0.9f, 1.1f, 0.15f), inside);
  expect_pixel(img, kCentre, kCentre, closed_form(0.9, 1.1, 0.15f, 7, {1, 1, 1}));
}

TEST(ClosedForm, TerminatesRightAfterTheSampleThatCrossesTau) {
  const float step = 0.15f;
  const float a = 2.0f, e = 0.7f;
  const double ad = a * static_cast<double>(step);
  for (int k : {1, 2, 3, 5, 9}) {
    SCOPED_TRACE("k = " + std::to_string(k));
    // tau midway (in optical depth) between sample k-1 and k: S_a crosses it at sample k.
    const float tau = static_cast<float>(1.0 - std::exp(-(k - 0.5) * ad));
    const Image img = render(homogeneous_box(e, a, step, tau), Camera{});
    const Expected want = closed_form(e, a, step, k, {1, 1, 1});
    expect_pixel(img, kCentre, kCentre, want);
    EXPECT_NEAR(want.a, 1.0 - std::exp(-k * ad), 1e-12);
    // One more sample would be ~(1-alpha)^k * alpha away: far outside the tolerance.
    EXPECT_GT(closed_form(e, a, step, k + 1, {1, 1, 1}).a - want.a, 1e-2);
  }
}

TEST(ClosedForm, EmissionWithoutAbsorptionIsInvisible) {
  // Every term is multiplied by alpha = 1 - exp(0) = 0.
  Camera c;
  c.rotate(20, -35, 10);
  const Image img = render(homogeneous_box(5.0f, 0.0f, 0.05f), c, 9, 7);
  for (float v : img.rgba) ASSERT_EQ(v, 0.0f);
}

TEST(ClosedForm, AbsorptionOnlyHasAlphaButNoColour) {
  const float a = 1.7f, step = 0.15f;
  const Image img = render(homogeneous_box(0.0f, a, step), Camera{});
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      for (int ch = 0; ch < 3; ++ch) ASSERT_EQ(img.pixel(x, y)[ch], 0.0f);
  EXPECT_NEAR(img.pixel(kCentre, kCentre)[3], 1.0 - std::exp(-14.0 * a * step), 1e-5);
}

TEST(ClosedForm, RayThatMissesTheBoxIsExactlyZero) {
  // Focal length 0.5: the corner ray (u = v = -0.8) is at |x| = 8 when it reaches z = -1.
  Camera wide;
  wide.focal_length = 0.5f;
  const Image img = render(homogeneous_box(1.0f, 3.0f, 0.1f), wide);
  for (int ch = 0; ch < 4; ++ch) {
    EXPECT_EQ(img.pixel(0, 0)[ch], 0.0f);
    EXPECT_EQ(img.pixel(kSize - 1, 0)[ch], 0.0f);
    EXPECT_EQ(img.pixel(0, kSize - 1)[ch], 0.0f);
  }
  // The same render does hit the box in the centre, so the zeros are not a blank image.
  EXPECT_GT(img.pixel(kCentre, kCentre)[3], 0.5f);
}

TEST(ClosedForm, CameraLookingAwayIsExactlyZero) {
  // distance -6: the eye is at (0, 0, 6) looking along +z, the box is behind it (t1 < 0).
  Camera away;
  away.distance = -6.0f;
  away.focal_length = 0.5f;
  const Image img = render(homogeneous_box(1.0f, 3.0f, 0.1f), away, 7, 7);
  for (float v : img.rgba) ASSERT_EQ(v, 0.0f);
}

}  // namespace
