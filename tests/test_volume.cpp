// Volume handles (SPEC §1): identity and version rules the backends' caches
// rely on, change records, typed access, normalization of integer samples,
// borrowed views, clone() and value statistics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <set>
#include <vector>

#include "volren/error.hpp"
#include "volren/volume.hpp"

namespace {

using volren::Box;
using volren::Dims;
using volren::SampleType;
using volren::Volume;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

std::vector<float> ramp(std::size_t n) {
  std::vector<float> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = 0.25f * static_cast<float>(i) - 1.0f;
  return v;
}

// The smallest box holding all `boxes`, computed here rather than with Box::united.
Box hull(std::initializer_list<Box> boxes) {
  std::size_t lo[3] = {SIZE_MAX, SIZE_MAX, SIZE_MAX}, hi[3] = {0, 0, 0};
  for (const Box& b : boxes) {
    const std::size_t o[3] = {b.origin.x, b.origin.y, b.origin.z};
    const std::size_t e[3] = {b.extent.x, b.extent.y, b.extent.z};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], o[a]);
      hi[a] = std::max(hi[a], o[a] + e[a]);
    }
  }
  return Box{{lo[0], lo[1], lo[2]}, {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]}};
}

bool is_whole(const std::optional<Box>& b, const Dims& d) {
  return !b.has_value() || *b == Box{{0, 0, 0}, d};
}

}  // namespace

TEST(VolumeIdentity, UniqueAcrossVolumes) {
  std::set<std::uint64_t> ids;
  std::vector<Volume> keep;
  for (int i = 0; i < 20; ++i) {
    keep.push_back(Volume::zeros({2, 2, 2}, SampleType::float32));
    keep.push_back(Volume::constant(1.0f));
  }
  for (const Volume& v : keep) ids.insert(v.id());
  EXPECT_EQ(ids.size(), keep.size());
  EXPECT_FALSE(keep[0].same_as(keep[1]));
  EXPECT_FALSE(keep[0].same_as(keep[2]));
}

TEST(VolumeIdentity, CopiesShareIdVersionAndData) {
  Volume a = Volume::from_vector<float>({2, 3, 1}, ramp(6));
  Volume b = a;  // NOLINT: the copy is the point
  Volume c(std::move(b));
  EXPECT_TRUE(a.same_as(c));
  EXPECT_EQ(a.id(), c.id());
  EXPECT_EQ(a.version(), c.version());
  EXPECT_EQ(a.data(), c.data());
  // An edit through one handle is seen through the other, with the same new version.
  const std::uint64_t before = a.version();
  c.edit<float>()[4] = 42.0f;
  EXPECT_EQ(a.at(0, 2, 0), 42.0f);
  EXPECT_NE(a.version(), before);
  EXPECT_EQ(a.version(), c.version());
  EXPECT_EQ(a.id(), c.id());
}

TEST(VolumeIdentity, IdStableAcrossEdits) {
  Volume v = Volume::zeros({3, 3, 3}, SampleType::uint16);
  const std::uint64_t id = v.id();
  v.edit<std::uint16_t>()[0] = 7;
  v.mark_changed();
  v.mark_changed(Box{{0, 0, 0}, {1, 1, 1}});
  EXPECT_EQ(v.id(), id);
}

TEST(VolumeVersion, ChangesOnEditAndMarkChangedOnly) {
  Volume v = Volume::from_vector<float>({4, 2, 2}, ramp(16));
  std::uint64_t last = v.version();
  // Reads do not bump the version.
  (void)v.data();
  (void)v.view<float>();
  (void)v.at(3, 1, 1);
  (void)v.stats();
  (void)v.dims();
  (void)v.bytes();
  (void)v.changed_since(last);
  Volume copy = v;
  (void)copy;
  EXPECT_EQ(v.version(), last);

  (void)v.edit<float>();
  EXPECT_NE(v.version(), last);
  last = v.version();
  v.mark_changed();
  EXPECT_NE(v.version(), last);
  last = v.version();
  v.mark_changed(Box{{1, 0, 0}, {2, 1, 1}});
  EXPECT_NE(v.version(), last);
  // Versions never repeat: caches keyed by (id, version) must not see an old key again.
  std::set<std::uint64_t> seen;
  for (int i = 0; i < 10; ++i) {
    EXPECT_TRUE(seen.insert(v.version()).second);
    v.mark_changed();
  }
}

