// Volumes: 3-D scalar grids, x fastest (SPEC §1).
//
// A Volume is a reference-counted handle. Copies of a Volume refer to the same
// data, identity and version -- the way the MATLAB toolbox's handle class
// behaves -- so one volume filling several roles (E = A) is one object and is
// uploaded once. clone() makes an independent copy with a new identity.
//
// Identity and version: id() is unique for the lifetime of the process;
// version() changes on every mutation made through the API (edit(),
// mark_changed()). Backends cache by (id, version) and nothing else, so a
// caller that changes data behind the library's back -- through a borrowed
// pointer -- must call mark_changed() afterwards.
//
// Borrowed views (Volume::borrow) do not own their memory. Lifetime rule: the
// caller keeps the memory alive, and does not change it without calling
// mark_changed(), until the last handle to the view (including the copies that
// passes and renderers hold) has been destroyed. A renderer holds no handle
// after render() returns, but its device cache remembers (id, version).
//
// Thread safety: concurrent reads are safe; mutating a volume while a render
// that uses it runs is not.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace volren {

enum class SampleType : std::uint8_t { float32, uint16, uint8 };

std::size_t bytes_per_sample(SampleType type) noexcept;
const char* to_string(SampleType type) noexcept;
/// Parses "float32" | "uint16" | "uint8"; throws Error naming `argument`.
SampleType parse_sample_type(const std::string& name, const std::string& argument = "type");

template <class T>
constexpr SampleType sample_type_of();
template <>
constexpr SampleType sample_type_of<float>() { return SampleType::float32; }
template <>
constexpr SampleType sample_type_of<std::uint16_t>() { return SampleType::uint16; }
template <>
constexpr SampleType sample_type_of<std::uint8_t>() { return SampleType::uint8; }

struct Dims {
  std::size_t x = 1;
  std::size_t y = 1;
  std::size_t z = 1;

  /// nx*ny*nz; throws Error(invalid_argument) if the product overflows size_t.
  std::size_t count() const;
  friend bool operator==(const Dims&, const Dims&) = default;
};

/// A sub-box of voxels: [origin, origin + extent) per axis.
struct Box {
  Dims origin{0, 0, 0};
  Dims extent{0, 0, 0};

  bool empty() const { return extent.x == 0 || extent.y == 0 || extent.z == 0; }
  /// The smallest box holding both (an empty box is the identity).
  Box united(const Box& other) const;
  friend bool operator==(const Box&, const Box&) = default;
};

/// Counts of voxels that validation cares about, computed once per version
/// (after a sub-box change of a clean volume only the box is rescanned).
struct VoxelStats {
  std::size_t nonfinite = 0;  ///< NaN or Inf voxels
  std::size_t negative = 0;   ///< voxels < 0
};

/// A volume's window (SPEC §1): its samples become clamp((v - lo) / (hi - lo), 0, 1), applied
/// at sample time. Window{lo, hi} needs finite lo < hi; Window::automatic() takes lo and hi from
/// the volume's values (Volume::auto_window).
struct Window {
  double lo = 0.0;
  double hi = 1.0;
  bool is_automatic = false;

  static Window automatic() { return {0.0, 1.0, true}; }
  friend bool operator==(const Window&, const Window&) = default;
};

namespace detail {
struct VolumeState;
}

class Volume {
 public:
  /// An owning volume filled with zeros.
  static Volume zeros(Dims dims, SampleType type);
  /// An owning volume that takes `data`; data.size() must equal dims.count().
  template <class T>
  static Volume from_vector(Dims dims, std::vector<T> data);
  /// A borrowed view of `count` samples at `data` (see the lifetime rule above).
  template <class T>
  static Volume borrow(Dims dims, const T* data, std::size_t count);
  /// A 1x1x1 float32 volume: sampling gives `value` everywhere.
  static Volume constant(float value);

  Dims dims() const;
  SampleType type() const;
  std::size_t voxel_count() const;
  std::size_t bytes() const;
  bool is_constant() const;  ///< dims are 1x1x1
  bool is_borrowed() const;

  std::uint64_t id() const;
  std::uint64_t version() const;

  /// Raw samples, x fastest, of type type().
  const void* data() const;
  /// Typed read access; throws Error if T does not match type().
  template <class T>
  std::span<const T> view() const;
  /// Typed write access to an owning volume. Bumps the version and records a
  /// whole-volume change before returning; throws for borrowed views.
  template <class T>
  std::span<T> edit();

  /// Record that the data changed (whole volume, or only `box`), bumping the version.
  void mark_changed();
  void mark_changed(const Box& box);
  /// The bounding box of all changes made after `version`, if the volume still
  /// remembers them (it keeps the last few); nullopt means "assume everything".
  std::optional<Box> changed_since(std::uint64_t version) const;

  /// The stored value at voxel (i, j, k), as a float (every type in its stored units, SPEC §1).
  float at(std::size_t i, std::size_t j, std::size_t k) const;
  /// Value statistics for the current version (cached).
  VoxelStats stats() const;

  /// The window its samples are seen through (SPEC §1), or none (nullopt, the default).
  /// Setting it changes no data and not the version: backends re-upload nothing. Shared by all
  /// handles to this volume. Throws Error(invalid_argument, "window") unless lo and hi are finite
  /// with lo < hi (an automatic window is always accepted).
  void set_window(std::optional<Window> window);
  std::optional<Window> window() const;
  /// The automatic window of the current version (computed once per version, cached): the
  /// 0.5th and 99.5th percentiles of the finite voxels, lo = s[floor(0.005 (N - 1))] and
  /// hi = s[ceil(0.995 (N - 1))] of the N finite values sorted ascending. When those are equal,
  /// the smallest and largest finite values; when all finite values equal v, [v - 1, v] for
  /// v > 0 (samples 1) and [v, v + 1] otherwise (samples 0); with no finite voxel, [0, 1].
  Window auto_window() const;
  /// The window in effect: window() with an automatic one resolved to auto_window(); nullopt
  /// when the volume has none.
  std::optional<Window> effective_window() const;

  /// A deep, owning copy with a new identity.
  Volume clone() const;

  /// True when both handles refer to the same volume.
  bool same_as(const Volume& other) const { return state_ == other.state_; }

 private:
  explicit Volume(std::shared_ptr<detail::VolumeState> state) : state_(std::move(state)) {}
  std::shared_ptr<detail::VolumeState> state_;
};

extern template Volume Volume::from_vector<float>(Dims, std::vector<float>);
extern template Volume Volume::from_vector<std::uint16_t>(Dims, std::vector<std::uint16_t>);
extern template Volume Volume::from_vector<std::uint8_t>(Dims, std::vector<std::uint8_t>);
extern template Volume Volume::borrow<float>(Dims, const float*, std::size_t);
extern template Volume Volume::borrow<std::uint16_t>(Dims, const std::uint16_t*, std::size_t);
extern template Volume Volume::borrow<std::uint8_t>(Dims, const std::uint8_t*, std::size_t);
extern template std::span<const float> Volume::view<float>() const;
extern template std::span<const std::uint16_t> Volume::view<std::uint16_t>() const;
extern template std::span<const std::uint8_t> Volume::view<std::uint8_t>() const;
extern template std::span<float> Volume::edit<float>();
extern template std::span<std::uint16_t> Volume::edit<std::uint16_t>();
extern template std::span<std::uint8_t> Volume::edit<std::uint8_t>();

}  // namespace volren
