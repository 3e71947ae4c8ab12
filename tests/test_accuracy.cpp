// CPU backend vs the independent float64 evaluator (SPEC §11): relative L2 error < 1e-4 per
// image on deterministic random scenes that cover the roles, sample types, gradients, lights,
// tables, camera settings and pass sums of SPEC §1-7.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "support/reference.hpp"
#include "volren/camera.hpp"
#include "volren/illumination.hpp"
#include "volren/pass.hpp"
#include "volren/renderer.hpp"
#include "volren/volume.hpp"

namespace {

using volren::Dims;
using volren::Pass;
using volren::SampleType;
using volren::Vec3;
using volren::Volume;

constexpr int kWidth = 40;
constexpr int kHeight = 30;
constexpr double kTolerance = 1e-4;

// A smooth field on normalized coordinates: soft Gaussian blobs, optionally faded towards the
// box faces so that rays leave the box through nearly empty space.
class SmoothField {
 public:
  SmoothField(std::mt19937& rng, int blobs, bool signed_values, bool fade)
      : fade_(fade), signed_(signed_values) {
    std::uniform_real_distribution<double> centre(0.25, 0.75);
    std::uniform_real_distribution<double> width(0.12, 0.3);
    std::uniform_real_distribution<double> amp(signed_values ? -1.5 : 0.4, 1.5);
    for (int i = 0; i < blobs; ++i)
      blobs_.push_back({centre(rng), centre(rng), centre(rng), width(rng), amp(rng)});
  }

  double operator()(double x, double y, double z) const {
    double sum = 0.0;
    for (const Blob& b : blobs_) {
      const double r2 = (x - b.x) * (x - b.x) + (y - b.y) * (y - b.y) + (z - b.z) * (z - b.z);
      sum += b.amp * std::exp(-r2 / (2.0 * b.sigma * b.sigma));
    }
    // Signed fields are used as gradient data as they are; densities go through 1 - exp(-s)
    // to stay in [0, 1), which the integer sample types need.
    double v = signed_ ? sum : 1.0 - std::exp(-std::max(sum, 0.0));
    if (fade_) v *= 4.0 * x * (1.0 - x) * 4.0 * y * (1.0 - y) * 4.0 * z * (1.0 - z);
    return v;
  }

 private:
  struct Blob {
    double x, y, z, sigma, amp;
  };
  std::vector<Blob> blobs_;
  bool fade_;
  bool signed_;
};

Volume make_volume(Dims n, SampleType type, const SmoothField& f) {
  std::vector<double> values;
  values.reserve(n.count());
  for (std::size_t k = 0; k < n.z; ++k)
    for (std::size_t j = 0; j < n.y; ++j)
      for (std::size_t i = 0; i < n.x; ++i)
        values.push_back(f((i + 0.5) / n.x, (j + 0.5) / n.y, (k + 0.5) / n.z));
  switch (type) {
    case SampleType::uint8: {
      std::vector<std::uint8_t> d;
      for (double v : values)
        d.push_back(static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)));
      return Volume::from_vector(n, std::move(d));
    }
    case SampleType::uint16: {
      std::vector<std::uint16_t> d;
      for (double v : values)
        d.push_back(static_cast<std::uint16_t>(std::lround(std::clamp(v, 0.0, 1.0) * 65535.0)));
      return Volume::from_vector(n, std::move(d));
    }
    case SampleType::float32:
    default: {
      std::vector<float> d;
      for (double v : values) d.push_back(static_cast<float>(v));
      return Volume::from_vector(n, std::move(d));
    }
  }
}

enum class Role { own, same_as_emission, constant };
enum class Table { none, hg, hg_physical, random };

// One pass's recipe; the random content comes from the scene's generator.
struct PassConfig {
  Dims e_dims{16, 16, 16};
  SampleType e_type = SampleType::float32;
  bool e_constant = false;
  Role absorption = Role::same_as_emission;
  Dims a_dims{16, 16, 16};
  SampleType a_type = SampleType::float32;
  Role reflection = Role::constant;
  Dims r_dims{1, 1, 1};
  SampleType r_type = SampleType::float32;
  std::optional<Dims> gradient_dims;  // set = precomputed gradient of these dims
  Table table = Table::hg;
  int table_n = 16;
  float hg_g = 0.8f;
  int lights = 1;
  Vec3 element_size{1.0f, 1.0f, 1.0f};
  float step = 0.0f;  // 0 = SPEC §4 default
  float tau = 0.95f;
  bool fade = true;
};