TEST(VolumeChanges, UnionOfBoxesSinceVersion) {
  Volume v = Volume::zeros({8, 6, 4}, SampleType::float32);
  const std::uint64_t v0 = v.version();
  const Box b1{{1, 2, 0}, {2, 1, 1}};
  const Box b2{{5, 0, 3}, {3, 2, 1}};
  const Box b3{{0, 4, 1}, {1, 2, 2}};
  v.mark_changed(b1);
  const std::uint64_t v1 = v.version();
  v.mark_changed(b2);
  const std::uint64_t v2 = v.version();
  v.mark_changed(b3);

  auto since0 = v.changed_since(v0);
  ASSERT_TRUE(since0.has_value());
  EXPECT_EQ(*since0, hull({b1, b2, b3}));
  // b2 and b3 by hand: x [0, 8), y [0, 6), z [1, 4).
  auto since1 = v.changed_since(v1);
  ASSERT_TRUE(since1.has_value());
  EXPECT_EQ(*since1, (Box{{0, 0, 1}, {8, 6, 3}}));
  auto since2 = v.changed_since(v2);
  ASSERT_TRUE(since2.has_value());
  EXPECT_EQ(*since2, b3);
  // Nothing changed since now: nothing (an empty box), or "assume everything".
  auto none = v.changed_since(v.version());
  EXPECT_TRUE(!none.has_value() || none->empty());
}

TEST(VolumeChanges, WholeVolumeChangeReportsWhole) {
  const Dims d{5, 4, 3};
  Volume v = Volume::zeros(d, SampleType::uint8);
  const std::uint64_t v0 = v.version();
  v.mark_changed(Box{{1, 1, 1}, {1, 1, 1}});
  const std::uint64_t v1 = v.version();
  v.mark_changed();
  EXPECT_TRUE(is_whole(v.changed_since(v0), d));
  EXPECT_TRUE(is_whole(v.changed_since(v1), d));
  // A box change after the whole change: still whole since v0, the box alone
  // since the whole change.
  const std::uint64_t v2 = v.version();
  v.mark_changed(Box{{0, 0, 2}, {2, 2, 1}});
  EXPECT_TRUE(is_whole(v.changed_since(v0), d));
  auto since2 = v.changed_since(v2);
  ASSERT_TRUE(since2.has_value());
  EXPECT_EQ(*since2, (Box{{0, 0, 2}, {2, 2, 1}}));
}

TEST(VolumeChanges, EditRecordsWholeChange) {
  const Dims d{3, 3, 3};
  Volume v = Volume::zeros(d, SampleType::float32);
  const std::uint64_t v0 = v.version();
  v.edit<float>()[13] = 1.0f;
  EXPECT_TRUE(is_whole(v.changed_since(v0), d));
}

TEST(VolumeChanges, ForgottenHistoryIsNeverUnderReported) {
  // After many changes the volume may forget old ones; it must then answer
  // "assume everything", never a box that misses the first change.
  Volume v = Volume::zeros({64, 2, 2}, SampleType::float32);
  const std::uint64_t v0 = v.version();
  for (std::size_t i = 0; i < 40; ++i) v.mark_changed(Box{{i, 0, 0}, {1, 1, 1}});
  auto since = v.changed_since(v0);
  if (since.has_value()) {
    EXPECT_EQ(*since, (Box{{0, 0, 0}, {40, 1, 1}}));
  }
}

TEST(VolumeBox, UnitedByHand) {
  const Box a{{1, 2, 3}, {2, 2, 2}};  // [1,3) [2,4) [3,5)
  const Box b{{0, 3, 4}, {2, 4, 3}};  // [0,2) [3,7) [4,7)
  EXPECT_EQ(a.united(b), (Box{{0, 2, 3}, {3, 5, 4}}));
  EXPECT_EQ(b.united(a), (Box{{0, 2, 3}, {3, 5, 4}}));
  const Box empty{};
  EXPECT_TRUE(empty.empty());
  EXPECT_EQ(empty.united(a), a);
  EXPECT_EQ(a.united(empty), a);
}

TEST(VolumeConstant, OneFloatVoxel) {
  for (float value : {0.0f, 1.0f, -2.5f, 1234.5f}) {
    const Volume c = Volume::constant(value);
    EXPECT_EQ(c.dims(), (Dims{1, 1, 1}));
    EXPECT_EQ(c.type(), SampleType::float32);
    EXPECT_TRUE(c.is_constant());
    EXPECT_FALSE(c.is_borrowed());
    EXPECT_EQ(c.voxel_count(), 1u);
    EXPECT_EQ(c.bytes(), 4u);
    EXPECT_EQ(c.at(0, 0, 0), value);
  }
  EXPECT_FALSE(Volume::zeros({1, 1, 2}, SampleType::float32).is_constant());
}

