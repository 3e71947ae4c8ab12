// volren_mex's scene-file and frame commands: renderScene, renderSceneFile and normalize. Scene
// files come in through volren::SceneFile and are rendered by the frames layer
// (volren/frames.hpp), the same calls the command line and C++ programs use.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "mex.h"
#include "mex_args.hpp"
#include "mex_commands.hpp"
#include "mex_state.hpp"
#include "volren/error.hpp"
#include "volren/frames.hpp"
#include "volren/image_ops.hpp"
#include "volren/limits.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"

namespace volren::mex {

namespace {

/// Optional text field `name` of the options struct (empty when absent or []).
std::string text_option(const mxArray* opts, const char* name) {
  if (opts == nullptr) return {};
  const mxArray* f = mxGetField(opts, 0, name);
  if (f == nullptr || mxIsEmpty(f)) return {};
  return text(f, std::string("options.") + name);
}

const mxArray* option(const mxArray* opts, const char* name) {
  if (opts == nullptr) return nullptr;
  const mxArray* f = mxGetField(opts, 0, name);
  return f == nullptr || mxIsEmpty(f) ? nullptr : f;
}

/// The renderer for a scene file: the options' backend, else the file's.
Renderer scene_renderer(const SceneFile& file, const mxArray* opts) {
  RendererOptions options;
  const std::string backend = text_option(opts, "backend");
  options.backend = backend.empty() ? file.backend() : parse_backend(backend, "options.backend");
  Renderer renderer(options);
  renderer.set_warning_handler([](const Warning& w) { state().warnings.push_back(w); });
  return renderer;
}

/// RGBA frames as H x W x 3 x N (rgb) and H x W x N (alpha) single arrays.
void frames_to_arrays(const std::vector<Image>& frames, mxArray*& rgb, mxArray*& alpha) {
  const std::size_t n = frames.size();
  const std::size_t h = n ? frames[0].height : 0, w = n ? frames[0].width : 0;
  // The frames and their copies in the arrays exist together until this returns.
  check_host_allocation(n * h * w, 2 * 4 * sizeof(float), "frames");
  const mwSize rgb_dims[4] = {mw(h), mw(w), 3, mw(n)};
  const mwSize alpha_dims[3] = {mw(h), mw(w), mw(n)};
  rgb = numeric_array(rgb_dims, mxSINGLE_CLASS);
  alpha = numeric_array(alpha_dims, mxSINGLE_CLASS);
  float* o = static_cast<float*>(mxGetData(rgb));
  float* a = static_cast<float*>(mxGetData(alpha));
  const std::size_t plane = h * w;
  for (std::size_t f = 0; f < n; ++f) {
    for (std::size_t x = 0; x < w; ++x) {
      for (std::size_t y = 0; y < h; ++y) {
        const float* p = frames[f].pixel(static_cast<int>(x), static_cast<int>(y));
        const std::size_t at = y + h * x;
        for (std::size_t ch = 0; ch < 3; ++ch) o[at + plane * (ch + 3 * f)] = p[ch];
        a[at + plane * f] = p[3];
      }
    }
  }
}

mxArray* report_struct(const SequenceReport& s, const std::vector<std::filesystem::path>& written,
                       const std::string& variant) {
  const char* names[] = {"first", "last",    "delivered",     "cancelled", "strategy",
                         "range", "seconds", "renderSeconds", "written",   "variant"};
  mxArray* r = mxCreateStructMatrix(1, 1, 10, names);
  mxSetField(r, 0, "first", double_scalar(s.first));
  mxSetField(r, 0, "last", double_scalar(s.last));
  mxSetField(r, 0, "delivered", double_scalar(s.delivered));
  mxSetField(r, 0, "cancelled", mxCreateLogicalScalar(s.cancelled));
  mxSetField(r, 0, "strategy",
             string_array(s.sequence_normalized ? to_string(s.strategy) : "none"));
  const mwSize two[2] = {1, 2};
  mxArray* range = numeric_array(two, mxDOUBLE_CLASS);
  if (s.sequence_normalized) {
    mxGetPr(range)[0] = s.range.min;
    mxGetPr(range)[1] = s.range.max;
  } else {
    mxGetPr(range)[0] = mxGetPr(range)[1] = mxGetNaN();
  }
  mxSetField(r, 0, "range", range);
  mxSetField(r, 0, "seconds", double_scalar(s.seconds));
  mxSetField(r, 0, "renderSeconds", double_scalar(s.render_seconds));
  std::vector<std::string> files;
  for (const auto& p : written) files.push_back(p.string());
  mxSetField(r, 0, "written", cell_of_strings(files, true));
  mxSetField(r, 0, "variant", string_array(variant));
  return r;
}

/// options.frames: [first last], 0-based, last excluded.
void frame_range(const mxArray* opts, SequenceOptions& o) {
  const mxArray* f = option(opts, "frames");
  if (f == nullptr) return;
  const std::vector<double> v = finite_values(f, "options.frames", 2);
  for (const double x : v) {
    if (x != std::floor(x) || std::abs(x) > 1e9) {
      invalid("options.frames", "must be two integers [first last], got " + std::to_string(x));
    }
  }
  o.first = static_cast<int>(v[0]);
  o.last = static_cast<int>(v[1]);
}

}  // namespace

// volren_mex('renderScene', file.json [, backend]) -> H x W x 4 single (RGBA): the scene file's
// frame 0 as rendered (keyframes and stereo applied), unprocessed.
void cmd_render_scene(const Call& c) {
  c.inputs(2);
  c.outputs(1);
  const SceneFile file = SceneFile::load(text(c.at(0, "scene file"), "scene file"));
  RendererOptions options;
  options.backend =
      c.nrhs >= 2 ? parse_backend(text(c.at(1, "backend"), "backend")) : file.backend();
  Renderer renderer(options);
  renderer.set_warning_handler([](const Warning& w) { state().warnings.push_back(w); });
  const Image image = render_frame(renderer, file.scene(), 0);
  const std::size_t h = image.height, w = image.width;
  // The image and its copy in the array exist together until this returns.
  check_host_allocation(h * w, 2 * 4 * sizeof(float), "frames");
  const mwSize dims[3] = {mw(h), mw(w), 4};
  mxArray* out = numeric_array(dims, mxSINGLE_CLASS);
  float* o = static_cast<float*>(mxGetData(out));
  for (std::size_t x = 0; x < w; ++x) {
    for (std::size_t y = 0; y < h; ++y) {
      const float* p = image.pixel(static_cast<int>(x), static_cast<int>(y));
      for (std::size_t ch = 0; ch < 4; ++ch) o[y + h * x + h * w * ch] = p[ch];
    }
  }
  c.plhs[0] = out;
}

// volren_mex('renderSceneFile', file.json [, options]) -> [rgb, alpha, report], or with
// options.output -> report. Options (a struct, every field optional): variant (default: the
// scene's "cuda" variant on CUDA, else none), backend, frames [first last] (0-based, last
// excluded), output (a file: .npy, .png, .mp4 or frames_%04d.png), frame (of an image output).
// The frames are finished per the scene's "output" (sequence normalization included).
void cmd_render_scene_file(const Call& c) {
  c.inputs(2);
  const SceneFile file = SceneFile::load(text(c.at(0, "scene file"), "scene file"));
  const mxArray* opts = c.nrhs >= 2 ? c.at(1, "options") : nullptr;
  if (opts != nullptr && !mxIsStruct(opts)) invalid("options", "must be a struct");
  Renderer renderer = scene_renderer(file, opts);
  std::string variant = text_option(opts, "variant");
  if (variant.empty()) variant = file.default_variant(renderer.backend());
  const Scene scene = file.scene(variant);
  for (const std::string& w : scene.warnings) state().warnings.push_back({"scene", w});

  SequenceOptions sequence;
  frame_range(opts, sequence);
  const std::string output = text_option(opts, "output");
  if (!output.empty()) {
    c.outputs(1);
    RenderFileOptions fo;
    fo.sequence = sequence;
    if (const mxArray* f = option(opts, "frame"))
      fo.frame = static_cast<int>(scalar(f, "options.frame"));
    const RenderFileReport r = render_file(renderer, scene, output, fo);
    c.plhs[0] = report_struct(r.sequence, r.written, variant);
    return;
  }
  c.outputs(3);
  ImageSink sink;
  const SequenceReport r = render_sequence(renderer, scene, sink, sequence);
  mxArray* rgb = nullptr;
  mxArray* alpha = nullptr;
  frames_to_arrays(sink.frames, rgb, alpha);
  c.plhs[0] = rgb;
  if (c.nlhs >= 2) {
    c.plhs[1] = alpha;
  } else {
    mxDestroyArray(alpha);
  }
  if (c.nlhs >= 3) c.plhs[2] = report_struct(r, {}, variant);
}

// volren_mex('normalize', x [, m, M]) -> x normalized per SPEC §9 over all its values (single
// stays single, double stays double); m and M ([] for the data's own) replace the range's ends.
void cmd_normalize(const Call& c) {
  c.inputs(3);
  c.outputs(1);
  const mxArray* x = c.at(0, "image");
  const mxClassID cls = mxGetClassID(x);
  if (mxIsComplex(x) || (cls != mxSINGLE_CLASS && cls != mxDOUBLE_CLASS)) {
    invalid("image", "must be a real single or double array, got " + class_of(x));
  }
  const std::size_t n = mxGetNumberOfElements(x);
  double lo = 0.0, hi = 0.0;
  const auto bound = [&](int i, const char* name, double& end) {
    if (c.nrhs <= i || mxIsEmpty(c.prhs[i])) return false;
    end = finite_values(c.prhs[i], name, 1)[0];
    return true;
  };
  const bool have_lo = bound(1, "minValue", lo);
  const bool have_hi = bound(2, "maxValue", hi);
  // The range first (it may refuse NaN or Inf), then a copy to normalize.
  ColorRange range;
  if (!(have_lo && have_hi)) {
    if (cls == mxSINGLE_CLASS) {
      range.extend(std::span<const float>(static_cast<const float*>(mxGetData(x)), n), 1, "image");
    } else {
      range.extend(std::span<const double>(mxGetPr(x), n), 1, "image");
    }
  }
  if (have_lo) range.min = lo;
  if (have_hi) range.max = hi;
  mxArray* out = mxDuplicateArray(x);
  if (cls == mxSINGLE_CLASS) {
    apply_range(std::span<float>(static_cast<float*>(mxGetData(out)), n), 1, range);
  } else {
    apply_range(std::span<double>(mxGetPr(out), n), 1, range);
  }
  c.plhs[0] = out;
}

}  // namespace volren::mex
