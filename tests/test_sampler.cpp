// The software trilinear sampler (src/core/sampler.hpp) against values computed by hand from
// SPEC §2: cell-centred, clamp-to-edge, uint8/uint16 normalized.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "core/sampler.hpp"
#include "support/reference.hpp"
#include "volren/volume.hpp"

namespace {

using volren::SampleType;
using volren::Vec3;
using volren::core::sample_trilinear;
using volren::core::VolumeView;

// f(i, j, k) = i + 10 j + 100 k: distinct per voxel and linear, so trilinear interpolation
// between cell centres reproduces it exactly (a hand check that needs no interpolation code).
std::vector<float> linear_data(int nx, int ny, int nz) {
  std::vector<float> d;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) d.push_back(static_cast<float>(i + 10 * j + 100 * k));
  return d;
}

VolumeView view_of(const std::vector<float>& d, int nx, int ny, int nz) {
  return VolumeView{d.data(), SampleType::float32, nx, ny, nz};
}

float centre(int i, int n) { return (static_cast<float>(i) + 0.5f) / static_cast<float>(n); }

TEST(Sampler, CellCentresGiveTheVoxel) {
  const int nx = 4, ny = 3, nz = 5;
  const auto d = linear_data(nx, ny, nz);
  const VolumeView v = view_of(d, nx, ny, nz);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const float expected = static_cast<float>(i + 10 * j + 100 * k);
        EXPECT_NEAR(sample_trilinear(v, {centre(i, nx), centre(j, ny), centre(k, nz)}), expected,
                    1e-4f)
            << i << "," << j << "," << k;
      }
}

TEST(Sampler, BoxEdgesClampToEdgeVoxel) {
  const int nx = 4, ny = 3, nz = 5;
  const auto d = linear_data(nx, ny, nz);
  const VolumeView v = view_of(d, nx, ny, nz);
  // q = 0 is half a cell outside the first centre, q = 1 half a cell past the last: clamp.
  EXPECT_FLOAT_EQ(sample_trilinear(v, {0.0f, 0.0f, 0.0f}), 0.0f);
  EXPECT_FLOAT_EQ(sample_trilinear(v, {1.0f, 1.0f, 1.0f}), 3.0f + 20.0f + 400.0f);
  EXPECT_FLOAT_EQ(sample_trilinear(v, {1.0f, 0.0f, 1.0f}), 3.0f + 400.0f);
  EXPECT_FLOAT_EQ(sample_trilinear(v, {0.0f, 1.0f, 0.0f}), 20.0f);
  // On one face, interior along the other axes: the face's voxel values.
  EXPECT_NEAR(sample_trilinear(v, {0.0f, centre(1, ny), centre(2, nz)}), 10.0f + 200.0f, 1e-4f);
  EXPECT_NEAR(sample_trilinear(v, {centre(2, nx), 1.0f, centre(3, nz)}), 2.0f + 20.0f + 300.0f,
              1e-4f);
  // Between q = 0 and the first centre (w != 0 but both neighbours clamp to voxel 0).
  EXPECT_NEAR(sample_trilinear(v, {0.05f, centre(0, ny), centre(0, nz)}), 0.0f, 1e-6f);
}

TEST(Sampler, OutsideTheBoxClamps) {
  const int nx = 4, ny = 3, nz = 5;
  const auto d = linear_data(nx, ny, nz);
  const VolumeView v = view_of(d, nx, ny, nz);
  EXPECT_FLOAT_EQ(sample_trilinear(v, {-0.3f, -2.0f, -100.0f}), 0.0f);
  EXPECT_FLOAT_EQ(sample_trilinear(v, {1.7f, 3.0f, 1e6f}), 3.0f + 20.0f + 400.0f);
  EXPECT_FLOAT_EQ(sample_trilinear(v, {-1e6f, 1.25f, -0.01f}), 20.0f);
  // Outside in x only: the x-edge voxel, interpolated normally in y and z.
  // y: q = 0.5 on ny = 3 -> g = 1.0 -> voxel j = 1; z: q = 0.5 on nz = 5 -> g = 2.0 -> k = 2.
  EXPECT_NEAR(sample_trilinear(v, {2.5f, 0.5f, 0.5f}), 3.0f + 10.0f + 200.0f, 1e-4f);
}

TEST(Sampler, MidwayBetweenCellsIsTheAverage) {
  const int nx = 4, ny = 3, nz = 5;
  const auto d = linear_data(nx, ny, nz);
  const VolumeView v = view_of(d, nx, ny, nz);
  // q = (i+1)/n lies midway between centres i and i+1.
  for (int i = 0; i + 1 < nx; ++i) {
    const float q = static_cast<float>(i + 1) / nx;
    EXPECT_NEAR(sample_trilinear(v, {q, centre(1, ny), centre(2, nz)}), i + 0.5f + 10.0f + 200.0f,
                1e-4f);
  }
  // Midway along all three axes: the mean of 8 voxels (i+.5) + 10(j+.5) + 100(k+.5).
  EXPECT_NEAR(sample_trilinear(v, {2.0f / nx, 1.0f / ny, 3.0f / nz}), 1.5f + 5.0f + 250.0f, 1e-4f);
}