struct SceneConfig {
  const char* name = "";
  std::vector<PassConfig> passes;
  bool rotate = true;
  float x_offset = 0.0f;
  float distance = 4.5f;
  float focal_length = 3.0f;
};

Pass build_pass(const PassConfig& c, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform = [&](double lo, double hi) {
    return static_cast<float>(lo + (hi - lo) * unit(rng));
  };
  Pass p;
  if (c.e_constant) {
    p.emission = Volume::constant(uniform(0.3, 1.0));
  } else {
    p.emission = make_volume(c.e_dims, c.e_type, SmoothField(rng, 4, false, c.fade));
  }
  switch (c.absorption) {
    case Role::same_as_emission:
      p.absorption = p.emission;
      break;
    case Role::constant:
      p.absorption = Volume::constant(uniform(0.2, 0.8));
      break;
    case Role::own:
      p.absorption = make_volume(c.a_dims, c.a_type, SmoothField(rng, 3, false, c.fade));
      break;
  }
  switch (c.reflection) {
    case Role::same_as_emission:
      p.reflection = *p.emission;
      break;
    case Role::constant:
      p.reflection = Volume::constant(uniform(0.3, 1.5));
      break;
    case Role::own:
      p.reflection = make_volume(c.r_dims, c.r_type, SmoothField(rng, 3, false, false));
      break;
  }
  if (c.gradient_dims) {
    p.gradient_x =
        make_volume(*c.gradient_dims, SampleType::float32, SmoothField(rng, 3, true, false));
    p.gradient_y =
        make_volume(*c.gradient_dims, SampleType::float32, SmoothField(rng, 3, true, false));
    p.gradient_z =
        make_volume(*c.gradient_dims, SampleType::float32, SmoothField(rng, 3, true, false));
  }
  switch (c.table) {
    case Table::none:
      break;
    case Table::hg:
      p.illumination = volren::henyey_greenstein(c.table_n, c.hg_g);
      break;
    case Table::hg_physical:
      p.illumination = volren::henyey_greenstein_physical(c.table_n, c.hg_g);
      break;
    case Table::random: {
      const Dims n{static_cast<std::size_t>(c.table_n), static_cast<std::size_t>(c.table_n),
                   static_cast<std::size_t>(c.table_n)};
      std::vector<float> t(n.count());
      for (float& v : t) v = uniform(0.0, 2.0);
      p.illumination = Volume::from_vector(n, std::move(t));
      break;
    }
  }
  for (int l = 0; l < c.lights; ++l) {
    // Random direction, 3 to 15 units away: some lights close enough to vary across the box.
    std::normal_distribution<double> gauss(0.0, 1.0);
    double d[3] = {gauss(rng), gauss(rng), gauss(rng)};
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const double r = 3.0 + 12.0 * unit(rng);
    p.lights.push_back({{static_cast<float>(r * d[0] / len), static_cast<float>(r * d[1] / len),
                         static_cast<float>(r * d[2] / len)},
                        {uniform(0.2, 1.0), uniform(0.2, 1.0), uniform(0.2, 1.0)}});
  }
  // Constant absorption fields are already scaled to an optical depth of a few units per
  // box; the smooth ones peak near 1 and need a larger factor.
  p.factors.absorption = c.absorption == Role::constant ? uniform(1.0, 3.0) : uniform(3.0, 12.0);
  p.factors.emission = uniform(0.5, 3.0);
  p.factors.reflection = uniform(0.5, 2.0);
  // Integer volumes hold the field times the type's maximum (make_volume) and sample in those
  // stored units (SPEC §1); the factors bring their samples back to the field's range.
  const auto unit_of = [](const Volume& v) {
    return v.type() == SampleType::uint8 ? 255.0f
                                         : (v.type() == SampleType::uint16 ? 65535.0f : 1.0f);
  };
  p.factors.emission /= unit_of(*p.emission);
  p.factors.absorption /= unit_of(*p.absorption);
  p.factors.reflection /= unit_of(p.reflection);
  p.color = {uniform(0.3, 1.0), uniform(0.3, 1.0), uniform(0.3, 1.0)};
  p.opacity_threshold = c.tau;
  p.element_size = c.element_size;
  if (c.step > 0.0f) p.step = c.step;
  return p;
}

// Builds a PassConfig from the defaults and a few edits.
template <class Edit>
PassConfig pass_with(Edit edit) {
  PassConfig c;
  edit(c);
  return c;
}

