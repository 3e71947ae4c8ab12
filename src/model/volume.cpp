// Volume handles: storage, identity/version, change records, value statistics and windows.
#include "volren/volume.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <limits>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "model/echo.hpp"
#include "volren/error.hpp"
#include "volren/limits.hpp"

namespace volren {

std::size_t bytes_per_sample(SampleType type) noexcept {
  switch (type) {
    case SampleType::float32: return 4;
    case SampleType::uint16: return 2;
    case SampleType::uint8: return 1;
  }
  return 4;
}

const char* to_string(SampleType type) noexcept {
  switch (type) {
    case SampleType::float32: return "float32";
    case SampleType::uint16: return "uint16";
    case SampleType::uint8: return "uint8";
  }
  return "float32";
}

SampleType parse_sample_type(const std::string& name, const std::string& argument) {
  if (name == "float32") return SampleType::float32;
  if (name == "uint16") return SampleType::uint16;
  if (name == "uint8") return SampleType::uint8;
  throw Error(ErrorCategory::invalid_argument, argument,
              "must be one of float32, uint16, uint8, got " + detail::quoted(name));
}

std::size_t Dims::count() const {
  std::size_t n = x;
  for (std::size_t d : {y, z}) {
    if (d != 0 && n > std::numeric_limits<std::size_t>::max() / d) {
      throw Error(ErrorCategory::invalid_argument, "dims",
                  "voxel count " + std::to_string(x) + "x" + std::to_string(y) + "x" +
                      std::to_string(z) + " overflows size_t");
    }
    n *= d;
  }
  return n;
}

Box Box::united(const Box& other) const {
  if (empty()) return other;
  if (other.empty()) return *this;
  auto lo = [](std::size_t a, std::size_t b) { return a < b ? a : b; };
  auto hi = [](std::size_t a, std::size_t b) { return a > b ? a : b; };
  Box r;
  r.origin = {lo(origin.x, other.origin.x), lo(origin.y, other.origin.y),
              lo(origin.z, other.origin.z)};
  r.extent = {hi(origin.x + extent.x, other.origin.x + other.extent.x) - r.origin.x,
              hi(origin.y + extent.y, other.origin.y + other.extent.y) - r.origin.y,
              hi(origin.z + extent.z, other.origin.z + other.extent.z) - r.origin.z};
  return r;
}

namespace detail {

namespace {
std::atomic<std::uint64_t> g_next_id{1};
constexpr std::size_t kChangeLogLength = 16;
}  // namespace

struct ChangeRecord {
  std::uint64_t version;  ///< the version this change produced
  Box box;                ///< empty = whole volume
};

struct VolumeState {
  Dims dims;
  SampleType type = SampleType::float32;
  std::size_t count = 0;
  // Owned storage: exactly one of these is used, matching `type` (moved in, never copied).
  std::vector<float> owned_f32;
  std::vector<std::uint16_t> owned_u16;
  std::vector<std::uint8_t> owned_u8;
  void* owned = nullptr;            ///< data of the owned vector; null for borrowed views
  const void* borrowed = nullptr;   ///< non-null for borrowed views
  std::uint64_t id = g_next_id.fetch_add(1);
  std::atomic<std::uint64_t> version{1};

  mutable std::mutex mutex;  ///< guards log and cached stats
  std::deque<ChangeRecord> log;
  mutable std::uint64_t stats_version = 0;
  mutable VoxelStats stats;
  std::optional<Window> window;  ///< guarded by mutex
  mutable std::uint64_t auto_window_version = 0;
  mutable Window auto_window;

  const void* data() const { return borrowed ? borrowed : owned; }

  template <class T>
  std::vector<T>& storage() {
    if constexpr (std::is_same_v<T, float>) return owned_f32;
    else if constexpr (std::is_same_v<T, std::uint16_t>) return owned_u16;
    else return owned_u8;
  }

  template <class T>
  void adopt(std::vector<T>&& v) {
    storage<T>() = std::move(v);
    owned = storage<T>().data();
    // Counted against the host-memory limit while this state lives (volren/limits.hpp).
    remove_host_bytes(counted_bytes);
    counted_bytes = storage<T>().size() * sizeof(T);
    add_host_bytes(counted_bytes);
  }
  std::size_t counted_bytes = 0;
  VolumeState() = default;
  VolumeState(const VolumeState&) = delete;
  VolumeState& operator=(const VolumeState&) = delete;
  ~VolumeState() { remove_host_bytes(counted_bytes); }

