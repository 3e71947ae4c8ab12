// volren::resize and volren::gradient (include/volren/volume_ops.hpp) against closed forms:
// linear resampling reproduces a linear function of the clamped sample position exactly,
// differences of polynomials are known, and every rule's error names its argument.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include "volren/error.hpp"
#include "volren/limits.hpp"
#include "volren/volume.hpp"
#include "volren/volume_ops.hpp"

namespace volren {
namespace {

template <class T>
Volume volume_of(Dims d, const std::function<T(double, double, double)>& f) {
  std::vector<T> v(d.count());
  for (std::size_t k = 0; k < d.z; ++k)
    for (std::size_t j = 0; j < d.y; ++j)
      for (std::size_t i = 0; i < d.x; ++i)
        v[i + d.x * (j + d.y * k)] = f(double(i), double(j), double(k));
  return Volume::from_vector(d, std::move(v));
}

template <class T>
T sample(const Volume& v, std::size_t i, std::size_t j, std::size_t k) {
  const Dims d = v.dims();
  return v.view<T>()[i + d.x * (j + d.y * k)];
}

/// Where output voxel o of m lands in input voxel coordinates (n voxels), clamped to the
/// voxel centres: cell-centred sampling with clamp to edge (docs/conventions.md).
double clamped_position(std::size_t o, std::size_t n, std::size_t m) {
  const double g = (double(o) + 0.5) * double(n) / double(m) - 0.5;
  return std::clamp(g, 0.0, double(n) - 1.0);
}

class HostLimit {
 public:
  explicit HostLimit(std::size_t bytes) { set_max_host_bytes(bytes); }
  ~HostLimit() { set_max_host_bytes(0); }
  HostLimit(const HostLimit&) = delete;
  HostLimit& operator=(const HostLimit&) = delete;
};

template <class F>
Error expect_error(F&& f, ErrorCategory category, const std::string& argument) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), category) << e.what();
    EXPECT_EQ(e.argument(), argument) << e.what();
    return e;
  }
  ADD_FAILURE() << "no error";
  return Error(ErrorCategory::internal, "test", "no error");
}

TEST(Resize, SameDimsGiveTheSameSamples) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  std::vector<float> f(7 * 5 * 3);
  for (float& x : f) x = u(rng);
  f[4] = std::numeric_limits<float>::quiet_NaN();  // a non-finite voxel stays where it is
  f[9] = std::numeric_limits<float>::infinity();
  const Volume v = Volume::from_vector({7, 5, 3}, f);
  const Volume r = resize(v, {7, 5, 3});
  EXPECT_FALSE(r.same_as(v));
  ASSERT_EQ(r.type(), SampleType::float32);
  ASSERT_EQ(r.dims(), (Dims{7, 5, 3}));
  const auto out = r.view<float>();
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (std::isnan(f[i])) {
      EXPECT_TRUE(std::isnan(out[i])) << i;
    } else {
      EXPECT_EQ(out[i], f[i]) << i;
    }
  }
  const Volume b = volume_of<std::uint8_t>(
      {4, 3, 2}, [](double i, double j, double k) { return std::uint8_t(i * 60 + j * 5 + k); });
  const Volume rb = resize(b, b.dims());
  ASSERT_EQ(rb.type(), SampleType::uint8);
  EXPECT_TRUE(std::equal(rb.view<std::uint8_t>().begin(), rb.view<std::uint8_t>().end(),
                         b.view<std::uint8_t>().begin()));
}

TEST(Resize, LinearRampIsReproducedAtTheClampedPositions) {
  // f(i) = 3i + 1 along x, upsampled 8 -> 16: weights 1/4 and 3/4, exact in double and float.
  const Volume v = volume_of<float>({8, 1, 1}, [](double i, double, double) { return 3 * i + 1; });
  const Volume r = resize(v, {16, 1, 1});
  for (std::size_t o = 0; o < 16; ++o) {
    EXPECT_EQ(sample<float>(r, o, 0, 0), float(3 * clamped_position(o, 8, 16) + 1)) << o;
  }
  // Inside, away from the clamped borders, the ramp continues: output o at (o - 0.5) / 2.
  EXPECT_EQ(sample<float>(r, 5, 0, 0), 3 * 2.25f + 1);
}

