// The CUDA backend: one kernel launch per pass running core::integrate_ray
// (the same integrator as the CPU backend) over texture-object samplers, with
// volumes kept resident by DeviceCache (SPEC §10).
//
// Per frame the backend allocates nothing once its buffers have grown to the
// image and light-list sizes in use: the output image, the light list and the
// pinned staging buffers are reused. Everything runs on the backend's one
// stream; render() returns after the image has been read back.
#include <cuda_runtime.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "render/backend.hpp"
#include "core/combine.hpp"
#include "core/integrator.hpp"
#include "core/render_mode.hpp"
#include "render/occupancy_grid.hpp"
#include "core/ray.hpp"
#include "cuda/cuda_backend.hpp"
#include "cuda/cuda_check.hpp"
#include "cuda/device_cache.cuh"
#include "render/cubic_cache.hpp"
#include "cuda/occupancy.cuh"
#include "cuda/texture_sampler.cuh"
#include "cuda/transfer_tables.cuh"
#include "volren/error.hpp"

namespace volren {
namespace cuda {

namespace {
/// Allocations left to succeed before the injected failure; < 0: none armed.
std::atomic<int> g_allocations_before_fault{-1};
}  // namespace

bool allocation_fault_injected() noexcept {
  int left = g_allocations_before_fault.load(std::memory_order_relaxed);
  while (left >= 0) {
    // left == 0: this allocation fails and the hook disarms; otherwise count it.
    if (g_allocations_before_fault.compare_exchange_weak(left, left - 1,
                                                         std::memory_order_relaxed)) {
      return left == 0;
    }
  }
  return false;
}

namespace {

/// Threads per block. The kernel is persistent: the grid fills the device
/// once and each warp takes 8x4-pixel tasks from a counter until none is left,
/// so warps whose rays miss the box or cross only empty space go on to other
/// pixels instead of leaving their multiprocessor idle (with one thread per
/// pixel, a block held its slot until its longest ray was done).
constexpr int kBlockThreads = 128;
constexpr int kTaskX = 8;
constexpr int kTaskY = 4;
static_assert(kTaskX * kTaskY == 32, "one task per warp");
/// Minimum resident blocks per multiprocessor asked of the compiler (caps the
/// registers per thread; see bench/RESULTS.md for the measured choice).
#ifndef VOLREN_CUDA_MIN_BLOCKS
#define VOLREN_CUDA_MIN_BLOCKS 1
#endif
/// Largest width or height accepted; the grid allows far more, but beyond
/// this the output buffer alone would not fit any current card.
constexpr int kMaxImageDimension = 32768;

/// Longest stretch of samples one task's rays take, when the pass's rays are
/// long enough to be cut (see segments_for()), and the most segments per ray
/// chosen that way. (Compile-time overrides for measuring variants.)
#ifndef VOLREN_CUDA_SEGMENT_SAMPLES
#define VOLREN_CUDA_SEGMENT_SAMPLES 256
#endif
#ifndef VOLREN_CUDA_AUTO_SEGMENTS
#define VOLREN_CUDA_AUTO_SEGMENTS 16
#endif
constexpr int kSegmentSamples = VOLREN_CUDA_SEGMENT_SAMPLES;
constexpr int kAutoSegments = VOLREN_CUDA_AUTO_SEGMENTS;
/// At most this many segments per ray (VOLREN_CUDA_SEGMENTS included), and
/// at most this much device memory for their partial results, or 1/50 of the
/// card's memory where that is less (so small cards keep room for volumes).
constexpr int kMaxSegments = 64;
constexpr std::size_t kSegmentBufferBytes = std::size_t{256} << 20;
constexpr std::size_t kSegmentBufferShare = 50;

/// Where task t of a pass cut into `segments` parts per ray lies: segment
/// t / tiles of the 8x4 tile t % tiles (all tiles' first segments first, so
/// the tasks handed out last are the rays' far ends).
struct TaskPlace {
  unsigned int tile;
  int segment;
};

__device__ __forceinline__ TaskPlace place_of(unsigned int task, unsigned int tiles, int segments) {
  if (segments == 1) return {task, 0};
  return {task % tiles, static_cast<int>(task / tiles)};
}

/// Writes pixel i of a pass: pass 0 sets it, later passes add to it (passes
/// are rendered separately and summed, SPEC §14).
__device__ __forceinline__ void store_pixel(float4* out, std::size_t i, const core::Rgba& c,
                                            bool accumulate) {
  float4 o = make_float4(c.r, c.g, c.b, c.a);
  if (accumulate) {
    const float4 prev = out[i];
    o = make_float4(prev.x + o.x, prev.y + o.y, prev.z + o.z, prev.w + o.w);
  }
  out[i] = o;
}

/// One pass over tasks [task_begin, task_end) of the image (see place_of;
/// tile t covers the 8x4 pixels at (t % tiles_x, t / tiles_x)). With one
/// segment per ray, pass 0 writes the output and later passes add to it
/// (passes are rendered separately and summed, SPEC §14). With more, each
/// task integrates its part of every ray from S = 0 into `segment_out`
/// (segment s of pixel i at s * pixels + i) and combine_segments_kernel
/// composites them. `next_task` counts the tasks handed out; it starts at 0.
/// `Iterator` is core::SkipEmptySpace (exact empty-space skipping over the
/// absorption volume's occupancy grid), core::SkipWithRuns (the same, with
/// uniform cells composited in closed form) or core::AllSamples. With kModes
/// the pass is in a mode other than composite (core::integrate_mode, one
/// segment per ray); the composite instances compile as they did without modes.
template <class Iterator, bool kModes = false>
__global__ void __launch_bounds__(kBlockThreads, VOLREN_CUDA_MIN_BLOCKS)
    render_pass_kernel(core::PassParams params, TextureSampler sampler, core::CameraParams camera,
                       float4* out, bool accumulate, Iterator iterator, unsigned int* next_task,
                       unsigned int task_begin, unsigned int task_end, int segments,
                       float4* segment_out) {
  const unsigned int lane = threadIdx.x % 32u;
  const unsigned int tiles_x = (static_cast<unsigned int>(camera.width) + kTaskX - 1) / kTaskX;
  const unsigned int tiles_y = (static_cast<unsigned int>(camera.height) + kTaskY - 1) / kTaskY;
  const std::size_t pixels = static_cast<std::size_t>(camera.width) * camera.height;
  for (;;) {
    unsigned int task = 0;
    if (lane == 0) task = task_begin + atomicAdd(next_task, 1u);
    task = __shfl_sync(0xffffffffu, task, 0);
    if (task >= task_end) return;
    const TaskPlace at = place_of(task, tiles_x * tiles_y, segments);
    const int px = static_cast<int>((at.tile % tiles_x) * kTaskX + lane % kTaskX);
    const int py = static_cast<int>((at.tile / tiles_x) * kTaskY + lane / kTaskX);
    if (px < camera.width && py < camera.height) {
      const core::Ray ray = core::camera_ray(camera, px, py);
      core::Rgba c;
      if constexpr (kModes) {
        c = core::integrate_mode(params, sampler, ray, iterator);
      } else {
        const core::RaySamples span = core::ray_samples(params, ray);
        const int k_begin = core::segment_start(span, at.segment, segments);
        const int k_end = core::segment_start(span, at.segment + 1, segments);
        c = core::integrate_samples(params, sampler, ray, span, k_begin, k_end, core::Rgba{},
                                    iterator);
      }
      const std::size_t i = static_cast<std::size_t>(py) * camera.width + px;
      if (segments > 1) {
        segment_out[static_cast<std::size_t>(at.segment) * pixels + i] =
            make_float4(c.r, c.g, c.b, c.a);
      } else {
        store_pixel(out, i, c, accumulate);
      }
    }
  }
}

/// Composites each pixel's `segments` partial results front to back
/// (core::combine_segments: where the ray's opacity passes tau inside a
/// segment, that segment is integrated again from the state in front of it,
/// so the ray stops at the same sample as when integrated in one piece).
template <class Iterator>
__global__ void __launch_bounds__(kBlockThreads)
    combine_segments_kernel(core::PassParams params, TextureSampler sampler,
                            core::CameraParams camera, float4* out, bool accumulate,
                            Iterator iterator, int segments, const float4* segment_out) {
  const std::size_t pixels = static_cast<std::size_t>(camera.width) * camera.height;
  const std::size_t i = static_cast<std::size_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i >= pixels) return;
  const int px = static_cast<int>(i % static_cast<std::size_t>(camera.width));
  const int py = static_cast<int>(i / static_cast<std::size_t>(camera.width));
  const core::Rgba acc = core::combine_segments(
      params, sampler, core::camera_ray(camera, px, py), segments,
      [&](int s) {
        const float4 v = segment_out[static_cast<std::size_t>(s) * pixels + i];
        return core::Rgba{v.x, v.y, v.z, v.w};
      },
      iterator);
  store_pixel(out, i, acc, accumulate);
}

/// All passes of a frame in one march per pixel (docs/combine.md): `params` and
/// `samplers` hold combined.pass_count passes in device memory. One thread per
/// pixel, one segment per ray.
__global__ void __launch_bounds__(kBlockThreads)
    render_combined_kernel(core::CombinedParams combined, const core::PassParams* params,
                           const TextureSampler* samplers, core::CameraParams camera,
                           float4* out) {
  const std::size_t pixels = static_cast<std::size_t>(camera.width) * camera.height;
  const std::size_t i = static_cast<std::size_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i >= pixels) return;
  const int px = static_cast<int>(i % static_cast<std::size_t>(camera.width));
  const int py = static_cast<int>(i / static_cast<std::size_t>(camera.width));
  const core::UniformPassSet<TextureSampler> set{params, samplers, combined.pass_count};
  store_pixel(out, i, core::integrate_combined(combined, set, core::camera_ray(camera, px, py)),
              false);
}

/// Parts each ray of a pass is cut into. The kernel's time is bounded below
/// by its longest task, i.e. the longest ray's chain of dependent fetches
/// (bench/RESULTS.md): rays that can be longer than kSegmentSamples samples
/// are cut into parts that different warps integrate at once, as far as
/// kAutoSegments and `buffer_bytes` allow. `forced` > 0 (from
/// VOLREN_CUDA_SEGMENTS) overrides the choice up to kMaxSegments. Passes in a
/// mode other than composite take one segment: their rays are integrated whole.
int segments_for(const core::PassParams& p, std::size_t pixels, std::size_t buffer_bytes,
                 int forced) {
  if (p.mode != core::kModeComposite) return 1;
  const std::size_t fit = std::max<std::size_t>(1, buffer_bytes / (pixels * sizeof(float4)));
  int wanted = 1;
  if (forced > 0) {
    wanted = forced;
  } else {
    // Samples along the box diagonal bound every ray's count.
    const float longest = 2.0f * length(p.box_half) / p.step + 1.0f;
    const float parts = std::ceil(longest / static_cast<float>(kSegmentSamples));
    wanted = parts >= static_cast<float>(kAutoSegments) ? kAutoSegments
                                                        : std::max(1, static_cast<int>(parts));
  }
  return static_cast<int>(std::min<std::size_t>(
      {static_cast<std::size_t>(wanted), static_cast<std::size_t>(kMaxSegments), fit}));
}

/// Makes `device` current for the scope and restores the previous device.
class DeviceScope {
 public:
  explicit DeviceScope(int device) {
    VOLREN_CUDA_CHECK(cudaGetDevice(&previous_));
    if (previous_ != device) VOLREN_CUDA_CHECK(cudaSetDevice(device));
  }
  ~DeviceScope() { VOLREN_CUDA_CHECK_NOTHROW(cudaSetDevice(previous_)); }
  DeviceScope(const DeviceScope&) = delete;
  DeviceScope& operator=(const DeviceScope&) = delete;

