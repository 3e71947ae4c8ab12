// Host-memory limit: sizes are checked against it before volren allocates volume data or
// images, so an absurd or corrupt size is a clear Error(out_of_host_memory), not a
// std::bad_alloc, an OOM kill or hours of swapping (docs/reliability.md).
//
// The limit is process-wide and covers the owning volumes volren holds (their bytes are
// counted while they live), the buffers counted by HostMemoryReservation (a reader's copy before
// conversion, a front end's output arrays) and the allocation being asked for. Caller-owned
// memory (Volume::borrow) is not counted. The check is advisory under concurrency: two threads that
// both pass it may together exceed the limit by one allocation each.
#pragma once

#include <cstddef>
#include <string>

namespace volren {

/// Sets the limit in bytes; 0 restores the default: the environment variable
/// VOLREN_MAX_MEMORY (parsed by parse_byte_size) when set, else the physical memory (or the
/// cgroup memory limit when that is smaller).
void set_max_host_bytes(std::size_t bytes);
/// The limit now in force.
std::size_t max_host_bytes();
/// Bytes held now by owning volumes and by HostMemoryReservations (below).
std::size_t host_bytes_in_use();

/// Throws Error(out_of_host_memory, argument, ...) stating the bytes needed, the bytes in use
/// and the limit when allocating `bytes` more would exceed the limit.
void check_host_allocation(std::size_t bytes, const std::string& argument);
/// As above for `count` elements of `element_size` bytes, also failing when the product
/// overflows size_t.
void check_host_allocation(std::size_t count, std::size_t element_size,
                           const std::string& argument);

/// Memory volren does not hold as a volume but that must share the limit while it exists: a
/// reader's buffer before conversion, a front end's output arrays. The constructor checks
/// `bytes` like check_host_allocation (throwing Error(out_of_host_memory) naming `argument`)
/// and then counts them in host_bytes_in_use() until the reservation is destroyed, so every
/// check made meanwhile sees them.
class HostMemoryReservation {
 public:
  HostMemoryReservation() = default;
  HostMemoryReservation(std::size_t bytes, const std::string& argument);
  /// As above for `count` elements of `element_size` bytes (an overflowing product throws).
  HostMemoryReservation(std::size_t count, std::size_t element_size, const std::string& argument);
  ~HostMemoryReservation();
  HostMemoryReservation(HostMemoryReservation&& other) noexcept;
  HostMemoryReservation& operator=(HostMemoryReservation&& other) noexcept;
  HostMemoryReservation(const HostMemoryReservation&) = delete;
  HostMemoryReservation& operator=(const HostMemoryReservation&) = delete;

  std::size_t bytes() const { return bytes_; }
  /// Stops counting now (the memory was freed, or a volume that counts it took it over).
  void release() noexcept;

 private:
  std::size_t bytes_ = 0;
};

/// Parses a byte count: digits with an optional fraction and an optional binary suffix
/// K, M, G, T (optionally followed by "iB" or "B", any case): "4096", "512M", "1.5GiB".
/// Throws Error(invalid_argument) naming `argument` otherwise, or when the value is 0 or
/// does not fit size_t.
std::size_t parse_byte_size(const std::string& text, const std::string& argument);

namespace detail {
/// Bookkeeping for owning volume storage (called by Volume's state).
void add_host_bytes(std::size_t bytes) noexcept;
void remove_host_bytes(std::size_t bytes) noexcept;
}  // namespace detail

}  // namespace volren
