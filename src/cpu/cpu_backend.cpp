// The CPU backend: the shared integrator over image tiles on a thread pool.
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <string>
#include <thread>

#include "core/empty_space.hpp"
#include "core/integrator.hpp"
#include "core/sampler.hpp"
#include "cpu/thread_pool.hpp"
#include "render/backend.hpp"
#include "render/occupancy_grid.hpp"

namespace volren::detail {
namespace {

constexpr int kTile = 16;

/// Integrates the rays of pixels [x0, x1) x [y0, y1) and adds them to `out`.
template <class Sampler>
VOLREN_HD_INLINE void render_tile(const core::PassParams& params, const Sampler& sampler,
                                  const core::SkipWithRuns& iterator,
                                  const core::CameraParams& cam, int x0, int x1, int y0, int y1,
                                  Image& out) {
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const core::Rgba c =
          core::integrate_ray(params, sampler, core::camera_ray(cam, x, y), iterator);
      float* px = out.pixel(x, y);
      px[0] += c.r;
      px[1] += c.g;
      px[2] += c.b;
      px[3] += c.a;
    }
  }
}

template <class Sampler>
void render_tile_baseline(const core::PassParams& params, const Sampler& sampler,
                          const core::SkipWithRuns& iterator, const core::CameraParams& cam,
                          int x0, int x1, int y0, int y1, Image& out) {
  render_tile(params, sampler, iterator, cam, x0, x1, y0, y1, out);
}

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define VOLREN_CPU_X86_64_V3 1
/// The same loop compiled for x86-64-v3 (AVX2, FMA, BMI), chosen at run time
/// when the CPU has those: fused multiply-adds and wider min/max/convert
/// instructions make the integrator about 20 % faster (bench/RESULTS.md).
/// Results differ from the baseline build by float rounding only (contracted
/// a*b+c); on one machine they are the same for every thread count. (GCC
/// only; other compilers build the baseline loop alone.)
template <class Sampler>
__attribute__((target("arch=x86-64-v3"))) void render_tile_v3(
    const core::PassParams& params, const Sampler& sampler, const core::SkipWithRuns& iterator,
    const core::CameraParams& cam, int x0, int x1, int y0, int y1, Image& out) {
  render_tile(params, sampler, iterator, cam, x0, x1, y0, y1, out);
}

bool cpu_has_x86_64_v3() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
         __builtin_cpu_supports("bmi2") && __builtin_cpu_supports("movbe");
}
#endif

core::VolumeView view_of(const Volume& v) {
  const Dims d = v.dims();
  return {v.data(),
          v.type(),
          static_cast<int>(d.x),
          static_cast<int>(d.y),
          static_cast<int>(d.z),
          sample_window_of(v)};
}

template <class TE>
core::SoftwareSamplerT<TE> make_sampler(const Pass& pass) {
  core::SoftwareSamplerT<TE> s;
  const core::VolumeView e = view_of(*pass.emission);
  s.emission = {static_cast<const TE*>(e.data), e.nx, e.ny, e.nz, e.window};
  s.absorption = view_of(*pass.absorption);
  s.absorption_is_emission = pass.absorption->same_as(*pass.emission);
  s.reflection = view_of(pass.reflection);
  if (pass.has_precomputed_gradient()) {
    s.gradient[0] = view_of(*pass.gradient_x);
    s.gradient[1] = view_of(*pass.gradient_y);
    s.gradient[2] = view_of(*pass.gradient_z);
  }
  if (pass.illumination) s.illumination = view_of(*pass.illumination);
  s.transfer.n = kTransferTableSize;
  if (pass.colormap) s.transfer.colormap = pass.colormap->table().data();
  if (pass.opacity) s.transfer.opacity = pass.opacity->table().data();
  if (pass.gradient_opacity) s.transfer.gradient_opacity = pass.gradient_opacity->table().data();
  if (!pass.masks.empty()) {
    const auto& leaves = pass.masks.front().mask.leaves();
    for (std::size_t l = 0; l < leaves.size(); ++l) s.mask[l] = view_of(leaves[l].volume);
  }
  return s;
}

class CpuBackend final : public BackendImpl {
 public:
  explicit CpuBackend(int threads) : pool_(threads) {}

  Backend kind() const override { return Backend::cpu; }
  std::string device_name() const override {
    return "CPU (" + std::to_string(pool_.size()) + " threads)";
  }
  // Limited only by host memory; 65536 keeps width*height*16 bytes far from overflow.
  int max_image_dimension() const override { return 65536; }

