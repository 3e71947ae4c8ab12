// Mask expressions: thresholded volumes combined by union, intersection, difference.
#include <cmath>
#include <string>

#include "volren/error.hpp"
#include "volren/pass.hpp"

namespace volren {

Mask Mask::threshold(Volume volume, float threshold) {
  if (!std::isfinite(threshold)) {
    throw Error(ErrorCategory::invalid_argument, "threshold",
                "mask threshold must be finite, got " + std::to_string(threshold));
  }
  Mask m;
  m.leaves_.push_back({std::move(volume), threshold});
  m.program_.push_back(0);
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
