// Float64 reference of the cubic interpolations (see reference_interpolation.hpp).
#include "support/reference_interpolation.hpp"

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

std::vector<double> voxels(const Volume& volume) {
  std::vector<double> v;
  v.reserve(volume.voxel_count());
  switch (volume.type()) {
    case SampleType::float32:
      for (float x : volume.view<float>()) v.push_back(x);
      break;
    case SampleType::uint16:
      for (std::uint16_t x : volume.view<std::uint16_t>()) v.push_back(x);
      break;
    case SampleType::uint8:
      for (std::uint8_t x : volume.view<std::uint8_t>()) v.push_back(x);
      break;
  }
  return v;
}

// Thomas algorithm for the tridiagonal interpolation conditions of one line.
void solve_line(std::vector<double>& v, std::size_t start, std::size_t n, std::size_t stride) {
  if (n == 1) return;  // 6 c / 6 = f
  std::vector<double> diag(n, 4.0 / 6.0), rhs(n);
  diag[0] = diag[n - 1] = 5.0 / 6.0;
  const double off = 1.0 / 6.0;
  for (std::size_t i = 0; i < n; ++i) rhs[i] = v[start + i * stride];
  for (std::size_t i = 1; i < n; ++i) {
    const double m = off / diag[i - 1];
    diag[i] -= m * off;
    rhs[i] -= m * rhs[i - 1];
  }
  std::vector<double> c(n);
  c[n - 1] = rhs[n - 1] / diag[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) c[i] = (rhs[i] - off * c[i + 1]) / diag[i];
  for (std::size_t i = 0; i < n; ++i) v[start + i * stride] = c[i];
}

double weight(Interpolation kind, int tap, double t) {
  if (kind == Interpolation::catmull_rom) {
    // Catmull-Rom: the cubic Hermite with tangents (f[i+1] - f[i-1]) / 2.
    switch (tap) {
      case 0: return -0.5 * t * (1 - t) * (1 - t);
      case 1: return 1 - 2.5 * t * t + 1.5 * t * t * t;
      case 2: return 0.5 * t * (1 + 4 * t - 3 * t * t);
      default: return -0.5 * t * t * (1 - t);
    }
  }
  // B-spline: beta3(t + 1 - tap) for taps at i - 1, i, i + 1, i + 2.
  const double x = std::abs(t + 1.0 - tap);
  if (x < 1.0) return 2.0 / 3.0 - x * x + 0.5 * x * x * x;
  if (x < 2.0) return (2.0 - x) * (2.0 - x) * (2.0 - x) / 6.0;
  return 0.0;
}

using ref::D3;
using ref::dot;
using ref::norm;
D3 d3(Vec3 v) { return ref::to_d3(v); }
double angle(D3 a, D3 b) {
  const double d = norm(a) * norm(b);
  return d <= 1e-30 ? 0.0 : std::acos(std::clamp(dot(a, b) / d, -1.0, 1.0));
}

// One role sampled with the cubic filter, through its volume's window.
struct CubicField {
  CubicField(const Volume& v, Interpolation kind)
      : taps(kind == Interpolation::cubic_bspline ? reference_bspline_coefficients(v) : voxels(v)),
        dims(v.dims()),
        kind(kind),
        window(v.effective_window()),
        non_negative(v.stats().negative == 0) {}
  double operator()(D3 q) const {
    double s = reference_cubic_sample(taps, dims, kind, q.x, q.y, q.z);
    // A volume without negative voxels samples to >= 0 (no ringing below 0).
    if (non_negative) s = std::max(s, 0.0);
    if (!window) return s;
    return std::clamp((s - window->lo) / (window->hi - window->lo), 0.0, 1.0);
  }
  std::vector<double> taps;
  Dims dims;
  Interpolation kind;
  std::optional<Window> window;
  bool non_negative;
};

}  // namespace

