// volren_mex's renderer commands: new, delete, render, check, memInfo, memClear and the
// MEX-wide counters (state). The volumes a render names come in as borrowed views
// (resolve_volume, mex_main.cpp).
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mex.h"
#include "mex_args.hpp"
#include "mex_commands.hpp"
#include "mex_names.hpp"
#include "mex_state.hpp"
#include "volren/camera.hpp"
#include "volren/clipping.hpp"
#include "volren/image.hpp"
#include "volren/limits.hpp"
#include "volren/pass.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"
#include "volren/shading.hpp"
#include "volren/stereo.hpp"
#include "volren/volume.hpp"

namespace volren::mex {
namespace {

RendererState& renderer_for(const mxArray* a) {
  const std::uint64_t h = uint64_scalar(a, "handle");
  auto it = state().renderers.find(h);
  if (it == state().renderers.end()) {
    invalid("handle", "is not a live renderer (it was deleted, or the MEX file was reloaded)");
  }
  return *it->second;
}

mxArray* resident_volumes(const std::vector<volren::ResidentVolume>& list) {
  const char* names[] = {"id", "version", "dims", "type", "bytes", "roles"};
  mxArray* s = mxCreateStructMatrix(1, list.size(), 6, names);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const volren::ResidentVolume& v = list[i];
    mxSetField(s, i, "id", double_scalar(static_cast<double>(v.id)));
    mxSetField(s, i, "version", double_scalar(static_cast<double>(v.version)));
    mxArray* dims = mxCreateDoubleMatrix(1, 3, mxREAL);
    double* d = mxGetPr(dims);
    d[0] = static_cast<double>(v.dims.x);
    d[1] = static_cast<double>(v.dims.y);
    d[2] = static_cast<double>(v.dims.z);
    mxSetField(s, i, "dims", dims);
    mxSetField(s, i, "type", string_array(volren::to_string(v.type)));
    mxSetField(s, i, "bytes", double_scalar(static_cast<double>(v.bytes)));
    mxSetField(s, i, "roles", cell_of_strings(v.roles, false));
  }
  return s;
}

// Rows of an n x 3 matrix given as a 1x3 (same for every frame) or frames x 3 array.
std::vector<volren::Vec3> per_frame_rows(const mxArray* a, const std::string& name,
                                         std::size_t frames) {
  const std::vector<double> v = doubles(a, name);
  for (double x : v) {
    if (!std::isfinite(x)) invalid(name, "must be finite");
  }
  const std::size_t rows = mxGetM(a);
  if (mxGetN(a) != 3 || (rows != 1 && rows != frames)) {
    invalid(name, "must be 1x3 or " + std::to_string(frames) + "x3, got " +
                      std::to_string(mxGetM(a)) + "x" + std::to_string(mxGetN(a)));
  }
  std::vector<volren::Vec3> out(frames);
  for (std::size_t f = 0; f < frames; ++f) {
    const std::size_t r = rows == 1 ? 0 : f;
    out[f] = {static_cast<float>(v[r]), static_cast<float>(v[r + rows]),
              static_cast<float>(v[r + 2 * rows])};
  }
  return out;
}

// Index (1-based, 0 = none) of a role's volume in the call's volume list.
std::size_t role_index(const mxArray* cfg, const char* name, std::size_t count) {
  const double v = scalar(field(cfg, name, "cfg"), std::string("cfg.") + name);
  if (v < 0 || v > static_cast<double>(count) || v != std::floor(v)) {
    invalid(std::string("cfg.") + name, "must be 0 or a volume index in [1, " +
                                            std::to_string(count) + "], got " + std::to_string(v));
  }
  return static_cast<std::size_t>(v);
}

}  // namespace

void cmd_new(const Call& c) {
  c.inputs(2);
  c.outputs(1);
  volren::RendererOptions options;
  if (c.nrhs >= 1)
    options.backend = volren::parse_backend(text(c.at(0, "backend"), "Backend"), "Backend");
  if (c.nrhs >= 2) {
    const double t = scalar(c.at(1, "threads"), "threads");
    // The upper bound (volren::max_cpu_threads) is the Renderer's to check.
    if (t < 0 || t != std::floor(t) || t > 2147483647.0) {
      invalid("threads",
              "must be an integer >= 0 (0 = all hardware threads), got " + std::to_string(t));
    }
    options.threads = static_cast<int>(t);
  }
  auto rs = std::make_unique<RendererState>(options);
  rs->renderer.set_warning_handler([](const volren::Warning& w) { state().warnings.push_back(w); });
  const std::uint64_t h = fresh_id();
  state().renderers.emplace(h, std::move(rs));
  c.plhs[0] = uint64_value(h);
}

