// Host-memory limit and byte-size parsing (see volren/limits.hpp).
#include "volren/limits.hpp"

#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <mutex>
#include <string>

#include "volren/error.hpp"

#if defined(__unix__) || defined(__APPLE__)
#include <unistd.h>
#endif

namespace volren {

namespace {

constexpr std::size_t kSizeMax = std::numeric_limits<std::size_t>::max();

std::atomic<std::size_t> g_in_use{0};
std::mutex g_limit_mutex;
std::size_t g_limit = 0;  ///< 0 = not yet computed or reset to the default

std::size_t physical_memory() {
  std::size_t bytes = kSizeMax;
#if defined(_SC_PHYS_PAGES) && defined(_SC_PAGE_SIZE)
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0 &&
      static_cast<std::size_t>(pages) <= kSizeMax / static_cast<std::size_t>(page)) {
    bytes = static_cast<std::size_t>(pages) * static_cast<std::size_t>(page);
  }
#endif
  // Containers: a cgroup limit below the machine's memory is the real ceiling.
  for (const char* file : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    std::ifstream in(file);
    unsigned long long v = 0;
    if (in >> v && v > 0 && v < bytes) bytes = static_cast<std::size_t>(v);
  }
  return bytes;
}

std::size_t default_limit() {
  if (const char* env = std::getenv("VOLREN_MAX_MEMORY"); env != nullptr && *env != '\0') {
    return parse_byte_size(env, "VOLREN_MAX_MEMORY");
  }
  return physical_memory();
}

std::string mib(std::size_t bytes) {
  const double m = static_cast<double>(bytes) / (1024.0 * 1024.0);
  std::string s = std::to_string(std::round(m * 10.0) / 10.0);
  s.erase(s.find('.') + 2);  // one decimal
  return s + " MiB";
}

std::string bytes_text(std::size_t bytes) {
  return std::to_string(bytes) + " bytes (" + mib(bytes) + ")";
}

}  // namespace

void set_max_host_bytes(std::size_t bytes) {
  const std::size_t limit = bytes == 0 ? default_limit() : bytes;
  std::lock_guard lock(g_limit_mutex);
  g_limit = limit;
}

std::size_t max_host_bytes() {
  std::lock_guard lock(g_limit_mutex);
  if (g_limit == 0) g_limit = default_limit();
  return g_limit;
}

std::size_t host_bytes_in_use() { return g_in_use.load(std::memory_order_relaxed); }

void check_host_allocation(std::size_t bytes, const std::string& argument) {
  const std::size_t limit = max_host_bytes();
  const std::size_t in_use = host_bytes_in_use();
  if (bytes <= limit && in_use <= limit - bytes) return;
  std::string rule = "needs " + bytes_text(bytes);
  if (in_use > 0) rule += " with " + bytes_text(in_use) + " already held by volumes and buffers";
  rule += ", more than the host memory limit of " + bytes_text(limit) +
          " (raise it with --max-memory, VOLREN_MAX_MEMORY or set_max_host_bytes)";
  throw Error(ErrorCategory::out_of_host_memory, argument, rule);
}

void check_host_allocation(std::size_t count, std::size_t element_size,
                           const std::string& argument) {
  if (element_size != 0 && count > kSizeMax / element_size) {
    throw Error(ErrorCategory::out_of_host_memory, argument,
                std::to_string(count) + " elements of " + std::to_string(element_size) +
                    " bytes overflow size_t");
  }
  check_host_allocation(count * element_size, argument);
}

HostMemoryReservation::HostMemoryReservation(std::size_t bytes, const std::string& argument) {
  check_host_allocation(bytes, argument);
  detail::add_host_bytes(bytes);
  bytes_ = bytes;
}

HostMemoryReservation::HostMemoryReservation(std::size_t count, std::size_t element_size,
                                             const std::string& argument) {
  check_host_allocation(count, element_size, argument);
  bytes_ = count * element_size;
  detail::add_host_bytes(bytes_);
}

HostMemoryReservation::~HostMemoryReservation() { release(); }

HostMemoryReservation::HostMemoryReservation(HostMemoryReservation&& other) noexcept
    : bytes_(other.bytes_) {
  other.bytes_ = 0;
}

HostMemoryReservation& HostMemoryReservation::operator=(HostMemoryReservation&& other) noexcept {
  if (this != &other) {
    release();
    bytes_ = other.bytes_;
    other.bytes_ = 0;
  }
  return *this;
}

void HostMemoryReservation::release() noexcept {
  detail::remove_host_bytes(bytes_);
  bytes_ = 0;
}

std::size_t parse_byte_size(const std::string& text, const std::string& argument) {
  auto bad = [&](const std::string& why) -> std::size_t {
    throw Error(ErrorCategory::invalid_argument, argument,
                why + "; expected a byte count such as 4096, 512M, 8G or 1.5GiB, got \"" + text +
                    "\"");
  };
  std::size_t i = 0;
  std::string number;
  while (i < text.size() && (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.')) {
    number += text[i++];
  }
  if (number.empty() || number.find('.') != number.rfind('.') || number == ".") {
    return bad("not a number");
  }
  std::string suffix;
  for (; i < text.size(); ++i) {
    suffix += static_cast<char>(std::toupper(static_cast<unsigned char>(text[i])));
  }
  double scale = 1.0;
  if (!suffix.empty()) {
    const char unit = suffix[0];
    const std::string rest = suffix.substr(1);
    if (rest != "" && rest != "B" && rest != "IB") return bad("unknown unit");
    switch (unit) {
      case 'B': scale = rest.empty() ? 1.0 : 0.0; break;
      case 'K': scale = 1024.0; break;
      case 'M': scale = 1024.0 * 1024.0; break;
      case 'G': scale = 1024.0 * 1024.0 * 1024.0; break;
      case 'T': scale = 1024.0 * 1024.0 * 1024.0 * 1024.0; break;
      default: scale = 0.0;
    }
    if (scale == 0.0) return bad("unknown unit");
  }
  const double value = std::strtod(number.c_str(), nullptr) * scale;
  // 2^digits (exact as a double) and above do not fit size_t.
  if (!(value < std::ldexp(1.0, std::numeric_limits<std::size_t>::digits))) return bad("too large");
  const auto bytes = static_cast<std::size_t>(value);
  if (bytes == 0) return bad("must be at least 1 byte");
  return bytes;
}

namespace detail {

void add_host_bytes(std::size_t bytes) noexcept {
  g_in_use.fetch_add(bytes, std::memory_order_relaxed);
}

void remove_host_bytes(std::size_t bytes) noexcept {
  g_in_use.fetch_sub(bytes, std::memory_order_relaxed);
}

}  // namespace detail

}  // namespace volren