std::vector<double> reference_bspline_coefficients(const Volume& volume) {
  std::vector<double> c = voxels(volume);
  const Dims d = volume.dims();
  for (std::size_t k = 0; k < d.z; ++k)
    for (std::size_t j = 0; j < d.y; ++j) solve_line(c, (k * d.y + j) * d.x, d.x, 1);
  for (std::size_t k = 0; k < d.z; ++k)
    for (std::size_t i = 0; i < d.x; ++i) solve_line(c, k * d.y * d.x + i, d.y, d.x);
  for (std::size_t j = 0; j < d.y; ++j)
    for (std::size_t i = 0; i < d.x; ++i) solve_line(c, j * d.x + i, d.z, d.x * d.y);
  return c;
}

double reference_cubic_sample(const std::vector<double>& taps, const Dims& d, Interpolation kind,
                              double qx, double qy, double qz) {
  const double q[3] = {qx, qy, qz};
  const std::ptrdiff_t n[3] = {static_cast<std::ptrdiff_t>(d.x), static_cast<std::ptrdiff_t>(d.y),
                               static_cast<std::ptrdiff_t>(d.z)};
  std::ptrdiff_t idx[3][4];
  double w[3][4];
  for (int a = 0; a < 3; ++a) {
    const double g = std::clamp(q[a] * static_cast<double>(n[a]) - 0.5, 0.0,
                                static_cast<double>(n[a] - 1));
    const double i = std::floor(g);
    for (int tap = 0; tap < 4; ++tap) {
      idx[a][tap] = std::clamp(static_cast<std::ptrdiff_t>(i) - 1 + tap, std::ptrdiff_t{0},
                               n[a] - 1);
      w[a][tap] = weight(kind, tap, g - i);
    }
  }
  double sum = 0.0;
  for (int c = 0; c < 4; ++c)
    for (int b = 0; b < 4; ++b)
      for (int a = 0; a < 4; ++a)
        sum += w[0][a] * w[1][b] * w[2][c] *
               taps[static_cast<std::size_t>(idx[0][a] + n[0] * (idx[1][b] + n[1] * idx[2][c]))];
  return sum;
}

