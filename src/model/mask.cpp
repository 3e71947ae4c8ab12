// Mask expressions: thresholded volumes combined by union, intersection, difference; the names
// of the gradient modes (the rest of pass.hpp that is not plain data).
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "model/echo.hpp"
#include "volren/error.hpp"
#include "volren/pass.hpp"

namespace volren {

const char* to_string(GradientMode mode) noexcept {
  return mode == GradientMode::on_the_fly_original ? "on_the_fly_original" : "on_the_fly";
}

GradientMode parse_gradient_mode(const std::string& name, const std::string& argument) {
  if (name == "on_the_fly") return GradientMode::on_the_fly;
  if (name == "on_the_fly_original") return GradientMode::on_the_fly_original;
  throw Error(ErrorCategory::invalid_argument, argument,
              "must be \"on_the_fly\" or \"on_the_fly_original\", got " + detail::quoted(name));
}

Mask Mask::threshold(Volume volume, float threshold) {
  if (!std::isfinite(threshold)) {
    throw Error(ErrorCategory::invalid_argument, "threshold",
                "mask threshold must be finite, got " + std::to_string(threshold));
  }
  Mask m;
  m.leaves_.push_back({std::move(volume), threshold, std::nullopt});
  m.program_.push_back(0);
  return m;
}

Mask Mask::half_space(int axis, bool positive_side, float at) {
  if (axis < 0 || axis > 2) {
    throw Error(ErrorCategory::invalid_argument, "axis",
                "must be 0 (x), 1 (y) or 2 (z), got " + std::to_string(axis));
  }
  if (!(at >= -1.0f && at <= 1.0f)) {
    throw Error(ErrorCategory::invalid_argument, "at",
                "is in box units and must be in [-1, 1], got " + std::to_string(at));
  }
  // Voxel i of n along the axis holds (i + 0.5)/n, so the SPEC §2 trilinear sample at box
  // coordinate q is q itself (for q in [0.5/n, 1 - 0.5/n]) and "sample > q0" is the half
  // space q > q0; the negative side thresholds the reversed ramp 1 - q.
  Dims dims{1, 1, 1};
  (axis == 0 ? dims.x : axis == 1 ? dims.y : dims.z) = kRampVoxels;
  std::vector<float> ramp(kRampVoxels);
  for (std::size_t i = 0; i < kRampVoxels; ++i) {
    const float q = static_cast<float>((static_cast<double>(i) + 0.5) / kRampVoxels);
    ramp[i] = positive_side ? q : 1.0f - q;
  }
  const double q0 = 0.5 * (static_cast<double>(at) + 1.0);
  Mask m = threshold(Volume::from_vector(dims, std::move(ramp)),
                     static_cast<float>(positive_side ? q0 : 1.0 - q0));
  m.leaves_.front().half_space = HalfSpace{axis, positive_side, at};
  return m;
}

Mask Mask::combined(const Mask& other, int op) const {
  if (empty() || other.empty()) {
    throw Error(ErrorCategory::invalid_argument, "mask", "cannot combine an empty mask");
  }
  if (leaves_.size() + other.leaves_.size() > static_cast<std::size_t>(kMaxLeaves)) {
    throw Error(ErrorCategory::invalid_argument, "mask",
                "a mask combines at most " + std::to_string(kMaxLeaves) + " volumes, got " +
                    std::to_string(leaves_.size() + other.leaves_.size()));
  }
  Mask m = *this;
  const int offset = static_cast<int>(leaves_.size());
  m.leaves_.insert(m.leaves_.end(), other.leaves_.begin(), other.leaves_.end());
  for (int code : other.program_) m.program_.push_back(code >= 0 ? code + offset : code);
  m.program_.push_back(op);
  return m;
}

Mask Mask::unite(const Mask& other) const { return combined(other, kUnite); }
Mask Mask::intersect(const Mask& other) const { return combined(other, kIntersect); }
Mask Mask::subtract(const Mask& other) const { return combined(other, kSubtract); }

}  // namespace volren
