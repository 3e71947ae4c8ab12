// Float64 evaluation of SPEC §2-6 (see reference.hpp). Written from the specification only.
#include "support/reference.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>

#include "support/reference_field.hpp"

namespace volren::test {
namespace {

using ref::component;
using ref::D3;
using ref::dot;
using ref::Field;
using ref::norm;
using ref::to_d3;

struct LightRef {
  D3 position;
  D3 color;
};

// Everything one pass needs, in double precision.
struct PassRef {
  Field emission;
  Field absorption;
  Field reflection;
  std::optional<Field> gradient[3];
  std::optional<Field> table;
  std::vector<LightRef> lights;
  double f_e, f_a, f_r;
  D3 color;
  double tau;
  double step;
  D3 b;  // box half extents
  D3 h;  // central-difference offsets (world units)
  bool original_gradient = false;  // GradientMode::on_the_fly_original
  // Pass::masks (at most one): leaf fields, thresholds, postfix program, factors inside.
  std::vector<Field> mask_leaves;
  std::vector<double> mask_thresholds;
  std::vector<int> mask_program;
  double m_e = 1.0, m_a = 1.0, m_r = 1.0;

  explicit PassRef(const Pass& pass)
      : emission(*pass.emission),
        absorption(*pass.absorption),
        reflection(pass.reflection),
        f_e(pass.factors.emission),
        f_a(pass.factors.absorption),
        f_r(pass.factors.reflection),
        color(to_d3(pass.color)),
        tau(pass.opacity_threshold),
        original_gradient(pass.gradient_mode == GradientMode::on_the_fly_original) {
    if (pass.gradient_x && pass.gradient_y && pass.gradient_z) {
      gradient[0].emplace(*pass.gradient_x);
      gradient[1].emplace(*pass.gradient_y);
      gradient[2].emplace(*pass.gradient_z);
    }
    if (pass.illumination) table.emplace(*pass.illumination);
    if (!pass.masks.empty()) {
      const MaskedFactors& mf = pass.masks.front();
      for (const Mask::Leaf& leaf : mf.mask.leaves()) {
        mask_leaves.emplace_back(leaf.volume);
        mask_thresholds.push_back(leaf.threshold);
      }
      mask_program = mf.mask.program();
      m_e = mf.factors.emission;
      m_a = mf.factors.absorption;
      m_r = mf.factors.reflection;
    }
    for (const Light& l : pass.lights) lights.push_back({to_d3(l.position), to_d3(l.color)});
    const Dims n = pass.emission->dims();
    const double nx = static_cast<double>(n.x);
    const double ny = static_cast<double>(n.y);
    const double nz = static_cast<double>(n.z);
    const D3 s = to_d3(pass.element_size);
    b = {1.0, (s.y * ny) / (s.x * nx), (s.z * nz) / (s.x * nx)};
    h = {1.0 / nx, 1.0 / ny, 1.0 / nz};
    step = pass.step ? static_cast<double>(*pass.step) : reference_default_step(n);
  }

  // The mask expression at q: leaves are "sample > threshold", combined by the
  // program's union (-1), intersection (-2) and difference (-3).
  bool inside_mask(D3 q) const {
    if (mask_program.empty()) return false;
    std::vector<bool> stack;
    for (int code : mask_program) {
      if (code >= 0) {
        stack.push_back(mask_leaves[code].sample(q) > mask_thresholds[code]);
        continue;
      }
      const bool rhs = stack.back();
      stack.pop_back();
      const bool lhs = stack.back();
      stack.pop_back();
      if (code == -1) stack.push_back(lhs || rhs);
      else if (code == -2) stack.push_back(lhs && rhs);
      else stack.push_back(lhs && !rhs);
    }
    return stack.back();
  }

