// The CPU backend: the shared integrator over image tiles on a thread pool.
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "core/combine.hpp"
#include "core/empty_space.hpp"
#include "core/integrator.hpp"
#include "core/interpolation.hpp"
#include "core/render_mode.hpp"
#include "core/sampler.hpp"
#include "cpu/thread_pool.hpp"
#include "render/backend.hpp"
#include "render/cubic_cache.hpp"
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
          core::integrate_pass(params, sampler, core::camera_ray(cam, x, y), iterator);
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

/// The sampler of a pass with a cubic interpolation (core/interpolation.hpp): E and A through
/// their B-spline coefficients (from `cache`) or, for Catmull-Rom, their voxels.
core::CubicSoftwareSampler make_cubic_sampler(const Pass& pass, BsplineCache& cache) {
  core::CubicSoftwareSampler s;
  static_cast<core::SoftwareSamplerT<float>&>(s) = make_sampler<float>(pass);
  s.emission = {};  // (the cubic views below replace it)
  const bool bspline = pass.interpolation == Interpolation::cubic_bspline;
  s.kind = bspline ? core::kInterpBspline : core::kInterpCatmullRom;
  auto cubic_view = [&](const Volume& v) {
    core::VolumeView view = view_of(bspline ? cache.coefficients_for(v) : v);
    view.window = sample_window_of(v);  // the volume's window, after the cubic sum
    return view;
  };
  s.cubic_emission = cubic_view(*pass.emission);
  s.cubic_absorption = s.absorption_is_emission ? s.cubic_emission : cubic_view(*pass.absorption);
  s.emission_floor = core::cubic_floor(pass.emission->stats().negative == 0);
  s.absorption_floor = core::cubic_floor(pass.absorption->stats().negative == 0);
  return s;
}

/// A pass's sampler with its emission type chosen at run time (the combined march takes passes
/// of any types together); the one for `type` is used.
struct AnySampler {
  SampleType type = SampleType::float32;
  core::SoftwareSamplerT<float> f32;
  core::SoftwareSamplerT<std::uint16_t> u16;
  core::SoftwareSamplerT<std::uint8_t> u8;
  bool cubic = false;  ///< a cubic interpolation: `cubic_sampler` is used, whatever the type
  core::CubicSoftwareSampler cubic_sampler;
};

AnySampler make_any_sampler(const Pass& pass, BsplineCache& cache) {
  AnySampler s;
  s.type = pass.emission->type();
  if (pass.interpolation != Interpolation::trilinear) {
    s.cubic = true;
    s.cubic_sampler = make_cubic_sampler(pass, cache);
    return s;
  }
  switch (s.type) {
    case SampleType::uint16:
      s.u16 = make_sampler<std::uint16_t>(pass);
      break;
    case SampleType::uint8:
      s.u8 = make_sampler<std::uint8_t>(pass);
      break;
    case SampleType::float32:
      s.f32 = make_sampler<float>(pass);
      break;
  }
  return s;
}

/// The pass set of core::integrate_combined over host samplers of any types. (A switch, not
/// std::visit, so that everything inlines into the x86-64-v3 tile loop.)
struct CpuPassSet {
  const core::PassParams* params_of = nullptr;
  const AnySampler* samplers = nullptr;
  int passes = 0;

  VOLREN_HD_INLINE int count() const { return passes; }
  VOLREN_HD_INLINE const core::PassParams& params(int i) const { return params_of[i]; }
  VOLREN_HD_INLINE bool sample(int i, Vec3 p, Vec3 q, Vec3 eye, float& a, Vec3& s) const {
    const AnySampler& S = samplers[i];
    if (S.cubic) return core::absorption_and_colour(params_of[i], S.cubic_sampler, p, q, eye, a, s);
    switch (S.type) {
      case SampleType::uint16:
        return core::absorption_and_colour(params_of[i], S.u16, p, q, eye, a, s);
      case SampleType::uint8:
        return core::absorption_and_colour(params_of[i], S.u8, p, q, eye, a, s);
      case SampleType::float32:
      default:
        return core::absorption_and_colour(params_of[i], S.f32, p, q, eye, a, s);
    }
  }
};

/// The combined march (docs/combine.md) for pixels [x0, x1) x [y0, y1), written into `out`.
VOLREN_HD_INLINE void render_combined_tile(const core::CombinedParams& combined,
                                           const CpuPassSet& set, const core::CameraParams& cam,
                                           int x0, int x1, int y0, int y1, Image& out) {
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const core::Rgba c = core::integrate_combined(combined, set, core::camera_ray(cam, x, y));
      float* px = out.pixel(x, y);
      px[0] = c.r;
      px[1] = c.g;
      px[2] = c.b;
      px[3] = c.a;
    }
  }
}

void render_combined_tile_baseline(const core::CombinedParams& combined, const CpuPassSet& set,
                                   const core::CameraParams& cam, int x0, int x1, int y0, int y1,
                                   Image& out) {
  render_combined_tile(combined, set, cam, x0, x1, y0, y1, out);
}

