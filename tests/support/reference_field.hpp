// The pieces every float64 reference evaluator shares: 3-vectors of doubles and a volume's
// voxels as doubles sampled per SPEC §1-2 (cell-centred trilinear, clamp to edge, then the
// window). Written from the specification only; no code of src/core/ is used.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "volren/math.hpp"
#include "volren/volume.hpp"

namespace volren::test::ref {

struct D3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double operator[](int axis) const { return axis == 0 ? x : (axis == 1 ? y : z); }
};

inline D3 operator+(D3 a, D3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline D3 operator-(D3 a, D3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline D3 operator*(double s, D3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline double norm(D3 a) { return std::sqrt(dot(a, a)); }
inline D3 to_d3(Vec3 v) { return {v.x, v.y, v.z}; }
inline double component(D3 a, int axis) { return a[axis]; }

/// A volume's samples converted once to doubles, in their stored units (SPEC §1), with its
/// window.
class Field {
 public:
  explicit Field(const Volume& volume) {
    const Dims d = volume.dims();
    n_[0] = static_cast<std::ptrdiff_t>(d.x);
    n_[1] = static_cast<std::ptrdiff_t>(d.y);
    n_[2] = static_cast<std::ptrdiff_t>(d.z);
    values_.reserve(d.x * d.y * d.z);
    if (const std::optional<Window> w = volume.effective_window()) {
      windowed_ = true;
      lo_ = w->lo;
      hi_ = w->hi;
    }
    switch (volume.type()) {
      case SampleType::float32:
        for (float v : volume.view<float>()) values_.push_back(v);
        break;
      case SampleType::uint16:
        for (std::uint16_t v : volume.view<std::uint16_t>()) values_.push_back(v);
        break;
      case SampleType::uint8:
        for (std::uint8_t v : volume.view<std::uint8_t>()) values_.push_back(v);
        break;
    }
  }

  std::ptrdiff_t n(int axis) const { return n_[axis]; }

  double voxel(std::ptrdiff_t i, std::ptrdiff_t j, std::ptrdiff_t k) const {
    return values_[static_cast<std::size_t>(i + n_[0] * (j + n_[1] * k))];
  }

  /// SPEC §2: g = q*n - 0.5, i0 = floor(g), w = g - i0, neighbours clamped to [0, n-1]; then
  /// SPEC §1's window: clamp((v - lo)/(hi - lo), 0, 1).
  double sample(D3 q) const {
    std::ptrdiff_t lo[3];
    std::ptrdiff_t hi[3];
    double w[3];
    for (int axis = 0; axis < 3; ++axis) {
      const double g = q[axis] * static_cast<double>(n_[axis]) - 0.5;
      const double i0 = std::floor(g);
      w[axis] = g - i0;
      const double last = static_cast<double>(n_[axis] - 1);
      lo[axis] = static_cast<std::ptrdiff_t>(std::clamp(i0, 0.0, last));
      hi[axis] = static_cast<std::ptrdiff_t>(std::clamp(i0 + 1.0, 0.0, last));
    }
    double sum = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
      const bool ux = (corner & 1) != 0;
      const bool uy = (corner & 2) != 0;
      const bool uz = (corner & 4) != 0;
      const double weight =
          (ux ? w[0] : 1.0 - w[0]) * (uy ? w[1] : 1.0 - w[1]) * (uz ? w[2] : 1.0 - w[2]);
      sum += weight * voxel(ux ? hi[0] : lo[0], uy ? hi[1] : lo[1], uz ? hi[2] : lo[2]);
    }
    if (windowed_) return std::clamp((sum - lo_) / (hi_ - lo_), 0.0, 1.0);
    return sum;
  }

 private:
  bool windowed_ = false;
  double lo_ = 0.0;
  double hi_ = 1.0;
  std::ptrdiff_t n_[3] = {1, 1, 1};
  std::vector<double> values_;
};

}  // namespace volren::test::ref