TEST(Resize, SeparableLinearFunctionUpAndDown) {
  const auto f = [](double x, double y, double z) { return 2 * x + 3 * y - z + 0.5; };
  const Volume v = volume_of<float>({10, 8, 6}, f);
  for (const Dims m : {Dims{5, 4, 3}, Dims{13, 7, 11}, Dims{1, 8, 2}, Dims{10, 3, 6}}) {
    const Volume r = resize(v, m);
    ASSERT_EQ(r.dims(), m);
    for (std::size_t k = 0; k < m.z; ++k)
      for (std::size_t j = 0; j < m.y; ++j)
        for (std::size_t i = 0; i < m.x; ++i) {
          const double expect = f(clamped_position(i, 10, m.x), clamped_position(j, 8, m.y),
                                  clamped_position(k, 6, m.z));
          EXPECT_NEAR(sample<float>(r, i, j, k), expect, 1e-5 * (1 + std::abs(expect)))
              << m.x << "x" << m.y << "x" << m.z << " at " << i << "," << j << "," << k;
        }
  }
}

TEST(Resize, ConstantAndSingletonVolumes) {
  const Volume c = Volume::constant(0.75f);
  const Volume r = resize(c, {3, 2, 4});
  for (const float x : r.view<float>()) EXPECT_EQ(x, 0.75f);
  // 1 x 5 x 1 stretched along x: every row copies the column.
  const Volume col = volume_of<float>({1, 5, 1}, [](double, double j, double) { return j * j; });
  const Volume w = resize(col, {4, 5, 1});
  for (std::size_t j = 0; j < 5; ++j)
    for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(sample<float>(w, i, j, 0), float(j * j));
}

TEST(Resize, IntegerTypesRoundToNearestAndStayInRange) {
  // uint8 [0 255] to 4 samples: 0, 63.75, 191.25, 255.
  const Volume b = Volume::from_vector<std::uint8_t>({2, 1, 1}, {0, 255});
  const Volume rb = resize(b, {4, 1, 1});
  ASSERT_EQ(rb.type(), SampleType::uint8);
  const std::vector<std::uint8_t> expect_b = {0, 64, 191, 255};
  EXPECT_TRUE(std::equal(expect_b.begin(), expect_b.end(), rb.view<std::uint8_t>().begin()));
  // Halving takes the mean of pairs: halves round away from zero, at the top of the range too.
  const Volume h = Volume::from_vector<std::uint16_t>({6, 1, 1}, {0, 1, 2, 5, 65534, 65535});
  const Volume rh = resize(h, {3, 1, 1});
  ASSERT_EQ(rh.type(), SampleType::uint16);
  const std::vector<std::uint16_t> expect_h = {1, 4, 65535};  // 0.5, 3.5, 65534.5
  EXPECT_TRUE(std::equal(expect_h.begin(), expect_h.end(), rh.view<std::uint16_t>().begin()));
  const Volume b2 = Volume::from_vector<std::uint8_t>({2, 1, 1}, {254, 255});
  EXPECT_EQ(sample<std::uint8_t>(resize(b2, {1, 1, 1}), 0, 0, 0), 255);  // 254.5
}

TEST(Resize, BorrowedVolumesAreReadNotChanged) {
  std::vector<std::uint16_t> data = {10, 20, 30, 40};
  const std::vector<std::uint16_t> keep = data;
  const Volume v = Volume::borrow({4, 1, 1}, data.data(), data.size());
  const Volume r = resize(v, {2, 1, 1});
  EXPECT_EQ(sample<std::uint16_t>(r, 0, 0, 0), 15);
  EXPECT_EQ(sample<std::uint16_t>(r, 1, 0, 0), 35);
  EXPECT_FALSE(r.is_borrowed());
  EXPECT_EQ(data, keep);
}

TEST(Resize, RejectsBadDimsAndTheMemoryLimit) {
  const Volume v = Volume::zeros({4, 4, 4}, SampleType::float32);
  for (const Dims bad : {Dims{0, 1, 1}, Dims{1, 0, 1}, Dims{1, 1, 0}}) {
    expect_error([&] { (void)resize(v, bad); }, ErrorCategory::invalid_argument, "dims");
  }
  const std::size_t huge = std::numeric_limits<std::size_t>::max() / 2;
  expect_error([&] { (void)resize(v, {huge, 4, 1}); }, ErrorCategory::invalid_argument, "dims");
  // 256^3 floats pass through doubles: far more than 1 MiB.
  const HostLimit limit(1 << 20);
  const Error e = expect_error(
      [&] {
        (void)resize(v, {256, 256, 256});
      },
      ErrorCategory::out_of_host_memory, "dims");
  EXPECT_NE(std::string(e.what()).find("host memory limit"), std::string::npos) << e.what();
  // Small results still fit under the limit.
  EXPECT_EQ(resize(v, {8, 8, 8}).dims(), (Dims{8, 8, 8}));
}

