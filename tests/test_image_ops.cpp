// SPEC §9 image utilities against values worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "volren/error.hpp"
#include "volren/image_ops.hpp"

namespace {

using volren::Error;
using volren::ErrorCategory;
using volren::Image;

// A w x h image from per-pixel RGBA quadruples.
Image make_image(int w, int h, std::vector<float> rgba) {
  Image img(w, h);
  img.rgba = std::move(rgba);
  return img;
}

void expect_rgba(const Image& img, const std::vector<float>& expected) {
  ASSERT_EQ(img.rgba.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(img.rgba[i], expected[i], 1e-6f) << "element " << i;
  }
}

TEST(ImageOpsNormalize, NonNegativeDividesByMax) {
  // m = 0 >= 0, M = 4 (over R, G, B; alpha 9 is not colour and must not count).
  const Image in = make_image(2, 1, {0.0f, 1.0f, 2.0f, 9.0f, 4.0f, 3.0f, 0.5f, 0.25f});
  expect_rgba(volren::normalize_image(in), {0.0f, 0.25f, 0.5f, 9.0f, 1.0f, 0.75f, 0.125f, 0.25f});
}

TEST(ImageOpsNormalize, PositiveMinimumStillDividesByMax) {
  // m = 2 >= 0: the rule is img / M, not (img - m) / (M - m).
  const Image in = make_image(1, 1, {2.0f, 4.0f, 8.0f, 1.0f});
  expect_rgba(volren::normalize_image(in), {0.25f, 0.5f, 1.0f, 1.0f});
}

TEST(ImageOpsNormalize, NegativeMinimumShiftsAndScales) {
  // m = -2, M = 6: (x + 2) / 8.
  const Image in = make_image(2, 1, {-2.0f, 0.0f, 6.0f, 0.5f, 2.0f, 1.0f, -1.0f, 0.0f});
  expect_rgba(volren::normalize_image(in), {0.0f, 0.25f, 1.0f, 0.5f, 0.5f, 0.375f, 0.125f, 0.0f});
}

TEST(ImageOpsNormalize, ConstantImageGivesZerosNotNaN) {
  for (float v : {0.0f, 0.7f, -3.0f}) {
    const Image in = make_image(2, 1, {v, v, v, 0.5f, v, v, v, 1.0f});
    const Image out = volren::normalize_image(in);
    expect_rgba(out, {0.0f, 0.0f, 0.0f, 0.5f, 0.0f, 0.0f, 0.0f, 1.0f});
  }
}

TEST(ImageOpsNormalize, RejectsNonFiniteAndMalformedImages) {
  Image nan = make_image(1, 1, {std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f, 0.0f});
  EXPECT_THROW(volren::normalize_image(nan), Error);
  Image bad(2, 2);
  bad.rgba.pop_back();
  try {
    volren::normalize_image(bad);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::invalid_argument);
    EXPECT_NE(std::string(e.what()).find("15"), std::string::npos) << e.what();
  }
}

TEST(ImageOpsNormalize, SequenceUsesOneRangeForAllFrames) {
  // Frames span [0, 2] and [1, 8]: one M = 8 for both, so frame 0 stays dim.
  std::vector<Image> frames{make_image(1, 1, {0.0f, 1.0f, 2.0f, 1.0f}),
                            make_image(1, 1, {1.0f, 4.0f, 8.0f, 1.0f})};
  const auto out = volren::normalize_sequence(frames);
  ASSERT_EQ(out.size(), 2u);
  expect_rgba(out[0], {0.0f, 0.125f, 0.25f, 1.0f});
  expect_rgba(out[1], {0.125f, 0.5f, 1.0f, 1.0f});

  // With a negative value in one frame, m = -1 and M = 3 apply to both: (x + 1) / 4.
  std::vector<Image> shifted{make_image(1, 1, {-1.0f, 0.0f, 1.0f, 0.0f}),
                             make_image(1, 1, {3.0f, 1.0f, 0.0f, 0.0f})};
  const auto out2 = volren::normalize_sequence(shifted);
  expect_rgba(out2[0], {0.0f, 0.25f, 0.5f, 0.0f});
  expect_rgba(out2[1], {1.0f, 0.5f, 0.25f, 0.0f});

  // All frames constant and equal: zeros.
  std::vector<Image> flat{make_image(1, 1, {0.3f, 0.3f, 0.3f, 1.0f}),
                          make_image(1, 1, {0.3f, 0.3f, 0.3f, 1.0f})};
  for (const Image& f : volren::normalize_sequence(flat)) expect_rgba(f, {0, 0, 0, 1.0f});
}

TEST(ImageOpsComplement, OneMinusColourAlphaKept) {
  const Image in = make_image(1, 1, {0.0f, 0.25f, 1.0f, 0.4f});
  expect_rgba(volren::complement(in), {1.0f, 0.75f, 0.0f, 0.4f});
}

TEST(ImageOpsGamma, SqrtAndGeneralGamma) {
  const Image in = make_image(1, 1, {0.25f, 0.81f, 1.0f, 0.49f});
  expect_rgba(volren::apply_gamma(in, 0.5), {0.5f, 0.9f, 1.0f, 0.49f});
  expect_rgba(volren::apply_gamma(in, 2.0), {0.0625f, 0.6561f, 1.0f, 0.49f});
  EXPECT_THROW(volren::apply_gamma(in, 0.0), Error);
  EXPECT_THROW(volren::apply_gamma(in, std::nan("")), Error);
  EXPECT_THROW(volren::apply_gamma(make_image(1, 1, {-0.1f, 0, 0, 0}), 0.5), Error);
}

TEST(ImageOpsAdd, SumsAllChannelsAndChecksSizes) {
  const Image a = make_image(1, 1, {0.1f, 0.2f, 0.3f, 0.5f});
  const Image b = make_image(1, 1, {1.0f, 2.0f, 3.0f, 0.25f});
  expect_rgba(volren::add_images(a, b), {1.1f, 2.2f, 3.3f, 0.75f});
  const std::vector<Image> three{a, b, a};
  expect_rgba(volren::add_images(three), {1.2f, 2.4f, 3.6f, 1.25f});
  try {
    volren::add_images(a, Image(2, 1));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::invalid_argument);
    EXPECT_EQ(e.argument(), "b");
  }
  EXPECT_THROW(volren::add_images(std::vector<Image>{}), Error);
}

}  // namespace