TEST(VolumeAccess, XFastestIndexing) {
  const Dims d{2, 3, 4};
  std::vector<float> data(24);
  for (std::size_t k = 0; k < 4; ++k)
    for (std::size_t j = 0; j < 3; ++j)
      for (std::size_t i = 0; i < 2; ++i) data[i + 2 * (j + 3 * k)] = 100.0f * k + 10.0f * j + i;
  const Volume v = Volume::from_vector(d, data);
  EXPECT_EQ(v.at(0, 0, 0), 0.0f);
  EXPECT_EQ(v.at(1, 0, 0), 1.0f);
  EXPECT_EQ(v.at(0, 2, 0), 20.0f);
  EXPECT_EQ(v.at(1, 2, 3), 321.0f);
  EXPECT_EQ(v.at(0, 1, 2), 210.0f);
  EXPECT_EQ(v.view<float>()[1 + 2 * (2 + 3 * 3)], 321.0f);
}

TEST(VolumeAccess, IntegerSamplesAreNormalized) {
  const Volume u8 = Volume::from_vector<std::uint8_t>({4, 1, 1}, {0, 51, 255, 128});
  EXPECT_EQ(u8.type(), SampleType::uint8);
  EXPECT_EQ(u8.bytes(), 4u);
  EXPECT_FLOAT_EQ(u8.at(0, 0, 0), 0.0f);
  EXPECT_FLOAT_EQ(u8.at(1, 0, 0), 51.0f);  // stored units (SPEC §1)
  EXPECT_FLOAT_EQ(u8.at(2, 0, 0), 255.0f);
  EXPECT_FLOAT_EQ(u8.at(3, 0, 0), 128.0f);
  const Volume u16 = Volume::from_vector<std::uint16_t>({1, 2, 2}, {0, 13107, 65535, 1000});
  EXPECT_EQ(u16.type(), SampleType::uint16);
  EXPECT_EQ(u16.bytes(), 8u);
  EXPECT_FLOAT_EQ(u16.at(0, 0, 0), 0.0f);
  EXPECT_FLOAT_EQ(u16.at(0, 1, 0), 13107.0f);
  EXPECT_FLOAT_EQ(u16.at(0, 0, 1), 65535.0f);
  EXPECT_FLOAT_EQ(u16.at(0, 1, 1), 1000.0f);
  // The raw view keeps the stored integers.
  EXPECT_EQ(u16.view<std::uint16_t>()[1], 13107);
}

TEST(VolumeAccess, ViewWithWrongTypeThrows) {
  const Volume f = Volume::zeros({2, 2, 2}, SampleType::float32);
  EXPECT_THROW((void)f.view<std::uint8_t>(), volren::Error);
  EXPECT_THROW((void)f.view<std::uint16_t>(), volren::Error);
  EXPECT_NO_THROW((void)f.view<float>());
  Volume u = Volume::zeros({2, 2, 2}, SampleType::uint8);
  EXPECT_THROW((void)u.view<float>(), volren::Error);
  EXPECT_THROW((void)u.edit<std::uint16_t>(), volren::Error);
  EXPECT_EQ(u.view<std::uint8_t>().size(), 8u);
}

TEST(VolumeAccess, ZerosAreZero) {
  for (SampleType t : {SampleType::float32, SampleType::uint16, SampleType::uint8}) {
    const Volume v = Volume::zeros({3, 2, 2}, t);
    EXPECT_EQ(v.type(), t);
    EXPECT_EQ(v.bytes(), 12 * volren::bytes_per_sample(t));
    for (std::size_t k = 0; k < 2; ++k)
      for (std::size_t j = 0; j < 2; ++j)
        for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(v.at(i, j, k), 0.0f);
  }
}

TEST(VolumeBorrow, ReadsCallerMemoryAndCannotBeEdited) {
  std::vector<std::uint8_t> mem = {10, 20, 30, 40, 50, 60};
  Volume v = Volume::borrow<std::uint8_t>({3, 2, 1}, mem.data(), mem.size());
  EXPECT_TRUE(v.is_borrowed());
  EXPECT_EQ(v.data(), static_cast<const void*>(mem.data()));
  EXPECT_FLOAT_EQ(v.at(2, 1, 0), 60.0f);  // stored units (SPEC §1)
  EXPECT_THROW((void)v.edit<std::uint8_t>(), volren::Error);
  // The caller changes its memory and says so.
  const std::uint64_t before = v.version();
  mem[5] = 255;
  v.mark_changed(Box{{2, 1, 0}, {1, 1, 1}});
  EXPECT_NE(v.version(), before);
  EXPECT_FLOAT_EQ(v.at(2, 1, 0), 255.0f);
}

