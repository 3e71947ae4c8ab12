// Write-then-rename output files shared by the writers in src/io/.
//
// Data goes to `<dir>/<name>.tmp-<pid>`; commit() flushes, closes and renames it over the
// target. Until commit() succeeds the target is untouched, and a destroyed uncommitted file
// removes its temporary, so a failed write never leaves a truncated or clobbered file.
#pragma once

#include <cstddef>
#include <cstdio>
#include <filesystem>

namespace volren::io_detail {

class AtomicFile {
 public:
  /// Creates the temporary file; throws Error(io) naming `target` if that is impossible.
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Appends bytes; throws Error(io) naming the target on failure.
  void write(const void* data, std::size_t bytes);
  /// Makes the written bytes the target's contents; throws Error(io) on failure.
  void commit();

  const std::filesystem::path& target() const { return target_; }

 private:
  [[noreturn]] void fail(const char* what, int error_number);

  std::filesystem::path target_;
  std::filesystem::path temporary_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

/// Throws Error(io) naming `path` unless it names a regular file that can be read.
void require_readable_file(const std::filesystem::path& path);

}  // namespace volren::io_detail

namespace volren::io_detail {

/// Reverses the bytes of each of `count` samples of `size` bytes at `data`.
void swap_bytes(void* data, std::size_t count, std::size_t size);

}  // namespace volren::io_detail
