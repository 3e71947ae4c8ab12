// Float64 evaluation of the combined march (see reference_combine.hpp), from docs/combine.md
// and SPEC §2-6 only.
#include "support/reference_combine.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>

#include "support/reference.hpp"
#include "support/reference_field.hpp"

namespace volren::test {
namespace {

using V = ref::D3;
using ref::dot;
double len(V a) { return ref::norm(a); }
V of(Vec3 v) { return ref::to_d3(v); }
double at(V a, int axis) { return a[axis]; }

// A volume sampled as a function of q (SPEC §1, §2).
struct Grid : ref::Field {
  using ref::Field::Field;
  double operator()(V q) const { return sample(q); }
};

double angle(V a, V b) {
  const double d = len(a) * len(b);
  return d <= 1e-30 ? 0.0 : std::acos(std::clamp(dot(a, b) / d, -1.0, 1.0));
}

// One pass: its fields, factors, box and colour rule (SPEC §5 with the common step).
struct Medium {
  Grid E, A, Rf;
  std::optional<Grid> G[3], L;
  std::vector<Grid> leaves;
  std::vector<double> thresholds;
  std::vector<int> program;
  double m_e = 1, m_a = 1, m_r = 1;
  std::vector<Light> lights;
  double f_e, f_a, f_r, step, tau;
  V C, b, h;
  bool original;

  explicit Medium(const Pass& p)
      : E(*p.emission),
        A(*p.absorption),
        Rf(p.reflection),
        lights(p.lights),
        f_e(p.factors.emission),
        f_a(p.factors.absorption),
        f_r(p.factors.reflection),
        step(p.step ? *p.step : reference_default_step(p.emission->dims())),
        tau(p.opacity_threshold),
        C(of(p.color)),
        original(p.gradient_mode == GradientMode::on_the_fly_original) {
    if (p.has_precomputed_gradient()) {
      G[0].emplace(*p.gradient_x);
      G[1].emplace(*p.gradient_y);
      G[2].emplace(*p.gradient_z);
    }
    if (p.illumination) L.emplace(*p.illumination);
    if (!p.masks.empty()) {
      for (const Mask::Leaf& leaf : p.masks[0].mask.leaves()) {
        leaves.emplace_back(leaf.volume);
        thresholds.push_back(leaf.threshold);
      }
      program = p.masks[0].mask.program();
      m_e = p.masks[0].factors.emission;
      m_a = p.masks[0].factors.absorption;
      m_r = p.masks[0].factors.reflection;
    }
    const Dims n = p.emission->dims();
    const V s = of(p.element_size);
    const double wx = s.x * static_cast<double>(n.x);
    b = {1.0, s.y * static_cast<double>(n.y) / wx, s.z * static_cast<double>(n.z) / wx};
    h = {1.0 / static_cast<double>(n.x), 1.0 / static_cast<double>(n.y),
         1.0 / static_cast<double>(n.z)};
  }

  V box(V p) const {
    return {(p.x + b.x) / (2 * b.x), (p.y + b.y) / (2 * b.y), (p.z + b.z) / (2 * b.z)};
  }

  bool masked(V q) const {
    if (program.empty()) return false;
    std::vector<bool> st;
    for (int code : program) {
      if (code >= 0) {
        st.push_back(leaves[code](q) > thresholds[code]);
        continue;
      }
      const bool r = st.back();
      st.pop_back();
      const bool l = st.back();
      st.pop_back();
      st.push_back(code == -1 ? (l || r) : (code == -2 ? (l && r) : (l && !r)));
    }
    return st.back();
  }

  // The ray's interval [t0, t1] in this pass's box; false when it misses.
  bool interval(V o, V w, double& t0, double& t1) const {
    double lo = -std::numeric_limits<double>::infinity(), hi = -lo;
    for (int a = 0; a < 3; ++a) {
      const double oa = at(o, a), wa = at(w, a), half = at(b, a);
      if (wa == 0.0) {
        if (oa < -half || oa > half) return false;
        continue;
      }
      const double ta = (-half - oa) / wa, tb = (half - oa) / wa;
      lo = std::max(lo, std::min(ta, tb));
      hi = std::min(hi, std::max(ta, tb));
    }
    if (lo > hi || hi < 0.0) return false;
    t0 = std::max(lo, 0.0);
    t1 = hi;
    return true;
  }