 private:
  int previous_ = 0;
};

/// A device allocation that only grows.
template <class T>
class DeviceBuffer {
 public:
  ~DeviceBuffer() { release(); }
  T* data() const { return data_; }
  std::size_t capacity() const { return capacity_; }
  std::size_t bytes() const { return capacity_ * sizeof(T); }
  /// Bytes that reserve(count) would allocate (0 when it already fits).
  std::size_t growth_bytes(std::size_t count) const {
    return count > capacity_ ? count * sizeof(T) : 0;
  }
  void reserve(std::size_t count) {
    if (count <= capacity_) return;
    release();
    VOLREN_CUDA_CHECK_ALLOC(cudaMalloc(&data_, count * sizeof(T)));
    capacity_ = count;
  }
  void release() noexcept {
    if (data_) VOLREN_CUDA_CHECK_NOTHROW(cudaFree(data_));
    data_ = nullptr;
    capacity_ = 0;
  }

 private:
  T* data_ = nullptr;
  std::size_t capacity_ = 0;
};

class CudaBackend final : public detail::BackendImpl {
 public:
  explicit CudaBackend(int device) : device_(device) {
    DeviceScope scope(device_);
    cudaDeviceProp prop{};
    VOLREN_CUDA_CHECK(cudaGetDeviceProperties(&prop, device_));
    name_ = prop.name;
    segment_buffer_bytes_ =
        std::min(kSegmentBufferBytes, prop.totalGlobalMem / kSegmentBufferShare);
    // A kernel image for this device must exist (sm_80/sm_90 code, PTX).
    cudaFuncAttributes attr{};
    const cudaError_t err = cudaFuncGetAttributes(&attr, render_pass_kernel<core::AllSamples>);
    if (err != cudaSuccess) {
      (void)cudaGetLastError();
      throw Error(ErrorCategory::unsupported, "device",
                  "CUDA device " + std::to_string(device_) + " (" + name_ +
                      ", compute capability " + std::to_string(prop.major) + "." +
                      std::to_string(prop.minor) +
                      ") cannot run this build's kernels: " + cudaGetErrorString(err));
    }
    max_dimension_ = kMaxImageDimension;
    // The persistent grid: as many blocks as can be resident at once.
    int blocks_skip = 0, blocks_runs = 0, blocks_all = 0, blocks_mode_skip = 0, blocks_mode_all = 0;
    VOLREN_CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(
        &blocks_skip, render_pass_kernel<core::SkipEmptySpace>, kBlockThreads, 0));
    VOLREN_CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(
        &blocks_runs, render_pass_kernel<core::SkipWithRuns>, kBlockThreads, 0));
    VOLREN_CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(
        &blocks_all, render_pass_kernel<core::AllSamples>, kBlockThreads, 0));
    VOLREN_CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(
        &blocks_mode_skip, render_pass_kernel<core::SkipEmptySpace, true>, kBlockThreads, 0));
    VOLREN_CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(
        &blocks_mode_all, render_pass_kernel<core::AllSamples, true>, kBlockThreads, 0));
    grid_mode_skip_ = std::max(1, blocks_mode_skip) * prop.multiProcessorCount;
    grid_mode_all_ = std::max(1, blocks_mode_all) * prop.multiProcessorCount;
    grid_skip_ = std::max(1, blocks_skip) * prop.multiProcessorCount;
    grid_runs_ = std::max(1, blocks_runs) * prop.multiProcessorCount;
    grid_all_ = std::max(1, blocks_all) * prop.multiProcessorCount;
    // Where a display watchdog limits kernel run time, split each pass into
    // launches of at most this many tasks (32 pixels each).
    // VOLREN_CUDA_TASKS_PER_LAUNCH overrides it (tests use it to check that a
    // split render gives the same image).
    int watchdog = 0;
    VOLREN_CUDA_CHECK(cudaDeviceGetAttribute(&watchdog, cudaDevAttrKernelExecTimeout, device_));
    if (watchdog) tasks_per_launch_ = 2048;
    if (const char* env = std::getenv("VOLREN_CUDA_TASKS_PER_LAUNCH")) {
      const long n = std::strtol(env, nullptr, 10);
      if (n > 0) tasks_per_launch_ = static_cast<unsigned int>(std::min<long>(n, 1L << 30));
    }
    const Dims max_extent{static_cast<std::size_t>(prop.maxTexture3D[0]),
                          static_cast<std::size_t>(prop.maxTexture3D[1]),
                          static_cast<std::size_t>(prop.maxTexture3D[2])};
    // VOLREN_CUDA_EMPTY_SPACE=0 turns empty-space skipping off (same image;
    // for measuring what it gains).
    if (const char* env = std::getenv("VOLREN_CUDA_EMPTY_SPACE");
        env && std::strcmp(env, "0") == 0) {
      skip_empty_space_ = false;
    }
    // VOLREN_CUDA_UNIFORM_RUNS=1 composites uniform cells in closed form, as
    // the CPU backend does. Off by default on the GPU until its kernels have
    // been checked on a device (docs/conventions.md); same image up to float
    // rounding either way.
    if (const char* env = std::getenv("VOLREN_CUDA_UNIFORM_RUNS");
        env && std::strcmp(env, "1") == 0) {
      uniform_runs_ = true;
    }
    // VOLREN_CUDA_SEGMENTS=N cuts every ray into N parts (1: rays in one
    // piece; same image up to float rounding; for measuring and tests).
    if (const char* env = std::getenv("VOLREN_CUDA_SEGMENTS")) {
      const long n = std::strtol(env, nullptr, 10);
      if (n > 0) forced_segments_ = static_cast<int>(std::min<long>(n, kMaxSegments));
    }
    try {
      VOLREN_CUDA_CHECK(cudaStreamCreateWithFlags(&stream_, cudaStreamNonBlocking));
      for (cudaEvent_t& e : events_) VOLREN_CUDA_CHECK(cudaEventCreate(&e));
      cache_ = std::make_unique<DeviceCache>(stream_, max_extent);
    } catch (...) {
      destroy_handles();  // the destructor does not run for a failed constructor
      throw;
    }
  }

  ~CudaBackend() override {
    VOLREN_CUDA_CHECK_NOTHROW(cudaSetDevice(device_));
    release_all();
    cache_.reset();
    destroy_handles();
  }

  Backend kind() const override { return Backend::cuda; }
  std::string device_name() const override { return name_; }
  int max_image_dimension() const override { return max_dimension_; }

  void render(const detail::PreparedScene& scene, Image& out) override {
    DeviceScope scope(device_);
    const std::size_t pixels = static_cast<std::size_t>(scene.width) * scene.height;
    std::size_t light_count = 0;
    for (const detail::PreparedPass& p : scene.passes) light_count += p.lights.size();
    std::size_t clip_count = 0;
    for (const detail::PreparedPass& p : scene.passes) clip_count += p.clips.size();

    VOLREN_CUDA_CHECK(cudaEventRecord(events_[0], stream_));
    const std::vector<VolumeUse> uses = with_bspline_uses(scene, collect_uses(scene));
    // The combined march visits every sample (docs/combine.md): no occupancy grids, no segments.
    const bool combined = scene.combine == PassCombine::composite;
    const std::size_t pass_count = combined ? scene.passes.size() : 0;
    std::size_t occupancy_bytes = 0;
    if (skip_empty_space_ && !combined) {
      for (const detail::PreparedPass& p : scene.passes) {
        const Volume& a = core::skip_volume(*p.pass);
        if (!a.is_constant() && occupancy_.find(a.id()) == occupancy_.end()) {
          occupancy_bytes += DeviceOccupancy::bytes_for(a.dims(), uniform_runs_);
        }
      }
    }
    const unsigned int tiles_x = (static_cast<unsigned int>(scene.width) + kTaskX - 1) / kTaskX;
    const unsigned int tiles_y = (static_cast<unsigned int>(scene.height) + kTaskY - 1) / kTaskY;
    const unsigned int tiles = tiles_x * tiles_y;
    std::vector<int> segments(scene.passes.size(), 1);
    std::size_t counters = 0;
    int most_segments = 1;
    for (std::size_t i = 0; i < scene.passes.size() && !combined; ++i) {
      segments[i] =
          segments_for(scene.passes[i].params, pixels, segment_buffer_bytes_, forced_segments_);
      most_segments = std::max(most_segments, segments[i]);
      const unsigned int tasks = tiles * static_cast<unsigned int>(segments[i]);
      counters += (tasks + tasks_per_launch_ - 1) / tasks_per_launch_;
    }
    const std::size_t segment_values = most_segments > 1 ? most_segments * pixels : 0;
    cache_->ensure_resident(uses, output_.growth_bytes(pixels) + lights_.growth_bytes(light_count) +
                                      clips_.growth_bytes(clip_count) +
                                      task_counters_.growth_bytes(counters) +
                                      segment_out_.growth_bytes(segment_values) + occupancy_bytes +
                                      pass_params_.growth_bytes(pass_count) +
                                      pass_samplers_.growth_bytes(pass_count));
    if (!combined) update_occupancy(scene);
    output_.reserve(pixels);
    segment_out_.reserve(segment_values);
    lights_.reserve(std::max<std::size_t>(light_count, 1));
    host_lights_.clear();
    for (const detail::PreparedPass& p : scene.passes) {
      host_lights_.insert(host_lights_.end(), p.lights.begin(), p.lights.end());
    }
    if (!host_lights_.empty()) {
      // Pageable source: the runtime has copied it out when this returns.
      VOLREN_CUDA_CHECK(cudaMemcpyAsync(lights_.data(), host_lights_.data(),
                                        host_lights_.size() * sizeof(Light), cudaMemcpyHostToDevice,
                                        stream_));
    }
    clips_.reserve(std::max<std::size_t>(clip_count, 1));
    host_clips_.clear();
    for (const detail::PreparedPass& p : scene.passes) {
      host_clips_.insert(host_clips_.end(), p.clips.begin(), p.clips.end());
    }
    if (!host_clips_.empty()) {
      VOLREN_CUDA_CHECK(cudaMemcpyAsync(clips_.data(), host_clips_.data(),
                                        host_clips_.size() * sizeof(core::ClipSlab),
                                        cudaMemcpyHostToDevice, stream_));
    }
    VOLREN_CUDA_CHECK(cudaEventRecord(events_[1], stream_));

    if (scene.passes.empty()) {
      VOLREN_CUDA_CHECK(cudaMemsetAsync(output_.data(), 0, pixels * sizeof(float4), stream_));
    }
    if (counters > 0) {
      task_counters_.reserve(counters);
      VOLREN_CUDA_CHECK(
          cudaMemsetAsync(task_counters_.data(), 0, counters * sizeof(unsigned int), stream_));
    }
    transfer_tables_.begin_frame();
    if (combined) render_combined(scene);
    std::size_t light_offset = 0;
    std::size_t clip_offset = 0;
    unsigned int* counter = task_counters_.data();
    for (std::size_t i = 0; i < scene.passes.size() && !combined; ++i) {
      const detail::PreparedPass& p = scene.passes[i];
      core::PassParams params = p.params;
      params.lights = lights_.data() + light_offset;
      params.light_count = static_cast<int>(p.lights.size());
      light_offset += p.lights.size();
      params.clips = clips_.data() + clip_offset;
      params.clip_count = static_cast<int>(p.clips.size());
      clip_offset += p.clips.size();
      TextureSampler sampler = make_sampler(p);
      bind_transfer_tables(*p.pass, sampler);
      // The composite skips cells of A that are all 0, the other modes cells of E.
      const bool composite = p.pass->mode == RenderMode::composite;
      const Volume& absorption = core::skip_volume(*p.pass);
      const auto occ = occupancy_.find(absorption.id());
      const bool skip = skip_empty_space_ && !absorption.is_constant() && occ != occupancy_.end() &&
                        core::may_skip_empty_cells(*p.pass);
      const core::SampleWindow absorption_window = detail::sample_window_of(absorption);
      const core::UniformRuns runs =
          skip && uniform_runs_ && composite
              ? core::uniform_runs_for(*p.pass, params, DeviceOccupancy::kCellVoxels)
              : core::UniformRuns{};
      const core::OccupancyGrid grid = skip ? occ->second.grid() : core::OccupancyGrid{};
      const int parts = segments[i];
      // One pass through the render (and, with segments, the combine) kernel
      // for the iterator type in use, with `grid_blocks` resident blocks.
      auto launch = [&](auto iterator, int grid_blocks) {
        const unsigned int tasks = tiles * static_cast<unsigned int>(parts);
        for (unsigned int begin = 0; begin < tasks; begin += tasks_per_launch_, ++counter) {
          const unsigned int end = std::min(tasks, begin + tasks_per_launch_);
          // No more blocks than the tasks can keep busy (small images).
          const unsigned int wanted = (end - begin + kBlockThreads / 32 - 1) / (kBlockThreads / 32);
          const unsigned int blocks = std::min(wanted, static_cast<unsigned int>(grid_blocks));
          render_pass_kernel<<<blocks, kBlockThreads, 0, stream_>>>(
              params, sampler, scene.camera, output_.data(), i > 0, iterator, counter, begin, end,
              parts, segment_out_.data());
          VOLREN_CUDA_CHECK_LAUNCH("render_pass_kernel");
        }
        if (parts > 1) {
          const unsigned int blocks =
              static_cast<unsigned int>((pixels + kBlockThreads - 1) / kBlockThreads);
          combine_segments_kernel<<<blocks, kBlockThreads, 0, stream_>>>(
              params, sampler, scene.camera, output_.data(), i > 0, iterator, parts,
              segment_out_.data());
          VOLREN_CUDA_CHECK_LAUNCH("combine_segments_kernel");
        }
      };
      // The other modes: one segment per ray (segments_for), the kModes kernel.
      auto launch_modes = [&](auto iterator, int grid_blocks) {
        for (unsigned int begin = 0; begin < tiles; begin += tasks_per_launch_, ++counter) {
          const unsigned int end = std::min(tiles, begin + tasks_per_launch_);
          const unsigned int wanted = (end - begin + kBlockThreads / 32 - 1) / (kBlockThreads / 32);
          const unsigned int blocks = std::min(wanted, static_cast<unsigned int>(grid_blocks));
          render_pass_kernel<decltype(iterator), true><<<blocks, kBlockThreads, 0, stream_>>>(
              params, sampler, scene.camera, output_.data(), i > 0, iterator, counter, begin, end,
              1, segment_out_.data());
          VOLREN_CUDA_CHECK_LAUNCH("render_pass_kernel");
        }
      };
      if (!composite) {
        if (skip) {
          launch_modes(core::skip_empty_space(grid, params.box_half, absorption_window),
                       grid_mode_skip_);
        } else {
          launch_modes(core::AllSamples{}, grid_mode_all_);
        }
      } else if (!skip) {
        launch(core::AllSamples{}, grid_all_);
      } else if (runs.emission != core::UniformEmission::off) {
        launch(core::skip_with_runs(grid, params.box_half, runs.emission, runs.emission_constant,
                                    absorption_window),
               grid_runs_);
      } else {
        launch(core::skip_empty_space(grid, params.box_half, absorption_window), grid_skip_);
      }
    }
    VOLREN_CUDA_CHECK(cudaEventRecord(events_[2], stream_));

    if (out.width != scene.width || out.height != scene.height || out.rgba.size() != pixels * 4) {
      out = Image(scene.width, scene.height);
    }
    VOLREN_CUDA_CHECK(cudaMemcpyAsync(out.rgba.data(), output_.data(), pixels * sizeof(float4),
                                      cudaMemcpyDeviceToHost, stream_));
    VOLREN_CUDA_CHECK(cudaEventRecord(events_[3], stream_));
    VOLREN_CUDA_CHECK(cudaStreamSynchronize(stream_));

    VOLREN_CUDA_CHECK(cudaEventElapsedTime(&timings_.upload_ms, events_[0], events_[1]));
    VOLREN_CUDA_CHECK(cudaEventElapsedTime(&timings_.render_ms, events_[1], events_[2]));
    VOLREN_CUDA_CHECK(cudaEventElapsedTime(&timings_.readback_ms, events_[2], events_[3]));
    VOLREN_CUDA_CHECK(cudaEventElapsedTime(&timings_.total_ms, events_[0], events_[3]));
  }

  MemoryReport memory_report() const override {
    DeviceScope scope(device_);
    MemoryReport r;
    cache_->fill_report(r);
    std::size_t buffers = output_.bytes() + segment_out_.bytes() + lights_.bytes() +
                          clips_.bytes() + task_counters_.bytes() + pass_params_.bytes() +
                          pass_samplers_.bytes();
    for (const auto& [id, occ] : occupancy_) buffers += occ.bytes();
    buffers += transfer_tables_.bytes();
    r.transfer_table_count = transfer_tables_.count();
    r.transfer_table_bytes = transfer_tables_.bytes();
    r.transfer_table_uploads = transfer_tables_.upload_count();
    r.bspline_coefficient_count = bspline_.count();
    r.bspline_coefficient_bytes = bspline_.bytes();
    r.buffer_bytes += buffers;
    r.resident_bytes += buffers;
    VOLREN_CUDA_CHECK(cudaMemGetInfo(&r.device_free_bytes, &r.device_total_bytes));
    return r;
  }

  void release() override {
    DeviceScope scope(device_);
    release_all();
  }

  const detail::CudaFrameTimings& timings() const { return timings_; }

 private:
  /// Launches render_combined_kernel over all passes of `scene` into output_ (lights_ and
  /// clips_ hold the passes' lights and clip slabs in pass order).
  void render_combined(const detail::PreparedScene& scene) {
    std::vector<core::PassParams> params;
    std::vector<TextureSampler> samplers;
    std::size_t light_offset = 0;
    std::size_t clip_offset = 0;
    for (const detail::PreparedPass& p : scene.passes) {
      params.push_back(p.params);
      params.back().lights = lights_.data() + light_offset;
      light_offset += p.lights.size();
      params.back().clips = clips_.data() + clip_offset;
      params.back().clip_count = static_cast<int>(p.clips.size());
      clip_offset += p.clips.size();
      samplers.push_back(make_sampler(p));
      bind_transfer_tables(*p.pass, samplers.back());
    }
    pass_params_.reserve(params.size());
    pass_samplers_.reserve(samplers.size());
    // Pageable sources: the runtime has copied them out when these return.
    VOLREN_CUDA_CHECK(cudaMemcpyAsync(pass_params_.data(), params.data(),
                                      params.size() * sizeof(core::PassParams),
                                      cudaMemcpyHostToDevice, stream_));
    VOLREN_CUDA_CHECK(cudaMemcpyAsync(pass_samplers_.data(), samplers.data(),
                                      samplers.size() * sizeof(TextureSampler),
                                      cudaMemcpyHostToDevice, stream_));
    const std::size_t pixels = static_cast<std::size_t>(scene.width) * scene.height;
    const unsigned int blocks =
        static_cast<unsigned int>((pixels + kBlockThreads - 1) / kBlockThreads);
    render_combined_kernel<<<blocks, kBlockThreads, 0, stream_>>>(
        scene.combined, pass_params_.data(), pass_samplers_.data(), scene.camera,
        output_.data());
    VOLREN_CUDA_CHECK_LAUNCH("render_combined_kernel");
  }

  void release_all() noexcept {
    if (stream_) VOLREN_CUDA_CHECK_NOTHROW(cudaStreamSynchronize(stream_));
    if (cache_) cache_->release();
    transfer_tables_.release();
    bspline_.clear();
    occupancy_.clear();
    output_.release();
    segment_out_.release();
    lights_.release();
    clips_.release();
    task_counters_.release();
    pass_params_.release();
    pass_samplers_.release();
    host_lights_.clear();
    host_lights_.shrink_to_fit();
    host_clips_.clear();
    host_clips_.shrink_to_fit();
  }

  void destroy_handles() noexcept {
    for (cudaEvent_t& e : events_) {
      if (e) VOLREN_CUDA_CHECK_NOTHROW(cudaEventDestroy(e));
      e = nullptr;
    }
    if (stream_) VOLREN_CUDA_CHECK_NOTHROW(cudaStreamDestroy(stream_));
    stream_ = nullptr;
  }

  /// Builds (on the GPU) the occupancy grid of every non-constant absorption
  /// volume whose version changed, and frees the grids no pass uses now.
  void update_occupancy(const detail::PreparedScene& scene) {
    if (!skip_empty_space_) return;
    std::map<std::uint64_t, bool> used;
    for (const detail::PreparedPass& p : scene.passes) {
      const Volume& a = core::skip_volume(*p.pass);
      if (a.is_constant()) continue;
      used[a.id()] = true;
      occupancy_[a.id()].build(a.id(), a.version(), cache_->array(a.id()), a.dims(), uniform_runs_,
                               stream_);
    }
    for (auto it = occupancy_.begin(); it != occupancy_.end();) {
      it = used.count(it->first) ? std::next(it) : occupancy_.erase(it);
    }
  }

  /// The non-constant volumes the integrator will sample, one entry per id
  /// with all its roles. Reflection, gradients and the illumination table are
  /// only sampled when the pass has reflected light (the table only in the table model).
  static std::vector<VolumeUse> collect_uses(const detail::PreparedScene& scene) {
    std::vector<VolumeUse> uses;
    std::map<std::uint64_t, std::size_t> index;
    auto add = [&](const Volume& v, const char* role, std::size_t pass) {
      if (v.is_constant()) return;
      auto [it, inserted] = index.emplace(v.id(), uses.size());
      if (inserted) {
        uses.push_back({&v, {}, "passes[" + std::to_string(pass) + "]." + role});
      }
      std::vector<std::string>& roles = uses[it->second].roles;
      if (std::find(roles.begin(), roles.end(), role) == roles.end()) roles.emplace_back(role);
    };
    for (std::size_t i = 0; i < scene.passes.size(); ++i) {
      const detail::PreparedPass& pp = scene.passes[i];
      const Pass& p = *pp.pass;
      add(*p.emission, "emission", i);
      add(*p.absorption, "absorption", i);
      if (!p.masks.empty()) {
        for (const Mask::Leaf& leaf : p.masks.front().mask.leaves()) add(leaf.volume, "mask", i);
      }
      if (!pp.params.illuminate) continue;
      add(p.reflection, "reflection", i);
      if (pp.params.precomputed_gradient) {
        add(*p.gradient_x, "gradient_x", i);
        add(*p.gradient_y, "gradient_y", i);
        add(*p.gradient_z, "gradient_z", i);
      }
      // The table is sampled only by the table model (core/shading.hpp).
      if (pp.params.shading == core::kShadingTable) add(*p.illumination, "illumination", i);
    }
    return uses;
  }

  /// `uses` and the B-spline coefficients of the cubic_bspline passes' E and A (computed on the
  /// host once per volume version, render/cubic_cache.hpp), which are uploaded like volumes.
  std::vector<VolumeUse> with_bspline_uses(const detail::PreparedScene& scene,
                                           std::vector<VolumeUse> uses) {
    std::map<std::uint64_t, bool> added;
    for (std::size_t i = 0; i < scene.passes.size(); ++i) {
      const Pass& p = *scene.passes[i].pass;
      if (p.interpolation != Interpolation::cubic_bspline) continue;
      for (const Volume* v : {&*p.emission, &*p.absorption}) {
        if (v->is_constant()) continue;
        const Volume& c = bspline_.coefficients_for(*v);
        if (added[c.id()]) continue;
        added[c.id()] = true;
        uses.push_back({&c, {"bspline_coefficients"},
                        "passes[" + std::to_string(i) + "].interpolation"});
      }
    }
    bspline_.drop_unused();
    return uses;
  }

  /// A role sampled with the pass's cubic filter: the coefficients' texture (B-spline) or the
  /// volume's own (Catmull-Rom), the volume's window applied after the sum.
  CubicRole cubic_role(const Volume& v, bool bspline) {
    CubicRole r;
    r.role = bspline && !v.is_constant() ? role(bspline_.coefficients_for(v, false)) : role(v);
    r.role.window = detail::sample_window_of(v);
    r.floor = core::cubic_floor(v.stats().negative == 0);
    if (v.is_constant()) r.role.value = core::apply_window(r.role.window, v.at(0, 0, 0));
    const Dims d = v.dims();
    r.nx = static_cast<int>(d.x);
    r.ny = static_cast<int>(d.y);
    r.nz = static_cast<int>(d.z);
    return r;
  }

  TextureRole role(const Volume& v) const {
    TextureRole r;
    r.window = detail::sample_window_of(v);
    if (v.is_constant()) {
      r.value = core::apply_window(r.window, v.at(0, 0, 0));
      r.is_constant = true;
    } else {
      r.texture = cache_->texture(v.id());
      r.scale = core::normalized_read_scale(v.type());
      r.is_constant = false;
    }
    return r;
  }

  TextureSampler make_sampler(const detail::PreparedPass& pp) {
    const Pass& p = *pp.pass;
    TextureSampler s;
    if (p.interpolation != Interpolation::trilinear) {
      const bool bspline = p.interpolation == Interpolation::cubic_bspline;
      s.interpolation = pp.params.interpolation;
      s.cubic_emission = cubic_role(*p.emission, bspline);
      s.cubic_absorption = cubic_role(*p.absorption, bspline);
    }
    s.emission = role(*p.emission);
    s.absorption = role(*p.absorption);
    s.absorption_is_emission = p.emission->id() == p.absorption->id();
    if (!p.masks.empty()) {
      const auto& leaves = p.masks.front().mask.leaves();
      for (std::size_t l = 0; l < leaves.size(); ++l) s.mask[l] = role(leaves[l].volume);
    }
    if (pp.params.illuminate) {
      s.reflection = role(p.reflection);
      if (pp.params.precomputed_gradient) {
        s.gradient[0] = role(*p.gradient_x);
        s.gradient[1] = role(*p.gradient_y);
        s.gradient[2] = role(*p.gradient_z);
      }
      if (pp.params.shading == core::kShadingTable) s.illumination = role(*p.illumination);
    }
    return s;
  }

  /// Points the sampler at the pass's transfer tables, uploading those not resident.
  void bind_transfer_tables(const Pass& p, TextureSampler& s) {
    if (p.colormap) {
      s.colormap = transfer_tables_.texture(p.colormap->content_hash(), p.colormap->table().data(),
                                            kTransferTableSize, 4, stream_);
    }
    if (p.opacity) {
      s.opacity = transfer_tables_.texture(p.opacity->content_hash(), p.opacity->table().data(),
                                           kTransferTableSize, 1, stream_);
    }
    if (p.gradient_opacity) {
      s.gradient_opacity = transfer_tables_.texture(p.gradient_opacity->content_hash(),
                                                    p.gradient_opacity->table().data(),
                                                    kTransferTableSize, 1, stream_);
    }
  }

  TransferTables transfer_tables_;                      ///< by content (transfer_tables.cuh)
  detail::BsplineCache bspline_;  ///< host coefficients of the cubic_bspline passes' E and A
  std::map<std::uint64_t, DeviceOccupancy> occupancy_;  ///< by id of core::skip_volume
  bool skip_empty_space_ = true;
  bool uniform_runs_ = false;  ///< closed-form runs through uniform cells (VOLREN_CUDA_UNIFORM_RUNS)
  int device_;
  std::string name_;
  int max_dimension_ = 0;
  cudaStream_t stream_ = nullptr;
  cudaEvent_t events_[4] = {nullptr, nullptr, nullptr, nullptr};
  std::unique_ptr<DeviceCache> cache_;
  DeviceBuffer<float4> output_;
  DeviceBuffer<float4> segment_out_;  ///< partial results of rays cut into segments
  int forced_segments_ = 0;           ///< VOLREN_CUDA_SEGMENTS; 0: segments_for() decides
  std::size_t segment_buffer_bytes_ = kSegmentBufferBytes;  ///< most for segment_out_
  DeviceBuffer<Light> lights_;
  DeviceBuffer<core::ClipSlab> clips_;        ///< every pass's clip slabs, pass after pass
  DeviceBuffer<unsigned int> task_counters_;  ///< one per kernel launch of a frame
  DeviceBuffer<core::PassParams> pass_params_;  ///< the combined march's passes
  DeviceBuffer<TextureSampler> pass_samplers_;
  int grid_skip_ = 1;                         ///< resident blocks of the kernel instances
  int grid_runs_ = 1;
  int grid_all_ = 1;
  int grid_mode_skip_ = 1;  ///< the same for the kernels of the other modes
  int grid_mode_all_ = 1;
  unsigned int tasks_per_launch_ = 0xffffffffu / 2;
  std::vector<Light> host_lights_;
  std::vector<core::ClipSlab> host_clips_;
  detail::CudaFrameTimings timings_;
};

}  // namespace
}  // namespace cuda

