// Float64 evaluation of clipped passes: a per-sample test of every clip object (see the header).
#include "support/reference_clipping.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "support/reference.hpp"

namespace volren::test {

namespace {

struct P3 {
  double x, y, z;
};
double dot3(P3 a, P3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
P3 of(Vec3 v) { return {v.x, v.y, v.z}; }

// World units per clip unit: 1 in box units; physical lengths are measured so that the box's x
// extent (2 world units) is s_x * n_x.
double world_per_unit(const Pass& pass, ClipUnits units) {
  if (units == ClipUnits::box) return 1.0;
  return 2.0 /
         (static_cast<double>(pass.element_size.x) * static_cast<double>(pass.emission->dims().x));
}

}  // namespace

bool reference_inside_clipping(const Pass& pass, double x, double y, double z) {
  const P3 p{x, y, z};
  for (const ClipPlane& plane : pass.clipping.planes) {
    const P3 n = of(plane.normal);
    const double len = std::sqrt(dot3(n, n));
    if (dot3(n, p) / len < plane.offset * world_per_unit(pass, plane.units)) return false;
  }
  for (const ClipBox& box : pass.clipping.boxes) {
    const double k = world_per_unit(pass, box.units);
    const P3 d{x - k * box.center.x, y - k * box.center.y, z - k * box.center.z};
    for (int axis = 0; axis < 3; ++axis) {
      const P3 u{box.rotation.m[0][axis], box.rotation.m[1][axis], box.rotation.m[2][axis]};
      const double half = 0.5 * k * static_cast<double>(box.size[axis]);
      if (std::abs(dot3(u, d)) / std::sqrt(dot3(u, u)) > half) return false;
    }
  }
  return true;
}

std::vector<double> reference_render_clipped(std::span<const Pass> passes, const Camera& camera,
                                             int width, int height) {
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  std::vector<double> out(pixels * 4, 0.0);
  const Mat3& R = camera.rotation;
  const P3 xa{R.m[0][0], R.m[1][0], R.m[2][0]};
  const P3 ya{R.m[0][1], R.m[1][1], R.m[2][1]};
  const P3 za{R.m[0][2], R.m[1][2], R.m[2][2]};
  const double c = camera.x_offset, d = camera.distance, f = camera.focal_length;
  const P3 o{c * xa.x - d * za.x, c * xa.y - d * za.y, c * xa.z - d * za.z};
  for (const Pass& pass : passes) {
    if (!pass.masks.empty() || (pass.illumination && !pass.lights.empty())) {
      throw std::invalid_argument("reference_render_clipped: emission and absorption only");
    }
    const Dims n = pass.emission->dims();
    const double nx = static_cast<double>(n.x);
    const P3 s = of(pass.element_size);
    const P3 b{1.0, s.y * static_cast<double>(n.y) / (s.x * nx),
               s.z * static_cast<double>(n.z) / (s.x * nx)};
    const double step = pass.step ? static_cast<double>(*pass.step) : reference_default_step(n);
    const P3 col = of(pass.color);
    for (int py = 0; py < height; ++py) {
      for (int px = 0; px < width; ++px) {
        const double u = 2.0 * (px + 0.5) / width - 1.0;
        const double v = (2.0 * (py + 0.5) / height - 1.0) * (double(height) / width);
        P3 w{u * xa.x + v * ya.x + f * za.x, u * xa.y + v * ya.y + f * za.y,
             u * xa.z + v * ya.z + f * za.z};
        const double wl = std::sqrt(dot3(w, w));
        w = {w.x / wl, w.y / wl, w.z / wl};
        // The box interval (slab method), as SPEC §3 states it.
        double lo = -std::numeric_limits<double>::infinity();
        double hi = std::numeric_limits<double>::infinity();
        bool miss = false;
        const double oc[3] = {o.x, o.y, o.z}, wc[3] = {w.x, w.y, w.z}, bc[3] = {b.x, b.y, b.z};
        for (int axis = 0; axis < 3; ++axis) {
          if (wc[axis] == 0.0) {
            if (std::abs(oc[axis]) > bc[axis]) miss = true;
            continue;
          }
          double ta = (-bc[axis] - oc[axis]) / wc[axis], tb = (bc[axis] - oc[axis]) / wc[axis];
          if (ta > tb) std::swap(ta, tb);
          lo = std::max(lo, ta);
          hi = std::min(hi, tb);
        }
        if (miss || lo > hi || hi < 0.0) continue;
        const double t0 = std::max(lo, 0.0);
        double acc[4] = {0, 0, 0, 0};
        for (long k = 0;; ++k) {
          const double t = t0 + static_cast<double>(k) * step;
          if (t > hi) break;
          const P3 p{o.x + t * w.x, o.y + t * w.y, o.z + t * w.z};
          if (!reference_inside_clipping(pass, p.x, p.y, p.z)) continue;
          const double qx = (p.x + b.x) / (2 * b.x), qy = (p.y + b.y) / (2 * b.y),
                       qz = (p.z + b.z) / (2 * b.z);
          const double e = pass.factors.emission * reference_sample(*pass.emission, qx, qy, qz);
          const double a = pass.factors.absorption * reference_sample(*pass.absorption, qx, qy, qz);
          const double alpha = 1.0 - std::exp(-a * step);
          const double weight = (1.0 - acc[3]) * alpha;
          acc[0] += weight * e * step * col.x;
          acc[1] += weight * e * step * col.y;
          acc[2] += weight * e * step * col.z;
          acc[3] += weight;
          if (acc[3] > pass.opacity_threshold) break;
        }
        const std::size_t i = (static_cast<std::size_t>(py) * width + px) * 4;
        for (int ch = 0; ch < 4; ++ch) out[i + ch] += acc[ch];
      }
    }
  }
  return out;
}

}  // namespace volren::test
