// CUDA backend benchmark over the SPEC §13 case study on the phantom (default
// 800x500x500 float, 800x500 image): per-frame times for unchanged volumes and
// for the fade with sub-box or full re-uploads, full-volume upload pageable vs
// pinned, the whole two-channel movie, the unchanged frames as a MIP and through a colormap,
// and the CPU backend as baseline.
// Results are recorded in bench/RESULTS.md and bench/history.md.
//
// Per-frame GPU times come from CUDA events the backend records on its stream
// (detail::cuda_frame_timings): upload (volumes and lights; it includes the
// host packing the GPU waits for), kernels, readback. "wall" is the host time
// of prepare_scene() + render(), i.e. what Renderer::render costs.
//
// The fade (frames 31-210 of 240): the emission data (E = A, as in the
// paper's scene) is multiplied by a factor going 1 -> 0.2 inside a mask, the
// half x < nx/2 of an ellipsoid filling the inner 70% of the box. The bench
// edits its own buffer (a borrowed volume) and calls mark_changed(box) with
// the mask's bounding box, or mark_changed() for a full re-upload.
#include <cuda_runtime.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include "cuda/cuda_backend.hpp"
#include "render/backend.hpp"
#include "render/prepare.hpp"
#include "volren/image_ops.hpp"
#include "volren/volren.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using volren::Dims;
using volren::Image;
using volren::Pass;
using volren::Volume;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

void check(cudaError_t err, const char* what) {
  if (err != cudaSuccess) {
    std::fprintf(stderr, "cuda_bench: %s: %s\n", what, cudaGetErrorString(err));
    std::exit(1);
  }
}

struct Options {
  Dims dims{800, 500, 500};
  int frames = 40;  ///< timed frames per mode, after warm-up
  int warmup = 3;
  int cpu_frames = 3;
  int movie_frames = 240;
  bool quick = false;
  float floor = 0.0f;  ///< raise every anatomy voxel to at least this (a background floor)
  bool big = false;    ///< only the 2048x2048x1024 uint16 memory check
  bool movie = true;   ///< time the whole two-channel movie
};

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "volren_cuda_bench: %s\n"
               "usage: volren_cuda_bench [--frames N] [--cpu-frames N] [--size X Y Z] [--quick]\n"
               "  --frames N      timed frames per mode after 3 warm-up frames (default 40)\n"
               "  --cpu-frames N  CPU backend baseline frames (default 3; 0 = skip)\n"
               "  --size X Y Z    phantom dims (default 800 500 500); image is 800*X/800 wide\n"
               "  --quick         200x125x125, 5 frames, 24-frame movie (a smoke test)\n"
               "  --floor F       every anatomy voxel >= F (no exactly empty space left)\n"
               "  --big           only: render a 2048x2048x1024 uint16 volume, report memory\n"
               "  --no-movie      skip the whole-movie timing (for quick variant runs)\n",
               why);
  std::exit(2);
}

long parse_int(const char* text, long lo, long hi) {
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || v < lo || v > hi) usage("bad number");
  return v;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    auto need = [&](int n) {
      if (i + n >= argc) usage("missing value");
    };
    if (a == "--frames") {
      need(1);
      o.frames = static_cast<int>(parse_int(argv[++i], 1, 100000));
    } else if (a == "--cpu-frames") {
      need(1);
      o.cpu_frames = static_cast<int>(parse_int(argv[++i], 0, 1000));
    } else if (a == "--size") {
      need(3);
      o.dims.x = static_cast<std::size_t>(parse_int(argv[++i], 8, 16384));
      o.dims.y = static_cast<std::size_t>(parse_int(argv[++i], 8, 16384));
      o.dims.z = static_cast<std::size_t>(parse_int(argv[++i], 8, 16384));
    } else if (a == "--quick") {
      o.quick = true;
    } else if (a == "--big") {
      o.big = true;
    } else if (a == "--no-movie") {
      o.movie = false;
    } else if (a == "--floor") {
      need(1);
      o.floor = std::strtof(argv[++i], nullptr);
      if (!(o.floor >= 0.0f && o.floor <= 1.0f)) usage("--floor must be in [0, 1]");
    } else {
      usage(("unknown argument " + std::string(a)).c_str());
    }
  }
  if (o.quick) {
    o.dims = {200, 125, 125};
    o.frames = 5;
    o.warmup = 1;
    o.cpu_frames = std::min(o.cpu_frames, 1);
    o.movie_frames = 24;
  }
  return o;
}

