// Float64 evaluation of the shading models (see reference_shading.hpp), written from
// docs/shading.md and SPEC §3-6.
#include "support/reference_shading.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "support/reference.hpp"
#include "support/reference_field.hpp"

namespace volren::test {
namespace {

using R3 = ref::D3;
using ref::dot;
using ref::norm;
R3 unit(R3 a) {
  const double n = norm(a);
  return n > 1e-300 ? (1.0 / n) * a : R3{};
}
R3 of(Vec3 v) { return ref::to_d3(v); }
R3 times(R3 a, R3 b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }

struct Ref {
  const Pass& pass;
  R3 b, h, color;
  double step;
  std::vector<Light> lights;  // the pass's, plus the headlight (position set per ray)

  explicit Ref(const Pass& p) : pass(p) {
    const Dims n = p.emission->dims();
    const double nx = n.x, ny = n.y, nz = n.z;
    const R3 s = of(p.element_size);
    b = {1.0, s.y * ny / (s.x * nx), s.z * nz / (s.x * nx)};
    h = {1.0 / nx, 1.0 / ny, 1.0 / nz};
    step = p.step ? double(*p.step) : reference_default_step(n);
    color = of(p.color);
    lights = p.lights;
    if (p.shading.headlight) lights.push_back(Light{{}, *p.shading.headlight});
  }
  R3 box(R3 p) const {
    return {(p.x + b.x) / (2 * b.x), (p.y + b.y) / (2 * b.y), (p.z + b.z) / (2 * b.z)};
  }
  double sample(const Volume& v, R3 p) const {
    const R3 q = box(p);
    return reference_sample(v, q.x, q.y, q.z);
  }
  R3 gradient(R3 p) const {
    const Volume& E = *pass.emission;
    const bool original = pass.gradient_mode == GradientMode::on_the_fly_original;
    const double dx = sample(E, p + R3{h.x, 0, 0}) - sample(E, p - R3{h.x, 0, 0});
    const double dy = sample(E, p + R3{0, h.y, 0}) - sample(E, p - R3{0, h.y, 0});
    const double dz = sample(E, p + R3{0, 0, h.z}) - sample(E, p - R3{0, 0, h.z});
    if (original) return {dx / 2, dy / 2, dz / 2};
    return {dx / (2 * h.x), dy / (2 * h.y), dz / (2 * h.z)};
  }
  double angle(R3 a, R3 c) const {
    const double d = norm(a) * norm(c);
    if (d <= 1e-30) return 0.0;
    return std::acos(std::clamp(dot(a, c) / d, -1.0, 1.0));
  }

  // Reflected light per unit r at p seen from eye o, times the material colour (docs/shading.md).
  R3 reflected(R3 p, R3 o) const {
    const Shading& sh = pass.shading;
    const R3 g = gradient(p);
    const double gl = norm(g);
    const bool phong = sh.model == ShadingModel::blinn_phong;
    if (gl <= 1e-12) return phong ? double(sh.blinn_phong.ambient) * color : R3{};
    const R3 n = (-1.0 / gl) * g;
    const R3 V = unit(o - p);
    R3 diffuse, specular;
    for (std::size_t l = 0; l < lights.size(); ++l) {
      const bool head = sh.headlight && l + 1 == lights.size();
      const R3 lp = head ? o : of(lights[l].position);
      const R3 K = of(lights[l].color);
      if (sh.model == ShadingModel::table) {
        const R3 li = o - p, lo = lp - p;
        const double a = angle(n, li) / std::numbers::pi, be = angle(n, lo) / std::numbers::pi;
        const R3 li_p = li - dot(li, n) * n, lo_p = lo - dot(lo, n) * n;
        double c = angle(li_p, lo_p) / std::numbers::pi;
        if (norm(li_p) <= 1e-6 * norm(li) || norm(lo_p) <= 1e-6 * norm(lo)) c = 0.0;
        diffuse = diffuse + reference_sample(*pass.illumination, a, be, c) * K;
        continue;
      }
      const R3 L = unit(lp - p);
      diffuse = diffuse + std::abs(dot(n, L)) * K;
      if (phong) {
        const R3 nv = dot(n, V) < 0 ? -1.0 * n : n;
        const double nh = dot(nv, unit(L + V));
        if (nh > 0) specular = specular + std::pow(nh, double(sh.blinn_phong.shininess)) * K;
      }
    }
    if (!phong) return times(diffuse, color);
    const BlinnPhong& m = sh.blinn_phong;
    const R3 d = R3{m.ambient, m.ambient, m.ambient} + double(m.diffuse) * diffuse;
    return times(d, color) + double(m.specular) * specular;
  }

