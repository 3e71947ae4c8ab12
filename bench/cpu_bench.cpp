// CPU backend benchmark: frame times for the paper's case-study scene (SPEC §13) and a 256^3
// scene, printed as a table. See bench/RESULTS.md for recorded numbers.
//
// Samples/s counts ray-box samples: for every pixel, the SPEC §4 samples t_k = t0 + k*Delta <= t1
// of its ray inside the box, computed on the host from the public geometry (camera, box, step).
// That is the work a renderer without empty-space skipping or early termination would do, so
// the figure is comparable across implementations; the backend itself may visit fewer.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "core/ray.hpp"
#include "render/prepare.hpp"
#include "volren/volren.hpp"

#ifndef VOLREN_BUILD_TYPE
#define VOLREN_BUILD_TYPE "unknown"
#endif

namespace {

using Clock = std::chrono::steady_clock;

struct Options {
  int frames = 5;
  int threads = 0;
  volren::Dims paper_dims{800, 500, 500};
  bool quick = false;
  volren::Interpolation interpolation = volren::Interpolation::trilinear;
};

struct SceneSpec {
  std::string name;
  volren::Dims dims;
  int width;
  int height;
};

struct Row {
  std::string scene;
  std::string image;
  int threads;
  int frames;
  double median_ms;
  double min_ms;
  double max_ms;
  double samples;  // ray-box samples per frame
};

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "volren_cpu_bench: %s\n"
               "usage: volren_cpu_bench [--frames N] [--threads N] [--size X Y Z] [--quick]\n"
               "  --frames N     timed frames per scene (default 5), after one warm-up frame\n"
               "  --threads N    CPU threads (default 0 = all hardware threads)\n"
               "  --size X Y Z   phantom dims of the paper scene (default 800 500 500)\n"
               "  --quick        small volumes and images, 2 frames (a smoke test)\n"
               "  --interpolation NAME  trilinear (default) | cubic_bspline | catmull_rom\n",
               why);
  std::exit(2);
}

long parse_int(const char* text, long lo, long hi, const char* what) {
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || v < lo || v > hi) {
    usage((std::string(what) + " must be an integer in [" + std::to_string(lo) + ", " +
           std::to_string(hi) + "], got \"" + text + "\"")
              .c_str());
  }
  return v;
}

Options parse_options(int argc, char** argv) {
  Options o;
  bool frames_given = false;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    auto need = [&](int n) {
      if (i + n >= argc)
        usage((std::string(a) + " needs " + std::to_string(n) + " value(s)").c_str());
    };
    if (a == "--frames") {
      need(1);
      o.frames = static_cast<int>(parse_int(argv[++i], 1, 100000, "--frames"));
      frames_given = true;
    } else if (a == "--threads") {
      need(1);
      o.threads = static_cast<int>(parse_int(argv[++i], 0, 4096, "--threads"));
    } else if (a == "--size") {
      need(3);
      o.paper_dims.x = static_cast<std::size_t>(parse_int(argv[++i], 1, 1 << 14, "--size X"));
      o.paper_dims.y = static_cast<std::size_t>(parse_int(argv[++i], 1, 1 << 14, "--size Y"));
      o.paper_dims.z = static_cast<std::size_t>(parse_int(argv[++i], 1, 1 << 14, "--size Z"));
    } else if (a == "--interpolation") {
      if (i + 1 >= argc) usage("--interpolation needs a name");
      try {
        o.interpolation = volren::parse_interpolation(argv[++i], "--interpolation");
      } catch (const volren::Error& e) {
        usage(e.what());
      }
    } else if (a == "--quick") {
      o.quick = true;
    } else if (a == "--help" || a == "-h") {
      usage("CPU backend frame times");
    } else {
      usage(("unknown argument \"" + std::string(a) + "\"").c_str());
    }
  }
  if (o.quick && !frames_given) o.frames = 2;
  return o;
}

/// The SPEC §13 camera: focal length 3, distance 6, rotate(90,0,0) then rotate(-15,15,15).
volren::Camera paper_camera() {
  volren::Camera cam;
  cam.focal_length = 3.0f;
  cam.distance = 6.0f;
  cam.rotate(90, 0, 0).rotate(-15, 15, 15);
  return cam;
}

/// Sum over pixels of the SPEC §4 sample count of each ray inside the box.
double ray_box_samples(const volren::Pass& pass, const volren::Camera& camera, int w, int h) {
  const volren::core::CameraParams cam = volren::detail::make_camera_params(camera, w, h);
  const volren::Dims n = pass.emission->dims();
  const volren::Vec3 b = volren::detail::box_half_extent(n, pass.element_size);
  const float dt = pass.step ? *pass.step : volren::detail::default_step(n);
  double total = 0.0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float t0, t1;
      if (!volren::core::clip_to_box(volren::core::camera_ray(cam, x, y), b, t0, t1)) continue;
      total += std::floor((t1 - t0) / dt) + 1.0;
    }
  }
  return total;
}

