// The B-spline coefficient cache (render/cubic_cache.hpp).
#include "render/cubic_cache.hpp"

#include "volren/interpolation.hpp"

namespace volren::detail {

const Volume& BsplineCache::coefficients_for(const Volume& volume, bool mark_used) {
  auto it = entries_.find(volume.id());
  if (it == entries_.end() || it->second.version != volume.version()) {
    Entry entry;
    entry.version = volume.version();
    if (it != entries_.end()) entries_.erase(it);  // the old version's bytes go first
    entry.coefficients = bspline_coefficients(volume);
    it = entries_.insert_or_assign(volume.id(), std::move(entry)).first;
  }
  if (mark_used) it->second.used = true;
  return it->second.coefficients;
}

void BsplineCache::drop_unused() {
  for (auto it = entries_.begin(); it != entries_.end();) {
    if (!it->second.used) {
      it = entries_.erase(it);
    } else {
      it->second.used = false;
      ++it;
    }
  }
}

std::size_t BsplineCache::bytes() const {
  std::size_t sum = 0;
  for (const auto& [id, entry] : entries_) sum += entry.coefficients.bytes();
  return sum;
}

}  // namespace volren::detail