TEST(Sampler, TrilinearWeightsByHand) {
  // 2x2x2 with a single non-zero corner (1,1,1) = 8: the value is 8*wx*wy*wz.
  std::vector<float> d(8, 0.0f);
  d[1 + 2 * (1 + 2 * 1)] = 8.0f;
  const VolumeView v = view_of(d, 2, 2, 2);
  // g = 2q - 0.5: q = 0.375 -> w = 0.25, q = 0.5 -> 0.5, q = 0.625 -> 0.75.
  EXPECT_NEAR(sample_trilinear(v, {0.375f, 0.5f, 0.625f}), 8.0f * 0.25f * 0.5f * 0.75f, 1e-6f);
  // Corner (0,0,0) = 8 instead: weight (1-wx)(1-wy)(1-wz).
  std::vector<float> d0(8, 0.0f);
  d0[0] = 8.0f;
  const VolumeView v0 = view_of(d0, 2, 2, 2);
  EXPECT_NEAR(sample_trilinear(v0, {0.375f, 0.5f, 0.625f}), 8.0f * 0.75f * 0.5f * 0.25f, 1e-6f);
  // A non-linear arrangement: v = 1 at (1,0,0) and (0,1,1), 3 at (1,1,1).
  std::vector<float> d2(8, 0.0f);
  d2[1] = 1.0f;
  d2[0 + 2 * (1 + 2 * 1)] = 1.0f;
  d2[1 + 2 * (1 + 2 * 1)] = 3.0f;
  const VolumeView v2 = view_of(d2, 2, 2, 2);
  const float wx = 0.25f, wy = 0.5f, wz = 0.75f;
  const float expected = wx * (1 - wy) * (1 - wz) + (1 - wx) * wy * wz + 3.0f * wx * wy * wz;
  EXPECT_NEAR(sample_trilinear(v2, {0.375f, 0.5f, 0.625f}), expected, 1e-6f);
}

TEST(Sampler, Uint8SamplesInStoredUnits) {
  // x: 0, 51, 255 (SPEC §1: stored units).
  const std::vector<std::uint8_t> d = {0, 51, 255};
  const VolumeView v{d.data(), SampleType::uint8, 3, 1, 1};
  EXPECT_NEAR(sample_trilinear(v, {centre(0, 3), 0.5f, 0.5f}), 0.0f, 1e-7f);
  EXPECT_NEAR(sample_trilinear(v, {centre(1, 3), 0.5f, 0.5f}), 51.0f, 1e-4f);
  EXPECT_NEAR(sample_trilinear(v, {centre(2, 3), 0.5f, 0.5f}), 255.0f, 1e-4f);
  EXPECT_NEAR(sample_trilinear(v, {2.0f / 3.0f, 0.5f, 0.5f}), 153.0f, 1e-4f);  // (51 + 255) / 2
  EXPECT_NEAR(sample_trilinear(v, {5.0f, -3.0f, 7.0f}), 255.0f, 1e-4f);
}

TEST(Sampler, Uint16SamplesInStoredUnits) {
  // z: 13107, 65535, 0 (SPEC §1: a uint16 voxel samples as its stored value).
  const std::vector<std::uint16_t> d = {13107, 65535, 0};
  const VolumeView v{d.data(), SampleType::uint16, 1, 1, 3};
  EXPECT_NEAR(sample_trilinear(v, {0.5f, 0.5f, centre(0, 3)}), 13107.0f, 1e-2f);
  EXPECT_NEAR(sample_trilinear(v, {0.5f, 0.5f, centre(1, 3)}), 65535.0f, 1e-2f);
  EXPECT_NEAR(sample_trilinear(v, {0.5f, 0.5f, 0.5f}), 65535.0f, 1e-2f);
  // Half way between the voxel centres: the means (13107 + 65535) / 2 and 65535 / 2.
  EXPECT_NEAR(sample_trilinear(v, {0.5f, 0.5f, 1.0f / 3.0f}), 39321.0f, 1e-2f);
  EXPECT_NEAR(sample_trilinear(v, {0.5f, 0.5f, 2.0f / 3.0f}), 32767.5f, 1e-2f);
  EXPECT_NEAR(sample_trilinear(v, {0.5f, 0.5f, 1.0f}), 0.0f, 1e-6f);
}

