// Interpolation names and the cubic B-spline prefilter (volren/interpolation.hpp).
#include "volren/interpolation.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "model/echo.hpp"
#include "volren/error.hpp"
#include "volren/limits.hpp"

namespace volren {

namespace {
struct InterpolationName {
  Interpolation interpolation;
  const char* name;
};
constexpr InterpolationName kNames[] = {
    {Interpolation::trilinear, "trilinear"},
    {Interpolation::cubic_bspline, "cubic_bspline"},
    {Interpolation::catmull_rom, "catmull_rom"},
};

/// The pole of the cubic B-spline's inverse filter, sqrt(3) - 2.
constexpr double kPole = -0.26794919243112270;

/// In-place prefilter of n samples spaced `stride` apart: the causal pass
/// c+[k] = f[k] + z c+[k-1], the anti-causal pass c-[k] = z (c-[k+1] - c+[k]) and the gain
/// (1 - z)(1 - 1/z) = 6. The signal continues mirrored about both ends (f[-1-k] = f[k],
/// f[n+k] = f[n-1-k]), so c+[-1] = sum_k z^k f[k] over that 2n-periodic extension and
/// c-[n-1] = z / (z - 1) c+[n-1].
void prefilter_line(double* f, std::size_t n, std::size_t stride) {
  const double z = kPole;
  const std::size_t period = 2 * n;
  auto extended = [&](std::size_t j) {  // f of the extension at index j >= 0
    const std::size_t m = j % period;
    return m < n ? f[m * stride] : f[(period - 1 - m) * stride];
  };
  // z^k < 1e-17 for k >= 30: the sum is exact to double rounding.
  double before = 0.0, zk = 1.0;
  for (std::size_t k = 0; k < 30; ++k, zk *= z) before += zk * extended(k);
  double prev = before;
  for (std::size_t k = 0; k < n; ++k) {
    f[k * stride] += z * prev;
    prev = f[k * stride];
  }
  double next = z / (z - 1.0) * f[(n - 1) * stride];
  f[(n - 1) * stride] = next;
  for (std::size_t k = n - 1; k-- > 0;) {
    next = z * (next - f[k * stride]);
    f[k * stride] = next;
  }
  for (std::size_t k = 0; k < n; ++k) f[k * stride] *= 6.0;
}

template <class T>
void load(const Volume& volume, std::vector<double>& out) {
  const std::span<const T> v = volume.view<T>();
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = static_cast<double>(v[i]);
}
}  // namespace

const char* to_string(Interpolation interpolation) noexcept {
  for (const InterpolationName& m : kNames) {
    if (m.interpolation == interpolation) return m.name;
  }
  return "trilinear";
}

Interpolation parse_interpolation(const std::string& name, const std::string& argument) {
  std::string names;
  for (const InterpolationName& m : kNames) {
    if (name == m.name) return m.interpolation;
    names += std::string(names.empty() ? "\"" : ", \"") + m.name + "\"";
  }
  throw Error(ErrorCategory::invalid_argument, argument,
              "must be one of " + names + ", got " + detail::quoted(name));
}

Volume bspline_coefficients(const Volume& volume) {
  const Dims d = volume.dims();
  const std::size_t count = volume.voxel_count();
  // The double working copy and the float result exist together.
  HostMemoryReservation work(count, sizeof(double) + sizeof(float), "volume");
  std::vector<double> c(count);
  switch (volume.type()) {
    case SampleType::float32: load<float>(volume, c); break;
    case SampleType::uint16: load<std::uint16_t>(volume, c); break;
    case SampleType::uint8: load<std::uint8_t>(volume, c); break;
  }
  const std::size_t nx = d.x, ny = d.y, nz = d.z;
  for (std::size_t k = 0; k < nz; ++k) {
    for (std::size_t j = 0; j < ny; ++j) prefilter_line(&c[(k * ny + j) * nx], nx, 1);
  }
  for (std::size_t k = 0; k < nz; ++k) {
    for (std::size_t i = 0; i < nx; ++i) prefilter_line(&c[k * ny * nx + i], ny, nx);
  }
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) prefilter_line(&c[j * nx + i], nz, nx * ny);
  }
  std::vector<float> out(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) out[i] = static_cast<float>(c[i]);
  std::vector<double>().swap(c);
  work.release();
  return Volume::from_vector<float>(d, std::move(out));
}

}  // namespace volren