  // Absorption a and colour s at p with common step dt (SPEC §5).
  void sample(V p, V eye, double dt, double& a, V& s) const {
    const V q = box(p);
    double e = f_e * E(q);
    a = f_a * A(q);
    double fr = f_r;
    if (masked(q)) {
      e *= m_e;
      a *= m_a;
      fr *= m_r;
    }
    s = (e * dt) * C;
    if (!L || lights.empty()) return;
    V g;
    if (G[0]) {
      g = {(*G[0])(q), (*G[1])(q), (*G[2])(q)};
    } else {
      auto Ew = [&](V x) { return E(box(x)); };
      const V sx{h.x, 0, 0}, sy{0, h.y, 0}, sz{0, 0, h.z};
      const V div = original ? V{2, 2, 2} : V{2 * h.x, 2 * h.y, 2 * h.z};
      g = {(Ew(p + sx) - Ew(p - sx)) / div.x, (Ew(p + sy) - Ew(p - sy)) / div.y,
           (Ew(p + sz) - Ew(p - sz)) / div.z};
    }
    const double gl = len(g);
    if (gl <= 1e-12) return;
    const V n = (-1.0 / gl) * g;
    const V li = eye - p;
    const double r = fr * Rf(q);
    for (const Light& l : lights) {
      const V lo = of(l.position) - p;
      const V lo_p = lo - dot(lo, n) * n, li_p = li - dot(li, n) * n;
      double gamma = angle(li_p, lo_p) / std::numbers::pi;
      if (len(li_p) <= 1e-6 * len(li) || len(lo_p) <= 1e-6 * len(lo)) gamma = 0.0;
      const double I =
          (*L)({angle(n, li) / std::numbers::pi, angle(n, lo) / std::numbers::pi, gamma});
      s = s + V{r * I * l.color.x * C.x, r * I * l.color.y * C.y, r * I * l.color.z * C.z};
    }
  }
};

}  // namespace

std::vector<double> reference_render_combined(std::span<const Pass> passes, const Camera& camera,
                                              int width, int height) {
  std::vector<Medium> media;
  for (const Pass& p : passes) media.emplace_back(p);
  double dt = std::numeric_limits<double>::infinity(), tau = 0.0;
  for (const Medium& m : media) {
    dt = std::min(dt, m.step);
    tau = std::max(tau, m.tau);
  }
  const Mat3& R = camera.rotation;
  const V x_axis{R.m[0][0], R.m[1][0], R.m[2][0]};
  const V y_axis{R.m[0][1], R.m[1][1], R.m[2][1]};
  const V z_axis{R.m[0][2], R.m[1][2], R.m[2][2]};
  const V o = camera.x_offset * x_axis - static_cast<double>(camera.distance) * z_axis;
  std::vector<double> out(static_cast<std::size_t>(width) * height * 4, 0.0);
  const std::size_t n = media.size();
  std::vector<double> first(n), last(n);
  std::vector<bool> hit(n);
  for (int py = 0; py < height; ++py) {
    for (int px = 0; px < width; ++px) {
      const double u = 2.0 * (px + 0.5) / width - 1.0;
      const double v = (2.0 * (py + 0.5) / height - 1.0) * (static_cast<double>(height) / width);
      const V d = u * x_axis + v * y_axis + static_cast<double>(camera.focal_length) * z_axis;
      const V w = (1.0 / len(d)) * d;
      double T0 = std::numeric_limits<double>::infinity(), T_end = -T0;
      for (std::size_t i = 0; i < n; ++i) {
        double t0 = 0.0, t1 = 0.0;
        hit[i] = media[i].interval(o, w, t0, t1);
        if (!hit[i]) continue;
        first[i] = t0;
        last[i] = t0 + std::floor((t1 - t0) / dt) * dt;  // t0_i + (n_i - 1) Delta
        T0 = std::min(T0, t0);
        T_end = std::max(T_end, last[i]);
      }
      double r = 0, g = 0, b = 0, alpha_sum = 0;
      for (long k = 0; T0 + static_cast<double>(k) * dt <= T_end + 1e-9 * dt; ++k) {
        const double t = T0 + static_cast<double>(k) * dt;
        const V p = o + t * w;
        double a = 0.0;
        V as{};
        for (std::size_t i = 0; i < n; ++i) {
          const double tol = 1e-9 * dt;  // the pass that starts first: t = t0_i exactly
          if (!hit[i] || t < first[i] - tol || t > last[i] + tol) continue;
          double ai;
          V si;
          media[i].sample(p, o, dt, ai, si);
          a += ai;
          as = as + ai * si;
        }
        if (a == 0.0) continue;
        const double alpha = 1.0 - std::exp(-a * dt);
        const double weight = (1.0 - alpha_sum) * alpha;
        r += weight * as.x / a;
        g += weight * as.y / a;
        b += weight * as.z / a;
        alpha_sum += weight;
        if (alpha_sum > tau) break;
      }
      double* px_out = &out[(static_cast<std::size_t>(py) * width + px) * 4];
      px_out[0] = r;
      px_out[1] = g;
      px_out[2] = b;
      px_out[3] = alpha_sum;
    }
  }
  return out;
}

}  // namespace volren::test