#if defined(VOLREN_CPU_X86_64_V3)
/// The same for x86-64-v3, as render_tile_v3: a single pass combined gives what it gives alone.
__attribute__((target("arch=x86-64-v3"))) void render_combined_tile_v3(
    const core::CombinedParams& combined, const CpuPassSet& set, const core::CameraParams& cam,
    int x0, int x1, int y0, int y1, Image& out) {
  render_combined_tile(combined, set, cam, x0, x1, y0, y1, out);
}
#endif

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
    done_before_ = 0;
    if (scene.combine == PassCombine::composite) {
      render_combined(scene, out);
      return;
    }
    std::map<std::uint64_t, core::OccupancyData> used;
    for (const PreparedPass& pp : scene.passes) {
      core::PassParams params = pp.params;
      params.lights = pp.lights.data();
      params.clips = pp.clips.data();
      // The composite skips cells of A that are all 0, the other modes cells of E.
      const Volume& skipped = core::skip_volume(*pp.pass);
      const core::OccupancyData& occupancy = occupancy_for(skipped, used);
      const core::UniformRuns runs =
          uniform_runs_ && pp.pass->mode == RenderMode::composite
              ? core::uniform_runs_for(*pp.pass, params, core::kCellVoxels)
              : core::UniformRuns{};
      core::SkipWithRuns iterator =
          core::skip_with_runs(occupancy.view(), params.box_half, runs.emission,
                               runs.emission_constant, sample_window_of(skipped));
      if (!core::may_skip_empty_cells(*pp.pass)) iterator.skip_empty = false;
      if (pp.pass->interpolation != Interpolation::trilinear) {
        render_pass(scene, params, make_cubic_sampler(*pp.pass, bspline_), iterator, out);
        done_before_ += static_cast<std::int64_t>(scene.width) * scene.height;
        continue;
      }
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
    bspline_.drop_unused();
  }

  MemoryReport memory_report() const override {
    MemoryReport r;
    r.bspline_coefficient_count = bspline_.count();
    r.bspline_coefficient_bytes = bspline_.bytes();
    return r;
  }
  void release() override {
    occupancy_.clear();
    bspline_.clear();
  }

 private:
  /// Adds one pass to `out`, tile by tile.
  template <class Sampler>
  void render_pass(const PreparedScene& scene, const core::PassParams& params,
                   const Sampler& sampler, const core::SkipWithRuns& iterator, Image& out) {
    const core::CameraParams cam = scene.camera;
    for_each_tile(scene, static_cast<std::int64_t>(scene.passes.size()),
                  [&](int x0, int x1, int y0, int y1) {
#if defined(VOLREN_CPU_X86_64_V3)
                    if (use_v3_) {
                      render_tile_v3(params, sampler, iterator, cam, x0, x1, y0, y1, out);
                    } else {
                      render_tile_baseline(params, sampler, iterator, cam, x0, x1, y0, y1, out);
                    }
#else
                    render_tile_baseline(params, sampler, iterator, cam, x0, x1, y0, y1, out);
#endif
                  });
  }

  /// All passes in one march per pixel (docs/combine.md), written into `out`.
  void render_combined(const PreparedScene& scene, Image& out) {
    std::vector<core::PassParams> params;
    std::vector<AnySampler> samplers;
    for (const PreparedPass& pp : scene.passes) {
      params.push_back(pp.params);
      params.back().lights = pp.lights.data();
      params.back().clips = pp.clips.data();
      samplers.push_back(make_any_sampler(*pp.pass, bspline_));
    }
    bspline_.drop_unused();
    const CpuPassSet set{params.data(), samplers.data(), static_cast<int>(params.size())};
    const core::CombinedParams combined = scene.combined;
    const core::CameraParams cam = scene.camera;
    for_each_tile(scene, 1, [&](int x0, int x1, int y0, int y1) {
#if defined(VOLREN_CPU_X86_64_V3)
      if (use_v3_) {
        render_combined_tile_v3(combined, set, cam, x0, x1, y0, y1, out);
      } else {
        render_combined_tile_baseline(combined, set, cam, x0, x1, y0, y1, out);
      }
#else
      render_combined_tile_baseline(combined, set, cam, x0, x1, y0, y1, out);
#endif
    });
  }

  /// Calls tile(x0, x1, y0, y1) for every 16 x 16 tile of the image on the pool, reporting
  /// progress out of width x height x `marches` pixels.
  template <class Tile>
  void for_each_tile(const PreparedScene& scene, std::int64_t marches, const Tile& tile_fn) {
    const int tiles_x = (scene.width + kTile - 1) / kTile;
    const int tiles_y = (scene.height + kTile - 1) / kTile;
    // Progress is reported by the calling thread only, after each tile it renders, with the
    // pixels every thread has finished: the caller's callback needs no locking.
    const std::thread::id caller = std::this_thread::get_id();
    const std::int64_t total = static_cast<std::int64_t>(scene.width) * scene.height * marches;
    std::atomic<std::int64_t> done{0};
    pool_.parallel_for(static_cast<std::size_t>(tiles_x) * tiles_y, [&](std::size_t tile) {
      const int x0 = static_cast<int>(tile % tiles_x) * kTile;
      const int y0 = static_cast<int>(tile / tiles_x) * kTile;
      const int x1 = std::min(x0 + kTile, scene.width);
      const int y1 = std::min(y0 + kTile, scene.height);
      tile_fn(x0, x1, y0, y1);
      if (scene.progress != nullptr) {
        const std::int64_t pixels = static_cast<std::int64_t>(x1 - x0) * (y1 - y0);
        const std::int64_t now = done.fetch_add(pixels, std::memory_order_relaxed) + pixels;
        if (std::this_thread::get_id() == caller) (*scene.progress)({done_before_ + now, total});
      }
    });
  }

  /// The occupancy grid of `absorption` (the volume a pass skips over) at its
  /// current version, built at most once per version and moved into `used`.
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
  BsplineCache bspline_;  ///< coefficients of the cubic_bspline passes' E and A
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