/// Movie frame f (1-based) of M: SPEC §13 path, 1200 degrees about y in total.
volren::Camera movie_camera(int f, int movie_frames) {
  volren::Camera c;
  c.focal_length = 3.0f;
  c.distance = 6.0f;
  c.rotate(90, 0, 0).rotate(-15, 15, 15).rotate(0, 1200.0 * (f - 1) / movie_frames, 0);
  return c;
}

/// The fade mask: per (y, z) row of its bounding box, the x range inside it.
class FadeMask {
 public:
  explicit FadeMask(Dims n) : n_(n) {
    auto lo = [](std::size_t m) { return static_cast<std::size_t>(std::floor(0.15 * m)); };
    auto hi = [](std::size_t m) { return static_cast<std::size_t>(std::ceil(0.85 * m)); };
    box_.origin = {lo(n.x), lo(n.y), lo(n.z)};
    box_.extent = {n.x / 2 - box_.origin.x, hi(n.y) - box_.origin.y, hi(n.z) - box_.origin.z};
    rows_.resize(box_.extent.y * box_.extent.z, {0, 0});
    for (std::size_t z = 0; z < box_.extent.z; ++z) {
      for (std::size_t y = 0; y < box_.extent.y; ++y) {
        const double qy = (box_.origin.y + y + 0.5) / n.y - 0.5;
        const double qz = (box_.origin.z + z + 0.5) / n.z - 0.5;
        const double r2 = 1.0 - (qy * qy + qz * qz) / (0.35 * 0.35);
        if (r2 <= 0.0) continue;
        const double half = 0.35 * std::sqrt(r2);
        // voxel centres (x + 0.5)/nx in [0.5 - half, min(0.5 + half, 0.5))
        const double x0 = std::max(0.0, std::ceil((0.5 - half) * n.x - 0.5));
        const std::size_t xa = static_cast<std::size_t>(x0);
        rows_[y + box_.extent.y * z] = {std::max(xa, box_.origin.x), n.x / 2};
      }
    }
  }
  const volren::Box& box() const { return box_; }

  /// The region as a uint8 volume (255 inside), for a Mask: the fade then
  /// changes no volume data at all.
  Volume region() const {
    std::vector<std::uint8_t> v(n_.count(), 0);
    for (std::size_t z = 0; z < box_.extent.z; ++z)
      for (std::size_t y = 0; y < box_.extent.y; ++y) {
        const auto [xa, xb] = rows_[y + box_.extent.y * z];
        const std::size_t base = ((box_.origin.z + z) * n_.y + box_.origin.y + y) * n_.x;
        for (std::size_t x = xa; x < xb; ++x) v[base + x] = 255;
      }
    return Volume::from_vector(n_, std::move(v));
  }

  /// data = orig * factor inside the mask (threads over z).
  void apply(const float* orig, float* data, float factor) const {
    const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
    auto work = [&](std::size_t z0, std::size_t z1) {
      for (std::size_t z = z0; z < z1; ++z)
        for (std::size_t y = 0; y < box_.extent.y; ++y) {
          const auto [xa, xb] = rows_[y + box_.extent.y * z];
          const std::size_t base = ((box_.origin.z + z) * n_.y + box_.origin.y + y) * n_.x;
          for (std::size_t x = xa; x < xb; ++x) data[base + x] = orig[base + x] * factor;
        }
    };
    std::vector<std::thread> pool;
    const std::size_t per = (box_.extent.z + threads - 1) / threads;
    for (unsigned t = 0; t < threads; ++t) {
      const std::size_t z0 = std::min(box_.extent.z, t * per),
                        z1 = std::min(box_.extent.z, (t + 1) * per);
      if (z0 < z1) pool.emplace_back(work, z0, z1);
    }
    for (auto& th : pool) th.join();
  }