  D3 box_coords(D3 p) const {
    return {(p.x + b.x) / (2.0 * b.x), (p.y + b.y) / (2.0 * b.y), (p.z + b.z) / (2.0 * b.z)};
  }
};

double angle(D3 a, D3 b) {
  const double denom = norm(a) * norm(b);
  if (denom <= 1e-30) return 0.0;
  return std::acos(std::clamp(dot(a, b) / denom, -1.0, 1.0));
}

// SPEC §5: gradient of the unscaled emission volume (or the precomputed one).
D3 gradient(const PassRef& P, D3 p, D3 q) {
  if (P.gradient[0])
    return {P.gradient[0]->sample(q), P.gradient[1]->sample(q), P.gradient[2]->sample(q)};
  const D3 ex{P.h.x, 0.0, 0.0};
  const D3 ey{0.0, P.h.y, 0.0};
  const D3 ez{0.0, 0.0, P.h.z};
  auto E = [&](D3 world) { return P.emission.sample(P.box_coords(world)); };
  // Divided by the offsets' span 2h (world units), or by 2 in the original toolbox's form.
  const D3 span =
      P.original_gradient ? D3{2.0, 2.0, 2.0} : D3{2.0 * P.h.x, 2.0 * P.h.y, 2.0 * P.h.z};
  return {(E(p + ex) - E(p - ex)) / span.x, (E(p + ey) - E(p - ey)) / span.y,
          (E(p + ez) - E(p - ez)) / span.z};
}

// SPEC §5: colour s of one sample at world point p seen from eye o.
D3 shade(const PassRef& P, D3 p, D3 q, D3 o, double e, double f_r) {
  D3 s = (e * P.step) * P.color;
  if (!P.table || P.lights.empty()) return s;
  const double r = f_r * P.reflection.sample(q);
  const D3 g = gradient(P, p, q);
  const double glen = norm(g);
  if (glen <= 1e-12) return s;
  const D3 n = (-1.0 / glen) * g;
  const D3 li = o - p;
  for (const LightRef& light : P.lights) {
    const D3 lo = light.position - p;
    const double alpha_l = angle(n, li) / std::numbers::pi;
    const double beta_l = angle(n, lo) / std::numbers::pi;
    const D3 lo_perp = lo - dot(lo, n) * n;
    const D3 li_perp = li - dot(li, n) * n;
    double gamma_l = angle(li_perp, lo_perp) / std::numbers::pi;
    if (norm(li_perp) <= 1e-6 * norm(li) || norm(lo_perp) <= 1e-6 * norm(lo)) gamma_l = 0.0;
    const double I = P.table->sample({alpha_l, beta_l, gamma_l});
    s.x += r * I * light.color.x * P.color.x;
    s.y += r * I * light.color.y * P.color.y;
    s.z += r * I * light.color.z * P.color.z;
  }
  return s;
}

struct Accum {
  double r = 0.0, g = 0.0, b = 0.0, a = 0.0;
};

// SPEC §3-§6 for one ray of one pass. `margin` is lowered to the closest decision seen.
Accum integrate(const PassRef& P, D3 o, D3 w, double& margin) {
  Accum acc;
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis) {
    const double oa = component(o, axis);
    const double wa = component(w, axis);
    const double half = component(P.b, axis);
    if (wa == 0.0) {
      margin = std::min(margin, std::abs(std::abs(oa) - half));
      if (oa < -half || oa > half) return acc;
      continue;
    }
    double ta = (-half - oa) / wa;
    double tb = (half - oa) / wa;
    if (ta > tb) std::swap(ta, tb);
    lo = std::max(lo, ta);
    hi = std::min(hi, tb);
  }
  margin = std::min(margin, std::abs(hi - lo));
  if (lo > hi || hi < 0.0) return acc;
  const double t0 = std::max(lo, 0.0);
  const double t1 = hi;
  for (long k = 0;; ++k) {
    const double t = t0 + static_cast<double>(k) * P.step;
    margin = std::min(margin, std::abs(t1 - t) / P.step);
    if (t > t1) break;
    const D3 p = o + t * w;
    const D3 q = P.box_coords(p);
    double e = P.f_e * P.emission.sample(q);
    double a = P.f_a * P.absorption.sample(q);
    double f_r = P.f_r;
    if (P.inside_mask(q)) {
      e *= P.m_e;
      a *= P.m_a;
      f_r *= P.m_r;
    }
    const double alpha = 1.0 - std::exp(-a * P.step);
    const D3 s = shade(P, p, q, o, e, f_r);
    const double weight = (1.0 - acc.a) * alpha;
    acc.r += weight * s.x;
    acc.g += weight * s.y;
    acc.b += weight * s.z;
    acc.a += weight;
    margin = std::min(margin, std::abs(acc.a - P.tau));
    if (acc.a > P.tau) break;
  }
  return acc;
}

}  // namespace