void cmd_delete(const Call& c) {
  c.inputs(1);
  c.outputs(0);
  state().renderers.erase(uint64_scalar(c.at(0, "handle"), "handle"));
}

void cmd_mem_clear(const Call& c) {
  c.inputs(1);
  c.outputs(0);
  renderer_for(c.at(0, "handle")).renderer.release();
}

void cmd_mem_info(const Call& c) {
  c.inputs(1);
  c.outputs(1);
  RendererState& rs = renderer_for(c.at(0, "handle"));
  const volren::MemoryReport r = rs.renderer.memory_report();
  const char* names[] = {"backend",       "device",      "uploadCount",     "uploadBytes",
                         "residentBytes", "bufferBytes", "deviceFreeBytes", "deviceTotalBytes",
                         "volumeUpdates", "frames",      "borrows",         "marks",
                         "cachedVolumes", "volumes"};
  constexpr int kFields = sizeof(names) / sizeof(names[0]);
  mxArray* s = mxCreateStructMatrix(1, 1, kFields, names);
  mxSetField(s, 0, "backend", string_array(volren::to_string(rs.renderer.backend())));
  mxSetField(s, 0, "device", string_array(rs.renderer.device_name()));
  mxSetField(s, 0, "uploadCount", double_scalar(static_cast<double>(r.upload_count)));
  mxSetField(s, 0, "uploadBytes", double_scalar(static_cast<double>(r.upload_bytes)));
  mxSetField(s, 0, "residentBytes", double_scalar(static_cast<double>(r.resident_bytes)));
  mxSetField(s, 0, "bufferBytes", double_scalar(static_cast<double>(r.buffer_bytes)));
  mxSetField(s, 0, "deviceFreeBytes", double_scalar(static_cast<double>(r.device_free_bytes)));
  mxSetField(s, 0, "deviceTotalBytes", double_scalar(static_cast<double>(r.device_total_bytes)));
  mxSetField(s, 0, "volumeUpdates", double_scalar(static_cast<double>(rs.volume_updates)));
  mxSetField(s, 0, "frames", double_scalar(static_cast<double>(rs.frames)));
  mxSetField(s, 0, "borrows", double_scalar(static_cast<double>(state().borrows)));
  mxSetField(s, 0, "marks", double_scalar(static_cast<double>(state().marks)));
  mxSetField(s, 0, "cachedVolumes", double_scalar(static_cast<double>(state().volumes.size())));
  mxSetField(s, 0, "volumes", resident_volumes(r.volumes));
  c.plhs[0] = s;
}