TEST(Gradient, QuadraticAlongEachAxis) {
  // f = i^2: central differences give 2i inside, one-sided ones 1 and 2n - 3 at the borders.
  const Dims d{6, 5, 4};
  for (int axis = 0; axis < 3; ++axis) {
    const Volume v = volume_of<float>(d, [&](double i, double j, double k) {
      const double t = axis == 0 ? i : (axis == 1 ? j : k);
      return t * t;
    });
    const GradientVolumes g = gradient(v);
    const Volume* along[3] = {&g.x, &g.y, &g.z};
    const std::size_t n = axis == 0 ? d.x : (axis == 1 ? d.y : d.z);
    for (int other = 0; other < 3; ++other) {
      ASSERT_EQ(along[other]->type(), SampleType::float32);
      ASSERT_EQ(along[other]->dims(), d);
      for (std::size_t k = 0; k < d.z; ++k)
        for (std::size_t j = 0; j < d.y; ++j)
          for (std::size_t i = 0; i < d.x; ++i) {
            const std::size_t p = axis == 0 ? i : (axis == 1 ? j : k);
            const double expect = other != axis ? 0.0
                                  : p == 0      ? 1.0
                                  : p == n - 1  ? 2.0 * n - 3.0
                                                : 2.0 * p;
            EXPECT_EQ(sample<float>(*along[other], i, j, k), float(expect))
                << "axis " << axis << ", derivative " << other << " at " << i << "," << j << ","
                << k;
          }
    }
  }
}

TEST(Gradient, LinearFunctionIsExactUpToTheBorders) {
  const Dims d{5, 4, 3};
  const Volume v =
      volume_of<float>(d, [](double i, double j, double k) { return 2 * i - 3 * j + 0.5 * k + 7; });
  const GradientVolumes g = gradient(v);
  for (const float x : g.x.view<float>()) EXPECT_EQ(x, 2.0f);
  for (const float y : g.y.view<float>()) EXPECT_EQ(y, -3.0f);
  for (const float z : g.z.view<float>()) EXPECT_EQ(z, 0.5f);
}

TEST(Gradient, SingletonAxesAreZero) {
  const Volume row = Volume::from_vector<float>({1, 3, 1}, {1.0f, 2.0f, 4.0f});
  const GradientVolumes g = gradient(row);
  const std::vector<float> expect_y = {1.0f, 1.5f, 2.0f};  // 2-1, (4-1)/2, 4-2
  EXPECT_TRUE(std::equal(expect_y.begin(), expect_y.end(), g.y.view<float>().begin()));
  for (const float x : g.x.view<float>()) EXPECT_EQ(x, 0.0f);
  for (const float z : g.z.view<float>()) EXPECT_EQ(z, 0.0f);
  const GradientVolumes one = gradient(Volume::constant(3.0f));
  EXPECT_EQ(one.x.view<float>()[0], 0.0f);
  EXPECT_EQ(one.y.view<float>()[0], 0.0f);
  EXPECT_EQ(one.z.view<float>()[0], 0.0f);
}

TEST(Gradient, IntegerSamplesInTheirStoredUnits) {
  const Volume b = Volume::from_vector<std::uint8_t>({3, 1, 1}, {0, 10, 40});
  const GradientVolumes gb = gradient(b);
  const std::vector<float> expect_b = {10.0f, 20.0f, 30.0f};
  EXPECT_TRUE(std::equal(expect_b.begin(), expect_b.end(), gb.x.view<float>().begin()));
  // Differences of uint16 values do not wrap: 0 - 65535 is negative.
  const Volume h = Volume::from_vector<std::uint16_t>({1, 1, 2}, {65535, 0});
  const GradientVolumes gh = gradient(h);
  EXPECT_EQ(gh.z.view<float>()[0], -65535.0f);
  EXPECT_EQ(gh.z.view<float>()[1], -65535.0f);
}

TEST(Gradient, RejectsTheMemoryLimit) {
  const Volume v = Volume::zeros({64, 64, 64}, SampleType::uint8);  // 3 x 1 MiB of floats out
  const HostLimit limit(2 << 20);
  expect_error([&] { (void)gradient(v); }, ErrorCategory::out_of_host_memory, "volume");
}

}  // namespace
}  // namespace volren