std::vector<SceneConfig> scene_configs() {
  std::vector<SceneConfig> s;
  // Appends a scene and returns it for camera edits (valid until the next call).
  auto add = [&s](const char* name, std::vector<PassConfig> passes) -> SceneConfig& {
    SceneConfig scene;
    scene.name = name;
    scene.passes = std::move(passes);
    s.push_back(std::move(scene));
    return s.back();
  };
  using C = PassConfig;
  add("same_volume_EA", {PassConfig{}});
  add("absorption_half_resolution", {pass_with([](C& c) {
        c.e_dims = {24, 20, 16};
        c.absorption = Role::own;
        c.a_dims = {12, 10, 8};
        c.lights = 2;
      })});
  add("reflection_own_size", {pass_with([](C& c) {
        c.e_dims = {20, 20, 20};
        c.reflection = Role::own;
        c.r_dims = {7, 9, 5};
        c.lights = 3;
      })});
  add("uint8_all_roles", {pass_with([](C& c) {
        c.e_dims = {18, 18, 18};
        c.e_type = SampleType::uint8;
        c.absorption = Role::own;
        c.a_dims = {9, 9, 9};
        c.a_type = SampleType::uint8;
        c.reflection = Role::own;
        c.r_dims = {6, 6, 6};
        c.r_type = SampleType::uint8;
      })});
  add("uint16_all_roles", {pass_with([](C& c) {
        c.e_dims = {17, 19, 15};
        c.e_type = SampleType::uint16;
        c.absorption = Role::own;
        c.a_dims = {17, 19, 15};
        c.a_type = SampleType::uint16;
        c.reflection = Role::own;
        c.r_dims = {8, 5, 9};
        c.r_type = SampleType::uint16;
        c.lights = 2;
      })});
  add("mixed_types", {pass_with([](C& c) {
        c.e_dims = {16, 20, 12};
        c.e_type = SampleType::uint16;
        c.absorption = Role::own;
        c.a_dims = {10, 10, 10};
        c.reflection = Role::own;
        c.r_dims = {5, 5, 5};
        c.r_type = SampleType::uint8;
        c.lights = 2;
      })});
  add("precomputed_gradient", {pass_with([](C& c) {
        c.gradient_dims = Dims{10, 12, 8};
        c.lights = 2;
      })});
  add("precomputed_gradient_uint8", {pass_with([](C& c) {
        c.e_dims = {14, 14, 20};
        c.e_type = SampleType::uint8;
        c.absorption = Role::own;
        c.a_dims = {7, 7, 10};
        c.gradient_dims = Dims{14, 14, 20};
        c.lights = 3;
      })});
  add("four_lights", {pass_with([](C& c) {
        c.e_dims = {20, 16, 18};
        c.lights = 4;
      })});
  add("constant_emission_precomputed_gradient", {pass_with([](C& c) {
        c.e_constant = true;
        c.absorption = Role::own;
        c.a_dims = {14, 14, 14};
        c.gradient_dims = Dims{9, 9, 9};
        c.lights = 2;
        c.step = 0.02f;
      })});
  add("constant_emission_no_normal", {pass_with([](C& c) {
        c.e_constant = true;
        c.absorption = Role::own;
        c.a_dims = {12, 16, 12};
        c.step = 0.017f;
      })});
  add("constant_absorption", {pass_with([](C& c) {
        c.absorption = Role::constant;
        c.lights = 2;
      })});
  add("element_size_stretched", {pass_with([](C& c) {
        c.e_dims = {16, 12, 20};
        c.element_size = {1.0f, 1.6f, 0.6f};
        c.lights = 2;
      })});
  add("element_size_uint16", {pass_with([](C& c) {
        c.e_dims = {20, 16, 12};
        c.e_type = SampleType::uint16;
        c.element_size = {0.5f, 0.3f, 0.8f};
      })});
  add("x_offset_positive", {pass_with([](C& c) { c.lights = 2; })}).x_offset = 0.35f;
  {
    SceneConfig& sc = add("x_offset_negative_close", {pass_with([](C& c) {
                            c.e_dims = {18, 14, 16};
                          })});
    sc.x_offset = -0.6f;
    sc.distance = 3.0f;
    sc.focal_length = 2.0f;
  }
  add("two_passes_summed", {pass_with([](C& c) { c.lights = 2; }), pass_with([](C& c) {
                              c.e_dims = {12, 18, 14};
                              c.absorption = Role::own;
                              c.a_dims = {6, 9, 7};
                              c.table = Table::hg_physical;
                              c.table_n = 12;
                              c.hg_g = 0.5f;
                              c.element_size = {1.0f, 0.8f, 1.2f};
                            })});
  add("three_passes_mixed", {pass_with([](C& c) {
                               c.e_dims = {14, 14, 14};
                               c.table = Table::none;
                               c.lights = 0;
                             }),
                             pass_with([](C& c) {
                               c.e_dims = {16, 12, 16};
                               c.e_type = SampleType::uint8;
                               c.lights = 2;
                               c.tau = 0.8f;
                             }),
                             pass_with([](C& c) {
                               c.e_dims = {10, 10, 10};
                               c.gradient_dims = Dims{10, 10, 10};
                               c.table = Table::random;
                               c.table_n = 6;
                               c.lights = 3;
                               c.step = 0.025f;
                             })});
  add("random_table", {pass_with([](C& c) {
        c.table = Table::random;
        c.table_n = 8;
        c.lights = 2;
      })});
  add("hg_physical", {pass_with([](C& c) {
        c.table = Table::hg_physical;
        c.table_n = 12;
        c.hg_g = 0.5f;
        c.lights = 2;
      })});
  add("hg_negative_g", {pass_with([](C& c) {
        c.e_dims = {15, 17, 13};
        c.table_n = 8;
        c.hg_g = -0.4f;
        c.lights = 3;
      })});
  add("no_lights_emission_only", {pass_with([](C& c) { c.lights = 0; })});
  add("no_table", {pass_with([](C& c) {
        c.table = Table::none;
        c.lights = 2;
      })});
  add("explicit_step", {pass_with([](C& c) {
        c.e_dims = {22, 18, 20};
        c.lights = 2;
        c.step = 0.031f;
      })});
  add("low_threshold", {pass_with([](C& c) {
        c.lights = 2;
        c.tau = 0.5f;
      })});
  add("no_fade_full_box", {pass_with([](C& c) {
        c.e_dims = {12, 12, 12};
        c.fade = false;
      })});
  {
    SceneConfig& sc = add("camera_inside_box", {pass_with([](C& c) { c.lights = 2; })});
    sc.distance = 0.5f;
    sc.focal_length = 1.5f;
  }
  add("axis_aligned_camera", {pass_with([](C& c) { c.lights = 2; })}).rotate = false;
  return s;
}