namespace {

// Clip objects in world (x, y, z): `planes` N x 4 [nx ny nz d], `boxes` N x 6
// [cx cy cz sx sy sz] (axis-aligned), both in `units` ('box' | 'physical'); [] for none. The
// rules are the library's (volren::validate_clipping, at render or 'check').
volren::Clipping clipping_of(const mxArray* planes, const mxArray* boxes,
                             const std::string& units_name) {
  volren::Clipping c;
  const volren::ClipUnits units = volren::parse_clip_units(units_name, "ClipUnits");
  const auto rows = [](const mxArray* a, std::size_t columns, const char* name) {
    std::vector<double> v;
    if (a == nullptr || mxIsEmpty(a)) return v;
    v = finite_values(a, name, mxGetNumberOfElements(a));
    if (mxGetNumberOfDimensions(a) != 2 || mxGetN(a) != columns) {
      invalid(name, "must be N x " + std::to_string(columns) + ", got " + class_of(a));
    }
    return v;
  };
  const std::vector<double> p = rows(planes, 4, "ClipPlanes");
  const std::size_t np = p.empty() ? 0 : mxGetM(planes);
  for (std::size_t i = 0; i < np; ++i) {
    const auto at = [&](std::size_t col) { return static_cast<float>(p[i + col * np]); };
    c.planes.push_back({{at(0), at(1), at(2)}, at(3), units});
  }
  const std::vector<double> b = rows(boxes, 6, "ClipBoxes");
  const std::size_t nb = b.empty() ? 0 : mxGetM(boxes);
  for (std::size_t i = 0; i < nb; ++i) {
    const auto at = [&](std::size_t col) { return static_cast<float>(b[i + col * nb]); };
    volren::ClipBox box;
    box.center = {at(0), at(1), at(2)};
    box.size = {at(3), at(4), at(5)};
    box.units = units;
    c.boxes.push_back(box);
  }
  return c;
}

// One pass of a render call: the pass and its per-frame factors, from a cfg (the call's own,
// or one of cfg.channels) whose role fields index `vols`.
struct PassConfig {
  volren::Pass pass;
  std::vector<volren::Vec3> factors;
  std::vector<volren::Vec3> mask_factors;
  bool masked = false;
};

PassConfig read_pass(const mxArray* cfg, const std::vector<volren::Volume>& vols,
                     std::size_t frames) {
  const std::size_t count = vols.size();
  PassConfig pc;
  volren::Pass& pass = pc.pass;
  const auto role = [&](const char* name) -> std::optional<volren::Volume> {
    const std::size_t i = role_index(cfg, name, count);
    if (i == 0) return std::nullopt;
    return vols[i - 1];
  };
  pass.emission = role("emission");
  pass.absorption = role("absorption");
  if (auto r = role("reflection")) pass.reflection = *r;
  pass.gradient_x = role("gradientX");
  pass.gradient_y = role("gradientY");
  pass.gradient_z = role("gradientZ");
  pass.illumination = role("illumination");
  const std::optional<volren::Volume> mask_volume = role("mask");

  pass.color = vec3(finite_values(field(cfg, "color", "cfg"), "Color", 3));
  pass.opacity_threshold =
      static_cast<float>(scalar(field(cfg, "opacityThreshold", "cfg"), "OpacityThreshold"));
  pass.element_size = vec3(finite_values(field(cfg, "elementSize", "cfg"), "ElementSizeUm", 3));
  const double step = scalar(field(cfg, "step", "cfg"), "step");
  if (step != 0) pass.step = static_cast<float>(step);
  pass.allow_nonfinite = scalar(field(cfg, "allowNonFinite", "cfg"), "AllowNonFinite") != 0;
  if (const mxArray* g = mxGetField(cfg, 0, "gradient")) {
    pass.gradient_mode = volren::parse_gradient_mode(text(g, "cfg.gradient"), "cfg.gradient");
  }
  // Rendering mode (RenderingStyle, IsosurfaceValue, Attenuation; docs/modes.md).
  if (const mxArray* m = mxGetField(cfg, 0, "mode")) {
    pass.mode = volren::parse_render_mode(text(m, "RenderingStyle"), "RenderingStyle");
  }
  if (const mxArray* v = mxGetField(cfg, 0, "isoLevel")) {
    pass.iso_level = static_cast<float>(scalar(v, "IsosurfaceValue"));
  }
  if (const mxArray* v = mxGetField(cfg, 0, "attenuation")) {
    pass.attenuation = static_cast<float>(scalar(v, "Attenuation"));
  }
  // Interpolation (docs/interpolation.md).
  if (const mxArray* v = mxGetField(cfg, 0, "interpolation")) {
    pass.interpolation = volren::parse_interpolation(text(v, "Interpolation"), "Interpolation");
  }
  // Shading (Shading, Headlight, Ambient, Diffuse, Specular, SpecularExponent; docs/shading.md);
  // the library checks the material (errors name Shading.blinn_phong.<member>).
  if (const mxArray* s = mxGetField(cfg, 0, "shading")) {
    pass.shading.model = volren::parse_shading_model(text(s, "Shading"), "Shading");
  }
  if (const mxArray* m = mxGetField(cfg, 0, "material")) {
    const std::vector<double> v =
        finite_values(m, "Ambient, Diffuse, Specular, SpecularExponent", 4);
    pass.shading.blinn_phong = {static_cast<float>(v[0]), static_cast<float>(v[1]),
                                static_cast<float>(v[2]), static_cast<float>(v[3])};
  }
  if (const mxArray* h = mxGetField(cfg, 0, "headlight")) {
    pass.shading.headlight = vec3(finite_values(h, "Headlight", 3));
  }
  volren::validate_shading(pass.shading, "Shading");
  {
    const mxArray* units = mxGetField(cfg, 0, "clipUnits");
    pass.clipping = clipping_of(mxGetField(cfg, 0, "clipPlanes"), mxGetField(cfg, 0, "clipBoxes"),
                                units ? text(units, "ClipUnits") : std::string("box"));
  }
  // Transfer functions (docs/transfer.md): colormap (a name or N x 4 [position r g b] rows) and
  // opacity (N x 2 [value opacity] rows); the library validates the points.
  if (const mxArray* m = mxGetField(cfg, 0, "colormap")) {
    if (mxIsChar(m)) {
      pass.colormap = volren::Colormap::named(text(m, "Colormap"), "Colormap");
    } else {
      const std::vector<double> v = doubles(m, "Colormap");
      const std::size_t n = mxGetM(m);
      if (mxGetN(m) != 4 || v.size() != 4 * n) invalid("Colormap", "internal layout must be N x 4");
      std::vector<volren::ColorPoint> points;
      for (std::size_t i = 0; i < n; ++i) {
        points.push_back({static_cast<float>(v[i]),
                          {static_cast<float>(v[i + n]), static_cast<float>(v[i + 2 * n]),
                           static_cast<float>(v[i + 3 * n])}});
      }
      pass.colormap = volren::Colormap::from_points(std::move(points), "Colormap");
    }
  }
  if (const mxArray* o = mxGetField(cfg, 0, "opacity")) {
    const std::vector<double> v = doubles(o, "Alphamap");
    const std::size_t n = mxGetM(o);
    if (mxGetN(o) != 2 || v.size() != 2 * n) invalid("Alphamap", "internal layout must be N x 2");
    std::vector<volren::OpacityPoint> points;
    for (std::size_t i = 0; i < n; ++i) {
      points.push_back({static_cast<float>(v[i]), static_cast<float>(v[i + n])});
    }
    pass.opacity = volren::OpacityCurve::from_points(std::move(points), "Alphamap");
  }

  const mxArray* lights_arg = field(cfg, "lights", "cfg");
  const std::vector<double> lights = doubles(lights_arg, "LightSources");
  if (!lights.empty()) {
    if (mxGetN(lights_arg) != 6) invalid("LightSources", "internal layout must be N x 6");
    const std::size_t n = mxGetM(lights_arg);
    for (std::size_t l = 0; l < n; ++l) {
      volren::Light light;
      light.position = {static_cast<float>(lights[l]), static_cast<float>(lights[l + n]),
                        static_cast<float>(lights[l + 2 * n])};
      light.color = {static_cast<float>(lights[l + 3 * n]), static_cast<float>(lights[l + 4 * n]),
                     static_cast<float>(lights[l + 5 * n])};
      pass.lights.push_back(light);
    }
  }

  pc.factors = per_frame_rows(field(cfg, "factors", "cfg"), "factors", frames);
  pc.mask_factors = per_frame_rows(field(cfg, "maskFactors", "cfg"), "maskFactors", frames);
  if (mask_volume) {
    const float t = static_cast<float>(scalar(field(cfg, "maskThreshold", "cfg"), "MaskThreshold"));
    pass.masks.push_back({volren::Mask::threshold(*mask_volume, t), {}});
    pc.masked = true;
  }
  return pc;
}

// The passes of a render call: cfg's own, then cfg.channels{1..N} (a cell of cfgs with the
// pass fields; VolumeRender.Channels), combined as cfg.combine says ('sum' when absent).
std::vector<PassConfig> read_passes(const mxArray* cfg, const std::vector<volren::Volume>& vols,
                                    std::size_t frames) {
  std::vector<PassConfig> out;
  out.push_back(read_pass(cfg, vols, frames));
  if (const mxArray* channels = mxGetField(cfg, 0, "channels")) {
    if (!mxIsCell(channels)) invalid("Channels", "must be a cell of pass configurations");
    for (std::size_t k = 0; k < mxGetNumberOfElements(channels); ++k) {
      out.push_back(read_pass(mxGetCell(channels, k), vols, frames));
    }
  }
  return out;
}

// volren_mex('render', handle, cfg, ids, versions, data1, ..., dataK)
//   -> rgb (H x W x 3 [x n] single) [, alpha (H x W [x n] single)]
// cfg (built by VolumeRender.m; world conventions already applied there):
//   width, height, focalLength, distance, xOffset, stereo ('anaglyph' | 'sideBySide'),
//   rotations (3x3xn), factors, maskFactors (1x3 or nx3), color, opacityThreshold,
//   elementSize (x y z), lights (N x 6: x y z r g b), emission, absorption, reflection,
//   gradientX, gradientY, gradientZ, illumination, mask (volume indices, 0 = none),
//   maskThreshold, allowNonFinite, step (0 = the SPEC §4 default); optional: gradient
//   ('on_the_fly' | 'on_the_fly_original', default 'on_the_fly'), windows (1 x K cell, one per
//   data array: [] for none, [lo hi] or 'auto'; Volume::set_window, SPEC §1), clipPlanes,
//   clipBoxes, clipUnits (clipping_of; default none), colormap (a name or N x 4
//   [position r g b]), opacity (N x 2 [value opacity]) (docs/transfer.md), channels (1 x N cell
//   of cfgs holding the pass fields above, indexing the same volumes: further passes), combine
//   ('sum' | 'composite', default 'sum'; docs/combine.md).
void render_call(const Call& c) {
  c.outputs(2);
  RendererState& rs = renderer_for(c.at(0, "handle"));
  const mxArray* cfg = c.at(1, "cfg");
  const mxArray* ids_arg = c.at(2, "ids");
  if (mxGetClassID(ids_arg) != mxUINT64_CLASS) invalid("ids", "must be uint64");
  const std::size_t count = mxGetNumberOfElements(ids_arg);
  const std::vector<double> versions = doubles(c.at(3, "versions"), "versions");
  if (versions.size() != count) invalid("versions", "must have one element per id");
  if (c.nrhs != 4 + static_cast<int>(count)) {
    invalid("volumes", "expected " + std::to_string(count) +
                           " data arrays after the versions, got " + std::to_string(c.nrhs - 4));
  }
  const auto* ids = static_cast<const std::uint64_t*>(mxGetData(ids_arg));
  std::vector<volren::Volume> vols;
  vols.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    vols.push_back(
        resolve_volume(ids[i], versions[i], c.prhs[4 + i], "volume " + std::to_string(i + 1)));
  }