 private:
  Dims n_;
  volren::Box box_;
  std::vector<std::pair<std::size_t, std::size_t>> rows_;
};

struct FrameSample {
  volren::detail::CudaFrameTimings gpu;
  double wall_ms = 0.0;  ///< prepare + render
  double edit_ms = 0.0;  ///< the bench's own data edit (not the renderer's)
  double upload_mb = 0.0;
};

struct ModeResult {
  std::string name;
  std::vector<FrameSample> samples;
  double med(double FrameSample::*m) const {
    std::vector<double> v;
    for (const auto& s : samples) v.push_back(s.*m);
    return median(v);
  }
  double med_gpu(float volren::detail::CudaFrameTimings::*m) const {
    std::vector<double> v;
    for (const auto& s : samples) v.push_back(s.gpu.*m);
    return median(v);
  }
};

/// Device memory the renderer holds after a frame: its volumes, its buffers
/// (output, lights, task counters, occupancy grids, staging) and the total per
/// voxel of `voxels` (the scene's main volume).
void print_memory(const char* mode, const volren::MemoryReport& r, std::size_t voxels) {
  std::size_t volume_bytes = 0;
  for (const volren::ResidentVolume& v : r.volumes) volume_bytes += v.bytes;
  std::printf(
      "device memory %s: %zu volumes %.1f MB, buffers %.1f MB, total %.1f MB = %.3f bytes per "
      "voxel of %s voxels; device free %.1f of %.1f GB\n",
      mode, r.volumes.size(), volume_bytes / 1e6, r.buffer_bytes / 1e6, r.resident_bytes / 1e6,
      static_cast<double>(r.resident_bytes) / static_cast<double>(voxels),
      std::to_string(voxels).c_str(), r.device_free_bytes / 1e9, r.device_total_bytes / 1e9);
}

class Bench {
 public:
  explicit Bench(const Options& o) : o_(o), backend_(volren::detail::make_cuda_backend(0)) {
    width_ = static_cast<int>(std::lround(800.0 * o.dims.x / 800.0));
    height_ = static_cast<int>(std::lround(500.0 * o.dims.x / 800.0));
  }

  FrameSample render(const std::vector<Pass>& passes, const volren::Camera& cam, Image& img) {
    const std::uint64_t before = backend_->memory_report().upload_bytes;
    FrameSample s;
    const auto t0 = Clock::now();
    const volren::detail::PreparedScene scene = volren::detail::prepare_scene(
        passes, cam, width_, height_, backend_->max_image_dimension(), [](volren::Warning) {});
    if (img.width != width_ || img.height != height_) img = Image(width_, height_);
    backend_->render(scene, img);
    s.wall_ms = ms_since(t0);
    s.gpu = volren::detail::cuda_frame_timings(*backend_);
    s.upload_mb = (backend_->memory_report().upload_bytes - before) / 1e6;
    return s;
  }

  volren::detail::BackendImpl& backend() { return *backend_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  Options o_;
  std::unique_ptr<volren::detail::BackendImpl> backend_;
  int width_ = 0, height_ = 0;
};

bool plausible(const Image& img) {
  bool lit = false;
  for (float v : img.rgba) {
    if (!std::isfinite(v)) return false;
    lit = lit || v > 0.0f;
  }
  return lit;
}

double relative_l2(const Image& a, const Image& b) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < a.rgba.size(); ++i) {
    const double d = static_cast<double>(a.rgba[i]) - b.rgba[i];
    num += d * d;
    den += static_cast<double>(b.rgba[i]) * b.rgba[i];
  }
  return den > 0 ? std::sqrt(num / den) : std::sqrt(num);
}