TEST(Sampler, SameNumbersSampleAlikeInEveryType) {
  // 3 x 2 x 2 voxels holding the integers 0..250 stored as uint8, uint16 and float32.
  const std::vector<std::uint8_t> d8 = {0, 17, 250, 3, 99, 128, 200, 1, 64, 33, 7, 255};
  const std::vector<std::uint16_t> d16(d8.begin(), d8.end());
  const std::vector<float> d32(d8.begin(), d8.end());
  const VolumeView v8{d8.data(), SampleType::uint8, 3, 2, 2};
  const VolumeView v16{d16.data(), SampleType::uint16, 3, 2, 2};
  const VolumeView v32{d32.data(), SampleType::float32, 3, 2, 2};
  for (Vec3 q : {Vec3{0.1f, 0.2f, 0.3f}, Vec3{0.5f, 0.5f, 0.5f}, Vec3{0.77f, 0.41f, 0.93f},
                 Vec3{centre(2, 3), centre(1, 2), centre(0, 2)}}) {
    const float f = sample_trilinear(v32, q);
    EXPECT_NEAR(sample_trilinear(v8, q), f, 1e-6f * std::abs(f));
    EXPECT_NEAR(sample_trilinear(v16, q), f, 1e-6f * std::abs(f));
  }
  EXPECT_EQ(sample_trilinear(v8, {centre(2, 3), centre(1, 2), centre(1, 2)}), 255.0f);
}

TEST(Sampler, SingleVoxelIsConstant) {
  const std::vector<float> d = {0.625f};
  const VolumeView v = view_of(d, 1, 1, 1);
  for (Vec3 q : {Vec3{0, 0, 0}, Vec3{0.5f, 0.5f, 0.5f}, Vec3{1, 1, 1}, Vec3{-4, 7, 0.3f}})
    EXPECT_EQ(sample_trilinear(v, q), 0.625f);
  const std::vector<std::uint8_t> d8 = {255};
  const VolumeView v8{d8.data(), SampleType::uint8, 1, 1, 1};
  EXPECT_EQ(sample_trilinear(v8, {0.2f, 0.9f, 0.4f}), 255.0f);
}

TEST(Sampler, FlatAxisIgnoresItsCoordinate) {
  // 2 x 1 x 2: y has one voxel, so any q.y gives the same value.
  const std::vector<float> d = {1.0f, 2.0f, 3.0f, 4.0f};  // (i,k): (0,0)=1 (1,0)=2 (0,1)=3 (1,1)=4
  const VolumeView v = view_of(d, 2, 1, 2);
  for (float qy : {-1.0f, 0.0f, 0.3f, 1.0f, 2.0f}) {
    EXPECT_NEAR(sample_trilinear(v, {0.5f, qy, 0.5f}), 2.5f, 1e-6f);
    EXPECT_NEAR(sample_trilinear(v, {0.25f, qy, 0.75f}), 3.0f, 1e-6f);
    // x w = 0.25 (q = 0.375), z at centre 0: 1 + 0.25 * (2 - 1).
    EXPECT_NEAR(sample_trilinear(v, {0.375f, qy, 0.25f}), 1.25f, 1e-6f);
  }
}

// Random data and points (inside and outside the box) against the float64 evaluator, for all
// three sample types.
TEST(Sampler, MatchesFloat64ReferenceAtRandomPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::uniform_real_distribution<float> coord(-0.2f, 1.2f);
  const volren::Dims dims{5, 4, 3};
  std::vector<float> f(dims.count());
  std::vector<std::uint16_t> u16(dims.count());
  std::vector<std::uint8_t> u8(dims.count());
  for (std::size_t i = 0; i < f.size(); ++i) {
    f[i] = unit(rng) * 4.0f - 1.0f;
    u16[i] = static_cast<std::uint16_t>(rng() % 65536);
    u8[i] = static_cast<std::uint8_t>(rng() % 256);
  }
  const auto vf = volren::Volume::from_vector(dims, f);
  const auto v16 = volren::Volume::from_vector(dims, u16);
  const auto v8 = volren::Volume::from_vector(dims, u8);
  for (int n = 0; n < 200; ++n) {
    const Vec3 q{coord(rng), coord(rng), coord(rng)};
    EXPECT_NEAR(sample_trilinear({f.data(), SampleType::float32, 5, 4, 3}, q),
                volren::test::reference_sample(vf, q.x, q.y, q.z), 2e-6);
    // Integer types sample in stored units (up to 65535): float rounding relative to the type's
    // maximum.
    EXPECT_NEAR(sample_trilinear({u16.data(), SampleType::uint16, 5, 4, 3}, q),
                volren::test::reference_sample(v16, q.x, q.y, q.z), 65535.0 * 1e-6);
    EXPECT_NEAR(sample_trilinear({u8.data(), SampleType::uint8, 5, 4, 3}, q),
                volren::test::reference_sample(v8, q.x, q.y, q.z), 255.0 * 1e-6);
  }
}

}  // namespace
