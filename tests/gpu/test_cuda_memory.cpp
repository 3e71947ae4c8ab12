// The CUDA backend's device memory manager (SPEC §10), observed through
// Renderer::memory_report(): upload counters, resident volumes, free device
// memory. Images after partial updates are compared bit for bit with a fresh
// renderer that uploads everything, which checks the sub-box offsets.
#include <gtest/gtest.h>
#include <sys/mman.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "gpu/gpu_scenes.hpp"
#include "volren/volren.hpp"
#if defined(VOLREN_HAVE_CUDA)
#include "cuda/cuda_backend.hpp"
#endif

namespace volren::gpu_test {
namespace {

Camera turned(double deg) {
  Camera c;
  c.rotate(25, deg, 10);
  c.distance = 5.0f;
  return c;
}

const ResidentVolume* find_resident(const MemoryReport& r, const Volume& v) {
  for (const ResidentVolume& rv : r.volumes) {
    if (rv.id == v.id()) return &rv;
  }
  return nullptr;
}

bool same_pixels(const Image& a, const Image& b) { return a.rgba == b.rgba; }

/// A pass with its own E, A, Rf volumes, a precomputed gradient and a table.
struct FullPass {
  std::mt19937 rng{11};
  Volume e = make_volume({24, 20, 18}, SampleType::float32, BlobField(rng, 4, false));
  Volume a = make_volume({12, 10, 9}, SampleType::uint16, BlobField(rng, 3, false));
  Volume rf = make_volume({8, 8, 8}, SampleType::uint8, BlobField(rng, 2, false));
  Volume gx = make_volume({10, 10, 10}, SampleType::float32, BlobField(rng, 2, true));
  Volume gy = make_volume({10, 10, 10}, SampleType::float32, BlobField(rng, 2, true));
  Volume gz = make_volume({10, 10, 10}, SampleType::float32, BlobField(rng, 2, true));
  Volume table = henyey_greenstein(16, 0.6f);
  Pass pass;
  FullPass() {
    pass.emission = e;
    pass.absorption = a;
    pass.reflection = rf;
    pass.gradient_x = gx;
    pass.gradient_y = gy;
    pass.gradient_z = gz;
    pass.illumination = table;
    pass.lights = {{{3, 4, -8}, {1, 0.8f, 0.6f}}};
    pass.factors.absorption = 8.0f;
  }
  std::vector<const Volume*> volumes() const { return {&e, &a, &rf, &gx, &gy, &gz, &table}; }
};

TEST(CudaMemory, SecondFrameOfUnchangedSceneUploadsNothing) {
  VOLREN_REQUIRE_CUDA();
  FullPass fp;
  Renderer r = cuda_renderer();
  const MemoryReport r0 = r.memory_report();
  EXPECT_EQ(r0.upload_count, 0u);
  EXPECT_TRUE(r0.volumes.empty());
  (void)r.render(fp.pass, turned(0), 40, 30);
  const MemoryReport r1 = r.memory_report();
  std::uint64_t expected_bytes = 0;
  for (const Volume* v : fp.volumes()) expected_bytes += v->bytes();
  EXPECT_EQ(r1.upload_count, 7u);
  EXPECT_EQ(r1.upload_bytes, expected_bytes);
  ASSERT_EQ(r1.volumes.size(), 7u);
  const ResidentVolume* ra = find_resident(r1, fp.a);
  ASSERT_NE(ra, nullptr);
  EXPECT_EQ(ra->dims, (Dims{12, 10, 9}));
  EXPECT_EQ(ra->type, SampleType::uint16);
  EXPECT_EQ(ra->bytes, 12u * 10 * 9 * 2);  // 2 bytes per voxel on the device too
  EXPECT_EQ(ra->version, fp.a.version());
  EXPECT_EQ(ra->roles, std::vector<std::string>{"absorption"});
  EXPECT_EQ(find_resident(r1, fp.rf)->bytes, 8u * 8 * 8);
  EXPECT_EQ(find_resident(r1, fp.gz)->roles, std::vector<std::string>{"gradient_z"});
  EXPECT_EQ(find_resident(r1, fp.table)->roles, std::vector<std::string>{"illumination"});
  EXPECT_GE(r1.resident_bytes, expected_bytes + r1.buffer_bytes);
  EXPECT_GE(r1.buffer_bytes, 40u * 30 * 16);  // at least the output image
  EXPECT_GT(r1.device_total_bytes, 0u);
  EXPECT_LE(r1.device_free_bytes, r1.device_total_bytes);

  for (int f = 1; f <= 3; ++f) (void)r.render(fp.pass, turned(20.0 * f), 40, 30);
  const MemoryReport r2 = r.memory_report();
  EXPECT_EQ(r2.upload_count, r1.upload_count);
  EXPECT_EQ(r2.upload_bytes, r1.upload_bytes);
}

TEST(CudaMemory, EmissionEqualsAbsorptionUploadsOnce) {
  VOLREN_REQUIRE_CUDA();
  std::mt19937 rng(3);
  const Volume v = make_volume({30, 22, 26}, SampleType::float32, BlobField(rng, 4, false));
  Pass p;
  p.emission = v;
  p.absorption = v;  // same handle: one volume in two roles
  p.factors.absorption = 5.0f;
  Renderer r = cuda_renderer();
  const Image img = r.render(p, turned(10), 40, 30);
  const MemoryReport m = r.memory_report();
  EXPECT_EQ(m.upload_count, 1u);
  EXPECT_EQ(m.upload_bytes, v.bytes());
  ASSERT_EQ(m.volumes.size(), 1u);
  EXPECT_EQ(m.volumes[0].roles, (std::vector<std::string>{"emission", "absorption"}));
  // And the image is right.
  Renderer cpu = cpu_renderer();
  EXPECT_LT(relative_l2(img, cpu.render(p, turned(10), 40, 30)), 1e-2);
}

TEST(CudaMemory, ConstantsNeedNoUpload) {
  VOLREN_REQUIRE_CUDA();
  Pass p;
  p.emission = Volume::constant(0.7f);
  p.absorption = Volume::constant(0.4f);
  Renderer r = cuda_renderer();
  const Image g = r.render(p, turned(0), 32, 24);
  EXPECT_EQ(r.memory_report().upload_count, 0u);
  EXPECT_TRUE(r.memory_report().volumes.empty());
  Renderer cpu = cpu_renderer();
  const Image c = cpu.render(p, turned(0), 32, 24);
  ASSERT_GT(l2_norm(c), 1e-3);
  EXPECT_LT(relative_l2(g, c), 1e-4);  // no texture filtering involved
}

TEST(CudaMemory, VersionBumpReuploadsThatVolumeOnly) {
  VOLREN_REQUIRE_CUDA();
  FullPass fp;
  Renderer r = cuda_renderer();
  (void)r.render(fp.pass, turned(0), 40, 30);
  const MemoryReport before = r.memory_report();
  {
    auto data = fp.e.edit<float>();  // whole-volume change, new version
    for (std::size_t i = 0; i < data.size(); ++i) data[i] *= (i % 7 == 0) ? 0.1f : 1.3f;
  }
  const Image img = r.render(fp.pass, turned(0), 40, 30);
  const MemoryReport after = r.memory_report();
  EXPECT_EQ(after.upload_count, before.upload_count + 1);
  EXPECT_EQ(after.upload_bytes, before.upload_bytes + fp.e.bytes());
  EXPECT_EQ(find_resident(after, fp.e)->version, fp.e.version());
  // The device copy is the new data: same image as a renderer that starts fresh.
  Renderer fresh = cuda_renderer();
  EXPECT_TRUE(same_pixels(img, fresh.render(fp.pass, turned(0), 40, 30)));
}

template <class T>
void check_sub_box_update(SampleType type) {
  std::mt19937 rng(5);
  const Dims n{37, 29, 31};
  const Volume src = make_volume(n, type, BlobField(rng, 5, false));
  std::vector<T> data(src.view<T>().begin(), src.view<T>().end());
  Volume v = Volume::borrow<T>(n, data.data(), data.size());
  Pass p;
  p.emission = v;
  p.absorption = v;
  p.illumination = henyey_greenstein(16, 0.7f);
  p.lights = {{{-4, 6, -9}, {1, 1, 1}}};
  p.factors.absorption = 6.0f;
  Renderer r = cuda_renderer();
  const Image unchanged = r.render(p, turned(30), 48, 36);
  const MemoryReport before = r.memory_report();

  // Brighten a box that rays cross, off every face so all offsets matter.
  const Box box{{5, 7, 9}, {20, 11, 13}};
  for (std::size_t z = box.origin.z; z < box.origin.z + box.extent.z; ++z)
    for (std::size_t y = box.origin.y; y < box.origin.y + box.extent.y; ++y)
      for (std::size_t x = box.origin.x; x < box.origin.x + box.extent.x; ++x) {
        T& d = data[x + n.x * (y + n.y * z)];
        if constexpr (std::is_same_v<T, float>) {
          d = 1.0f - 0.5f * d;
        } else {
          d = static_cast<T>(std::numeric_limits<T>::max() - d / 2);
        }
      }
  v.mark_changed(box);
  // A second, overlapping change before the next frame: the union is uploaded.
  const Box box2{{0, 0, 0}, {3, 2, 1}};
  data[1] = data[2];
  v.mark_changed(box2);

  const Image img = r.render(p, turned(30), 48, 36);
  const MemoryReport after = r.memory_report();
  const Box u = box.united(box2);
  const std::uint64_t box_bytes = u.extent.x * u.extent.y * u.extent.z * sizeof(T);
  EXPECT_EQ(after.upload_count, before.upload_count + 1);
  EXPECT_EQ(after.upload_bytes - before.upload_bytes, box_bytes);
  EXPECT_LT(box_bytes, v.bytes());
  Renderer fresh = cuda_renderer();
  const Image full = fresh.render(p, turned(30), 48, 36);
  EXPECT_TRUE(same_pixels(img, full)) << "relative L2 " << relative_l2(img, full);
  // The change is visible, and right.
  EXPECT_GT(relative_l2(img, unchanged), 1e-2);
  Renderer cpu = cpu_renderer();
  EXPECT_LT(relative_l2(img, cpu.render(p, turned(30), 48, 36)), 1e-2);
}

TEST(CudaMemory, SubBoxChangeUploadsOnlyTheBoxFloat) {
  VOLREN_REQUIRE_CUDA();
  check_sub_box_update<float>(SampleType::float32);
}

TEST(CudaMemory, SubBoxChangeUploadsOnlyTheBoxUint8) {
  VOLREN_REQUIRE_CUDA();
  check_sub_box_update<std::uint8_t>(SampleType::uint8);
}

TEST(CudaMemory, SubBoxChangeUploadsOnlyTheBoxUint16) {
  VOLREN_REQUIRE_CUDA();
  check_sub_box_update<std::uint16_t>(SampleType::uint16);
}

TEST(CudaMemory, ThreePassesSharingOneVolumeUploadItOnce) {
  VOLREN_REQUIRE_CUDA();
  std::mt19937 rng(9);
  const Volume v = make_volume({28, 24, 20}, SampleType::uint16, BlobField(rng, 4, false));
  const Volume table = henyey_greenstein(32, 0.8f);
  std::vector<Pass> passes(3);
  const Vec3 colors[3] = {{1, 0.2f, 0.2f}, {0.2f, 1, 0.2f}, {0.2f, 0.2f, 1}};
  for (int i = 0; i < 3; ++i) {
    passes[i].emission = v;
    passes[i].absorption = v;
    passes[i].reflection = v;
    passes[i].illumination = table;
    passes[i].lights = {{{2.0f * i - 2, 5, -10}, {1, 1, 1}}};
    passes[i].color = colors[i];
    passes[i].factors.absorption = 3.0f + i;
    passes[i].factors.emission = 1.0f + 0.5f * i;
  }
  Renderer r = cuda_renderer();
  const Image g = r.render(passes, turned(40), 40, 32);
  const MemoryReport m = r.memory_report();
  EXPECT_EQ(m.upload_count, 2u);
  EXPECT_EQ(m.upload_bytes, v.bytes() + table.bytes());
  const ResidentVolume* rv = find_resident(m, v);
  ASSERT_NE(rv, nullptr);
  EXPECT_EQ(rv->roles, (std::vector<std::string>{"emission", "absorption", "reflection"}));
  Renderer cpu = cpu_renderer();
  const Image c = cpu.render(passes, turned(40), 40, 32);
  ASSERT_GT(l2_norm(c), 1e-3);
  EXPECT_LT(relative_l2(g, c), 1e-2);
  // The sum of passes is the sum of the single-pass images.
  Image sum(40, 32);
  for (int i = 0; i < 3; ++i) {
    const Image one = r.render(passes[i], turned(40), 40, 32);
    for (std::size_t k = 0; k < sum.rgba.size(); ++k) sum.rgba[k] += one.rgba[k];
  }
  EXPECT_LT(relative_l2(g, sum), 1e-6);
}

/// Anonymous pages reserved but never touched: a volume far larger than host
/// memory could hold costs nothing until read (and it is never read).
class UntouchedPages {
 public:
  explicit UntouchedPages(std::size_t bytes) : bytes_(bytes) {
    p_ = mmap(nullptr, bytes, PROT_READ, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  }
  ~UntouchedPages() {
    if (p_ != MAP_FAILED) munmap(p_, bytes_);
  }
  UntouchedPages(const UntouchedPages&) = delete;
  UntouchedPages& operator=(const UntouchedPages&) = delete;
  const std::uint8_t* data() const {
    return p_ == MAP_FAILED ? nullptr : static_cast<const std::uint8_t*>(p_);
  }

 private:
  void* p_;
  std::size_t bytes_;
};

TEST(CudaMemory, VolumeLargerThanFreeMemoryFailsAndLeavesCacheIntact) {
  VOLREN_REQUIRE_CUDA();
  FullPass fp;
  Renderer r = cuda_renderer();
  const Image first = r.render(fp.pass, turned(15), 40, 30);
  const MemoryReport before = r.memory_report();

  // A uint8 volume (never scanned by validation) just over free device memory.
  const std::size_t plane = std::size_t{4096} * 4096;
  const std::size_t nz = before.device_free_bytes / plane + 16;
  ASSERT_LE(nz, 16384u) << "card larger than this test assumes";
  const Dims huge_dims{4096, 4096, nz};
  UntouchedPages pages(huge_dims.count());
  ASSERT_NE(pages.data(), nullptr) << "could not reserve address space";
  const Volume huge = Volume::borrow<std::uint8_t>(huge_dims, pages.data(), huge_dims.count());
  ASSERT_GT(huge.bytes(), before.device_free_bytes);
  Pass big = fp.pass;
  big.emission = huge;
  big.absorption = huge;

  try {
    (void)r.render(big, turned(15), 40, 30);
    FAIL() << "rendering a volume larger than free device memory did not throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::out_of_device_memory) << e.what();
    const std::string msg = e.what();
    std::printf("error message: %s\n", msg.c_str());
    EXPECT_NE(msg.find(std::to_string(huge.bytes())), std::string::npos) << msg;
    EXPECT_NE(msg.find("free"), std::string::npos) << msg;
    EXPECT_NE(msg.find("passes[0].emission"), std::string::npos) << msg;
  }
  const MemoryReport after_fail = r.memory_report();
  EXPECT_EQ(after_fail.upload_count, before.upload_count);
  ASSERT_EQ(after_fail.volumes.size(), before.volumes.size());
  for (const ResidentVolume& rv : before.volumes) {
    bool found = false;
    for (const ResidentVolume& a : after_fail.volumes)
      found = found || (a.id == rv.id && a.version == rv.version);
    EXPECT_TRUE(found) << "volume " << rv.id << " was evicted";
  }
  // The previous scene still renders, from the resident copies, identically.
  const Image again = r.render(fp.pass, turned(15), 40, 30);
  EXPECT_TRUE(same_pixels(first, again));
  EXPECT_EQ(r.memory_report().upload_count, before.upload_count);
  Renderer cpu = cpu_renderer();
  EXPECT_LT(relative_l2(again, cpu.render(fp.pass, turned(15), 40, 30)), 1e-2);
}

#if defined(VOLREN_HAVE_CUDA)
// A device allocation that fails past the free-memory check (an injected
// cudaErrorMemoryAllocation, detail::cuda_fail_allocation_after) at each
// point of a frame that brings new volumes (their arrays, the occupancy grid):
// the render throws out_of_device_memory, and afterwards the renderer renders
// the resident scene bit for bit as before and the new scene correctly.
TEST(CudaFaults, InjectedAllocationFailureLeavesTheRendererUsable) {
  VOLREN_REQUIRE_CUDA();
  FullPass fp;
  Renderer r = cuda_renderer();
  Renderer cpu = cpu_renderer();
  const Image first = r.render(fp.pass, turned(15), 40, 30);
  int failures = 0;
  for (int successes = 0; successes <= 4; ++successes) {
    SCOPED_TRACE("allocation " + std::to_string(successes + 1) + " of the frame fails");
    Pass other = fp.pass;  // new identities: the frame must allocate
    other.emission = fp.e.clone();
    other.absorption = fp.a.clone();
    detail::cuda_fail_allocation_after(successes);
    bool threw = false;
    try {
      (void)r.render(other, turned(15), 40, 30);
    } catch (const Error& e) {
      threw = true;
      EXPECT_EQ(e.category(), ErrorCategory::out_of_device_memory) << e.what();
    }
    detail::cuda_fail_allocation_after(-1);
    failures += threw ? 1 : 0;
    EXPECT_TRUE(same_pixels(first, r.render(fp.pass, turned(15), 40, 30)));
    const Image g = r.render(other, turned(15), 40, 30);
    EXPECT_TRUE(all_finite(g));
    EXPECT_LT(relative_l2(g, cpu.render(other, turned(15), 40, 30)), 1e-2);
  }
  EXPECT_GE(failures, 2) << "the frames made fewer allocations than the test injects into";
}
#endif

TEST(CudaMemory, ThousandFramesLeaveFreeMemoryUnchanged) {
  VOLREN_REQUIRE_CUDA();
  FullPass fp;
  Renderer r = cuda_renderer();
  Image img(32, 24);
  const Pass passes[] = {fp.pass};
  r.render_into(passes, turned(0), 32, 24, img);
  const MemoryReport start = r.memory_report();
  for (int f = 1; f <= 1000; ++f) {
    Camera c = turned(0.37 * f);
    c.focal_length = 2.5f + 0.001f * f;
    r.render_into(passes, c, 32, 24, img);
  }
  const MemoryReport end = r.memory_report();
  EXPECT_EQ(end.device_free_bytes, start.device_free_bytes);
  EXPECT_EQ(end.resident_bytes, start.resident_bytes);
  EXPECT_EQ(end.upload_count, start.upload_count);
  EXPECT_TRUE(all_finite(img));
}

TEST(CudaMemory, ReleaseFreesEverythingAndTheRendererStaysUsable) {
  VOLREN_REQUIRE_CUDA();
  FullPass fp;
  Renderer r = cuda_renderer();
  const Image first = r.render(fp.pass, turned(5), 40, 30);
  r.release();
  // The first launch loads the kernel module, which stays: measure after one cycle.
  const std::size_t free_released = r.memory_report().device_free_bytes;
  const MemoryReport empty = r.memory_report();
  EXPECT_TRUE(empty.volumes.empty());
  EXPECT_EQ(empty.resident_bytes, 0u);
  EXPECT_EQ(empty.buffer_bytes, 0u);

  const Image second = r.render(fp.pass, turned(5), 40, 30);
  EXPECT_TRUE(same_pixels(first, second));
  const MemoryReport m = r.memory_report();
  EXPECT_EQ(m.upload_count, 14u);  // everything uploaded again
  r.release();
  EXPECT_EQ(r.memory_report().device_free_bytes, free_released);
}

TEST(CudaMemory, GrowingImagesReuseBuffersOnceGrown) {
  VOLREN_REQUIRE_CUDA();
  FullPass fp;
  Renderer r = cuda_renderer();
  (void)r.render(fp.pass, turned(0), 64, 48);
  const MemoryReport big = r.memory_report();
  (void)r.render(fp.pass, turned(0), 16, 12);  // smaller: the buffer is reused
  (void)r.render(fp.pass, turned(0), 64, 48);
  const MemoryReport again = r.memory_report();
  EXPECT_EQ(again.buffer_bytes, big.buffer_bytes);
  EXPECT_EQ(again.device_free_bytes, big.device_free_bytes);
}

}  // namespace
}  // namespace volren::gpu_test
