// Validation (SPEC §12) and reduction of the public scene to integrator parameters.
#include "render/prepare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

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
                            const std::function<void(Warning)>& warn) {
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
    const bool illuminate = pass.illumination.has_value() && !pass.lights.empty();
    if (!illuminate) {
      warn({"no_reflected_light",
            at + ": no illumination table or no lights, so no reflected light is rendered"});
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

    PreparedPass pp;
    pp.pass = &pass;
    pp.lights = pass.lights;
    const Dims n = pass.emission->dims();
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
    p.transfer = transfer_params(pass, at);
    scene.passes.push_back(std::move(pp));
  }
  warn_extent_mismatch(passes, warn);
  return scene;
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