  void record_change(const Box& box) {
    std::lock_guard lock(mutex);
    const std::uint64_t v = version.fetch_add(1) + 1;
    log.push_back({v, box});
    if (log.size() > kChangeLogLength) log.pop_front();
  }
};

}  // namespace detail

namespace {

void validate_dims(const Dims& dims) {
  if (dims.x == 0 || dims.y == 0 || dims.z == 0) {
    throw Error(ErrorCategory::invalid_argument, "dims",
                "each of nx, ny, nz must be >= 1, got " + std::to_string(dims.x) + "x" +
                    std::to_string(dims.y) + "x" + std::to_string(dims.z));
  }
  (void)dims.count();  // throws on overflow
}

void validate_count(const Dims& dims, std::size_t count) {
  validate_dims(dims);
  if (count != dims.count()) {
    throw Error(ErrorCategory::invalid_argument, "data",
                "has " + std::to_string(count) + " values; expected nx*ny*nz = " +
                    std::to_string(dims.count()));
  }
}

std::shared_ptr<detail::VolumeState> make_state(Dims dims, SampleType type) {
  auto s = std::make_shared<detail::VolumeState>();
  s->dims = dims;
  s->type = type;
  s->count = dims.count();
  return s;
}

}  // namespace

Volume Volume::zeros(Dims dims, SampleType type) {
  validate_dims(dims);
  check_host_allocation(dims.count(), bytes_per_sample(type), "dims");
  auto s = make_state(dims, type);
  switch (type) {
    case SampleType::float32: s->adopt(std::vector<float>(s->count, 0.0f)); break;
    case SampleType::uint16: s->adopt(std::vector<std::uint16_t>(s->count, 0)); break;
    case SampleType::uint8: s->adopt(std::vector<std::uint8_t>(s->count, 0)); break;
  }
  return Volume(std::move(s));
}

template <class T>
Volume Volume::from_vector(Dims dims, std::vector<T> data) {
  validate_count(dims, data.size());
  auto s = make_state(dims, sample_type_of<T>());
  s->adopt(std::move(data));
  return Volume(std::move(s));
}

template <class T>
Volume Volume::borrow(Dims dims, const T* data, std::size_t count) {
  validate_count(dims, count);
  if (data == nullptr) throw Error(ErrorCategory::invalid_argument, "data", "must not be null");
  auto s = make_state(dims, sample_type_of<T>());
  s->borrowed = data;
  return Volume(std::move(s));
}

Volume Volume::constant(float value) { return from_vector(Dims{1, 1, 1}, std::vector<float>{value}); }

Dims Volume::dims() const { return state_->dims; }
SampleType Volume::type() const { return state_->type; }
std::size_t Volume::voxel_count() const { return state_->count; }
std::size_t Volume::bytes() const { return state_->count * bytes_per_sample(state_->type); }
bool Volume::is_constant() const { return state_->count == 1; }
bool Volume::is_borrowed() const { return state_->borrowed != nullptr; }
std::uint64_t Volume::id() const { return state_->id; }
std::uint64_t Volume::version() const { return state_->version.load(); }
const void* Volume::data() const { return state_->data(); }

template <class T>
std::span<const T> Volume::view() const {
  if (sample_type_of<T>() != state_->type) {
    throw Error(ErrorCategory::invalid_argument, "volume",
                std::string("holds ") + to_string(state_->type) + ", not " +
                    to_string(sample_type_of<T>()));
  }
  return {static_cast<const T*>(state_->data()), state_->count};
}

template <class T>
std::span<T> Volume::edit() {
  if (is_borrowed()) {
    throw Error(ErrorCategory::invalid_argument, "volume",
                "is a borrowed view; change the caller's memory and call mark_changed()");
  }
  (void)view<T>();  // type check
  state_->record_change(Box{});
  return {static_cast<T*>(state_->owned), state_->count};
}

void Volume::mark_changed() { state_->record_change(Box{}); }

void Volume::mark_changed(const Box& box) {
  const Dims d = state_->dims;
  if (box.origin.x + box.extent.x > d.x || box.origin.y + box.extent.y > d.y ||
      box.origin.z + box.extent.z > d.z) {
    throw Error(ErrorCategory::invalid_argument, "box", "must lie inside the volume's dims");
  }
  if (box.empty()) return;  // nothing changed
  state_->record_change(box);
}

std::optional<Box> Volume::changed_since(std::uint64_t version) const {
  std::lock_guard lock(state_->mutex);
  const std::uint64_t now = state_->version.load();
  if (version >= now) return Box{};  // nothing changed: an empty box
  // The log must cover every version in (version, now].
  if (state_->log.empty() || state_->log.front().version > version + 1) return std::nullopt;
  Box united;
  for (const auto& rec : state_->log) {
    if (rec.version <= version) continue;
    if (rec.box.empty()) return std::nullopt;  // a whole-volume change
    united = united.united(rec.box);
  }
  return united;
}

float Volume::at(std::size_t i, std::size_t j, std::size_t k) const {
  const Dims d = state_->dims;
  if (i >= d.x || j >= d.y || k >= d.z) {
    throw Error(ErrorCategory::invalid_argument, "index", "outside the volume's dims");
  }
  const std::size_t idx = i + d.x * (j + d.y * k);
  const void* p = state_->data();
  switch (state_->type) {
    case SampleType::float32: return static_cast<const float*>(p)[idx];
    case SampleType::uint16:
      return static_cast<const std::uint16_t*>(p)[idx];
    case SampleType::uint8:
      return static_cast<const std::uint8_t*>(p)[idx];
  }
  return 0.0f;
}

namespace {

template <class T>
void count_voxels(const T* p, const Dims& d, const Box& box, VoxelStats& st) {
  for (std::size_t k = box.origin.z; k < box.origin.z + box.extent.z; ++k) {
    for (std::size_t j = box.origin.y; j < box.origin.y + box.extent.y; ++j) {
      const T* row = p + d.x * (j + d.y * k) + box.origin.x;
      std::size_t nonfinite = 0, negative = 0;
      for (std::size_t i = 0; i < box.extent.x; ++i) {
        if constexpr (std::is_floating_point_v<T>) {
          const float x = row[i];
          nonfinite += !std::isfinite(x);
          negative += x < 0.0f;
        }
      }
      st.nonfinite += nonfinite;
      st.negative += negative;
    }
  }
}

}  // namespace

VoxelStats Volume::stats() const {
  std::unique_lock lock(state_->mutex);
  const std::uint64_t v = state_->version.load();
  if (state_->stats_version == v) return state_->stats;
  const Dims d = state_->dims;
  Box region{{0, 0, 0}, d};
  VoxelStats st;
  // A clean volume (no NaN/Inf, no negatives) whose later changes are all
  // sub-boxes stays clean outside them: rescan only the union of the boxes.
  if (state_->stats_version != 0 && state_->stats.nonfinite == 0 && state_->stats.negative == 0) {
    lock.unlock();
    const std::optional<Box> changed = changed_since(state_->stats_version);
    lock.lock();
    if (changed) region = *changed;
  }
  if (state_->type == SampleType::float32) {
    // Large regions (an 800 MB volume after every edit) are split into z slabs
    // over the hardware threads; the counts are sums, so the split is invisible.
    const float* data = static_cast<const float*>(state_->data());
    const std::size_t voxels = region.extent.x * region.extent.y * region.extent.z;
    const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    const std::size_t slabs = voxels < (std::size_t{1} << 23) ? 1 : std::min<std::size_t>(hw, region.extent.z);
    std::vector<VoxelStats> parts(slabs);
    std::vector<std::thread> workers;
    for (std::size_t t = 0; t < slabs; ++t) {
      Box part = region;
      part.origin.z = region.origin.z + region.extent.z * t / slabs;
      part.extent.z = region.origin.z + region.extent.z * (t + 1) / slabs - part.origin.z;
      if (t + 1 == slabs) {
        count_voxels(data, d, part, parts[t]);
      } else {
        workers.emplace_back([&, part, t] { count_voxels(data, d, part, parts[t]); });
      }
    }
    for (auto& w : workers) w.join();
    for (const VoxelStats& p : parts) {
      st.nonfinite += p.nonfinite;
      st.negative += p.negative;
    }
  }  // integer samples are always finite and >= 0
  state_->stats = st;
  state_->stats_version = v;
  return st;
}

namespace {

/// SPEC §1 "auto" window of a volume's values (Volume::auto_window states the rule).
Window window_from_sorted_ranks(std::size_t n, double at_lo, double at_hi, double min, double max) {
  if (n == 0) return {0.0, 1.0, false};
  double lo = at_lo, hi = at_hi;
  if (!(lo < hi)) {
    lo = min;
    hi = max;
  }
  if (!(lo < hi)) return lo > 0.0 ? Window{lo - 1.0, lo, false} : Window{lo, lo + 1.0, false};
  return {lo, hi, false};
}

std::string window_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

/// The ranks of the two percentiles among n sorted values.
std::size_t rank_lo(std::size_t n) { return 5 * (n - 1) / 1000; }
std::size_t rank_hi(std::size_t n) { return (995 * (n - 1) + 999) / 1000; }

/// Integer samples: a histogram gives the ranks exactly.
template <class T>
Window integer_auto_window(std::span<const T> values) {
  std::vector<std::size_t> histogram(std::size_t(std::numeric_limits<T>::max()) + 1, 0);
  for (const T v : values) ++histogram[v];
  const std::size_t n = values.size();
  if (n == 0) return {0.0, 1.0, false};
  const auto value_at_rank = [&](std::size_t rank) {
    std::size_t seen = 0;
    for (std::size_t v = 0; v < histogram.size(); ++v) {
      seen += histogram[v];
      if (seen > rank) return static_cast<double>(v);
    }
    return static_cast<double>(histogram.size() - 1);
  };
  return window_from_sorted_ranks(n, value_at_rank(rank_lo(n)), value_at_rank(rank_hi(n)),
                                  value_at_rank(0), value_at_rank(n - 1));
}

Window float_auto_window(std::span<const float> values) {
  std::size_t finite = 0;
  for (const float v : values) finite += std::isfinite(v) ? 1 : 0;
  if (finite == 0) return {0.0, 1.0, false};
  check_host_allocation(finite * sizeof(float), "volume");
  std::vector<float> s;
  s.reserve(finite);
  for (const float v : values) {
    if (std::isfinite(v)) s.push_back(v);
  }
  const std::size_t n = s.size();
  const auto [mn, mx] = std::minmax_element(s.begin(), s.end());
  const double min = *mn, max = *mx;
  std::nth_element(s.begin(), s.begin() + rank_lo(n), s.end());
  const double at_lo = s[rank_lo(n)];
  std::nth_element(s.begin(), s.begin() + rank_hi(n), s.end());
  const double at_hi = s[rank_hi(n)];
  return window_from_sorted_ranks(n, at_lo, at_hi, min, max);
}

}  // namespace

void Volume::set_window(std::optional<Window> window) {
  if (window && !window->is_automatic &&
      !(std::isfinite(window->lo) && std::isfinite(window->hi) && window->lo < window->hi)) {
    throw Error(ErrorCategory::invalid_argument, "window",
                "must be [lo, hi] with finite lo < hi, got [" + window_number(window->lo) + ", " +
                    window_number(window->hi) + "]");
  }
  std::lock_guard lock(state_->mutex);
  state_->window = window;
}

std::optional<Window> Volume::window() const {
  std::lock_guard lock(state_->mutex);
  return state_->window;
}

Window Volume::auto_window() const {
  {
    std::lock_guard lock(state_->mutex);
    if (state_->auto_window_version == state_->version.load()) return state_->auto_window;
  }
  const std::uint64_t v = version();
  Window w;
  switch (state_->type) {
    case SampleType::uint8:
      w = integer_auto_window(view<std::uint8_t>());
      break;
    case SampleType::uint16:
      w = integer_auto_window(view<std::uint16_t>());
      break;
    case SampleType::float32:
      w = float_auto_window(view<float>());
      break;
  }
  std::lock_guard lock(state_->mutex);
  state_->auto_window = w;
  state_->auto_window_version = v;
  return w;
}

std::optional<Window> Volume::effective_window() const {
  const std::optional<Window> w = window();
  if (w && w->is_automatic) return auto_window();
  return w;
}

Volume Volume::clone() const {
  check_host_allocation(bytes(), "volume");
  auto s = make_state(state_->dims, state_->type);
  s->window = window();
  auto copy = [&]<class T>(const T*) {
    const T* src = static_cast<const T*>(state_->data());
    s->adopt(std::vector<T>(src, src + state_->count));
  };
  switch (state_->type) {
    case SampleType::float32: copy(static_cast<const float*>(nullptr)); break;
    case SampleType::uint16: copy(static_cast<const std::uint16_t*>(nullptr)); break;
    case SampleType::uint8: copy(static_cast<const std::uint8_t*>(nullptr)); break;
  }
  return Volume(std::move(s));
}

template Volume Volume::from_vector<float>(Dims, std::vector<float>);
template Volume Volume::from_vector<std::uint16_t>(Dims, std::vector<std::uint16_t>);
template Volume Volume::from_vector<std::uint8_t>(Dims, std::vector<std::uint8_t>);
template Volume Volume::borrow<float>(Dims, const float*, std::size_t);
template Volume Volume::borrow<std::uint16_t>(Dims, const std::uint16_t*, std::size_t);
template Volume Volume::borrow<std::uint8_t>(Dims, const std::uint8_t*, std::size_t);
template std::span<const float> Volume::view<float>() const;
template std::span<const std::uint16_t> Volume::view<std::uint16_t>() const;
template std::span<const std::uint8_t> Volume::view<std::uint8_t>() const;
template std::span<float> Volume::edit<float>();
template std::span<std::uint16_t> Volume::edit<std::uint16_t>();
template std::span<std::uint8_t> Volume::edit<std::uint8_t>();

}  // namespace volren