struct Outcome {
  std::string name;
  double rel_l2 = 0.0;
  double hit_fraction = 0.0;         // pixels whose reference alpha > 0
  double terminated_fraction = 0.0;  // of those, pixels with alpha > tau; -1 for several passes
};

std::vector<Outcome>& outcomes() {
  static std::vector<Outcome> all;
  return all;
}

class AccuracyScenes : public ::testing::TestWithParam<int> {
 public:
  static void TearDownTestSuite() {
    if (outcomes().empty()) return;  // only the baseline-ISA cases ran
    double worst = 0.0;
    std::string worst_name;
    int mixed = 0;
    std::cout << "[ accuracy ] scene                                   rel-L2     hit  opaque\n";
    for (const Outcome& o : outcomes()) {
      std::cout << "[ accuracy ] " << std::left << std::setw(40) << o.name << std::right
                << std::scientific << std::setprecision(2) << o.rel_l2 << std::fixed
                << std::setprecision(2) << "  " << o.hit_fraction << "  " << o.terminated_fraction
                << "\n";
      if (o.rel_l2 > worst) {
        worst = o.rel_l2;
        worst_name = o.name;
      }
      if (o.terminated_fraction > 0.02 && o.terminated_fraction < 0.98) ++mixed;
    }
    std::cout << std::defaultfloat << "[ accuracy ] max relative L2 error " << worst << " ("
              << worst_name << "), tolerance " << kTolerance << "\n";
    ::testing::Test::RecordProperty("max_rel_l2", std::to_string(worst));
    ::testing::Test::RecordProperty("scenes_with_partial_termination", mixed);
    // The set is meant to exercise early termination on some rays but not all; a full run that
    // does not is a broken test design, not a passing test.
    if (outcomes().size() == scene_configs().size() && mixed < 10) {
      ADD_FAILURE() << "only " << mixed << " scenes terminate on some but not all rays";
    }
  }
};