  void render(const PreparedScene& scene, Image& out) override {
    std::fill(out.rgba.begin(), out.rgba.end(), 0.0f);
    std::map<std::uint64_t, core::OccupancyData> used;
    done_before_ = 0;
    for (const PreparedPass& pp : scene.passes) {
      core::PassParams params = pp.params;
      params.lights = pp.lights.data();
      const core::OccupancyData& occupancy = occupancy_for(*pp.pass->absorption, used);
      const core::UniformRuns runs = uniform_runs_
                                         ? core::uniform_runs_for(*pp.pass, params, core::kCellVoxels)
                                         : core::UniformRuns{};
      core::SkipWithRuns iterator =
          core::skip_with_runs(occupancy.view(), params.box_half, runs.emission,
                               runs.emission_constant, sample_window_of(*pp.pass->absorption));
      if (!core::transfer_keeps_empty_space(params.transfer)) iterator.skip_empty = false;
      switch (pp.pass->emission->type()) {
        case SampleType::float32:
          render_pass(scene, params, make_sampler<float>(*pp.pass), iterator, out);
          break;
        case SampleType::uint16:
          render_pass(scene, params, make_sampler<std::uint16_t>(*pp.pass), iterator, out);
          break;
        case SampleType::uint8:
          render_pass(scene, params, make_sampler<std::uint8_t>(*pp.pass), iterator, out);
          break;
      }
      done_before_ += static_cast<std::int64_t>(scene.width) * scene.height;
    }
    occupancy_ = std::move(used);  // keep the grids this frame used, drop the rest
  }

 private:
  /// Adds one pass to `out`, tile by tile.
  template <class Sampler>
  void render_pass(const PreparedScene& scene, const core::PassParams& params,
                   const Sampler& sampler, const core::SkipWithRuns& iterator, Image& out) {
    const int tiles_x = (scene.width + kTile - 1) / kTile;
    const int tiles_y = (scene.height + kTile - 1) / kTile;
    const core::CameraParams cam = scene.camera;
    // Progress is reported by the calling thread only, after each tile it renders, with the
    // pixels every thread has finished: the caller's callback needs no locking.
    const std::thread::id caller = std::this_thread::get_id();
    const std::int64_t total = static_cast<std::int64_t>(scene.width) * scene.height *
                               static_cast<std::int64_t>(scene.passes.size());
    std::atomic<std::int64_t> done{0};
    pool_.parallel_for(static_cast<std::size_t>(tiles_x) * tiles_y, [&](std::size_t tile) {
      const int x0 = static_cast<int>(tile % tiles_x) * kTile;
      const int y0 = static_cast<int>(tile / tiles_x) * kTile;
      const int x1 = std::min(x0 + kTile, scene.width);
      const int y1 = std::min(y0 + kTile, scene.height);
#if defined(VOLREN_CPU_X86_64_V3)
      if (use_v3_) {
        render_tile_v3(params, sampler, iterator, cam, x0, x1, y0, y1, out);
      } else {
        render_tile_baseline(params, sampler, iterator, cam, x0, x1, y0, y1, out);
      }
#else
      render_tile_baseline(params, sampler, iterator, cam, x0, x1, y0, y1, out);
#endif
      if (scene.progress != nullptr) {
        const std::int64_t pixels = static_cast<std::int64_t>(x1 - x0) * (y1 - y0);
        const std::int64_t now = done.fetch_add(pixels, std::memory_order_relaxed) + pixels;
        if (std::this_thread::get_id() == caller) (*scene.progress)({done_before_ + now, total});
      }
    });
  }

  /// The occupancy grid of `absorption` at its current version, built at most
  /// once per version and moved into `used`.
  const core::OccupancyData& occupancy_for(const Volume& absorption,
                                           std::map<std::uint64_t, core::OccupancyData>& used) {
    if (auto it = used.find(absorption.id()); it != used.end()) return it->second;
    auto cached = occupancy_.find(absorption.id());
    if (cached != occupancy_.end() && cached->second.volume_version == absorption.version()) {
      return used.emplace(absorption.id(), std::move(cached->second)).first->second;
    }
    auto run = [this](std::size_t n, const std::function<void(std::size_t)>& fn) {
      pool_.parallel_for(n, fn);
    };
    return used.emplace(absorption.id(), core::build_occupancy(absorption, run)).first->second;
  }

  cpu::ThreadPool pool_;
  std::int64_t done_before_ = 0;  ///< pixels of the passes already rendered in this call
#if defined(VOLREN_CPU_X86_64_V3)
  /// VOLREN_CPU_BASELINE=1 keeps the baseline x86-64 code (for measuring).
  bool use_v3_ = cpu_has_x86_64_v3() && std::getenv("VOLREN_CPU_BASELINE") == nullptr;
#endif
  std::map<std::uint64_t, core::OccupancyData> occupancy_;
  /// VOLREN_CPU_UNIFORM_RUNS=0 composites uniform cells sample by sample (for measuring).
  bool uniform_runs_ = [] {
    const char* env = std::getenv("VOLREN_CPU_UNIFORM_RUNS");
    return env == nullptr || std::string(env) != "0";
  }();
};

}  // namespace

std::unique_ptr<BackendImpl> make_cpu_backend(int threads) {
  return std::make_unique<CpuBackend>(threads);
}

}  // namespace volren::detail