struct UploadResult {
  double pageable_ms = 0.0, pinned_ms = 0.0;
};

/// Raw cudaMemcpy3D of the whole volume into a 3-D array, from pageable and
/// from pinned host memory (median of 5 each).
UploadResult time_raw_uploads(const float* src, Dims n) {
  const std::size_t bytes = n.count() * sizeof(float);
  cudaArray_t array = nullptr;
  const cudaChannelFormatDesc desc = cudaCreateChannelDesc<float>();
  check(cudaMalloc3DArray(&array, &desc, make_cudaExtent(n.x, n.y, n.z)), "cudaMalloc3DArray");
  void* pinned = nullptr;
  check(cudaHostAlloc(&pinned, bytes, cudaHostAllocDefault), "cudaHostAlloc");
  std::memcpy(pinned, src, bytes);
  cudaEvent_t e0, e1;
  check(cudaEventCreate(&e0), "cudaEventCreate");
  check(cudaEventCreate(&e1), "cudaEventCreate");
  auto time_from = [&](const void* host) {
    std::vector<double> v;
    for (int rep = 0; rep < 6; ++rep) {
      cudaMemcpy3DParms p{};
      p.srcPtr = make_cudaPitchedPtr(const_cast<void*>(host), n.x * sizeof(float), n.x, n.y);
      p.dstArray = array;
      p.extent = make_cudaExtent(n.x, n.y, n.z);
      p.kind = cudaMemcpyHostToDevice;
      check(cudaEventRecord(e0, nullptr), "cudaEventRecord");
      check(cudaMemcpy3D(&p), "cudaMemcpy3D");
      check(cudaEventRecord(e1, nullptr), "cudaEventRecord");
      check(cudaEventSynchronize(e1), "cudaEventSynchronize");
      float ms = 0.0f;
      check(cudaEventElapsedTime(&ms, e0, e1), "cudaEventElapsedTime");
      if (rep > 0) v.push_back(ms);  // the first copy pays for page faults / TLB setup
    }
    return median(v);
  };
  UploadResult r;
  r.pageable_ms = time_from(src);
  r.pinned_ms = time_from(pinned);
  check(cudaEventDestroy(e0), "cudaEventDestroy");
  check(cudaEventDestroy(e1), "cudaEventDestroy");
  check(cudaFreeHost(pinned), "cudaFreeHost");
  check(cudaFreeArray(array), "cudaFreeArray");
  return r;
}

std::string dims_text(const Dims& d) {
  return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
}

/// One channel at the SPEC §13 settings: E = A = `v`, Rf = constant 1, the
/// illumination table `hg`, one white light at (0, 15, -15), tau = 0.95.
Pass spec13_pass(const Volume& v, const Volume& hg, volren::Vec3 element_size, volren::Vec3 color) {
  Pass p;
  p.emission = v;
  p.absorption = v;
  p.reflection = Volume::constant(1.0f);
  p.illumination = hg;
  p.lights = {{{0.0f, 15.0f, -15.0f}, {1.0f, 1.0f, 1.0f}}};
  p.opacity_threshold = 0.95f;
  p.element_size = element_size;
  p.color = color;
  return p;
}