  if (const mxArray* windows = mxGetField(cfg, 0, "windows")) {
    if (!mxIsCell(windows) || mxGetNumberOfElements(windows) != count) {
      invalid("cfg.windows", "must be a cell array with one element per data array (" +
                                 std::to_string(count) + "), got " + class_of(windows));
    }
    for (std::size_t i = 0; i < count; ++i) {
      const mxArray* w = mxGetCell(windows, i);
      const std::string at = "cfg.windows{" + std::to_string(i + 1) + "}";
      if (w == nullptr || mxIsEmpty(w)) {
        vols[i].set_window(std::nullopt);
      } else if (mxIsChar(w)) {
        if (text(w, at) != "auto") invalid(at, "must be [], [lo hi] or 'auto'");
        vols[i].set_window(volren::Window::automatic());
      } else {
        const std::vector<double> lohi = finite_values(w, at, 2);
        if (!(lohi[0] < lohi[1])) invalid(at, "must be [lo hi] with lo < hi");
        vols[i].set_window(volren::Window{lohi[0], lohi[1]});
      }
    }
  } else {
    for (volren::Volume& v : vols) v.set_window(std::nullopt);
  }

  const int width = positive_int(field(cfg, "width", "cfg"), "ImageResolution(1)");
  const int height = positive_int(field(cfg, "height", "cfg"), "ImageResolution(2)");