std::vector<double> reference_render_cubic(const Pass& pass, const Camera& camera, int width,
                                           int height, bool mip) {
  const CubicField E(*pass.emission, pass.interpolation);
  const CubicField A(*pass.absorption, pass.interpolation);
  const Dims n = pass.emission->dims();
  const double nx = static_cast<double>(n.x), ny = static_cast<double>(n.y),
               nz = static_cast<double>(n.z);
  const D3 s = d3(pass.element_size);
  const D3 b{1.0, (s.y * ny) / (s.x * nx), (s.z * nz) / (s.x * nx)};
  const D3 h{1.0 / nx, 1.0 / ny, 1.0 / nz};
  const double step = pass.step ? double(*pass.step) : reference_default_step(n);
  const double f_e = pass.factors.emission, f_a = pass.factors.absorption,
               f_r = pass.factors.reflection, tau = pass.opacity_threshold;
  const D3 C = d3(pass.color);
  const bool lit = pass.illumination.has_value() && !pass.lights.empty();
  auto box = [&](D3 p) {
    return D3{(p.x + b.x) / (2 * b.x), (p.y + b.y) / (2 * b.y), (p.z + b.z) / (2 * b.z)};
  };
  auto sample = [](const Volume& v, D3 q) { return reference_sample(v, q.x, q.y, q.z); };

  const Mat3& R = camera.rotation;
  const D3 xa{R.m[0][0], R.m[1][0], R.m[2][0]}, ya{R.m[0][1], R.m[1][1], R.m[2][1]},
      za{R.m[0][2], R.m[1][2], R.m[2][2]};
  const D3 o = double(camera.x_offset) * xa - double(camera.distance) * za;
  std::vector<double> out(static_cast<std::size_t>(width) * height * 4, 0.0);
  for (int py = 0; py < height; ++py) {
    for (int px = 0; px < width; ++px) {
      const double u = 2.0 * (px + 0.5) / width - 1.0;
      const double v = (2.0 * (py + 0.5) / height - 1.0) * (double(height) / width);
      D3 w = u * xa + v * ya + double(camera.focal_length) * za;
      w = (1.0 / norm(w)) * w;
      double lo = -std::numeric_limits<double>::infinity(), hi = -lo;
      const double oc[3] = {o.x, o.y, o.z}, wc[3] = {w.x, w.y, w.z}, bc[3] = {b.x, b.y, b.z};
      bool miss = false;
      for (int a = 0; a < 3; ++a) {
        if (wc[a] == 0.0) {
          miss = miss || std::abs(oc[a]) > bc[a];
          continue;
        }
        double ta = (-bc[a] - oc[a]) / wc[a], tb = (bc[a] - oc[a]) / wc[a];
        if (ta > tb) std::swap(ta, tb);
        lo = std::max(lo, ta);
        hi = std::min(hi, tb);
      }
      if (miss || lo > hi || hi < 0.0) continue;
      const double t0 = std::max(lo, 0.0);
      double r = 0, g = 0, bl = 0, al = 0, m = -std::numeric_limits<double>::infinity();
      for (long k = 0;; ++k) {
        const double t = t0 + double(k) * step;
        if (t > hi) break;
        const D3 p = o + t * w;
        const D3 q = box(p);
        const double e = E(q);
        if (mip) {
          m = std::max(m, f_e * e);
          continue;
        }
        const double a = f_a * A(q);
        D3 col = (f_e * e * step) * C;
        if (lit) {
          const double rf = f_r * sample(pass.reflection, q);
          auto Ew = [&](D3 pw) { return E(box(pw)); };
          const D3 grad{(Ew(p + D3{h.x, 0, 0}) - Ew(p - D3{h.x, 0, 0})) / (2 * h.x),
                        (Ew(p + D3{0, h.y, 0}) - Ew(p - D3{0, h.y, 0})) / (2 * h.y),
                        (Ew(p + D3{0, 0, h.z}) - Ew(p - D3{0, 0, h.z})) / (2 * h.z)};
          const double gl = norm(grad);
          if (gl > 1e-12) {
            const D3 nrm = (-1.0 / gl) * grad;
            const D3 li = o - p;
            for (const Light& light : pass.lights) {
              const D3 lo_ = d3(light.position) - p;
              const double al_ = angle(nrm, li) / std::numbers::pi;
              const double be = angle(nrm, lo_) / std::numbers::pi;
              const D3 lop = lo_ - dot(lo_, nrm) * nrm, lip = li - dot(li, nrm) * nrm;
              double ga = angle(lip, lop) / std::numbers::pi;
              if (norm(lip) <= 1e-6 * norm(li) || norm(lop) <= 1e-6 * norm(lo_)) ga = 0.0;
              const double I = sample(*pass.illumination, D3{al_, be, ga});
              const D3 lc = d3(light.color);
              col = col + (rf * I) * D3{lc.x * C.x, lc.y * C.y, lc.z * C.z};
            }
          }
        }
        const double wgt = (1.0 - al) * (1.0 - std::exp(-a * step));
        r += wgt * col.x;
        g += wgt * col.y;
        bl += wgt * col.z;
        al += wgt;
        if (al > tau) break;
      }
      double* px4 = &out[(static_cast<std::size_t>(py) * width + px) * 4];
      if (mip) {
        if (m > -std::numeric_limits<double>::infinity()) {
          px4[0] = m * C.x;
          px4[1] = m * C.y;
          px4[2] = m * C.z;
          px4[3] = 1.0;
        }
      } else {
        px4[0] = r;
        px4[1] = g;
        px4[2] = bl;
        px4[3] = al;
      }
    }
  }
  return out;
}

}  // namespace volren::test
