// The B-spline coefficient volumes of the passes that sample with Interpolation::cubic_bspline
// (volren::bspline_coefficients), computed once per (volume id, version) and kept while the
// frames that use them last. They are owning volumes, so their bytes count against the
// host-memory limit (volren/limits.hpp) while they are cached.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>

#include "volren/pass.hpp"
#include "volren/volume.hpp"

namespace volren::detail {

class BsplineCache {
 public:
  /// The coefficients of `volume` at its current version, computed when not cached; marked as
  /// used by this frame unless `mark_used` is false.
  const Volume& coefficients_for(const Volume& volume, bool mark_used = true);
  /// Forgets every volume not asked for since the last call (after a frame).
  void drop_unused();
  void clear() { entries_.clear(); }
  std::size_t count() const { return entries_.size(); }
  std::size_t bytes() const;

 private:
  struct Entry {
    std::uint64_t version = 0;
    Volume coefficients = Volume::constant(0.0f);
    bool used = false;
  };
  std::map<std::uint64_t, Entry> entries_;
};

}  // namespace volren::detail