  const mxArray* rot = field(cfg, "rotations", "cfg");
  const std::vector<double> rotations = doubles(rot, "RotationMatrix");
  const mwSize* rd = mxGetDimensions(rot);
  if (rotations.empty() || mxGetNumberOfDimensions(rot) > 3 || rd[0] != 3 || rd[1] != 3) {
    invalid("RotationMatrix", "must be 3x3 (3x3xn for a sequence)");
  }
  const std::size_t frames = rotations.size() / 9;

  std::vector<PassConfig> configs = read_passes(cfg, vols, frames);
  volren::PassCombine combine = volren::PassCombine::sum;
  if (const mxArray* m = mxGetField(cfg, 0, "combine")) {
    combine = volren::parse_pass_combine(text(m, "PassCombine"), "PassCombine");
  }
  std::vector<volren::Pass> passes;
  for (const PassConfig& pc : configs) passes.push_back(pc.pass);

  volren::Camera camera;
  camera.focal_length = static_cast<float>(scalar(field(cfg, "focalLength", "cfg"), "FocalLength"));
  camera.distance = static_cast<float>(scalar(field(cfg, "distance", "cfg"), "DistanceToObject"));
  const double x_offset = scalar(field(cfg, "xOffset", "cfg"), "CameraXOffset");
  const std::string stereo = text(field(cfg, "stereo", "cfg"), "StereoOutput");
  volren::StereoOptions stereo_options;
  stereo_options.x_offset = static_cast<float>(x_offset);
  if (stereo == "anaglyph") {
    stereo_options.mode = volren::StereoMode::anaglyph;
  } else if (stereo == "sideBySide") {
    stereo_options.mode = volren::StereoMode::side_by_side;
  } else {
    invalid("StereoOutput", "must be anaglyph or sideBySide, got " + stereo);
  }