// Renders scene `index` on the CPU backend and checks it against the float64
// reference. baseline_isa: the renderer is created with VOLREN_CPU_BASELINE=1,
// so it runs the plain x86-64 build of the integrator instead of the
// x86-64-v3 one the backend picks on CPUs that have AVX2 and FMA.
void check_against_reference(int index, bool baseline_isa) {
  const SceneConfig config = scene_configs()[static_cast<std::size_t>(index)];
  std::mt19937 rng(1000u + static_cast<unsigned>(index));
  std::vector<Pass> passes;
  for (const PassConfig& pc : config.passes) passes.push_back(build_pass(pc, rng));

  volren::Camera camera;
  if (config.rotate) {
    std::uniform_real_distribution<double> deg(-180.0, 180.0);
    const double a = deg(rng), b = deg(rng), c = deg(rng);
    camera.rotate(a, b, c);
  }
  camera.x_offset = config.x_offset;
  camera.distance = config.distance;
  camera.focal_length = config.focal_length;

  if (baseline_isa) {
    ASSERT_EQ(setenv("VOLREN_CPU_BASELINE", "1", 1), 0);
  }
  volren::Renderer renderer({.backend = volren::Backend::cpu});
  if (baseline_isa) unsetenv("VOLREN_CPU_BASELINE");
  const volren::Image img = renderer.render(passes, camera, kWidth, kHeight);
  std::vector<double> margins;
  const std::vector<double> ref =
      volren::test::reference_render(passes, camera, kWidth, kHeight, &margins);

  ASSERT_EQ(img.width, kWidth);
  ASSERT_EQ(img.height, kHeight);
  ASSERT_TRUE(volren::test::all_finite(img)) << "NaN or Inf in the CPU image";

  // The scene must exercise the integrator: a fair share of pixels hit something.
  int hit = 0, terminated = 0;
  double ref_norm2 = 0.0;
  for (int i = 0; i < kWidth * kHeight; ++i) {
    if (ref[i * 4 + 3] > 1e-6) ++hit;
    if (ref[i * 4 + 3] > passes[0].opacity_threshold) ++terminated;
    for (int ch = 0; ch < 4; ++ch) ref_norm2 += ref[i * 4 + ch] * ref[i * 4 + ch];
  }
  ASSERT_GT(hit, kWidth * kHeight / 10) << "scene too empty to test anything";

  const double err = volren::test::relative_l2(img, ref);
  // Summed alpha says nothing about termination of one pass: report single passes only.
  const double terminated_share =
      passes.size() == 1 && hit ? static_cast<double>(terminated) / hit : -1.0;
  if (!baseline_isa) {
    outcomes().push_back(
        {config.name, err, static_cast<double>(hit) / (kWidth * kHeight), terminated_share});
  }
  ::testing::Test::RecordProperty("rel_l2", std::to_string(err));

  if (!(err < kTolerance)) {
    // Explain the failure: the pixels that contribute most, and how close the double
    // evaluation was to a discrete decision there (tiny margin = branch flip float vs double).
    std::vector<std::pair<double, int>> worst;
    for (int i = 0; i < kWidth * kHeight; ++i) {
      double d2 = 0.0;
      for (int ch = 0; ch < 4; ++ch) {
        const double d = img.rgba[i * 4 + ch] - ref[i * 4 + ch];
        d2 += d * d;
      }
      worst.push_back({d2, i});
    }
    std::sort(worst.rbegin(), worst.rend());
    std::ostringstream msg;
    msg << std::setprecision(9);
    for (int n = 0; n < 5; ++n) {
      const int i = worst[n].second;
      msg << "  pixel (" << i % kWidth << "," << i / kWidth << ") share of error^2 "
          << worst[n].first / (err * err * ref_norm2) << " margin " << margins[i] << "\n    cpu";
      for (int ch = 0; ch < 4; ++ch) msg << " " << img.rgba[i * 4 + ch];
      msg << "\n    ref";
      for (int ch = 0; ch < 4; ++ch) msg << " " << ref[i * 4 + ch];
      msg << "\n";
    }
    ADD_FAILURE() << config.name << ": relative L2 error " << err << " >= " << kTolerance << "\n"
                  << msg.str();
  }
}

TEST_P(AccuracyScenes, CpuMatchesFloat64Reference) { check_against_reference(GetParam(), false); }

TEST_P(AccuracyScenes, CpuBaselineIsaMatchesFloat64Reference) {
  check_against_reference(GetParam(), true);
}

INSTANTIATE_TEST_SUITE_P(Accuracy, AccuracyScenes,
                         ::testing::Range(0, static_cast<int>(scene_configs().size())),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(scene_configs()[info.param].name);
                         });

TEST(AccuracyReference, SceneSetIsLargeEnough) { EXPECT_GE(scene_configs().size(), 20u); }

}  // namespace
