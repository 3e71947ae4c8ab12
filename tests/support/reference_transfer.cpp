// Float64 reference for passes with transfer functions (reference_transfer.hpp).
#include "support/reference_transfer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "support/reference.hpp"
#include "support/reference_field.hpp"

namespace volren::test {
namespace {

using ref::D3;
using ref::dot;
using ref::norm;
using Grid = ref::Field;
D3 d3(Vec3 v) { return ref::to_d3(v); }

double angle(D3 a, D3 b) {
  const double d = norm(a) * norm(b);
  if (d <= 1e-30) return 0.0;
  return std::acos(std::clamp(dot(a, b) / d, -1.0, 1.0));
}

}  // namespace

void reference_colormap(const Colormap& map, double t, double rgb[3]) {
  const auto& p = map.points();
  auto put = [&](const ColorPoint& c) {
    rgb[0] = c.color.x;
    rgb[1] = c.color.y;
    rgb[2] = c.color.z;
  };
  if (t <= p.front().position) return put(p.front());
  if (t >= p.back().position) return put(p.back());
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (t <= p[i].position) {
      const double x0 = p[i - 1].position, x1 = p[i].position;
      const double w = (t - x0) / (x1 - x0);
      rgb[0] = (1 - w) * p[i - 1].color.x + w * p[i].color.x;
      rgb[1] = (1 - w) * p[i - 1].color.y + w * p[i].color.y;
      rgb[2] = (1 - w) * p[i - 1].color.z + w * p[i].color.z;
      return;
    }
  }
}

double reference_curve(const OpacityCurve& curve, double x) {
  const auto& p = curve.points();
  if (x <= p.front().value) return p.front().opacity;
  if (x >= p.back().value) return p.back().opacity;
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (x <= p[i].value) {
      const double w = (x - p[i - 1].value) / (p[i].value - p[i - 1].value);
      return (1 - w) * p[i - 1].opacity + w * p[i].opacity;
    }
  }
  return p.back().opacity;
}