  // The output arrays (allocated after the first frame) are MATLAB's once this returns, but
  // while the frames render they exist next to the renderer's image: counted from the start, so
  // the image's own check sees them and an absurd sequence is refused up front.
  const std::size_t pixels =
      static_cast<std::size_t>(width) * static_cast<std::size_t>(height) *
      (x_offset != 0 && stereo_options.mode == volren::StereoMode::side_by_side ? 2 : 1);
  const volren::HostMemoryReservation outputs(pixels * frames,
                                              (c.nlhs >= 2 ? 4 : 3) * sizeof(float), "frames");
  mxArray* rgb = nullptr;
  mxArray* alpha = nullptr;
  volren::Image image;
  for (std::size_t f = 0; f < frames; ++f) {
    for (int r = 0; r < 3; ++r) {
      for (int col = 0; col < 3; ++col) {
        // MATLAB's column-major 3x3: element (r, col) at r + 3*col.
        camera.rotation.m[r][col] = static_cast<float>(rotations[f * 9 + r + 3 * col]);
      }
    }
    for (std::size_t k = 0; k < passes.size(); ++k) {
      const PassConfig& pc = configs[k];
      passes[k].factors = {pc.factors[f].x, pc.factors[f].y, pc.factors[f].z};
      if (pc.masked) {
        passes[k].masks.front().factors = {pc.mask_factors[f].x, pc.mask_factors[f].y,
                                           pc.mask_factors[f].z};
      }
    }
    if (x_offset == 0) {
      rs.renderer.render_into(passes, camera, width, height, image, combine);
    } else {
      image = volren::render_stereo(rs.renderer, passes, camera, width, height, stereo_options,
                                    combine);
    }
    if (f == 0) {
      // Counted once the scene rendered: a failed render changes no bookkeeping.
      for (std::size_t i = 0; i < count; ++i) {
        auto [it, inserted] = rs.rendered_versions.emplace(ids[i], versions[i]);
        if (inserted || it->second != versions[i]) {
          it->second = versions[i];
          ++rs.volume_updates;
        }
      }
      const mwSize rgb_dims[4] = {static_cast<mwSize>(image.height),
                                  static_cast<mwSize>(image.width), 3, mw(frames)};
      rgb = numeric_array(std::span<const mwSize>(rgb_dims, frames > 1 ? 4 : 3), mxSINGLE_CLASS);
      if (c.nlhs >= 2) {
        const mwSize a_dims[3] = {static_cast<mwSize>(image.height),
                                  static_cast<mwSize>(image.width), mw(frames)};
        alpha = numeric_array(std::span<const mwSize>(a_dims, frames > 1 ? 3 : 2), mxSINGLE_CLASS);
      }
    }
    ++rs.frames;
    const std::size_t h = static_cast<std::size_t>(image.height);
    const std::size_t w = static_cast<std::size_t>(image.width);
    float* out = static_cast<float*>(mxGetData(rgb)) + f * h * w * 3;
    float* out_alpha = alpha ? static_cast<float*>(mxGetData(alpha)) + f * h * w : nullptr;
    // image(row, col, :) is pixel (col-1, row-1): row-major RGBA to column-major H x W x 3.
    for (std::size_t x = 0; x < w; ++x) {
      for (std::size_t y = 0; y < h; ++y) {
        const float* p = image.pixel(static_cast<int>(x), static_cast<int>(y));
        const std::size_t o = y + h * x;
        out[o] = p[0];
        out[o + h * w] = p[1];
        out[o + 2 * h * w] = p[2];
        if (out_alpha) out_alpha[o] = p[3];
      }
    }
  }
  c.plhs[0] = rgb;
  if (c.nlhs >= 2) c.plhs[1] = alpha;
}

}  // namespace

