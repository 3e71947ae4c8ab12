// Headerless raw volume files (SPEC §1 layout: x fastest), as the scene files' `raw` entries use.
#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "model/echo.hpp"
#include "volren/error.hpp"
#include "volren/io.hpp"
#include "volren/limits.hpp"

namespace volren {

namespace fs = std::filesystem;

namespace {

std::string dims_text(const Dims& d) {
  return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
}

template <class T>
Volume read_samples(const fs::path& path, std::FILE* f, Dims dims, std::size_t count,
                    Endian endian) {
  std::vector<T> data(count);
  if (std::fread(data.data(), sizeof(T), count, f) != count) {
    throw Error(ErrorCategory::io, path.string(),
                std::string("read failed (") + std::strerror(errno) + ")");
  }
  const bool file_little = endian == Endian::little;
  const bool host_little = std::endian::native == std::endian::little;
  if (sizeof(T) > 1 && file_little != host_little) {
    io_detail::swap_bytes(data.data(), data.size(), sizeof(T));
  }
  return Volume::from_vector<T>(dims, std::move(data));
}

}  // namespace

Endian parse_endian(const std::string& name, const std::string& argument) {
  if (name == "little") return Endian::little;
  if (name == "big") return Endian::big;
  throw Error(ErrorCategory::invalid_argument, argument,
              "must be \"little\" or \"big\", got " + detail::quoted(name));
}

Volume read_raw(const fs::path& path, Dims dims, SampleType type, Endian endian) {
  if (dims.x < 1 || dims.y < 1 || dims.z < 1) {
    throw Error(ErrorCategory::invalid_argument, "dims",
                "each of x, y, z must be >= 1, got " + dims_text(dims));
  }
  const std::size_t count = dims.count();
  const std::size_t sample_bytes = bytes_per_sample(type);
  if (count > SIZE_MAX / sample_bytes) {
    throw Error(ErrorCategory::invalid_argument, "dims", dims_text(dims) + " is too large");
  }
  const std::size_t expected = count * sample_bytes;

  io_detail::require_readable_file(path);
  std::error_code ec;
  const std::uintmax_t actual = fs::file_size(path, ec);
  if (ec) throw Error(ErrorCategory::io, path.string(), "cannot get size (" + ec.message() + ")");
  if (actual != expected) {
    throw Error(ErrorCategory::io, path.string(),
                "file has " + std::to_string(actual) + " bytes, but dims " + dims_text(dims) +
                    " of " + to_string(type) + " need " + std::to_string(expected) + " bytes");
  }
  check_host_allocation(expected, path.string());

  errno = 0;
  std::FILE* f = std::fopen(path.string().c_str(), "rb");
  if (f == nullptr) {
    throw Error(ErrorCategory::io, path.string(),
                std::string("cannot open for reading (") + std::strerror(errno) + ")");
  }
  struct Closer {
    std::FILE* f;
    ~Closer() { std::fclose(f); }
  } closer{f};

  switch (type) {
    case SampleType::float32:
      return read_samples<float>(path, f, dims, count, endian);
    case SampleType::uint16:
      return read_samples<std::uint16_t>(path, f, dims, count, endian);
    case SampleType::uint8:
      return read_samples<std::uint8_t>(path, f, dims, count, endian);
  }
  throw Error(ErrorCategory::invalid_argument, "type", "unknown sample type");
}

void write_raw(const fs::path& path, const Volume& volume) {
  const std::size_t bytes = volume.bytes();
  const std::size_t sample_bytes = bytes_per_sample(volume.type());
  io_detail::AtomicFile file(path);
  if (std::endian::native == std::endian::little || sample_bytes == 1) {
    file.write(volume.data(), bytes);
  } else {
    // Swap a slice at a time so a large volume is not duplicated in memory.
    constexpr std::size_t chunk = std::size_t{16} << 20;
    const auto* p = static_cast<const unsigned char*>(volume.data());
    std::vector<unsigned char> buffer;
    for (std::size_t done = 0; done < bytes; done += chunk) {
      const std::size_t n = bytes - done < chunk ? bytes - done : chunk;
      buffer.assign(p + done, p + done + n);
      io_detail::swap_bytes(buffer.data(), n / sample_bytes, sample_bytes);
      file.write(buffer.data(), n);
    }
  }
  file.commit();
}

}  // namespace volren
