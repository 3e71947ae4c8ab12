// Resampling and gradient volumes (include/volren/volume_ops.hpp).
#include "volren/volume_ops.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "volren/error.hpp"
#include "volren/limits.hpp"

namespace volren {
namespace {

std::string dims_text(const Dims& d) {
  return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
}

/// nx*ny*nz, or SIZE_MAX when it overflows (the memory check then refuses it).
std::size_t count_or_max(const Dims& d) {
  std::size_t n = d.x;
  for (const std::size_t e : {d.y, d.z}) {
    if (e != 0 && n > std::numeric_limits<std::size_t>::max() / e) {
      return std::numeric_limits<std::size_t>::max();
    }
    n *= e;
  }
  return n;
}

std::size_t& extent(Dims& d, int axis) { return axis == 0 ? d.x : (axis == 1 ? d.y : d.z); }
std::size_t extent(const Dims& d, int axis) { return axis == 0 ? d.x : (axis == 1 ? d.y : d.z); }

/// Samples below an axis (its stride) and above it, for x-fastest data.
std::size_t stride_of(const Dims& d, int axis) {
  return axis == 0 ? 1 : (axis == 1 ? d.x : d.x * d.y);
}

/// Where output sample o of m falls among n input samples: the two neighbours (clamped) and
/// the weight of the upper one.
struct Tap {
  std::size_t i0, i1;
  double w;
};

std::vector<Tap> taps(std::size_t n, std::size_t m) {
  std::vector<Tap> out(m);
  const double last = static_cast<double>(n - 1);
  for (std::size_t o = 0; o < m; ++o) {
    const double g =
        (static_cast<double>(o) + 0.5) * static_cast<double>(n) / static_cast<double>(m) - 0.5;
    const double f = std::floor(g);
    out[o] = {static_cast<std::size_t>(std::clamp(f, 0.0, last)),
              static_cast<std::size_t>(std::clamp(f + 1.0, 0.0, last)), g - f};
  }
  return out;
}

/// `in` (dims n, x fastest) resampled along `axis` to m samples.
std::vector<double> resample_axis(const std::vector<double>& in, const Dims& n, int axis,
                                  std::size_t m) {
  const std::size_t len = extent(n, axis);
  const std::size_t inner = stride_of(n, axis);
  const std::size_t outer = in.size() / (len * inner);
  const std::vector<Tap> t = taps(len, m);
  std::vector<double> out(outer * m * inner);
  for (std::size_t o = 0; o < outer; ++o) {
    const double* src = in.data() + o * len * inner;
    double* dst = out.data() + o * m * inner;
    for (std::size_t i = 0; i < m; ++i) {
      const double* a = src + t[i].i0 * inner;
      const double* b = src + t[i].i1 * inner;
      double* d = dst + i * inner;
      const double w = t[i].w;
      if (w == 0.0) {
        // On an input voxel centre: that voxel alone (a non-finite neighbour stays out).
        std::copy(a, a + inner, d);
      } else {
        for (std::size_t k = 0; k < inner; ++k) d[k] = (1.0 - w) * a[k] + w * b[k];
      }
    }
  }
  return out;
}

template <class T>
std::vector<double> as_doubles(const Volume& v) {
  const std::span<const T> s = v.view<T>();
  return std::vector<double>(s.begin(), s.end());
}

template <class T>
Volume volume_of(const Dims& dims, const std::vector<double>& v) {
  std::vector<T> out(v.size());
  if constexpr (std::is_same_v<T, float>) {
    for (std::size_t i = 0; i < v.size(); ++i) out[i] = static_cast<float>(v[i]);
  } else {
    constexpr double kMax = static_cast<double>(std::numeric_limits<T>::max());
    for (std::size_t i = 0; i < v.size(); ++i) {
      out[i] = static_cast<T>(std::clamp(std::round(v[i]), 0.0, kMax));
    }
  }
  return Volume::from_vector(dims, std::move(out));
}

template <class T>
GradientVolumes gradient_of(const Volume& volume, const double (&per_unit)[3]) {
  const Dims n = volume.dims();
  const std::span<const T> f = volume.view<T>();
  std::vector<float> g[3];
  for (int axis = 0; axis < 3; ++axis) {
    const std::size_t len = extent(n, axis);
    const std::size_t inner = stride_of(n, axis);
    const std::size_t outer = f.size() / (len * inner);
    std::vector<float>& out = g[axis];
    out.assign(f.size(), 0.0f);
    if (len == 1) continue;  // no neighbours along this axis: zero
    for (std::size_t o = 0; o < outer; ++o) {
      const std::size_t base = o * len * inner;
      for (std::size_t p = 0; p < len; ++p) {
        // One-sided at the borders (spacing 1), central inside (spacing 2).
        const std::size_t lo = p == 0 ? p : p - 1;
        const std::size_t hi = p == len - 1 ? p : p + 1;
        const double h = static_cast<double>(hi - lo);
        for (std::size_t k = 0; k < inner; ++k) {
          const double a = static_cast<double>(f[base + lo * inner + k]);
          const double b = static_cast<double>(f[base + hi * inner + k]);
          out[base + p * inner + k] = static_cast<float>((b - a) / h * per_unit[axis]);
        }
      }
    }
  }
  return {Volume::from_vector(n, std::move(g[0])), Volume::from_vector(n, std::move(g[1])),
          Volume::from_vector(n, std::move(g[2]))};
}

}  // namespace

Volume resize(const Volume& volume, Dims dims) {
  if (dims.x == 0 || dims.y == 0 || dims.z == 0) {
    throw Error(ErrorCategory::invalid_argument, "dims",
                "each of nx, ny, nz must be >= 1, got " + dims_text(dims));
  }
  (void)dims.count();  // throws invalid_argument naming "dims" when the product overflows
  const Dims n = volume.dims();
  // Each pass holds its input and output as doubles; the last also the result's samples.
  const Dims after_x{dims.x, n.y, n.z};
  const Dims after_y{dims.x, dims.y, n.z};
  const std::size_t largest =
      std::max({count_or_max(n), count_or_max(after_x), count_or_max(after_y), count_or_max(dims)});
  check_host_allocation(largest, 2 * sizeof(double) + bytes_per_sample(volume.type()), "dims");

  std::vector<double> v;
  switch (volume.type()) {
    case SampleType::float32:
      v = as_doubles<float>(volume);
      break;
    case SampleType::uint16:
      v = as_doubles<std::uint16_t>(volume);
      break;
    case SampleType::uint8:
      v = as_doubles<std::uint8_t>(volume);
      break;
  }
  Dims cur = n;
  for (int axis = 0; axis < 3; ++axis) {
    const std::size_t m = extent(dims, axis);
    if (m == extent(cur, axis)) continue;  // the identity: every output is on a voxel centre
    v = resample_axis(v, cur, axis, m);
    extent(cur, axis) = m;
  }
  switch (volume.type()) {
    case SampleType::uint16:
      return volume_of<std::uint16_t>(dims, v);
    case SampleType::uint8:
      return volume_of<std::uint8_t>(dims, v);
    case SampleType::float32:
      break;
  }
  return volume_of<float>(dims, v);
}

namespace {

GradientVolumes gradient_per_unit(const Volume& volume, const double (&per_unit)[3]) {
  check_host_allocation(volume.voxel_count(), 3 * sizeof(float), "volume");
  switch (volume.type()) {
    case SampleType::uint16:
      return gradient_of<std::uint16_t>(volume, per_unit);
    case SampleType::uint8:
      return gradient_of<std::uint8_t>(volume, per_unit);
    case SampleType::float32:
      break;
  }
  return gradient_of<float>(volume, per_unit);
}

}  // namespace

GradientVolumes gradient(const Volume& volume) {
  const double per_voxel[3] = {1.0, 1.0, 1.0};
  return gradient_per_unit(volume, per_voxel);
}

GradientVolumes gradient(const Volume& volume, Vec3 element_size) {
  const Vec3& s = element_size;
  if (!(std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.z) && s.x > 0.0f &&
        s.y > 0.0f && s.z > 0.0f)) {
    throw Error(ErrorCategory::invalid_argument, "element_size",
                "each of x, y, z must be finite and > 0");
  }
  // SPEC §2: the box spans 2b with b = (1, sy*ny/(sx*nx), sz*nz/(sx*nx)), so a voxel is
  // 2 s_a / (s_x n_x) world units long along axis a; per world unit is per voxel over that.
  const Dims n = volume.dims();
  const double sx_nx = static_cast<double>(s.x) * static_cast<double>(n.x);
  const double per_world[3] = {sx_nx / (2.0 * s.x), sx_nx / (2.0 * s.y), sx_nx / (2.0 * s.z)};
  return gradient_per_unit(volume, per_world);
}

}  // namespace volren