// The library's checks name its own arguments (passes[0].opacity_threshold, camera.x_offset);
// a VolumeRender user set properties: errors and warnings name those (mex_names.hpp).
void cmd_render(const Call& c) {
  const std::size_t first_warning = state().warnings.size();
  try {
    render_call(c);
  } catch (const volren::Error& e) {
    rename_warnings(first_warning);
    throw with_property_names(e);
  }
  rename_warnings(first_warning);
}

// volren_mex('check', property, value): the library's rule for one camera property of
// VolumeRender, for its set methods (an assignment fails at once, as render() would):
// 'FocalLength', 'DistanceToObject', 'CameraXOffset' (a finite scalar) or 'RotationMatrix'
// (3x3); or for its clip objects: 'ClipPlanes' (N x 4) or 'ClipBoxes' (N x 6). Errors name the
// property.
void cmd_check(const Call& c) {
  c.inputs(2);
  c.outputs(0);
  const std::string property = text(c.at(0, "property"), "property");
  const mxArray* value = c.at(1, "value");
  try {
    if (property == "ClipPlanes" || property == "ClipBoxes") {
      const bool planes = property == "ClipPlanes";
      volren::validate_clipping(
          clipping_of(planes ? value : nullptr, planes ? nullptr : value, "box"),
          "passes[0].clipping");
      return;
    }
    volren::Camera camera;
    if (property == "FocalLength") {
      camera.focal_length = static_cast<float>(scalar(value, property));
    } else if (property == "DistanceToObject") {
      camera.distance = static_cast<float>(scalar(value, property));
    } else if (property == "CameraXOffset") {
      // The stereo rule (SPEC §8), with the default focal length and a one-pixel image.
      (void)volren::stereo_delta(static_cast<float>(scalar(value, property)), camera.focal_length,
                                 1);
    } else if (property == "RotationMatrix") {
      const std::vector<double> m = finite_values(value, property, 9);
      if (mxGetM(value) != 3 || mxGetN(value) != 3) invalid(property, "must be 3x3");
      for (int r = 0; r < 3; ++r) {
        for (int col = 0; col < 3; ++col)
          camera.rotation.m[r][col] = static_cast<float>(m[r + 3 * col]);
      }
    } else {
      invalid("property",
              "must be FocalLength, DistanceToObject, CameraXOffset or RotationMatrix, got " +
                  property);
    }
    camera.validate();
  } catch (const volren::Error& e) {
    throw with_property_names(e);
  }
}

// volren_mex('state') -> struct with the MEX-wide counters (for tests).
void cmd_state(const Call& c) {
  c.inputs(0);
  c.outputs(1);
  const char* names[] = {"borrows",   "marks",  "cachedVolumes",
                         "renderers", "movies", "hostBytesInUse"};
  mxArray* s = mxCreateStructMatrix(1, 1, 6, names);
  mxSetField(s, 0, "borrows", double_scalar(static_cast<double>(state().borrows)));
  mxSetField(s, 0, "marks", double_scalar(static_cast<double>(state().marks)));
  mxSetField(s, 0, "cachedVolumes", double_scalar(static_cast<double>(state().volumes.size())));
  mxSetField(s, 0, "renderers", double_scalar(static_cast<double>(state().renderers.size())));
  mxSetField(s, 0, "movies", double_scalar(static_cast<double>(state().movies.size())));
  // Bytes of the volumes volren owns (borrowed views are not counted): shows that the
  // toolbox's volumes are not copied.
  mxSetField(s, 0, "hostBytesInUse",
             double_scalar(static_cast<double>(volren::host_bytes_in_use())));
  c.plhs[0] = s;
}

}  // namespace volren::mex