  bool reflects() const {
    const bool light = !lights.empty();
    switch (pass.shading.model) {
      case ShadingModel::table:
        return pass.illumination && light;
      case ShadingModel::lambert:
        return light;
      case ShadingModel::blinn_phong:
        return light || pass.shading.blinn_phong.ambient != 0.0f;
      case ShadingModel::none:
        return false;
    }
    return false;
  }

  // SPEC §4-6 along o + t w.
  void integrate(R3 o, R3 w, double* out) const {
    double lo = -INFINITY, hi = INFINITY;
    const double oc[3] = {o.x, o.y, o.z}, wc[3] = {w.x, w.y, w.z}, bc[3] = {b.x, b.y, b.z};
    for (int a = 0; a < 3; ++a) {
      if (wc[a] == 0.0) {
        if (std::abs(oc[a]) > bc[a]) return;
        continue;
      }
      double t0 = (-bc[a] - oc[a]) / wc[a], t1 = (bc[a] - oc[a]) / wc[a];
      if (t0 > t1) std::swap(t0, t1);
      lo = std::max(lo, t0);
      hi = std::min(hi, t1);
    }
    if (lo > hi || hi < 0) return;
    const double t0 = std::max(lo, 0.0);
    const bool lit = reflects();
    double acc[4] = {0, 0, 0, 0};
    for (long k = 0;; ++k) {
      const double t = t0 + double(k) * step;
      if (t > hi) break;
      const R3 p = o + t * w;
      const double e = pass.factors.emission * sample(*pass.emission, p);
      const double A = pass.factors.absorption * sample(*pass.absorption, p);
      R3 s = (e * step) * color;
      if (lit) {
        const double r = pass.factors.reflection * sample(pass.reflection, p);
        if (r != 0.0) s = s + r * reflected(p, o);
      }
      const double wgt = (1.0 - acc[3]) * (1.0 - std::exp(-A * step));
      acc[0] += wgt * s.x;
      acc[1] += wgt * s.y;
      acc[2] += wgt * s.z;
      acc[3] += wgt;
      if (acc[3] > pass.opacity_threshold) break;
    }
    for (int c = 0; c < 4; ++c) out[c] += acc[c];
  }
};

}  // namespace

std::vector<double> reference_render_shading(std::span<const Pass> passes, const Camera& camera,
                                             int width, int height) {
  std::vector<double> out(std::size_t(width) * height * 4, 0.0);
  std::vector<Ref> refs;
  for (const Pass& p : passes) refs.emplace_back(p);
  const Mat3& M = camera.rotation;  // row-major; the camera axes are its columns
  const R3 xa{M.m[0][0], M.m[1][0], M.m[2][0]};
  const R3 ya{M.m[0][1], M.m[1][1], M.m[2][1]};
  const R3 za{M.m[0][2], M.m[1][2], M.m[2][2]};
  const R3 o = double(camera.x_offset) * xa - double(camera.distance) * za;
  for (int py = 0; py < height; ++py) {
    for (int px = 0; px < width; ++px) {
      const double u = 2.0 * (px + 0.5) / width - 1.0;
      const double v = (2.0 * (py + 0.5) / height - 1.0) * (double(height) / width);
      const R3 w = unit(u * xa + v * ya + double(camera.focal_length) * za);
      double* px_out = &out[(std::size_t(py) * width + px) * 4];
      for (const Ref& r : refs) r.integrate(o, w, px_out);
    }
  }
  return out;
}

}  // namespace volren::test
