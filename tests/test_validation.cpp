// Every SPEC §12 bad-input rule through the public API: the error category,
// the argument named in what(), the warnings that do not stop a render, and
// that a renderer which has just refused a call still renders a valid scene
// bit for bit like a fresh one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <regex>
#include <string>
#include <vector>

#include "volren/volren.hpp"

namespace {

using volren::Camera;
using volren::Dims;
using volren::ErrorCategory;
using volren::Image;
using volren::Pass;
using volren::Renderer;
using volren::SampleType;
using volren::Volume;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kWidth = 12;
constexpr int kHeight = 10;

volren::RendererOptions cpu_options() {
  volren::RendererOptions o;
  o.backend = volren::Backend::cpu;
  o.threads = 2;
  return o;
}

// A small smooth blob, so the image has emission, absorption and reflected light.
std::vector<float> blob(const Dims& d) {
  std::vector<float> v(d.count());
  for (std::size_t k = 0; k < d.z; ++k)
    for (std::size_t j = 0; j < d.y; ++j)
      for (std::size_t i = 0; i < d.x; ++i) {
        const double x = (i + 0.5) / d.x - 0.5, y = (j + 0.5) / d.y - 0.5,
                     z = (k + 0.5) / d.z - 0.5;
        v[i + d.x * (j + d.y * k)] = static_cast<float>(std::exp(-8.0 * (x * x + y * y + z * z)));
      }
  return v;
}

const Dims kDims{6, 5, 4};

// A volume with `bad` copies of `value` (NaN, Inf, a negative) at spread-out voxels.
Volume with_bad_voxels(const Dims& d, std::size_t bad, float value) {
  std::vector<float> v = blob(d);
  for (std::size_t n = 0; n < bad; ++n) v[(n * 7 + 3) % v.size()] = value;
  return Volume::from_vector(d, std::move(v));
}

Pass valid_pass() {
  Pass p;
  const Volume e = Volume::from_vector(kDims, blob(kDims));
  p.emission = e;
  p.absorption = e;
  p.illumination = volren::henyey_greenstein(8, 0.5f);
  p.lights = {volren::Light{{0.0f, 15.0f, -15.0f}, {0.5f, 0.5f, 0.5f}}};
  p.factors.absorption = 4.0f;
  p.factors.emission = 2.0f;
  p.color = {1.0f, 0.8f, 0.6f};
  return p;
}

Camera valid_camera() {
  Camera c;
  c.rotate(20, 30, 0);
  return c;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// True when `n` appears in `s` as a whole number (not as part of another).
bool contains_number(const std::string& s, std::size_t n) {
  const std::regex re("(^|[^0-9.])" + std::to_string(n) + "([^0-9.]|$)");
  return std::regex_search(s, re);
}

// Runs fn, expects a volren::Error of `category` whose what() contains `name`;
// returns what() ("" when nothing was thrown).
std::string expect_error(const std::function<void()>& fn, const std::string& name,
                         ErrorCategory category = ErrorCategory::invalid_argument) {
  try {
    fn();
  } catch (const volren::Error& e) {
    EXPECT_EQ(e.category(), category)
        << "got " << volren::to_string(e.category()) << ": " << e.what();
    EXPECT_TRUE(contains(e.what(), name)) << "what() = \"" << e.what() << "\", expected " << name;
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected volren::Error naming " << name
                  << ", got std::exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected volren::Error naming " << name << ", nothing was thrown";
  return "";
}

std::size_t count_code(const std::vector<volren::Warning>& ws, const std::string& code) {
  std::size_t n = 0;
  for (const auto& w : ws) n += w.code == code;
  return n;
}

const volren::Warning* find_code(const std::vector<volren::Warning>& ws, const std::string& code) {
  for (const auto& w : ws) {
    if (w.code == code) return &w;
  }
  return nullptr;
}

class Validation : public ::testing::Test {
 protected:
  void SetUp() override {
    Renderer fresh(cpu_options());
    reference_ = fresh.render(valid_pass(), valid_camera(), kWidth, kHeight);
    ASSERT_TRUE(fresh.take_warnings().empty()) << "the valid scene must not warn";
    double sum = 0;
    for (float v : reference_.rgba) sum += v;
    ASSERT_GT(sum, 0.0) << "the valid scene must produce light, or bit-equality means nothing";
  }

  // Renders `pass` with the fixture's renderer.
  Image render(const Pass& pass, const Camera& cam = valid_camera(), int w = kWidth,
               int h = kHeight) {
    return renderer_.render(pass, cam, w, h);
  }

  Image render(const std::vector<Pass>& passes) {
    return renderer_.render(std::span<const Pass>(passes), valid_camera(), kWidth, kHeight);
  }

  // The failed call before this one must have left the renderer as good as new.
  void expect_usable() {
    const Image img = render(valid_pass());
    ASSERT_EQ(img.width, reference_.width);
    ASSERT_EQ(img.height, reference_.height);
    ASSERT_EQ(img.rgba.size(), reference_.rgba.size());
    EXPECT_EQ(std::memcmp(img.rgba.data(), reference_.rgba.data(), img.rgba.size() * sizeof(float)),
              0)
        << "renderer gives a different image after a failed call";
  }

  // Expects render(pass) to fail naming `name`, then that the renderer still works.
  std::string expect_render_error(const Pass& pass, const std::string& name) {
    const std::string what = expect_error([&] { (void)render(pass); }, name);
    expect_usable();
    return what;
  }

  Renderer renderer_{cpu_options()};
  Image reference_;
};

}  // namespace

// --- volumes -------------------------------------------------------------

TEST(ValidationVolume, ZeroDims) {
  for (const Dims& d : {Dims{0, 4, 4}, Dims{4, 0, 4}, Dims{4, 4, 0}, Dims{0, 0, 0}}) {
    SCOPED_TRACE(std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z));
    expect_error([&] { (void)Volume::zeros(d, SampleType::float32); }, "dims");
    expect_error([&] { (void)Volume::from_vector<float>(d, {}); }, "dims");
    expect_error([&] { (void)Volume::from_vector<std::uint8_t>(d, {}); }, "dims");
    const float dummy = 0.0f;
    expect_error([&] { (void)Volume::borrow<float>(d, &dummy, 0); }, "dims");
  }
}

TEST(ValidationVolume, DataSizeMismatch) {
  const std::string w1 = expect_error(
      [] {
        (void)Volume::from_vector<float>({2, 2, 2}, std::vector<float>(7));
      },
      "data");
  EXPECT_TRUE(contains_number(w1, 7) && contains_number(w1, 8)) << w1;
  const std::string w2 = expect_error(
      [] {
        (void)Volume::from_vector<std::uint16_t>({3, 1, 5}, std::vector<std::uint16_t>(16));
      },
      "data");
  EXPECT_TRUE(contains_number(w2, 16) && contains_number(w2, 15)) << w2;
  std::vector<std::uint8_t> mem(9);
  const std::string w3 = expect_error(
      [&] {
        (void)Volume::borrow<std::uint8_t>({2, 2, 2}, mem.data(), 9);
      },
      "data");
  EXPECT_TRUE(contains_number(w3, 9) && contains_number(w3, 8)) << w3;
}

TEST(ValidationVolume, DimsProductOverflow) {
  const std::size_t big = std::size_t{1} << 40;
  const Dims d{big, big, big};
  expect_error([&] { (void)Volume::zeros(d, SampleType::uint8); }, "dims");
  expect_error([&] { (void)Volume::from_vector<float>(d, {}); }, "dims");
  const float dummy = 0.0f;
  expect_error([&] { (void)Volume::borrow<float>(d, &dummy, 1); }, "dims");
  expect_error([&] { (void)d.count(); }, "dims");
}

// --- illumination tables ---------------------------------------------------

TEST(ValidationIllumination, TableArguments) {
  for (float g : {-1.5f, 1.01f, kNaN, kInf}) {
    expect_error([g] { (void)volren::henyey_greenstein(8, g); }, "g");
    expect_error([g] { (void)volren::henyey_greenstein_physical(8, g); }, "g");
  }
  for (int n : {1, 0, -2}) {
    expect_error([n] { (void)volren::henyey_greenstein(n, 0.5f); }, "n");
    expect_error([n] { (void)volren::henyey_greenstein_physical(n, 0.5f); }, "n");
  }
}

// --- image and camera ----------------------------------------------------

TEST_F(Validation, ImageSize) {
  const int max = renderer_.max_image_dimension();
  ASSERT_GT(max, 0);
  const Pass p = valid_pass();
  for (int w : {0, -1, -100}) {
    expect_error([&] { (void)render(p, valid_camera(), w, kHeight); }, "width");
    expect_usable();
  }
  for (int h : {0, -1, -100}) {
    expect_error([&] { (void)render(p, valid_camera(), kWidth, h); }, "height");
    expect_usable();
  }
  if (max < std::numeric_limits<int>::max()) {
    expect_error([&] { (void)render(p, valid_camera(), max + 1, 1); }, "width");
    expect_usable();
    expect_error([&] { (void)render(p, valid_camera(), 1, max + 1); }, "height");
    expect_usable();
  }
  // A 1x1 image is valid.
  const Image one = render(p, valid_camera(), 1, 1);
  EXPECT_EQ(one.rgba.size(), 4u);
}

TEST_F(Validation, NonFiniteCamera) {
  const Pass p = valid_pass();
  for (float bad : {kNaN, kInf, -kInf}) {
    Camera c = valid_camera();
    c.distance = bad;
    expect_error([&] { (void)render(p, c); }, "camera.distance");
    expect_usable();
    c = valid_camera();
    c.focal_length = bad;
    expect_error([&] { (void)render(p, c); }, "camera.focal_length");
    expect_usable();
    c = valid_camera();
    c.x_offset = bad;
    expect_error([&] { (void)render(p, c); }, "camera.x_offset");
    expect_usable();
    c = valid_camera();
    c.rotation.m[1][2] = bad;
    expect_error([&] { (void)render(p, c); }, "camera.rotation");
    expect_usable();
  }
  Camera c = valid_camera();
  c.focal_length = 0.0f;
  expect_error([&] { (void)render(p, c); }, "camera.focal_length");
  expect_usable();
}

// From f = 1.8e19 on, the length of a ray direction (u, v, f) overflows float and every ray
// misses the box: a black image, which used to come back without a word.
TEST_F(Validation, FocalLengthBeyondFloatRaysIsRejected) {
  const Pass p = valid_pass();
  for (float f : {2e19f, 1e30f, 3e38f, 1.0000001e18f}) {
    Camera c = valid_camera();
    c.focal_length = f;
    const std::string w = expect_error([&] { (void)render(p, c); }, "camera.focal_length");
    EXPECT_TRUE(contains(w, "1e18")) << w;
    expect_usable();
  }
  // At the bound the image is a magnified view of the ray through the centre: finite.
  Camera c = valid_camera();
  c.focal_length = Camera::kMaxFocalLength;
  for (float v : render(p, c).rgba) ASSERT_TRUE(std::isfinite(v));
}

// A light of colour 3.4e38 is finite, but the light reflected by a sample (its colour times
// f_r = 1e4 times the table's phase value) is not: the image would hold Inf. The render fails
// naming the light instead.
TEST_F(Validation, ImageOverflowingFloatIsAnErrorNamingTheLargestInput) {
  Pass p = valid_pass();
  p.lights[0].color = {3.4e38f, 3.4e38f, 3.4e38f};
  p.factors.reflection = 1e4f;
  std::string w = expect_render_error(p, "passes[0].lights[0].color");
  EXPECT_TRUE(contains(w, "NaN/Inf")) << w;
  // Emission: e * step * C with f_e = 3.4e38, C = 100 and a step of about 0.06.
  p = valid_pass();
  p.factors.emission = 3.4e38f;
  p.color = {100.0f, 100.0f, 100.0f};
  w = expect_render_error(p, "passes[0].factors.emission");
  // Negative absorption makes light grow along the ray; it is named before anything else.
  p = valid_pass();
  p.factors.absorption = -3e3f;
  (void)renderer_.take_warnings();
  w = expect_render_error(p, "passes[0].factors.absorption");
  EXPECT_TRUE(contains(w, "negative absorption")) << w;
}

TEST_F(Validation, AllowedNonFiniteVoxelsGiveZeroPixelsAndAWarning) {
  Pass p = valid_pass();
  p.absorption = with_bad_voxels(kDims, 4, kNaN);
  p.allow_nonfinite = true;
  (void)renderer_.take_warnings();
  const Image img = render(p);
  for (float v : img.rgba) ASSERT_TRUE(std::isfinite(v));
  const auto ws = renderer_.take_warnings();
  const volren::Warning* w = find_code(ws, "nonfinite_pixels");
  ASSERT_NE(w, nullptr) << "no nonfinite_pixels warning";
  EXPECT_TRUE(contains(w->message, "passes[0]")) << w->message;
  // A ray that samples a NaN voxel is NaN in all four channels, now 0; every other ray is that
  // of the same scene without the NaN voxels.
  Pass clean = valid_pass();
  clean.absorption = Volume::from_vector(kDims, blob(kDims));
  const Image ref = render(clean);
  std::size_t zeroed = 0;
  for (std::size_t px = 0; px < img.rgba.size(); px += 4) {
    const float* a = img.rgba.data() + px;
    const float* b = ref.rgba.data() + px;
    const bool as_clean = a[0] == b[0] && a[1] == b[1] && a[2] == b[2] && a[3] == b[3];
    const bool zero = a[0] == 0.0f && a[1] == 0.0f && a[2] == 0.0f && a[3] == 0.0f;
    EXPECT_TRUE(as_clean || zero) << "pixel " << px / 4;
    zeroed += !as_clean;
  }
  EXPECT_GT(zeroed, 0u) << "no ray met a NaN voxel";
  expect_usable();
}

// --- passes ----------------------------------------------------------------

TEST_F(Validation, OpacityThreshold) {
  for (float tau : {0.0f, -0.1f, 1.5f, kNaN, kInf}) {
    SCOPED_TRACE(tau);
    Pass p = valid_pass();
    p.opacity_threshold = tau;
    expect_render_error(p, "passes[0].opacity_threshold");
  }
  Pass p = valid_pass();
  p.opacity_threshold = 1.0f;
  EXPECT_NO_THROW((void)render(p));
  p.opacity_threshold = 1e-3f;
  EXPECT_NO_THROW((void)render(p));
}

TEST_F(Validation, MissingEmissionOrAbsorption) {
  Pass p = valid_pass();
  p.emission.reset();
  expect_render_error(p, "passes[0].emission");
  p = valid_pass();
  p.absorption.reset();
  expect_render_error(p, "passes[0].absorption");
  // The index of the offending pass is named.
  std::vector<Pass> two = {valid_pass(), valid_pass()};
  two[1].emission.reset();
  expect_error([&] { (void)render(two); }, "passes[1].emission");
  expect_usable();
  two = {valid_pass(), valid_pass()};
  two[1].absorption.reset();
  expect_error([&] { (void)render(two); }, "passes[1].absorption");
  expect_usable();
}

TEST_F(Validation, PartialGradient) {
  const Volume g = Volume::from_vector(kDims, blob(kDims));
  Pass p = valid_pass();
  p.gradient_x = g;
  expect_render_error(p, "passes[0].gradient");
  p.gradient_y = g;
  expect_render_error(p, "passes[0].gradient");
  Pass only_z = valid_pass();
  only_z.gradient_z = g;
  expect_render_error(only_z, "passes[0].gradient");
  // All three are fine.
  p.gradient_z = g;
  EXPECT_NO_THROW((void)render(p));
}

TEST_F(Validation, ElementSizeAndStep) {
  for (volren::Vec3 s : {volren::Vec3{0, 1, 1}, volren::Vec3{1, -1, 1}, volren::Vec3{1, 1, kNaN},
                         volren::Vec3{kInf, 1, 1}, volren::Vec3{1, -0.0f, 1}}) {
    Pass p = valid_pass();
    p.element_size = s;
    expect_render_error(p, "passes[0].element_size");
  }
  for (float step : {0.0f, -0.01f, kNaN, kInf}) {
    SCOPED_TRACE(step);
    Pass p = valid_pass();
    p.step = step;
    expect_render_error(p, "passes[0].step");
  }
  Pass p = valid_pass();
  p.element_size = {0.5f, 1.0f, 2.0f};
  p.step = 0.05f;
  EXPECT_NO_THROW((void)render(p));
}

TEST_F(Validation, NonFiniteFactorsColorLights) {
  for (float bad : {kNaN, kInf, -kInf}) {
    SCOPED_TRACE(bad);
    Pass p = valid_pass();
    p.factors.emission = bad;
    expect_render_error(p, "passes[0].factors.emission");
    p = valid_pass();
    p.factors.absorption = bad;
    expect_render_error(p, "passes[0].factors.absorption");
    p = valid_pass();
    p.factors.reflection = bad;
    expect_render_error(p, "passes[0].factors.reflection");
    p = valid_pass();
    p.color.y = bad;
    expect_render_error(p, "passes[0].color");
    p = valid_pass();
    p.lights[0].position.z = bad;
    expect_render_error(p, "passes[0].lights[0].position");
    p = valid_pass();
    p.lights[0].color.x = bad;
    expect_render_error(p, "passes[0].lights[0].color");
    // The second light of the second pass.
    std::vector<Pass> two = {valid_pass(), valid_pass()};
    two[1].lights.push_back(volren::Light{{bad, 0, 0}, {1, 1, 1}});
    expect_error([&] { (void)render(two); }, "passes[1].lights[1].position");
    expect_usable();
  }
}

TEST_F(Validation, EmptyPassList) {
  const std::vector<Pass> none;
  expect_error([&] { (void)render(none); }, "passes");
  expect_usable();
}

// --- voxel values ------------------------------------------------------------

TEST_F(Validation, NonFiniteVoxelsAreErrorsNamingRoleAndCount) {
  struct Case {
    const char* name;
    float value;
    std::size_t count;
  };
  for (const Case& c : {Case{"NaN", kNaN, 5}, Case{"Inf", kInf, 3}, Case{"-Inf", -kInf, 6}}) {
    SCOPED_TRACE(c.name);
    const Volume bad = with_bad_voxels(kDims, c.count, c.value);
    {
      Pass p = valid_pass();  // E = A: named as the emission
      p.emission = bad;
      p.absorption = bad;
      const std::string w = expect_render_error(p, "passes[0].emission");
      EXPECT_TRUE(contains_number(w, c.count)) << w;
    }
    {
      Pass p = valid_pass();
      p.absorption = bad;
      const std::string w = expect_render_error(p, "passes[0].absorption");
      EXPECT_TRUE(contains_number(w, c.count)) << w;
    }
    {
      Pass p = valid_pass();
      p.reflection = bad;
      const std::string w = expect_render_error(p, "passes[0].reflection");
      EXPECT_TRUE(contains_number(w, c.count)) << w;
    }
    {
      Pass p = valid_pass();
      p.gradient_x = Volume::from_vector(kDims, blob(kDims));
      p.gradient_y = bad;
      p.gradient_z = Volume::from_vector(kDims, blob(kDims));
      const std::string w = expect_render_error(p, "passes[0].gradient");
      EXPECT_TRUE(contains_number(w, c.count)) << w;
    }
    {
      Pass p = valid_pass();
      std::vector<float> t(8 * 8 * 8, 0.1f);
      for (std::size_t n = 0; n < c.count; ++n) t[n * 11] = c.value;
      p.illumination = Volume::from_vector(Dims{8, 8, 8}, std::move(t));
      const std::string w = expect_render_error(p, "passes[0].illumination");
      EXPECT_TRUE(contains_number(w, c.count)) << w;
    }
    {
      std::vector<Pass> two = {valid_pass(), valid_pass()};
      two[1].emission = bad;
      const std::string w = expect_error([&] { (void)render(two); }, "passes[1].emission");
      EXPECT_TRUE(contains_number(w, c.count)) << w;
      expect_usable();
    }
  }
}

TEST_F(Validation, NonFiniteVoxelsAllowedWarnWithCount) {
  const Volume bad = with_bad_voxels(kDims, 4, kNaN);
  Pass p = valid_pass();
  p.absorption = bad;
  p.allow_nonfinite = true;
  (void)renderer_.take_warnings();
  const Image img = render(p);
  EXPECT_EQ(img.width, kWidth);
  EXPECT_EQ(img.height, kHeight);
  const auto ws = renderer_.take_warnings();
  const volren::Warning* w = find_code(ws, "nonfinite_voxels");
  ASSERT_NE(w, nullptr) << "no nonfinite_voxels warning";
  EXPECT_TRUE(contains_number(w->message, 4)) << w->message;
  EXPECT_TRUE(contains(w->message, "passes[0].absorption")) << w->message;
  expect_usable();
}

TEST_F(Validation, NegativeAbsorptionWarns) {
  // Negative voxels in a separate absorption volume.
  Pass p = valid_pass();
  p.absorption = with_bad_voxels(kDims, 3, -0.5f);
  (void)renderer_.take_warnings();
  EXPECT_NO_THROW((void)render(p));
  auto ws = renderer_.take_warnings();
  EXPECT_EQ(count_code(ws, "negative_absorption"), 1u);
  // A negative absorption factor on non-negative data.
  Renderer r2(cpu_options());
  Pass q = valid_pass();
  q.factors.absorption = -1.0f;
  EXPECT_NO_THROW((void)r2.render(q, valid_camera(), kWidth, kHeight));
  ws = r2.take_warnings();
  EXPECT_EQ(count_code(ws, "negative_absorption"), 1u);
  expect_usable();
}

TEST_F(Validation, NoReflectedLightWarnsOncePerRenderer) {
  Pass no_lights = valid_pass();
  no_lights.lights.clear();
  Pass no_table = valid_pass();
  no_table.illumination.reset();
  for (const Pass* p : {&no_lights, &no_table}) {
    Renderer r(cpu_options());
    std::size_t total = 0;
    for (int frame = 0; frame < 3; ++frame) {
      EXPECT_NO_THROW((void)r.render(*p, valid_camera(), kWidth, kHeight));
      total += count_code(r.take_warnings(), "no_reflected_light");
    }
    EXPECT_EQ(total, 1u) << "expected one no_reflected_light warning over three frames";
    // A fresh renderer warns again.
    Renderer r2(cpu_options());
    (void)r2.render(*p, valid_camera(), kWidth, kHeight);
    EXPECT_EQ(count_code(r2.take_warnings(), "no_reflected_light"), 1u);
  }
  // Through a handler instead of take_warnings().
  Renderer r(cpu_options());
  std::vector<volren::Warning> got;
  r.set_warning_handler([&](const volren::Warning& w) { got.push_back(w); });
  (void)r.render(no_lights, valid_camera(), kWidth, kHeight);
  (void)r.render(no_lights, valid_camera(), kWidth, kHeight);
  EXPECT_EQ(count_code(got, "no_reflected_light"), 1u);
  EXPECT_TRUE(r.take_warnings().empty());
}

TEST_F(Validation, ValidSceneDoesNotWarn) {
  (void)render(valid_pass());
  EXPECT_TRUE(renderer_.take_warnings().empty());
}

TEST_F(Validation, ManyFailuresInARowThenValid) {
  // Interleave failures of every kind on one renderer, then check once more.
  Pass bad_tau = valid_pass();
  bad_tau.opacity_threshold = 0.0f;
  Pass bad_voxels = valid_pass();
  bad_voxels.emission = with_bad_voxels(kDims, 2, kNaN);
  Camera bad_cam = valid_camera();
  bad_cam.distance = kNaN;
  for (int i = 0; i < 3; ++i) {
    EXPECT_THROW((void)render(bad_tau), volren::Error);
    EXPECT_THROW((void)render(bad_voxels), volren::Error);
    EXPECT_THROW((void)render(valid_pass(), bad_cam), volren::Error);
    EXPECT_THROW((void)render(valid_pass(), valid_camera(), 0, 4), volren::Error);
  }
  expect_usable();
  // render_into with a mismatched output buffer after a failure.
  Image out(3, 3);
  EXPECT_THROW(renderer_.render_into(std::span<const Pass>(&bad_tau, 1), valid_camera(), kWidth,
                                     kHeight, out),
               volren::Error);
  const Pass good = valid_pass();
  renderer_.render_into(std::span<const Pass>(&good, 1), valid_camera(), kWidth, kHeight, out);
  ASSERT_EQ(out.rgba.size(), reference_.rgba.size());
  EXPECT_EQ(std::memcmp(out.rgba.data(), reference_.rgba.data(), out.rgba.size() * sizeof(float)),
            0);
}