/// The memory check: the default mode must fit a 2048x2048x1024 uint16
/// volume (8.6 GB) on an 80 GB card. Renders three frames of a soft ball of
/// that size (E = A, on-the-fly gradient, the SPEC §13 settings otherwise) at
/// 800x500 and reports the device memory the renderer holds.
int run_big() {
  const Dims n{2048, 2048, 1024};
  auto t0 = Clock::now();
  std::vector<std::uint16_t> data(n.count());
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      for (std::size_t z = t; z < n.z; z += threads) {
        for (std::size_t y = 0; y < n.y; ++y) {
          std::uint16_t* row = data.data() + (z * n.y + y) * n.x;
          for (std::size_t x = 0; x < n.x; ++x) {
            const double u = (x + 0.5) / n.x - 0.5, v = (y + 0.5) / n.y - 0.5,
                         w = (z + 0.5) / n.z - 0.5;
            const double r = 2.0 * std::sqrt(u * u + v * v + w * w);  // 1 on the inscribed ball
            row[x] =
                static_cast<std::uint16_t>(std::lround(65535.0 * std::max(0.0, 1.0 - r) * 0.05));
          }
        }
      }
    });
  }
  for (std::thread& t : pool) t.join();
  const Volume ball = Volume::from_vector(n, std::move(data));
  std::printf("uint16 volume %s (%.1f GB) made in %.2f s\n", dims_text(n).c_str(),
              ball.bytes() / 1e9, ms_since(t0) / 1e3);
  Pass p = spec13_pass(ball, volren::henyey_greenstein(64, 0.8f), {1.0f, 1.0f, 1.0f}, {1, 1, 1});
  p.factors = {30.0f, 30.0f, 1.0f};
  auto backend = volren::detail::make_cuda_backend(0);
  Image img(800, 500);
  for (int f = 1; f <= 3; ++f) {
    const auto f0 = Clock::now();
    const std::vector<Pass> passes = {p};
    const volren::detail::PreparedScene scene =
        volren::detail::prepare_scene(passes, movie_camera(f, 240), 800, 500,
                                      backend->max_image_dimension(), [](volren::Warning) {});
    backend->render(scene, img);
    const volren::detail::CudaFrameTimings g = volren::detail::cuda_frame_timings(*backend);
    std::printf("frame %d: wall %.1f ms, kernel %.2f ms, upload %.1f ms\n", f, ms_since(f0),
                g.render_ms, g.upload_ms);
  }
  print_memory("(2048x2048x1024 uint16)", backend->memory_report(), n.count());
  if (!plausible(img)) {
    std::fprintf(stderr, "the image is empty or not finite\n");
    return 1;
  }
  return 0;
}

