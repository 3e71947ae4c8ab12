// Write-then-rename output files (see atomic_file.hpp).
#include "io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>

#include "volren/error.hpp"
#include "volren/io.hpp"

#if defined(_WIN32)
#include <process.h>
#define VOLREN_GETPID _getpid
#else
#include <unistd.h>
#define VOLREN_GETPID getpid
#endif

namespace volren::io_detail {

namespace fs = std::filesystem;

void check_output_target(const fs::path& target) {
  if (target.empty()) throw Error(ErrorCategory::io, "path", "output file name is empty");
  std::error_code ec;
  if (fs::is_directory(target, ec)) {
    throw Error(ErrorCategory::io, target.string(), "is a directory, not a file");
  }
  const fs::path dir = target.parent_path();
  if (!dir.empty() && !fs::is_directory(dir, ec)) {
    throw Error(ErrorCategory::io, target.string(),
                "cannot write: directory " + dir.string() + " does not exist");
  }
}

fs::path temporary_path(const fs::path& target, bool keep_extension) {
  const std::string tag = ".tmp-" + std::to_string(static_cast<long long>(VOLREN_GETPID()));
  if (keep_extension) return target.parent_path() / (tag + "-" + target.filename().string());
  fs::path temporary = target;
  temporary += tag;
  return temporary;
}

void rename_over(const fs::path& temporary, const fs::path& target) {
  std::error_code ec;
  fs::rename(temporary, target, ec);
  if (ec) {
    throw Error(ErrorCategory::io, target.string(),
                "cannot rename " + temporary.string() + " over it (" + ec.message() + ")");
  }
}

AtomicFile::AtomicFile(fs::path target) : target_(std::move(target)) {
  check_output_target(target_);
  temporary_ = temporary_path(target_);
  errno = 0;
  file_ = std::fopen(temporary_.string().c_str(), "wb");
  if (file_ == nullptr) fail("cannot create file", errno);
}

AtomicFile::~AtomicFile() {
  if (file_ != nullptr) std::fclose(file_);
  if (!committed_) {
    std::error_code ignored;
    fs::remove(temporary_, ignored);
  }
}

void AtomicFile::fail(const char* what, int error_number) {
  std::string rule = what;
  if (error_number != 0) rule += std::string(" (") + std::strerror(error_number) + ")";
  if (file_ != nullptr) {
    std::fclose(file_);
    file_ = nullptr;
  }
  std::error_code ignored;
  fs::remove(temporary_, ignored);
  throw Error(ErrorCategory::io, target_.string(), rule);
}

void AtomicFile::write(const void* data, std::size_t bytes) {
  if (file_ == nullptr) fail("file is closed", 0);
  const auto* p = static_cast<const unsigned char*>(data);
  // Chunked so a short write reports errno close to where it happened.
  constexpr std::size_t chunk = std::size_t{64} << 20;
  while (bytes > 0) {
    const std::size_t n = bytes < chunk ? bytes : chunk;
    errno = 0;
    if (std::fwrite(p, 1, n, file_) != n) fail("write failed", errno);
    p += n;
    bytes -= n;
  }
}

void AtomicFile::commit() {
  if (file_ == nullptr) fail("file is closed", 0);
  errno = 0;
  if (std::fflush(file_) != 0) fail("write failed", errno);
  std::FILE* f = file_;
  file_ = nullptr;
  errno = 0;
  if (std::fclose(f) != 0) fail("write failed", errno);
  rename_over(temporary_, target_);  // on failure the destructor removes the temporary
  committed_ = true;
}

void require_readable_file(const fs::path& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) {
    throw Error(ErrorCategory::io, path.string(), "no such file");
  }
  if (!fs::is_regular_file(status)) {
    throw Error(ErrorCategory::io, path.string(), "is not a regular file");
  }
}

}  // namespace volren::io_detail

namespace volren::io_detail {

void swap_bytes(void* data, std::size_t count, std::size_t size) {
  auto* p = static_cast<unsigned char*>(data);
  for (std::size_t i = 0; i < count; ++i, p += size) {
    for (std::size_t a = 0, b = size - 1; a < b; ++a, --b) std::swap(p[a], p[b]);
  }
}

}  // namespace volren::io_detail

namespace volren {

void write_text_file(const std::filesystem::path& path, std::string_view text) {
  io_detail::AtomicFile file(path);
  file.write(text.data(), text.size());
  file.commit();
}

std::string read_text_file(const std::filesystem::path& path) {
  io_detail::require_readable_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCategory::io, path.string(), "cannot open for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw Error(ErrorCategory::io, path.string(), "read failed");
  return text.str();
}

}  // namespace volren
