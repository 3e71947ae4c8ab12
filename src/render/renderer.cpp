// Renderer: backend selection, validation, warnings.
#include "volren/renderer.hpp"

#include <algorithm>
#include <cstdlib>
#include <set>
#include <string>
#include <thread>
#include <utility>

#include "model/echo.hpp"
#include "render/backend.hpp"
#include "render/prepare.hpp"
#include "volren/error.hpp"
#include "volren/limits.hpp"

namespace volren {

const char* to_string(Backend backend) noexcept {
  switch (backend) {
    case Backend::automatic:
      return "auto";
    case Backend::cpu:
      return "cpu";
    case Backend::cuda:
      return "cuda";
  }
  return "auto";
}

Backend parse_backend(std::string_view name, const std::string& argument) {
  if (name == "auto") return Backend::automatic;
  if (name == "cpu") return Backend::cpu;
  if (name == "cuda") return Backend::cuda;
  throw Error(ErrorCategory::invalid_argument, argument,
              "must be one of auto, cpu, cuda, got " + detail::quoted(name));
}

const char* to_string(PassCombine combine) noexcept {
  return combine == PassCombine::composite ? "composite" : "sum";
}

PassCombine parse_pass_combine(std::string_view name, const std::string& argument) {
  if (name == "sum") return PassCombine::sum;
  if (name == "composite") return PassCombine::composite;
  throw Error(ErrorCategory::invalid_argument, argument,
              "must be \"sum\" or \"composite\", got " + detail::quoted(name));
}

int max_cpu_threads() noexcept {
  const unsigned hardware = std::thread::hardware_concurrency();  // 0 when unknown
  return static_cast<int>(std::clamp(4u * std::min(hardware, 1024u), 64u, 1024u));
}

bool cuda_available() {
#if defined(VOLREN_HAVE_CUDA)
  return detail::cuda_device_count() > 0;
#else
  return false;
#endif
}

bool cuda_compiled() noexcept {
#if defined(VOLREN_HAVE_CUDA)
  return true;
#else
  return false;
#endif
}

std::vector<std::string> cuda_device_names() {
  std::vector<std::string> names;
#if defined(VOLREN_HAVE_CUDA)
  const int count = detail::cuda_device_count();
  for (int d = 0; d < count; ++d) names.push_back(detail::cuda_device_name(d));
#endif
  return names;
}

namespace {

std::unique_ptr<detail::BackendImpl> make_backend(const RendererOptions& options) {
  Backend choice = options.backend;
  if (choice == Backend::automatic) {
    if (const char* env = std::getenv("VOLREN_BACKEND"); env != nullptr && *env != '\0') {
      choice = parse_backend(env, "VOLREN_BACKEND");
    }
  }
  if (options.threads < 0 || options.threads > max_cpu_threads()) {
    throw Error(ErrorCategory::invalid_argument, "threads",
                "must be in [0, " + std::to_string(max_cpu_threads()) +
                    "] (0 = all hardware threads; the bound is 4 x the hardware threads, " +
                    std::to_string(std::thread::hardware_concurrency()) +
                    " here, within [64, 1024]), got " + std::to_string(options.threads));
  }
  if (choice == Backend::automatic) choice = cuda_available() ? Backend::cuda : Backend::cpu;
  if (choice == Backend::cuda) {
#if defined(VOLREN_HAVE_CUDA)
    const int count = detail::cuda_device_count();
    if (count == 0) {
      throw Error(ErrorCategory::unsupported, "backend",
                  "cuda was requested but no usable CUDA device was found");
    }
    if (options.device < 0 || options.device >= count) {
      throw Error(ErrorCategory::invalid_argument, "device",
                  "must be in [0, " + std::to_string(count - 1) + "], got " +
                      std::to_string(options.device));
    }
    return detail::make_cuda_backend(options.device);
#else
    throw Error(ErrorCategory::unsupported, "backend",
                "cuda was requested but this build of volren has no CUDA backend "
                "(configure with -DVOLREN_CUDA=ON)");
#endif
  }
  return detail::make_cpu_backend(options.threads);
}

}  // namespace

Renderer::Renderer(RendererOptions options)
    : impl_(make_backend(options)), progress_(std::move(options.progress)) {}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

Image Renderer::render(const Pass& pass, const Camera& camera, int width, int height) {
  return render(std::span<const Pass>(&pass, 1), camera, width, height);
}

Image Renderer::render(std::span<const Pass> passes, const Camera& camera, int width, int height,
                       PassCombine combine) {
  Image out;
  render_into(passes, camera, width, height, out, combine);
  return out;
}

void Renderer::render_into(std::span<const Pass> passes, const Camera& camera, int width,
                           int height, Image& out, PassCombine combine) {
  detail::PreparedScene scene =
      detail::prepare_scene(passes, camera, width, height, impl_->max_image_dimension(),
                            [this](Warning w) { warn(std::move(w)); }, combine);
  const std::int64_t marches =
      combine == PassCombine::composite ? 1 : static_cast<std::int64_t>(passes.size());
  const RenderProgress all{0, static_cast<std::int64_t>(width) * height * marches};
  if (out.width != width || out.height != height ||
      out.rgba.size() != static_cast<std::size_t>(width) * height * 4) {
    check_host_allocation(static_cast<std::size_t>(width) * static_cast<std::size_t>(height),
                          4 * sizeof(float), "width x height");
    out = Image(width, height);
  }
  if (progress_) {
    scene.progress = &progress_;
    progress_(all);
  }
  impl_->render(scene, out);
  if (progress_) progress_({all.total, all.total});
  detail::check_rendered_image(passes, out, [this](Warning w) { warn(std::move(w)); });
}

void Renderer::warn(Warning w) {
  // Each distinct warning is reported once per renderer, not once per frame.
  const std::string key = w.code + '\n' + w.message;
  if (!reported_.insert(key).second) return;
  if (warning_handler_) {
    warning_handler_(w);
  } else {
    pending_warnings_.push_back(std::move(w));
  }
}

Backend Renderer::backend() const { return impl_->kind(); }
std::string Renderer::device_name() const { return impl_->device_name(); }
int Renderer::max_image_dimension() const { return impl_->max_image_dimension(); }
MemoryReport Renderer::memory_report() const { return impl_->memory_report(); }
void Renderer::release() { impl_->release(); }

void Renderer::set_warning_handler(std::function<void(const Warning&)> handler) {
  warning_handler_ = std::move(handler);
}

std::vector<Warning> Renderer::take_warnings() { return std::exchange(pending_warnings_, {}); }

}  // namespace volren