int run(const Options& o) {
  if (volren::detail::cuda_device_count() == 0) {
    std::fprintf(stderr, "volren_cuda_bench: no CUDA device; skipping\n");
    return 77;
  }
  cudaDeviceProp prop{};
  check(cudaGetDeviceProperties(&prop, 0), "cudaGetDeviceProperties");
  int driver = 0, runtime = 0;
  check(cudaDriverGetVersion(&driver), "cudaDriverGetVersion");
  check(cudaRuntimeGetVersion(&runtime), "cudaRuntimeGetVersion");
  std::printf("device: %s, %d SMs, %.1f GiB, compute capability %d.%d, driver %d, runtime %d\n",
              prop.name, prop.multiProcessorCount, prop.totalGlobalMem / 1073741824.0, prop.major,
              prop.minor, driver, runtime);

  if (o.big) return run_big();

  auto t0 = Clock::now();
  volren::PhantomOptions po;
  po.dims = o.dims;
  const volren::Phantom phantom = volren::make_phantom(po);
  std::printf("phantom %s generated in %.2f s\n", dims_text(o.dims).c_str(), ms_since(t0) / 1e3);

  const Dims n = o.dims;
  const auto orig = phantom.anatomy.view<float>();
  std::vector<float> data(orig.begin(), orig.end());
  if (o.floor > 0.0f) {
    for (float& v : data) v = std::max(v, o.floor);
    std::printf("background floor: every anatomy voxel >= %g\n", o.floor);
  }
  Volume brain = Volume::borrow<float>(n, data.data(), data.size());
  const volren::Volume hg = volren::henyey_greenstein(64, 0.8f);
  auto channel = [&](const Volume& v, volren::Vec3 color) {
    return spec13_pass(v, hg, phantom.element_size_um, color);
  };
  const std::vector<Pass> anatomy = {channel(brain, {1, 1, 1})};
  const std::vector<Pass> both = {channel(brain, {1, 1, 1}),
                                  channel(phantom.expression, {0.2f, 1.0f, 0.3f})};
  const FadeMask mask(n);
  const volren::Box& box = mask.box();
  const std::size_t box_bytes = box.extent.x * box.extent.y * box.extent.z * sizeof(float);
  std::printf("fade box origin %s extent %s: %.1f MB of %.1f MB\n", dims_text(box.origin).c_str(),
              dims_text(box.extent).c_str(), box_bytes / 1e6, brain.bytes() / 1e6);

  Bench bench(o);
  std::printf("image %dx%d, %d timed frames per mode after %d warm-up\n", bench.width(),
              bench.height(), o.frames, o.warmup);
  const int M = o.movie_frames;
  const int fade_first = M / 8 + 1, fade_last = M - M / 8;  // 31..210 of 240
  auto fade_factor = [&](int f) {
    if (f < fade_first) return 1.0f;
    if (f > fade_last) return 0.2f;
    return 1.0f - 0.8f * static_cast<float>(f - fade_first + 1) / (fade_last - fade_first + 1);
  };

  Image img;
  // (a) unchanged volumes, the rotation of frames 1..
  ModeResult a{"(a) unchanged volumes", {}};
  for (int i = 0; i < o.warmup + o.frames; ++i) {
    const FrameSample s = bench.render(anatomy, movie_camera(1 + i % M, M), img);
    if (i == 0) {
      std::printf("first frame (uploads %.1f MB): %.1f ms wall, GPU upload %.1f ms\n", s.upload_mb,
                  s.wall_ms, s.gpu.upload_ms);
      if (!plausible(img)) {
        std::fprintf(stderr, "the image is empty or not finite\n");
        return 1;
      }
    }
    if (i >= o.warmup) a.samples.push_back(s);
  }
  print_memory("(a)", bench.backend().memory_report(), n.count());

  // (e), (f): the frames of (a) as a maximum intensity projection and composited through the
  // viridis colormap (docs/modes.md, docs/transfer.md); nothing is uploaded after the first.
  auto variant = [&](const char* name, const std::function<void(Pass&)>& edit) {
    std::vector<Pass> passes = anatomy;
    edit(passes[0]);
    ModeResult r{name, {}};
    for (int i = 0; i < o.warmup + o.frames; ++i) {
      FrameSample s = bench.render(passes, movie_camera(1 + i % M, M), img);
      if (i >= o.warmup) r.samples.push_back(s);
    }
    return std::make_pair(r, passes);
  };
  const auto [mip, mip_passes] =
      variant("(e) MIP", [](Pass& p) { p.mode = volren::RenderMode::mip; });
  const auto [cmap, colormap_passes] = variant(
      "(f) colormap viridis", [](Pass& p) { p.colormap = volren::Colormap::named("viridis"); });

  // (b), (c): the fade section with sub-box or whole-volume change records.
  auto fade_mode = [&](const char* name, bool sub_box, Image& last) {
    ModeResult r{name, {}};
    std::memcpy(data.data(), orig.data(), brain.bytes());
    brain.mark_changed();
    (void)bench.render(anatomy, movie_camera(fade_first, M), img);
    for (int i = 0; i < o.warmup + o.frames; ++i) {
      const int f = fade_first + i % (fade_last - fade_first + 1);
      const auto e0 = Clock::now();
      mask.apply(orig.data(), data.data(), fade_factor(f));
      if (sub_box) {
        brain.mark_changed(box);
      } else {
        brain.mark_changed();
      }
      const double edit_ms = ms_since(e0);
      FrameSample s = bench.render(anatomy, movie_camera(f, M), img);
      s.edit_ms = edit_ms;
      if (i >= o.warmup) r.samples.push_back(s);
    }
    last = img;
    return r;
  };
  Image last_b, last_c;
  const ModeResult b = fade_mode("(b) fade, sub-box updates", true, last_b);
  const ModeResult c = fade_mode("(c) fade, full re-uploads", false, last_c);
  // (d) the fade as a mask evaluated per sample (Pass::masks): factors change,
  // volume data does not, so nothing is uploaded per frame.
  std::memcpy(data.data(), orig.data(), brain.bytes());
  brain.mark_changed();
  const Volume region = mask.region();
  ModeResult d{"(d) fade, mask factors", {}};
  for (int i = 0; i < o.warmup + o.frames; ++i) {
    const int f = fade_first + i % (fade_last - fade_first + 1);
    std::vector<Pass> masked = anatomy;
    masked[0].masks.push_back({volren::Mask::threshold(region, 0.5f),
                               volren::Factors{fade_factor(f), fade_factor(f), 1.0f}});
    FrameSample s = bench.render(masked, movie_camera(f, M), img);
    if (i >= o.warmup) d.samples.push_back(s);
  }
  print_memory("(d)", bench.backend().memory_report(), n.count());
  const bool fade_identical = last_b.rgba == last_c.rgba;
  std::printf("fade: last sub-box frame and last full-upload frame identical: %s\n",
              fade_identical ? "yes" : "NO");

  // Whole movie: two channels, all frames rendered and read back, then the
  // SPEC §13 post-processing (normalize as a sequence, sqrt, complement).
  double edit_total = 0.0, movie_render_ms = 0.0, post_ms = 0.0, movie_ms = 0.0;
  bool movie_ok = true;
  if (o.movie) {
    std::memcpy(data.data(), orig.data(), brain.bytes());
    brain.mark_changed();
    bench.backend().release();  // the movie starts with nothing resident
    std::vector<Image> frames(M);
    const auto m0 = Clock::now();
    for (int f = 1; f <= M; ++f) {
      if (f >= fade_first && f <= fade_last) {
        const auto e0 = Clock::now();
        mask.apply(orig.data(), data.data(), fade_factor(f));
        brain.mark_changed(box);
        edit_total += ms_since(e0);
      }
      (void)bench.render(both, movie_camera(f, M), frames[f - 1]);
    }
    movie_render_ms = ms_since(m0);
    const auto p0 = Clock::now();
    std::vector<Image> movie = volren::normalize_sequence(std::move(frames));
    for (Image& im : movie) im = volren::complement(volren::apply_gamma(std::move(im), 0.5));
    post_ms = ms_since(p0);
    movie_ms = ms_since(m0);
    movie_ok = std::all_of(movie.begin(), movie.end(), [](const Image& im) {
      return std::all_of(im.rgba.begin(), im.rgba.end(), [](float v) { return std::isfinite(v); });
    });
  }

  // Raw upload bandwidth (the backend is idle; its volumes stay resident).
  const UploadResult up = time_raw_uploads(orig.data(), n);

  // CPU backend at the same settings: unchanged volumes, frames 1...
  std::vector<double> cpu_ms;
  double cpu_err = -1.0, mip_err = -1.0, colormap_err = -1.0;
  int cpu_threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (o.cpu_frames > 0) {
    std::memcpy(data.data(), orig.data(), brain.bytes());
    brain.mark_changed();
    auto cpu = volren::detail::make_cpu_backend(0);
    Image cimg(bench.width(), bench.height());
    for (int i = 0; i < o.cpu_frames; ++i) {
      const auto c0 = Clock::now();
      const auto scene = volren::detail::prepare_scene(
          anatomy, movie_camera(1 + i, M), bench.width(), bench.height(),
          cpu->max_image_dimension(), [](volren::Warning) {});
      cpu->render(scene, cimg);
      cpu_ms.push_back(ms_since(c0));
      std::printf("CPU frame %d: %.0f ms\n", i + 1, cpu_ms.back());
      if (i == 0) {
        Image g;
        (void)bench.render(anatomy, movie_camera(1, M), g);
        cpu_err = relative_l2(g, cimg);
      }
    }
    // One frame of (e) and (f) on both backends.
    for (const auto& [passes, err] :
         {std::pair{&mip_passes, &mip_err}, std::pair{&colormap_passes, &colormap_err}}) {
      const auto scene =
          volren::detail::prepare_scene(*passes, movie_camera(1, M), bench.width(), bench.height(),
                                        cpu->max_image_dimension(), [](volren::Warning) {});
      cpu->render(scene, cimg);
      Image g;
      (void)bench.render(*passes, movie_camera(1, M), g);
      *err = relative_l2(g, cimg);
    }
    std::printf("CPU backend: %s\n", cpu->device_name().c_str());
  }

  // ---- table
  std::printf("\nvolren CUDA backend on %s; phantom %s float, image %dx%d, SPEC §13 settings\n",
              prop.name, dims_text(n).c_str(), bench.width(), bench.height());
  std::printf("%-28s %9s %9s %9s %9s %9s %9s %9s\n", "mode (median of frames)", "kernel", "upload",
              "readback", "GPU frame", "wall", "edit", "MB up");
  for (const ModeResult* m : {static_cast<const ModeResult*>(&a), &b, &c,
                              static_cast<const ModeResult*>(&d), &mip, &cmap}) {
    std::printf("%-28s %9.2f %9.2f %9.2f %9.2f %9.2f %9.2f %9.1f\n", m->name.c_str(),
                m->med_gpu(&volren::detail::CudaFrameTimings::render_ms),
                m->med_gpu(&volren::detail::CudaFrameTimings::upload_ms),
                m->med_gpu(&volren::detail::CudaFrameTimings::readback_ms),
                m->med_gpu(&volren::detail::CudaFrameTimings::total_ms),
                m->med(&FrameSample::wall_ms), m->med(&FrameSample::edit_ms),
                m->med(&FrameSample::upload_mb));
  }
  std::printf(
      "(ms; GPU frame = upload + kernel + readback by CUDA events; wall = prepare_scene + "
      "render on the host; edit = the bench's own fade edit, not part of the frame)\n");
  const double gb = n.count() * sizeof(float) / 1e9;
  std::printf(
      "full-volume upload %.0f MB: pageable cudaMemcpy3D %.1f ms (%.1f GB/s), pinned %.1f ms "
      "(%.1f GB/s), volren staged (c) %.1f ms\n",
      gb * 1e3, up.pageable_ms, gb / (up.pageable_ms * 1e-3), up.pinned_ms,
      gb / (up.pinned_ms * 1e-3), c.med_gpu(&volren::detail::CudaFrameTimings::upload_ms));
  if (o.movie) {
    std::printf(
        "movie %d frames x 2 channels: %.2f s total (render+readback %.2f s incl. fade edits "
        "%.2f s, post-processing %.2f s), %.1f ms/frame; finite: %s\n",
        M, movie_ms / 1e3, movie_render_ms / 1e3, edit_total / 1e3, post_ms / 1e3,
        movie_render_ms / M, movie_ok ? "yes" : "NO");
  }
  if (!cpu_ms.empty()) {
    std::printf(
        "CPU backend (%d threads) same settings, (a) frames: median %.0f ms/frame over %zu "
        "frames; CUDA vs CPU relative L2 %.2e\n",
        cpu_threads, median(cpu_ms), cpu_ms.size(), cpu_err);
    std::printf("CUDA vs CPU relative L2, frame 1: (e) MIP %.2e, (f) colormap %.2e\n", mip_err,
                colormap_err);
  }
  std::printf("fade sub-box vs full-upload images identical: %s\n", fade_identical ? "yes" : "NO");
  const auto within = [](double err) { return err < 1e-2; };  // SPEC §11 (-1: not measured)
  return (fade_identical && movie_ok && within(cpu_err) && within(mip_err) && within(colormap_err))
             ? 0
             : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "volren_cuda_bench: %s\n", e.what());
    return 1;
  }
}