/// The pixels are finite and some are lit: a broken render is not a fast one.
bool plausible(const volren::Image& img) {
  bool lit = false;
  for (float v : img.rgba) {
    if (!std::isfinite(v)) return false;
    lit = lit || v > 0.0f;
  }
  return lit;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

std::string dims_text(const volren::Dims& d) {
  return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
}

Row run_scene(const SceneSpec& spec, const Options& o, volren::Renderer& renderer,
              const volren::Volume& illumination) {
  volren::PhantomOptions po;
  po.dims = spec.dims;
  const auto g0 = Clock::now();
  const volren::Phantom phantom = volren::make_phantom(po);
  const double gen_s = std::chrono::duration<double>(Clock::now() - g0).count();
  std::fprintf(stderr, "%s: phantom %s generated in %.2f s\n", spec.name.c_str(),
               dims_text(spec.dims).c_str(), gen_s);

  // E = A = anatomy, Rf = constant 1, gradient on the fly, HG 64 / 0.8, tau 0.95.
  volren::Pass pass;
  pass.emission = phantom.anatomy;
  pass.absorption = phantom.anatomy;
  pass.reflection = volren::Volume::constant(1.0f);
  pass.illumination = illumination;
  pass.lights = {{{0.0f, 15.0f, -15.0f}, {1.0f, 1.0f, 1.0f}}};
  pass.opacity_threshold = 0.95f;
  pass.element_size = phantom.element_size_um;
  pass.interpolation = o.interpolation;
  const volren::Camera camera = paper_camera();

  volren::Image img(spec.width, spec.height);
  const volren::Pass passes[] = {pass};
  const auto w0 = Clock::now();
  renderer.render_into(passes, camera, spec.width, spec.height, img);  // warm-up (caches)
  const double warm_ms = std::chrono::duration<double, std::milli>(Clock::now() - w0).count();
  if (!plausible(img)) {
    std::fprintf(stderr, "%s: the image is empty or not finite\n", spec.name.c_str());
    std::exit(1);
  }
  std::fprintf(stderr, "%s: warm-up frame %.1f ms\n", spec.name.c_str(), warm_ms);

  std::vector<double> ms;
  for (int f = 0; f < o.frames; ++f) {
    const auto t0 = Clock::now();
    renderer.render_into(passes, camera, spec.width, spec.height, img);
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    std::fprintf(stderr, "%s: frame %d %.1f ms\n", spec.name.c_str(), f + 1, ms.back());
  }
  Row row;
  row.scene = spec.name + " " + dims_text(spec.dims);
  if (o.interpolation != volren::Interpolation::trilinear) {
    row.scene += std::string(" ") + volren::to_string(o.interpolation);
  }
  row.image = std::to_string(spec.width) + "x" + std::to_string(spec.height);
  row.frames = o.frames;
  row.median_ms = median(ms);
  row.min_ms = *std::min_element(ms.begin(), ms.end());
  row.max_ms = *std::max_element(ms.begin(), ms.end());
  row.samples = ray_box_samples(pass, camera, spec.width, spec.height);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse_options(argc, argv);
  std::vector<SceneSpec> scenes;
  if (o.quick) {
    scenes = {{"paper", {200, 125, 125}, 200, 125}, {"cube", {64, 64, 64}, 128, 128}};
  } else {
    scenes = {{"paper", o.paper_dims, 800, 500}, {"cube", {256, 256, 256}, 512, 512}};
  }
  try {
    volren::RendererOptions ro;
    ro.backend = volren::Backend::cpu;
    ro.threads = o.threads;
    volren::Renderer renderer(ro);
    renderer.set_warning_handler(
        [](const volren::Warning& w) { std::fprintf(stderr, "warning: %s\n", w.message.c_str()); });
    const int threads = o.threads > 0
                            ? o.threads
                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const volren::Volume hg = volren::henyey_greenstein(64, 0.8f);

    std::vector<Row> rows;
    for (const SceneSpec& s : scenes) {
      rows.push_back(run_scene(s, o, renderer, hg));
      rows.back().threads = threads;
    }

    std::printf("volren CPU backend, %s, build type %s\n", renderer.device_name().c_str(),
                VOLREN_BUILD_TYPE);
    std::printf("%-22s %-9s %7s %6s %10s %9s %9s %12s %11s\n", "scene", "image", "threads",
                "frames", "median ms", "min ms", "max ms", "Msamples", "Msamples/s");
    for (const Row& r : rows) {
      std::printf("%-22s %-9s %7d %6d %10.1f %9.1f %9.1f %12.1f %11.1f\n", r.scene.c_str(),
                  r.image.c_str(), r.threads, r.frames, r.median_ms, r.min_ms, r.max_ms,
                  r.samples * 1e-6, r.samples * 1e-6 / (r.median_ms * 1e-3));
    }
    std::printf(
        "Msamples: ray-box samples per frame (SPEC §4 count over all pixels, computed on "
        "the host)\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "volren_cpu_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