namespace detail {

int cuda_device_count() noexcept {
  int count = 0;
  if (cudaGetDeviceCount(&count) != cudaSuccess) {
    (void)cudaGetLastError();  // no driver or no device: not an error here
    return 0;
  }
  return count;
}

std::string cuda_device_name(int device) {
  cudaDeviceProp prop{};
  if (cudaGetDeviceProperties(&prop, device) != cudaSuccess) {
    (void)cudaGetLastError();
    return "";
  }
  return prop.name;
}

std::unique_ptr<BackendImpl> make_cuda_backend(int device) {
  const int count = cuda_device_count();
  if (device < 0 || device >= count) {
    throw Error(ErrorCategory::unsupported, "device",
                "CUDA device " + std::to_string(device) + " is not available (" +
                    std::to_string(count) + " usable CUDA device(s))");
  }
  return std::make_unique<cuda::CudaBackend>(device);
}

void cuda_fail_allocation_after(int successes) noexcept {
  cuda::g_allocations_before_fault.store(successes < 0 ? -1 : successes, std::memory_order_relaxed);
}

CudaFrameTimings cuda_frame_timings(const BackendImpl& backend) {
  const auto* cuda_backend = dynamic_cast<const cuda::CudaBackend*>(&backend);
  if (!cuda_backend) {
    throw Error(ErrorCategory::invalid_argument, "backend", "is not the CUDA backend");
  }
  return cuda_backend->timings();
}

}  // namespace detail
}  // namespace volren