TEST(VolumeClone, NewIdentitySameDataIndependent) {
  std::vector<float> mem = ramp(12);
  const Volume borrowed = Volume::borrow<float>({3, 2, 2}, mem.data(), mem.size());
  for (const Volume& src : {Volume::from_vector<float>({3, 2, 2}, ramp(12)), borrowed}) {
    Volume c = src.clone();
    EXPECT_NE(c.id(), src.id());
    EXPECT_FALSE(c.same_as(src));
    EXPECT_FALSE(c.is_borrowed());
    EXPECT_EQ(c.dims(), src.dims());
    EXPECT_EQ(c.type(), src.type());
    EXPECT_NE(c.data(), src.data());
    for (std::size_t i = 0; i < 12; ++i) EXPECT_EQ(c.view<float>()[i], src.view<float>()[i]);
    // Editing the clone leaves the source alone.
    const std::uint64_t src_version = src.version();
    c.edit<float>()[0] = 99.0f;
    EXPECT_EQ(src.at(0, 0, 0), -1.0f);
    EXPECT_EQ(src.version(), src_version);
  }
  const Volume u16 = Volume::from_vector<std::uint16_t>({2, 1, 1}, {3, 65535});
  const Volume c16 = u16.clone();
  EXPECT_EQ(c16.type(), SampleType::uint16);
  EXPECT_EQ(c16.view<std::uint16_t>()[1], 65535);
}

TEST(VolumeStats, CountsNonFiniteAndNegative) {
  // 2 NaN, 1 +Inf, 3 negatives (finite), the rest >= 0.
  std::vector<float> d = {0.5f, -1.0f, kNaN, 2.0f, -0.25f, kInf, 0.0f, kNaN, -3.0f, 1.0f};
  const Volume v = Volume::from_vector<float>({10, 1, 1}, d);
  const volren::VoxelStats s = v.stats();
  EXPECT_EQ(s.nonfinite, 3u);
  EXPECT_EQ(s.negative, 3u);
}

TEST(VolumeStats, IntegerVolumesAreCleanAndFinite) {
  const Volume u8 = Volume::from_vector<std::uint8_t>({3, 1, 1}, {0, 255, 102});
  EXPECT_EQ(u8.stats().nonfinite, 0u);
  EXPECT_EQ(u8.stats().negative, 0u);
  const Volume u16 = Volume::from_vector<std::uint16_t>({2, 1, 1}, {0, 65535});
  EXPECT_EQ(u16.stats().nonfinite, 0u);
  EXPECT_EQ(u16.stats().negative, 0u);
}

TEST(VolumeStats, FollowTheVersion) {
  Volume v = Volume::zeros({4, 4, 4}, SampleType::float32);
  EXPECT_EQ(v.stats().nonfinite, 0u);
  EXPECT_EQ(v.stats().negative, 0u);
  // Change through edit(): the cached stats must not be reused.
  {
    auto e = v.edit<float>();
    e[5] = kNaN;
    e[6] = -1.0f;
  }
  EXPECT_EQ(v.stats().nonfinite, 1u);
  EXPECT_EQ(v.stats().negative, 1u);
  // Repair and add problems in a sub-box only, reported through mark_changed(box).
  {
    auto e = v.edit<float>();
    e[5] = 0.0f;
    e[6] = 0.0f;
  }
  EXPECT_EQ(v.stats().nonfinite, 0u);
  std::vector<float> mem(64, 1.0f);
  Volume b = Volume::borrow<float>({4, 4, 4}, mem.data(), mem.size());
  EXPECT_EQ(b.stats().negative, 0u);
  mem[1 + 4 * (2 + 4 * 3)] = -5.0f;  // voxel (1, 2, 3)
  mem[2 + 4 * (2 + 4 * 3)] = kInf;   // voxel (2, 2, 3)
  b.mark_changed(Box{{1, 2, 3}, {2, 1, 1}});
  EXPECT_EQ(b.stats().negative, 1u);
  EXPECT_EQ(b.stats().nonfinite, 1u);
}

TEST(VolumeDims, CountAndOverflow) {
  EXPECT_EQ((Dims{3, 4, 5}.count()), 60u);
  const std::size_t big = std::size_t{1} << 40;
  EXPECT_THROW((void)(Dims{big, big, big}.count()), volren::Error);
  EXPECT_THROW((void)(Dims{big, big, 1}.count()), volren::Error);
}