std::vector<double> reference_render_transfer(const Pass& pass, const Camera& camera, int width,
                                              int height) {
  if (!pass.masks.empty() || pass.has_precomputed_gradient() ||
      pass.gradient_mode != GradientMode::on_the_fly) {
    throw std::invalid_argument(
        "reference_render_transfer: masks and gradient volumes are not "
        "covered");
  }
  const Grid E(*pass.emission), A(*pass.absorption), Rf(pass.reflection);
  std::optional<Grid> L;
  if (pass.illumination) L.emplace(*pass.illumination);
  // t = v through E's window, or E's automatic window where E has none (docs/transfer.md).
  std::optional<Window> t_window;
  if (!pass.emission->effective_window()) t_window = pass.emission->auto_window();
  auto t_of = [&](double v) {
    if (!t_window) return v;
    return std::clamp((v - t_window->lo) / (t_window->hi - t_window->lo), 0.0, 1.0);
  };
  const Dims n = pass.emission->dims();
  const D3 s = d3(pass.element_size);
  const D3 b{1.0, s.y * n.y / (s.x * n.x), s.z * n.z / (s.x * n.x)};
  const D3 h{1.0 / n.x, 1.0 / n.y, 1.0 / n.z};
  const double step = pass.step ? *pass.step : reference_default_step(n);
  const double f_e = pass.factors.emission, f_a = pass.factors.absorption,
               f_r = pass.factors.reflection;
  const D3 C = d3(pass.color);
  auto box = [&](D3 p) {
    return D3{(p.x + b.x) / (2 * b.x), (p.y + b.y) / (2 * b.y), (p.z + b.z) / (2 * b.z)};
  };
  auto grad = [&](D3 p) {
    auto e = [&](D3 w) { return E.sample(box(w)); };
    return D3{(e(p + D3{h.x, 0, 0}) - e(p - D3{h.x, 0, 0})) / (2 * h.x),
              (e(p + D3{0, h.y, 0}) - e(p - D3{0, h.y, 0})) / (2 * h.y),
              (e(p + D3{0, 0, h.z}) - e(p - D3{0, 0, h.z})) / (2 * h.z)};
  };

  const Mat3& R = camera.rotation;
  const D3 xa{R.m[0][0], R.m[1][0], R.m[2][0]}, ya{R.m[0][1], R.m[1][1], R.m[2][1]},
      za{R.m[0][2], R.m[1][2], R.m[2][2]};
  const D3 o = camera.x_offset * xa - static_cast<double>(camera.distance) * za;
  std::vector<double> out(static_cast<std::size_t>(width) * height * 4, 0.0);
  for (int py = 0; py < height; ++py) {
    for (int px = 0; px < width; ++px) {
      const double u = 2.0 * (px + 0.5) / width - 1.0;
      const double v = (2.0 * (py + 0.5) / height - 1.0) * (double(height) / width);
      D3 w = u * xa + v * ya + static_cast<double>(camera.focal_length) * za;
      w = (1.0 / norm(w)) * w;
      double t0 = -std::numeric_limits<double>::infinity(),
             t1 = std::numeric_limits<double>::infinity();
      bool miss = false;
      const double oc[3] = {o.x, o.y, o.z}, wc[3] = {w.x, w.y, w.z}, bc[3] = {b.x, b.y, b.z};
      for (int a = 0; a < 3; ++a) {
        if (wc[a] == 0.0) {
          if (std::abs(oc[a]) > bc[a]) miss = true;
          continue;
        }
        double ta = (-bc[a] - oc[a]) / wc[a], tb = (bc[a] - oc[a]) / wc[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
      }
      if (miss || t0 > t1 || t1 < 0.0) continue;
      t0 = std::max(t0, 0.0);
      double S[4] = {0, 0, 0, 0};
      for (long k = 0;; ++k) {
        const double t = t0 + k * step;
        if (t > t1) break;
        const D3 p = o + t * w;
        const D3 q = box(p);
        const double val = E.sample(q);
        double a = pass.opacity ? reference_curve(*pass.opacity, t_of(val)) : A.sample(q);
        a *= f_a;
        if (pass.gradient_opacity) a *= reference_curve(*pass.gradient_opacity, norm(grad(p)));
        double mat[3] = {C.x, C.y, C.z};
        double em[3] = {val * C.x, val * C.y, val * C.z};
        if (pass.colormap) {
          double c[3];
          reference_colormap(*pass.colormap, t_of(val), c);
          for (int i = 0; i < 3; ++i) mat[i] = em[i] = c[i] * (i == 0 ? C.x : i == 1 ? C.y : C.z);
        }
        double col[3] = {f_e * step * em[0], f_e * step * em[1], f_e * step * em[2]};
        if (L && !pass.lights.empty()) {
          const double r = f_r * Rf.sample(q);
          const D3 g = grad(p);
          const double gl = norm(g);
          if (gl > 1e-12) {
            const D3 nn = (-1.0 / gl) * g;
            const D3 li = o - p;
            for (const Light& light : pass.lights) {
              const D3 lo = d3(light.position) - p;
              const D3 lo_p = lo - dot(lo, nn) * nn, li_p = li - dot(li, nn) * nn;
              double gamma = angle(li_p, lo_p) / std::numbers::pi;
              if (norm(li_p) <= 1e-6 * norm(li) || norm(lo_p) <= 1e-6 * norm(lo)) gamma = 0.0;
              const double I = L->sample(
                  {angle(nn, li) / std::numbers::pi, angle(nn, lo) / std::numbers::pi, gamma});
              col[0] += r * I * light.color.x * mat[0];
              col[1] += r * I * light.color.y * mat[1];
              col[2] += r * I * light.color.z * mat[2];
            }
          }
        }
        const double alpha = 1.0 - std::exp(-a * step);
        const double wgt = (1.0 - S[3]) * alpha;
        for (int i = 0; i < 3; ++i) S[i] += wgt * col[i];
        S[3] += wgt;
        if (S[3] > pass.opacity_threshold) break;
      }
      const std::size_t idx = (static_cast<std::size_t>(py) * width + px) * 4;
      for (int i = 0; i < 4; ++i) out[idx + i] = S[i];
    }
  }
  return out;
}

}  // namespace volren::test
