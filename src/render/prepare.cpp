// Validation (SPEC §12) and reduction of the public scene to integrator parameters.
#include "render/prepare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/shading.hpp"
#include "volren/error.hpp"

namespace volren::detail {

float default_step(const Dims& n) {
  const double x = static_cast<double>(n.x), y = static_cast<double>(n.y),
               z = static_cast<double>(n.z);
  const double m =
      std::min({std::sqrt(x * x + y * y), std::sqrt(y * y + z * z), std::sqrt(x * x + z * z)});
  return static_cast<float>(1.0 / (2.2 * m));
}

Vec3 box_half_extent(const Dims& n, Vec3 s) {
  const double wx = static_cast<double>(s.x) * n.x;
  return {1.0f, static_cast<float>(s.y * n.y / wx), static_cast<float>(s.z * n.z / wx)};
}

std::vector<core::ClipSlab> clip_slabs(const Clipping& clipping, const Dims& n, Vec3 spacing) {
  // Physical units: the box's x extent 2 (world) is s_x * n_x physical units, and b scales
  // every axis alike (SPEC §2), so one factor converts every length and position.
  const double world_per_physical = 2.0 / (static_cast<double>(spacing.x) * n.x);
  const auto scale = [&](ClipUnits units) {
    return units == ClipUnits::physical ? world_per_physical : 1.0;
  };
  const auto to_float = [](double v) { return static_cast<float>(std::clamp(v, -3.4e38, 3.4e38)); };
  std::vector<core::ClipSlab> slabs;
  slabs.reserve(clipping.planes.size() + 3 * clipping.boxes.size());
  for (const ClipPlane& plane : clipping.planes) {
    const double nx = plane.normal.x, ny = plane.normal.y, nz = plane.normal.z;
    const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
    const Vec3 unit{static_cast<float>(nx / len), static_cast<float>(ny / len),
                    static_cast<float>(nz / len)};
    slabs.push_back({unit, to_float(plane.offset * scale(plane.units)), core::kNoUpperBound});
  }
  for (const ClipBox& box : clipping.boxes) {
    const double k = scale(box.units);
    for (int axis = 0; axis < 3; ++axis) {
      const Vec3 u = box.rotation.column(axis);
      const double len = std::sqrt(double(u.x) * u.x + double(u.y) * u.y + double(u.z) * u.z);
      const double ux = u.x / len, uy = u.y / len, uz = u.z / len;
      const double mid = k * (ux * box.center.x + uy * box.center.y + uz * box.center.z);
      const double half = 0.5 * k * static_cast<double>(box.size[axis]);
      slabs.push_back({{static_cast<float>(ux), static_cast<float>(uy), static_cast<float>(uz)},
                       to_float(mid - half),
                       std::min(to_float(mid + half), std::nextafter(core::kNoUpperBound, 0.0f))});
    }
  }
  return slabs;
}

core::CameraParams make_camera_params(const Camera& camera, int width, int height) {
  core::CameraParams c{};
  c.x_axis = camera.rotation.column(0);
  c.y_axis = camera.rotation.column(1);
  c.z_axis = camera.rotation.column(2);
  c.eye = camera.eye();
  c.focal_length = camera.focal_length;
  c.width = width;
  c.height = height;
  return c;
}

namespace {

[[noreturn]] void fail(const std::string& argument, const std::string& rule) {
  throw Error(ErrorCategory::invalid_argument, argument, rule);
}

// Shortest round-trip-ish form for values of any magnitude (to_string prints 1e-35 as 0.000000).
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

core::SampleWindow sample_window_of(const Volume& volume) {
  core::SampleWindow w;
  if (const std::optional<Window> win = volume.effective_window()) {
    w.on = true;
    w.lo = static_cast<float>(win->lo);
    w.inv_width = static_cast<float>(1.0 / (win->hi - win->lo));
  }
  return w;
}

namespace {

std::string str(float v) {
  std::string s = std::to_string(v);
  return s;
}

void require_finite(float v, const std::string& argument) {
  if (!std::isfinite(v)) fail(argument, "must be finite, got " + str(v));
}

void require_finite(Vec3 v, const std::string& argument) {
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
    fail(argument, "must be finite, got (" + str(v.x) + ", " + str(v.y) + ", " + str(v.z) + ")");
  }
}

void check_voxels(const Volume& v, const std::string& argument, bool allow_nonfinite,
                  const std::function<void(Warning)>& warn) {
  const VoxelStats st = v.stats();
  if (st.nonfinite == 0) return;
  const std::string what = "has " + std::to_string(st.nonfinite) + " NaN/Inf voxels";
  if (!allow_nonfinite) fail(argument, what + " (set allow_nonfinite to render anyway)");
  warn({"nonfinite_voxels", argument + ": " + what});
}

// Every pass is drawn in a box whose x half-extent is 1 (SPEC §2), so passes whose volumes
// span different physical extents (element_size * dims of E) are stretched onto each other; a
// squashed channel would otherwise go unnoticed.
void warn_extent_mismatch(std::span<const Pass> passes, const std::function<void(Warning)>& warn) {
  if (passes.size() < 2) return;
  const auto extent = [](const Pass& p) {
    const Dims n = p.emission->dims();
    return Vec3{p.element_size.x * static_cast<float>(n.x),
                p.element_size.y * static_cast<float>(n.y),
                p.element_size.z * static_cast<float>(n.z)};
  };
  const auto text = [](const Vec3& e) { return num(e.x) + " x " + num(e.y) + " x " + num(e.z); };
  const Vec3 first = extent(passes[0]);
  const auto same = [](float a, float b) {
    return std::abs(a - b) <= 1e-4f * std::max(std::abs(a), std::abs(b));
  };
  for (std::size_t i = 1; i < passes.size(); ++i) {
    const Vec3 e = extent(passes[i]);
    if (same(e.x, first.x) && same(e.y, first.y) && same(e.z, first.z)) continue;
    warn({"extent_mismatch",
          "passes[0] spans " + text(first) + " and passes[" + std::to_string(i) + "] spans " +
              text(e) +
              " (element_size * emission dims, x y z); every pass is drawn in a box of x "
              "half-extent 1, so they are stretched onto each other: give each pass the "
              "element_size of its data"});
  }
}

// Pass::mode and its parameters (docs/modes.md).
void check_mode(const Pass& pass, const std::string& at) {
  if (static_cast<int>(pass.mode) > static_cast<int>(RenderMode::isosurface)) {
    fail(at + ".mode",
         "is not a rendering mode (code " + std::to_string(static_cast<int>(pass.mode)) + ")");
  }
  require_finite(pass.iso_level, at + ".iso_level");
  if (!std::isfinite(pass.attenuation) || !(pass.attenuation >= 0.0f)) {
    fail(at + ".attenuation", "must be finite and >= 0, got " + str(pass.attenuation));
  }
}

// The range every sample's value u = f * E(q) lies in, f the pass's emission factor or that
// times the mask's: trilinear samples lie within the voxels' range, which a window maps into
// [0, 1] and an integer type bounds; float volumes without a window, and cubic samples without
// one, are unbounded.
void value_bounds(const Pass& pass, float& lo, float& hi) {
  const Volume& e = *pass.emission;
  double v_lo = 0.0, v_hi = 1.0;
  // A cubic filter overshoots the voxels' range; only a window bounds it.
  const bool cubic = pass.interpolation != Interpolation::trilinear;
  if (!e.effective_window() && cubic) {
    v_lo = -HUGE_VAL;
    v_hi = HUGE_VAL;
  } else if (!e.effective_window()) {
    switch (e.type()) {
      case SampleType::uint8:
        v_hi = 255.0;
        break;
      case SampleType::uint16:
        v_hi = 65535.0;
        break;
      case SampleType::float32:
        v_lo = -HUGE_VAL;
        v_hi = HUGE_VAL;
        break;
    }
  }
  double u_lo = HUGE_VAL, u_hi = -HUGE_VAL;
  const auto add = [&](double f) {
    const double a = f == 0.0 ? 0.0 : f * v_lo, b = f == 0.0 ? 0.0 : f * v_hi;
    u_lo = std::min({u_lo, a, b});
    u_hi = std::max({u_hi, a, b});
  };
  add(pass.factors.emission);
  if (!pass.masks.empty()) add(double(pass.factors.emission) * pass.masks.front().factors.emission);
  lo = static_cast<float>(u_lo);
  hi = static_cast<float>(u_hi);
}

/// Whether the pass's shading model gives reflected light at all: the table needs a table and
/// a light (its list or the headlight), Lambert a light, Blinn-Phong a light or its ambient term.
bool shading_reflects(const Pass& pass) {
  const bool light = !pass.lights.empty() || pass.shading.headlight.has_value();
  switch (pass.shading.model) {
    case ShadingModel::table:
      return pass.illumination.has_value() && light;
    case ShadingModel::lambert:
      return light;
    case ShadingModel::blinn_phong:
      return light || pass.shading.blinn_phong.ambient != 0.0f;
    case ShadingModel::none:
      return false;
  }
  return false;
}

void set_shading_params(const Shading& shading, core::PassParams& p) {
  p.shading = static_cast<int>(shading.model);
  p.headlight = shading.headlight.has_value();
  p.headlight_color = shading.headlight.value_or(Vec3{0.0f, 0.0f, 0.0f});
  p.k_ambient = shading.blinn_phong.ambient;
  p.k_diffuse = shading.blinn_phong.diffuse;
  p.k_specular = shading.blinn_phong.specular;
  p.shininess = shading.blinn_phong.shininess;
}

void set_mode_params(const Pass& pass, core::PassParams& p) {
  p.mode = static_cast<int>(pass.mode);
  p.iso_level = pass.iso_level;
  // delta_x = 2 / n_x: the box's x extent is 2 (SPEC §2).
  p.attenuation_per_sample = static_cast<float>(double(pass.attenuation) * p.step *
                                                static_cast<double>(pass.emission->dims().x) / 2.0);
  value_bounds(pass, p.value_lo, p.value_hi);
}

}  // namespace

core::TransferParams transfer_params(const Pass& pass, const std::string& at) {
  core::TransferParams t;
  t.table_size = kTransferTableSize;
  t.colormap = pass.colormap.has_value();
  t.opacity = pass.opacity.has_value();
  t.gradient_opacity = pass.gradient_opacity.has_value();
  if (pass.opacity) {
    const std::vector<OpacityPoint>& points = pass.opacity->points();
    for (std::size_t k = 0; k < points.size(); ++k) {
      if (!(points[k].value <= 1.0f)) {
        fail(at + ".opacity[" + std::to_string(k) + "].value",
             "must be in [0, 1] (the value t of docs/transfer.md), got " + str(points[k].value));
      }
    }
  }
  if (pass.gradient_opacity) t.gradient_inv_end = 1.0f / pass.gradient_opacity->table_end();
  // t = v where E has a window (v is in [0, 1] already); E's automatic window otherwise.
  if ((t.colormap || t.opacity) && pass.emission && !pass.emission->effective_window()) {
    const Window w = pass.emission->auto_window();
    t.window.on = true;
    t.window.lo = static_cast<float>(w.lo);
    t.window.inv_width = static_cast<float>(1.0 / (w.hi - w.lo));
  }
  return t;
}

PreparedScene prepare_scene(std::span<const Pass> passes, const Camera& camera, int width,
                            int height, int max_image_dimension,
                            const std::function<void(Warning)>& warn, PassCombine combine) {
  if (width < 1 || width > max_image_dimension) {
    fail("width", "must be in [1, " + std::to_string(max_image_dimension) + "], got " +
                      std::to_string(width));
  }
  if (height < 1 || height > max_image_dimension) {
    fail("height", "must be in [1, " + std::to_string(max_image_dimension) + "], got " +
                       std::to_string(height));
  }
  camera.validate();
  if (passes.empty()) fail("passes", "at least one pass is required");

  PreparedScene scene;
  scene.width = width;
  scene.height = height;
  scene.camera = make_camera_params(camera, width, height);
  scene.passes.reserve(passes.size());

  for (std::size_t i = 0; i < passes.size(); ++i) {
    const Pass& pass = passes[i];
    const std::string at = "passes[" + std::to_string(i) + "]";
    if (!pass.emission) fail(at + ".emission", "an emission volume is required");
    if (!pass.absorption) fail(at + ".absorption", "an absorption volume is required");
    const int given =
        pass.gradient_x.has_value() + pass.gradient_y.has_value() + pass.gradient_z.has_value();
    if (given != 0 && given != 3) {
      fail(at + ".gradient",
           "give all three gradient volumes (x, y, z) or none, got " + std::to_string(given));
    }
    if (!(pass.opacity_threshold > 0.0f && pass.opacity_threshold <= 1.0f)) {
      fail(at + ".opacity_threshold", "must be in (0, 1], got " + str(pass.opacity_threshold));
    }
    require_finite(pass.element_size, at + ".element_size");
    if (!(pass.element_size.x > 0 && pass.element_size.y > 0 && pass.element_size.z > 0)) {
      fail(at + ".element_size", "each spacing must be > 0");
    }
    if (pass.step) {
      if (!std::isfinite(*pass.step) || !(*pass.step > 0.0f)) {
        fail(at + ".step", "must be finite and > 0, got " + str(*pass.step));
      }
    }
    require_finite(pass.factors.emission, at + ".factors.emission");
    require_finite(pass.factors.absorption, at + ".factors.absorption");
    require_finite(pass.factors.reflection, at + ".factors.reflection");
    require_finite(pass.color, at + ".color");
    for (std::size_t l = 0; l < pass.lights.size(); ++l) {
      const std::string lat = at + ".lights[" + std::to_string(l) + "]";
      require_finite(pass.lights[l].position, lat + ".position");
      require_finite(pass.lights[l].color, lat + ".color");
    }

    check_voxels(*pass.emission, at + ".emission", pass.allow_nonfinite, warn);
    if (!pass.absorption->same_as(*pass.emission)) {
      check_voxels(*pass.absorption, at + ".absorption", pass.allow_nonfinite, warn);
    }
    check_voxels(pass.reflection, at + ".reflection", pass.allow_nonfinite, warn);
    if (pass.has_precomputed_gradient()) {
      check_voxels(*pass.gradient_x, at + ".gradient_x", pass.allow_nonfinite, warn);
      check_voxels(*pass.gradient_y, at + ".gradient_y", pass.allow_nonfinite, warn);
      check_voxels(*pass.gradient_z, at + ".gradient_z", pass.allow_nonfinite, warn);
    }
    if (pass.illumination) {
      check_voxels(*pass.illumination, at + ".illumination", pass.allow_nonfinite, warn);
    }
    if (pass.absorption->stats().negative > 0) {
      warn({"negative_absorption", at + ".absorption: has " +
                                       std::to_string(pass.absorption->stats().negative) +
                                       " negative voxels (they add light instead of absorbing)"});
    }
    if (pass.factors.absorption < 0.0f) {
      warn({"negative_absorption",
            at + ".factors.absorption: is negative (" + str(pass.factors.absorption) + ")"});
    }
    check_mode(pass, at);
    if (static_cast<int>(pass.interpolation) > static_cast<int>(Interpolation::catmull_rom)) {
      fail(at + ".interpolation",
           "is not an interpolation (code " + std::to_string(static_cast<int>(pass.interpolation)) +
               ")");
    }
    validate_shading(pass.shading, at + ".shading");
    // Only the composite and the isosurface draw reflected light.
    const bool lit_mode = pass.mode == RenderMode::composite || pass.mode == RenderMode::isosurface;
    const bool illuminate = lit_mode && shading_reflects(pass);
    if (lit_mode && !illuminate && pass.shading.model != ShadingModel::none) {
      warn({"no_reflected_light",
            at + (pass.shading.model == ShadingModel::table
                      ? ": no illumination table or no lights, so no reflected light is rendered"
                      : ": no lights and no headlight, so no reflected light is rendered")});
    }

    if (pass.masks.size() > 1) {
      fail(at + ".masks", "at most one masked factor set per pass is supported, got " +
                              std::to_string(pass.masks.size()));
    }
    core::MaskParams mask{};
    if (!pass.masks.empty()) {
      const MaskedFactors& mf = pass.masks.front();
      const std::string mat = at + ".masks[0]";
      if (mf.mask.empty()) fail(mat + ".mask", "the mask is empty");
      if (mf.mask.leaves().size() > static_cast<std::size_t>(core::kMaxMaskLeaves) ||
          mf.mask.program().size() > static_cast<std::size_t>(core::kMaxMaskProgram)) {
        fail(mat + ".mask",
             "combines more than " + std::to_string(core::kMaxMaskLeaves) + " volumes");
      }
      require_finite(mf.factors.emission, mat + ".factors.emission");
      require_finite(mf.factors.absorption, mat + ".factors.absorption");
      require_finite(mf.factors.reflection, mat + ".factors.reflection");
      for (std::size_t l = 0; l < mf.mask.leaves().size(); ++l) {
        const Mask::Leaf& leaf = mf.mask.leaves()[l];
        const std::string lat = mat + ".mask.leaves[" + std::to_string(l) + "]";
        require_finite(leaf.threshold, lat + ".threshold");
        check_voxels(leaf.volume, lat, pass.allow_nonfinite, warn);
        mask.threshold[l] = leaf.threshold;
        // A leaf over the emission volume reads the sample's e (the same
        // fetch at the same point) instead of fetching it again.
        if (leaf.volume.same_as(*pass.emission)) mask.emission_leaves |= 1u << l;
      }
      mask.program_length = static_cast<int>(mf.mask.program().size());
      for (int c = 0; c < mask.program_length; ++c) mask.program[c] = mf.mask.program()[c];
      mask.f_e = mf.factors.emission;
      mask.f_a = mf.factors.absorption;
      mask.f_r = mf.factors.reflection;
      if (mf.factors.absorption < 0.0f) {
        warn({"negative_absorption",
              mat + ".factors.absorption: is negative (" + str(mf.factors.absorption) + ")"});
      }
    }

    validate_clipping(pass.clipping, at + ".clipping");

    PreparedPass pp;
    pp.pass = &pass;
    pp.lights = pass.lights;
    const Dims n = pass.emission->dims();
    pp.clips = clip_slabs(pass.clipping, n, pass.element_size);
    core::PassParams& p = pp.params;
    p.box_half = box_half_extent(n, pass.element_size);
    p.grad_offset = {1.0f / static_cast<float>(n.x), 1.0f / static_cast<float>(n.y),
                     1.0f / static_cast<float>(n.z)};
    p.grad_dq = {p.grad_offset.x / (2.0f * p.box_half.x), p.grad_offset.y / (2.0f * p.box_half.y),
                 p.grad_offset.z / (2.0f * p.box_half.z)};
    p.grad_scale =
        pass.gradient_mode == GradientMode::on_the_fly_original
            ? Vec3{0.5f, 0.5f, 0.5f}
            : Vec3{0.5f / p.grad_offset.x, 0.5f / p.grad_offset.y, 0.5f / p.grad_offset.z};
    // Extreme spacing ratios give a box that is flat (b -> 0), infinite or NaN in float, where
    // box coordinates become NaN (found by fuzz_scene).
    for (float b : {p.box_half.y, p.box_half.z}) {
      if (!(b >= 1e-30f && b <= 1e30f)) {
        fail(at + ".element_size",
             "gives a box of half-extents (1, " + num(p.box_half.y) + ", " + num(p.box_half.z) +
                 "); the ratios of s*n between axes must lie in [1e-30, 1e30]");
      }
    }
    p.color = pass.color;
    p.step = pass.step ? *pass.step : default_step(n);
    // The longest segment inside the box is its diagonal 2|b| (found by fuzz_scene: a step of
    // 1e-30 overflowed the integrator's int sample count; small steps took hours).
    const double diagonal =
        2.0 * std::sqrt(double(p.box_half.x) * p.box_half.x + double(p.box_half.y) * p.box_half.y +
                        double(p.box_half.z) * p.box_half.z);
    if (diagonal / p.step > core::kMaxSamplesPerRay - 1) {
      fail(at + ".step", std::string(pass.step ? "" : "the default ") + "step " + num(p.step) +
                             " gives " + num(diagonal / p.step) +
                             " samples along the box diagonal " + num(diagonal) + "; at most " +
                             std::to_string(core::kMaxSamplesPerRay) + " are allowed");
    }
    p.tau = pass.opacity_threshold;
    p.f_e = pass.factors.emission;
    p.f_a = pass.factors.absorption;
    p.f_r = pass.factors.reflection;
    p.lights = nullptr;
    p.light_count = static_cast<int>(pass.lights.size());
    p.mask = mask;
    p.precomputed_gradient = pass.has_precomputed_gradient();
    p.illuminate = illuminate;
    p.clips = nullptr;
    p.clip_count = static_cast<int>(pp.clips.size());
    set_mode_params(pass, p);
    p.transfer = transfer_params(pass, at);
    p.interpolation = static_cast<int>(pass.interpolation);
    set_shading_params(pass.shading, p);
    scene.passes.push_back(std::move(pp));
  }
  warn_extent_mismatch(passes, warn);
  if (combine == PassCombine::composite) prepare_combined(passes, scene);
  return scene;
}

void prepare_combined(std::span<const Pass> passes, PreparedScene& scene) {
  if (passes.size() > static_cast<std::size_t>(core::kMaxCombinedPasses)) {
    fail("passes", "combine \"composite\" takes at most " +
                       std::to_string(core::kMaxCombinedPasses) + " passes, got " +
                       std::to_string(passes.size()));
  }
  // The combined march composites (SPEC §6); a pass in another rendering mode has no
  // absorption and colour per sample to mix.
  for (std::size_t i = 0; i < passes.size(); ++i) {
    if (passes[i].mode != RenderMode::composite) {
      fail("passes[" + std::to_string(i) + "].mode",
           "combine \"composite\" composites every pass in one march, so each pass must be in "
           "mode \"composite\", got \"" + std::string(to_string(passes[i].mode)) + "\"");
    }
  }
  core::CombinedParams c;
  c.pass_count = static_cast<int>(scene.passes.size());
  std::size_t finest = 0;
  Vec3 reach{0.0f, 0.0f, 0.0f};  // the half extents of the smallest box holding every box
  for (std::size_t i = 0; i < scene.passes.size(); ++i) {
    const core::PassParams& p = scene.passes[i].params;
    if (i == 0 || p.step < c.step) {
      c.step = p.step;
      finest = i;
    }
    c.tau = i == 0 ? p.tau : std::max(c.tau, p.tau);
    reach = {std::max(reach.x, p.box_half.x), std::max(reach.y, p.box_half.y),
             std::max(reach.z, p.box_half.z)};
  }
  const double diagonal = 2.0 * std::sqrt(double(reach.x) * reach.x + double(reach.y) * reach.y +
                                          double(reach.z) * reach.z);
  if (diagonal / c.step > core::kMaxSamplesPerRay - 1) {
    fail("passes[" + std::to_string(finest) + "].step",
         "the combined march's step " + num(c.step) + " (the smallest of the passes') gives " +
             num(diagonal / c.step) + " samples across the passes' boxes (diagonal " +
             num(diagonal) + "); at most " + std::to_string(core::kMaxSamplesPerRay) +
             " are allowed");
  }
  for (PreparedPass& pp : scene.passes) pp.params.step = c.step;
  scene.combine = PassCombine::composite;
  scene.combined = c;
}

namespace {

/// The largest |value| of a volume's samples (in stored units, SPEC §1).
double max_abs(const Volume& v) {
  double m = 0.0;
  const auto scan = [&m](auto samples) {
    for (const auto x : samples) {
      const double d = std::abs(static_cast<double>(x));
      if (std::isfinite(d)) m = std::max(m, d);
    }
  };
  switch (v.type()) {
    case SampleType::uint8:
      scan(v.view<std::uint8_t>());
      break;
    case SampleType::uint16:
      scan(v.view<std::uint16_t>());
      break;
    case SampleType::float32:
      scan(v.view<float>());
      break;
  }
  return m;
}

bool has_nonfinite_voxels(const Pass& pass) {
  const auto bad = [](const Volume& v) { return v.stats().nonfinite > 0; };
  if ((pass.emission && bad(*pass.emission)) || (pass.absorption && bad(*pass.absorption)) ||
      bad(pass.reflection) || (pass.illumination && bad(*pass.illumination))) {
    return true;
  }
  if (pass.has_precomputed_gradient() &&
      (bad(*pass.gradient_x) || bad(*pass.gradient_y) || bad(*pass.gradient_z))) {
    return true;
  }
  for (const MaskedFactors& mf : pass.masks) {
    for (const Mask::Leaf& leaf : mf.mask.leaves()) {
      if (bad(leaf.volume)) return true;
    }
  }
  return false;
}

}  // namespace

void check_rendered_image(std::span<const Pass> passes, Image& image,
                          const std::function<void(Warning)>& warn) {
  std::size_t nonfinite = 0;
  for (float v : image.rgba) nonfinite += std::isfinite(v) ? 0 : 1;
  if (nonfinite == 0) return;

  std::string allowed;
  for (std::size_t i = 0; i < passes.size(); ++i) {
    if (passes[i].allow_nonfinite && has_nonfinite_voxels(passes[i])) {
      allowed += (allowed.empty() ? "passes[" : ", passes[") + std::to_string(i) + "]";
    }
  }
  if (!allowed.empty()) {
    for (float& v : image.rgba) {
      if (!std::isfinite(v)) v = 0.0f;
    }
    // No count in the message: a movie would repeat the warning with every frame's.
    warn({"nonfinite_pixels", "image: NaN/Inf values from the NaN/Inf voxels allowed in " +
                                  allowed + " were set to 0"});
    return;
  }

  // Every input is finite (prepare_scene checked), so the light along some rays overflowed.
  // Negative absorption makes light grow exponentially along a ray (it was warned about).
  for (std::size_t i = 0; i < passes.size(); ++i) {
    const Pass& pass = passes[i];
    const std::string at = "passes[" + std::to_string(i) + "]";
    std::string negative;
    if (pass.factors.absorption < 0.0f) negative = at + ".factors.absorption";
    if (pass.absorption && pass.absorption->stats().negative > 0) negative = at + ".absorption";
    if (!negative.empty()) {
      throw Error(ErrorCategory::invalid_argument, negative,
                  "the rendered image holds " + std::to_string(nonfinite) +
                      " NaN/Inf values: negative absorption made the light along some rays "
                      "exceed float's range (3.4e38)");
    }
  }
  // Otherwise the largest input is the likely cause.
  std::string cause = "passes";
  double largest = 0.0;
  const auto consider = [&](double value, const std::string& name) {
    if (std::abs(value) > largest) {
      largest = std::abs(value);
      cause = name;
    }
  };
  const auto consider3 = [&](Vec3 v, const std::string& name) {
    consider(std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}), name);
  };
  for (std::size_t i = 0; i < passes.size(); ++i) {
    const Pass& pass = passes[i];
    const std::string at = "passes[" + std::to_string(i) + "]";
    consider(pass.factors.emission, at + ".factors.emission");
    consider(pass.factors.absorption, at + ".factors.absorption");
    consider(pass.factors.reflection, at + ".factors.reflection");
    consider3(pass.color, at + ".color");
    for (std::size_t l = 0; l < pass.lights.size(); ++l) {
      consider3(pass.lights[l].color, at + ".lights[" + std::to_string(l) + "].color");
    }
    if (pass.shading.headlight) consider3(*pass.shading.headlight, at + ".shading.headlight");
    for (const MaskedFactors& mf : pass.masks) {
      consider(mf.factors.emission, at + ".masks[0].factors.emission");
      consider(mf.factors.absorption, at + ".masks[0].factors.absorption");
      consider(mf.factors.reflection, at + ".masks[0].factors.reflection");
    }
    if (pass.emission) consider(max_abs(*pass.emission), at + ".emission");
    if (pass.absorption) consider(max_abs(*pass.absorption), at + ".absorption");
    consider(max_abs(pass.reflection), at + ".reflection");
    if (pass.illumination) consider(max_abs(*pass.illumination), at + ".illumination");
  }
  throw Error(ErrorCategory::invalid_argument, cause,
              "the rendered image holds " + std::to_string(nonfinite) +
                  " NaN/Inf values: the light along some rays exceeds float's range (3.4e38); "
                  "the largest value of the scene is this one's, " +
                  num(largest));
}

}  // namespace volren::detail
