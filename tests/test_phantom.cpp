// Tests of the SPEC §13 phantom generator: determinism, shape properties and the
// zero background that empty-space skipping depends on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "volren/error.hpp"
#include "volren/phantom.hpp"

namespace volren {
namespace {

/// FNV-1a over the raw bytes of a float32 volume.
std::uint64_t hash_bytes(const Volume& v) {
  const auto* p = static_cast<const unsigned char*>(v.data());
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < v.bytes(); ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

bool same_bytes(const Volume& a, const Volume& b) {
  return a.bytes() == b.bytes() && std::memcmp(a.data(), b.data(), a.bytes()) == 0;
}

Phantom small_phantom(std::uint32_t seed = 1, int threads = 0, Dims dims = {96, 60, 60}) {
  PhantomOptions o;
  o.dims = dims;
  o.seed = seed;
  o.threads = threads;
  return make_phantom(o);
}

TEST(Phantom, SameOptionsGiveIdenticalBytes) {
  const Phantom a = small_phantom(7);
  const Phantom b = small_phantom(7);
  EXPECT_EQ(hash_bytes(a.anatomy), hash_bytes(b.anatomy));
  EXPECT_EQ(hash_bytes(a.expression), hash_bytes(b.expression));
  EXPECT_TRUE(same_bytes(a.anatomy, b.anatomy));
  EXPECT_TRUE(same_bytes(a.expression, b.expression));
  // Two calls produce two volumes, not two handles of one.
  EXPECT_FALSE(a.anatomy.same_as(b.anatomy));
  EXPECT_EQ(a.element_size_um, b.element_size_um);
}

TEST(Phantom, DifferentSeedGivesDifferentData) {
  // 200 x 125 x 125 so that nuclei and clusters are larger than a voxel.
  const Phantom a = small_phantom(1, 0, {200, 125, 125});
  const Phantom b = small_phantom(2, 0, {200, 125, 125});
  EXPECT_NE(hash_bytes(a.anatomy), hash_bytes(b.anatomy));
  EXPECT_NE(hash_bytes(a.expression), hash_bytes(b.expression));
}

TEST(Phantom, ResultDoesNotDependOnThreadCount) {
  const Phantom one = small_phantom(3, 1);
  for (int threads : {2, 5, 64}) {
    const Phantom many = small_phantom(3, threads);
    EXPECT_TRUE(same_bytes(one.anatomy, many.anatomy)) << threads << " threads";
    EXPECT_TRUE(same_bytes(one.expression, many.expression)) << threads << " threads";
  }
}

TEST(Phantom, DimsAndTypeAreHonoured) {
  const Dims dims{37, 23, 11};
  const Phantom p = small_phantom(1, 0, dims);
  for (const Volume* v : {&p.anatomy, &p.expression}) {
    EXPECT_EQ(v->dims(), dims);
    EXPECT_EQ(v->type(), SampleType::float32);
    EXPECT_EQ(v->voxel_count(), std::size_t{37 * 23 * 11});
    EXPECT_FALSE(v->is_borrowed());
  }
  EXPECT_GT(p.element_size_um.x, 0.0f);
  EXPECT_GT(p.element_size_um.y, 0.0f);
  EXPECT_GT(p.element_size_um.z, 0.0f);
}

TEST(Phantom, TinyDimsWork) {
  for (Dims dims : {Dims{1, 1, 1}, Dims{2, 1, 3}, Dims{1, 5, 1}}) {
    const Phantom p = small_phantom(1, 0, dims);
    EXPECT_EQ(p.anatomy.dims(), dims);
    for (float v : p.anatomy.view<float>()) EXPECT_TRUE(v >= 0.0f && v <= 1.0f);
  }
}

TEST(Phantom, ValuesAreFiniteAndInUnitRange) {
  const Phantom p = small_phantom();
  for (const Volume* v : {&p.anatomy, &p.expression}) {
    float lo = 1.0f, hi = 0.0f;
    for (float x : v->view<float>()) {
      ASSERT_TRUE(std::isfinite(x));
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    EXPECT_GE(lo, 0.0f);
    EXPECT_LE(hi, 1.0f);
    EXPECT_GT(hi, 0.5f);  // both channels have bright parts
  }
}

TEST(Phantom, BackgroundIsExactlyZeroOnEveryBoundaryFace) {
  const Dims d{96, 60, 60};
  const Phantom p = small_phantom(1, 0, d);
  for (const Volume* v : {&p.anatomy, &p.expression}) {
    // The eight corners, then every voxel of the six faces.
    for (std::size_t k : {std::size_t{0}, d.z - 1})
      for (std::size_t j : {std::size_t{0}, d.y - 1})
        for (std::size_t i : {std::size_t{0}, d.x - 1}) EXPECT_EQ(v->at(i, j, k), 0.0f);
    std::size_t nonzero_on_faces = 0;
    for (std::size_t k = 0; k < d.z; ++k)
      for (std::size_t j = 0; j < d.y; ++j)
        for (std::size_t i = 0; i < d.x; ++i) {
          const bool face =
              i == 0 || j == 0 || k == 0 || i == d.x - 1 || j == d.y - 1 || k == d.z - 1;
          if (face && v->at(i, j, k) != 0.0f) ++nonzero_on_faces;
        }
    EXPECT_EQ(nonzero_on_faces, 0u);
  }
}

TEST(Phantom, ExpressionLiesInsideTheAnatomy) {
  const Phantom p = small_phantom(1, 0, {200, 125, 125});
  const auto a = p.anatomy.view<float>();
  const auto e = p.expression.view<float>();
  std::size_t anatomy_voxels = 0, expression_voxels = 0, outside = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    anatomy_voxels += a[i] > 0.0f;
    expression_voxels += e[i] > 0.0f;
    outside += e[i] > 0.0f && !(a[i] > 0.0f);
  }
  EXPECT_EQ(outside, 0u);
  EXPECT_GT(expression_voxels, 0u);
  // "A smaller inner structure": a small fraction of the body.
  EXPECT_LT(expression_voxels * 20, anatomy_voxels);
  // The body fills a good part of the box but leaves background around it.
  EXPECT_GT(anatomy_voxels * 10, a.size());
  EXPECT_LT(anatomy_voxels * 2, a.size());
}

/// Extent (first and last index) of non-zero voxels along one axis.
struct Extent {
  std::size_t lo = SIZE_MAX, hi = 0;
};

TEST(Phantom, BodyIsElongatedAlongX) {
  // A cube of voxels: any elongation comes from the shape, not from the dims.
  const Dims d{64, 64, 64};
  const Phantom p = small_phantom(1, 0, d);
  Extent ex[3];
  for (std::size_t k = 0; k < d.z; ++k)
    for (std::size_t j = 0; j < d.y; ++j)
      for (std::size_t i = 0; i < d.x; ++i) {
        if (p.anatomy.at(i, j, k) == 0.0f) continue;
        const std::size_t idx[3] = {i, j, k};
        for (int a = 0; a < 3; ++a) {
          ex[a].lo = std::min(ex[a].lo, idx[a]);
          ex[a].hi = std::max(ex[a].hi, idx[a]);
        }
      }
  const auto len = [&](int a) { return static_cast<double>(ex[a].hi - ex[a].lo + 1); };
  EXPECT_GT(len(0), 1.3 * len(1));
  EXPECT_GT(len(0), 1.3 * len(2));
}

TEST(Phantom, ShellIsBrighterThanInterior) {
  const Dims d{200, 125, 125};
  const Phantom p = small_phantom(1, 0, d);
  // Walk the central row from the -x face: the first non-zero run is the shell.
  const std::size_t j = d.y / 2, k = d.z / 2;
  std::size_t first = 0;
  while (first < d.x && p.anatomy.at(first, j, k) == 0.0f) ++first;
  ASSERT_LT(first, d.x / 4);
  float shell_peak = 0.0f;
  for (std::size_t i = first; i < first + 10; ++i)
    shell_peak = std::max(shell_peak, p.anatomy.at(i, j, k));
  EXPECT_GT(shell_peak, 0.6f);
  // Deep inside, most voxels are dim tissue between nuclei.
  std::size_t dim = 0, total = 0;
  for (std::size_t i = d.x / 4; i < 3 * d.x / 4; ++i) {
    ++total;
    dim += p.anatomy.at(i, j, k) < 0.3f;
  }
  EXPECT_GT(dim * 10, total * 7);
}

TEST(Phantom, InteriorHoldsManyNucleusLikeBlobs) {
  // Strict 26-neighbour local maxima away from the surface are the nuclei.
  const Dims d{200, 125, 125};
  const Phantom p = small_phantom(1, 0, d);
  const auto& a = p.anatomy;
  constexpr std::size_t kMargin = 6;  // beyond the shell
  int maxima = 0;
  for (std::size_t k = kMargin; k + kMargin < d.z; ++k)
    for (std::size_t j = kMargin; j + kMargin < d.y; ++j)
      for (std::size_t i = kMargin; i + kMargin < d.x; ++i) {
        const float c = a.at(i, j, k);
        if (c < 0.2f) continue;
        bool is_max = true;
        for (int dz = -1; dz <= 1 && is_max; ++dz)
          for (int dy = -1; dy <= 1 && is_max; ++dy)
            for (int dx = -1; dx <= 1 && is_max; ++dx) {
              if (dx == 0 && dy == 0 && dz == 0) continue;
              if (!(a.at(i + dx, j + dy, k + dz) < c)) is_max = false;
            }
        if (!is_max) continue;
        // Far from the background in every axis direction: not a shell ridge.
        bool deep = true;
        for (int s : {-1, 1}) {
          const std::ptrdiff_t m = s * static_cast<std::ptrdiff_t>(kMargin);
          deep = deep && a.at(i + m, j, k) > 0.0f && a.at(i, j + m, k) > 0.0f &&
                 a.at(i, j, k + m) > 0.0f;
        }
        maxima += deep;
      }
  EXPECT_GE(maxima, 300);  // "hundreds of nuclei"
}

TEST(Phantom, RejectsInvalidOptions) {
  PhantomOptions o;
  o.dims = {0, 10, 10};
  try {
    make_phantom(o);
    FAIL() << "zero dims accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::invalid_argument);
    EXPECT_EQ(e.argument(), "dims");
  }
  o.dims = {8, 8, 8};
  o.threads = -1;
  try {
    make_phantom(o);
    FAIL() << "negative thread count accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::invalid_argument);
    EXPECT_EQ(e.argument(), "threads");
  }
}

}  // namespace
}  // namespace volren
