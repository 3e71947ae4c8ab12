// Float64 reference of the rendering modes (see reference_modes.hpp).
#include "support/reference_modes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include "support/reference.hpp"
#include "support/reference_field.hpp"

namespace volren::test {
namespace {

constexpr double kPiD = 3.14159265358979323846;

using P3 = ref::D3;
using Grid = ref::Field;
using ref::to_d3;
double dot3(P3 a, P3 b) { return ref::dot(a, b); }
double len3(P3 a) { return ref::norm(a); }

struct ModePass {
  const Pass* pass;
  Grid emission, reflection;
  std::optional<Grid> table;
  std::optional<Grid> gradient[3];
  std::vector<Grid> leaves;
  P3 b, h, color;
  double step;
  ModePass(const Pass& p) : pass(&p), emission(*p.emission), reflection(p.reflection) {
    if (p.illumination) table.emplace(*p.illumination);
    if (p.has_precomputed_gradient()) {
      gradient[0].emplace(*p.gradient_x);
      gradient[1].emplace(*p.gradient_y);
      gradient[2].emplace(*p.gradient_z);
    }
    if (!p.masks.empty()) {
      for (const Mask::Leaf& l : p.masks.front().mask.leaves()) leaves.emplace_back(l.volume);
    }
    const Dims n = p.emission->dims();
    const double sx = p.element_size.x * double(n.x);
    b = {1.0, p.element_size.y * double(n.y) / sx, p.element_size.z * double(n.z) / sx};
    h = {1.0 / double(n.x), 1.0 / double(n.y), 1.0 / double(n.z)};
    color = to_d3(p.color);
    step = p.step ? double(*p.step) : reference_default_step(n);
  }
  P3 box(P3 p) const {
    return {(p.x + b.x) / (2 * b.x), (p.y + b.y) / (2 * b.y), (p.z + b.z) / (2 * b.z)};
  }
  bool inside_mask(P3 q) const {
    if (pass->masks.empty()) return false;
    const Mask& m = pass->masks.front().mask;
    std::vector<bool> stack;
    for (int code : m.program()) {
      if (code >= 0) {
        stack.push_back(leaves[code].sample(q) > m.leaves()[code].threshold);
        continue;
      }
      const bool y = stack.back();
      stack.pop_back();
      const bool x = stack.back();
      stack.pop_back();
      stack.push_back(code == Mask::kUnite       ? (x || y)
                      : code == Mask::kIntersect ? (x && y)
                                                 : (x && !y));
    }
    return stack.back();
  }
  // u = f_e * E(q), times the mask's emission factor inside it; f_r likewise.
  double value(P3 q, double* f_r = nullptr) const {
    double u = double(pass->factors.emission) * emission.sample(q);
    double r = pass->factors.reflection;
    if (inside_mask(q)) {
      u *= pass->masks.front().factors.emission;
      r *= pass->masks.front().factors.reflection;
    }
    if (f_r) *f_r = r;
    return u;
  }
  double angle(P3 x, P3 y) const {
    const double d = len3(x) * len3(y);
    if (!(d > 1e-30)) return 0.0;
    return std::acos(std::clamp(dot3(x, y) / d, -1.0, 1.0));
  }
  // SPEC §5 reflected light per unit colour and reflection sample: sum_l I_l K_l.
  P3 reflected(P3 p, P3 q, P3 eye) const {
    P3 g;
    if (gradient[0]) {
      g = {gradient[0]->sample(q), gradient[1]->sample(q), gradient[2]->sample(q)};
    } else {
      const bool original = pass->gradient_mode == GradientMode::on_the_fly_original;
      double gv[3];
      for (int a = 0; a < 3; ++a) {
        P3 off{};
        (a == 0 ? off.x : a == 1 ? off.y : off.z) = h[a];
        const double diff = emission.sample(box(p + off)) - emission.sample(box(p - off));
        gv[a] = diff / (original ? 2.0 : 2.0 * h[a]);
      }
      g = {gv[0], gv[1], gv[2]};
    }
    const double gl = len3(g);
    P3 sum{};
    if (!(gl > 1e-12)) return sum;
    const P3 nrm = (-1.0 / gl) * g;
    const P3 li = eye - p;
    const P3 li_perp = li - dot3(li, nrm) * nrm;
    for (const Light& light : pass->lights) {
      const P3 lo = to_d3(light.position) - p;
      const P3 lo_perp = lo - dot3(lo, nrm) * nrm;
      const double a = angle(nrm, li) / kPiD, bt = angle(nrm, lo) / kPiD;
      double c = 0.0;
      if (len3(li_perp) > 1e-6 * len3(li) && len3(lo_perp) > 1e-6 * len3(lo)) {
        c = angle(li_perp, lo_perp) / kPiD;
      }
      const double I = table->sample({a, bt, c});
      sum = sum + I * to_d3(light.color);
    }
    return sum;
  }
};

struct Pixel {
  double r = 0, g = 0, b = 0, a = 0;
  double t = std::numeric_limits<double>::quiet_NaN();
  double margin = std::numeric_limits<double>::infinity();
};

Pixel integrate(const ModePass& P, P3 o, P3 w) {
  Pixel px;
  double lo = -HUGE_VAL, hi = HUGE_VAL;
  for (int a = 0; a < 3; ++a) {
    if (w[a] == 0.0) {
      if (std::abs(o[a]) > P.b[a]) return px;
      continue;
    }
    double ta = (-P.b[a] - o[a]) / w[a], tb = (P.b[a] - o[a]) / w[a];
    if (ta > tb) std::swap(ta, tb);
    lo = std::max(lo, ta);
    hi = std::min(hi, tb);
  }
  if (lo > hi || hi < 0.0) return px;
  const double t0 = std::max(lo, 0.0);
  std::vector<double> u;
  for (long k = 0;; ++k) {
    const double t = t0 + double(k) * P.step;
    if (t > hi) break;
    u.push_back(P.value(P.box(o + t * w)));
  }
  if (u.empty()) return px;
  const Pass& pass = *P.pass;
  double value = 0.0;
  switch (pass.mode) {
    case RenderMode::mip:
      value = *std::max_element(u.begin(), u.end());
      break;
    case RenderMode::minip:
      value = *std::min_element(u.begin(), u.end());
      break;
    case RenderMode::average: {
      double s = 0.0;
      for (double x : u) s += x;
      value = s / double(u.size());
      break;
    }
    case RenderMode::attenuated_mip: {
      // A_k = u_k exp(-lambda (Delta / delta_x) sum_{j<k} clamp(u_j, 0, 1)), delta_x = 2 / n_x.
      const double per = pass.attenuation * P.step * double(P.emission.n(0)) / 2.0;
      double front = 0.0;
      value = -HUGE_VAL;
      for (double x : u) {
        value = std::max(value, x * std::exp(-per * front));
        front += std::clamp(x, 0.0, 1.0);
      }
      break;
    }
    case RenderMode::isosurface: {
      const double level = pass.iso_level;
      for (double x : u) px.margin = std::min(px.margin, std::abs(x - level));
      std::size_t k = 0;
      while (k < u.size() && !(u[k] >= level)) ++k;
      if (k == u.size()) return px;
      double t_hi = t0 + double(k) * P.step;
      if (k > 0) {
        double t_lo = t_hi - P.step;
        for (int i = 0; i < 60; ++i) {
          const double mid = 0.5 * (t_lo + t_hi);
          (P.value(P.box(o + mid * w)) >= level ? t_hi : t_lo) = mid;
        }
      }
      const P3 p = o + t_hi * w;
      const P3 q = P.box(p);
      double f_r = 1.0;
      (void)P.value(q, &f_r);
      const P3 c = level * P.color;
      P3 s = c;
      if (P.table && !pass.lights.empty()) {
        const double r = f_r * P.reflection.sample(q);
        const P3 I = P.reflected(p, q, o);
        s = {r * I.x * c.x, r * I.y * c.y, r * I.z * c.z};
      }
      px.r = s.x;
      px.g = s.y;
      px.b = s.z;
      px.a = 1.0;
      px.t = t_hi;
      return px;
    }
    case RenderMode::composite:
      break;
  }
  const P3 c = value * P.color;
  px.r = c.x;
  px.g = c.y;
  px.b = c.z;
  px.a = 1.0;
  return px;
}

}  // namespace

std::vector<double> reference_render_modes(std::span<const Pass> passes, const Camera& camera,
                                           int width, int height, std::vector<double>* iso_t,
                                           std::vector<double>* iso_margin) {
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  std::vector<double> out(pixels * 4, 0.0);
  if (iso_t) iso_t->assign(pixels, std::numeric_limits<double>::quiet_NaN());
  if (iso_margin) iso_margin->assign(pixels, std::numeric_limits<double>::infinity());
  const Mat3& R = camera.rotation;
  const P3 xa{R.m[0][0], R.m[1][0], R.m[2][0]};
  const P3 ya{R.m[0][1], R.m[1][1], R.m[2][1]};
  const P3 za{R.m[0][2], R.m[1][2], R.m[2][2]};
  const P3 o = double(camera.x_offset) * xa - double(camera.distance) * za;
  for (const Pass& pass : passes) {
    if (pass.mode == RenderMode::composite) {
      const std::vector<double> c = reference_render(std::span(&pass, 1), camera, width, height);
      for (std::size_t i = 0; i < out.size(); ++i) out[i] += c[i];
      continue;
    }
    const ModePass P(pass);
    for (int py = 0; py < height; ++py) {
      for (int px = 0; px < width; ++px) {
        const double u = 2.0 * (px + 0.5) / width - 1.0;
        const double v = (2.0 * (py + 0.5) / height - 1.0) * (double(height) / width);
        const P3 d = u * xa + v * ya + double(camera.focal_length) * za;
        const Pixel r = integrate(P, o, (1.0 / len3(d)) * d);
        const std::size_t i = static_cast<std::size_t>(py) * width + px;
        out[i * 4 + 0] += r.r;
        out[i * 4 + 1] += r.g;
        out[i * 4 + 2] += r.b;
        out[i * 4 + 3] += r.a;
        if (pass.mode == RenderMode::isosurface) {
          if (iso_t) (*iso_t)[i] = r.t;
          if (iso_margin) (*iso_margin)[i] = r.margin;
        }
      }
    }
  }
  return out;
}

}  // namespace volren::test