double reference_sample(const Volume& volume, double qx, double qy, double qz) {
  return Field(volume).sample({qx, qy, qz});
}

double reference_default_step(const Dims& n) {
  const double nx = static_cast<double>(n.x);
  const double ny = static_cast<double>(n.y);
  const double nz = static_cast<double>(n.z);
  const double shortest = std::min(
      {std::sqrt(nx * nx + ny * ny), std::sqrt(ny * ny + nz * nz), std::sqrt(nx * nx + nz * nz)});
  return 1.0 / (2.2 * shortest);
}

std::vector<double> reference_render(std::span<const Pass> passes, const Camera& camera, int width,
                                     int height, std::vector<double>* margins) {
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  std::vector<double> out(pixels * 4, 0.0);
  if (margins) margins->assign(pixels, std::numeric_limits<double>::infinity());

  std::vector<PassRef> refs;
  refs.reserve(passes.size());
  for (const Pass& pass : passes) refs.emplace_back(pass);

  // Mat3 is row-major; the camera axes are the columns.
  const Mat3& R = camera.rotation;
  const D3 x_axis{R.m[0][0], R.m[1][0], R.m[2][0]};
  const D3 y_axis{R.m[0][1], R.m[1][1], R.m[2][1]};
  const D3 z_axis{R.m[0][2], R.m[1][2], R.m[2][2]};
  const double d = camera.distance;
  const double f = camera.focal_length;
  const double c = camera.x_offset;
  const D3 o = c * x_axis - d * z_axis;
  const double W = width;
  const double H = height;

  for (int py = 0; py < height; ++py) {
    for (int px = 0; px < width; ++px) {
      const double u = 2.0 * (px + 0.5) / W - 1.0;
      const double v = (2.0 * (py + 0.5) / H - 1.0) * (H / W);
      const D3 dir = u * x_axis + v * y_axis + f * z_axis;
      const D3 w = (1.0 / norm(dir)) * dir;
      const std::size_t index = static_cast<std::size_t>(py) * width + px;
      double margin = std::numeric_limits<double>::infinity();
      for (const PassRef& P : refs) {
        const Accum acc = integrate(P, o, w, margin);
        out[index * 4 + 0] += acc.r;
        out[index * 4 + 1] += acc.g;
        out[index * 4 + 2] += acc.b;
        out[index * 4 + 3] += acc.a;
      }
      if (margins) (*margins)[index] = margin;
    }
  }
  return out;
}

double relative_l2(const Image& image, const std::vector<double>& ref) {
  double diff2 = 0.0;
  double ref2 = 0.0;
  const std::size_t n = std::min(image.rgba.size(), ref.size());
  for (std::size_t i = 0; i < n; ++i) {
    const double d = static_cast<double>(image.rgba[i]) - ref[i];
    diff2 += d * d;
    ref2 += ref[i] * ref[i];
  }
  // A size mismatch is an error of the whole image, never silently ignored.
  if (image.rgba.size() != ref.size()) return std::numeric_limits<double>::infinity();
  if (ref2 == 0.0) return std::sqrt(diff2);
  return std::sqrt(diff2 / ref2);
}

bool all_finite(const Image& image) {
  return std::all_of(image.rgba.begin(), image.rgba.end(),
                     [](float v) { return std::isfinite(v); });
}

}  // namespace volren::test
