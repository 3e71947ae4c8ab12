// Write-then-rename output files shared by the writers in src/io/.
//
// Data goes to `<dir>/<name>.tmp-<pid>`; commit() flushes, closes and renames it over the
// target. Until commit() succeeds the target is untouched, and a destroyed uncommitted file
// removes its temporary, so a failed write never leaves a truncated or clobbered file. The
// target checks, the temporary's name and the rename below are also used by the writers that
// let a library write the file by name (TemporaryOutput, the MP4 writer).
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

/// Throws Error(io) naming `target` unless it can name an output file: not a directory, and in
/// a directory that exists. An empty name throws Error(io) for the argument "path".
void check_output_target(const std::filesystem::path& target);

/// The name a writer uses for `target` until the data is complete: `<target>.tmp-<pid>`, or
/// with `keep_extension` `<dir>/.tmp-<pid>-<name>` (for libraries that pick the format or the
/// compression by the name's extension, e.g. ".nii.gz").
std::filesystem::path temporary_path(const std::filesystem::path& target,
                                     bool keep_extension = false);

/// Renames `temporary` over `target`; throws Error(io) naming `target` on failure (the
/// temporary is left for the caller to remove).
void rename_over(const std::filesystem::path& temporary, const std::filesystem::path& target);

/// Throws Error(io) naming `path` unless it names a regular file that can be read.
void require_readable_file(const std::filesystem::path& path);

}  // namespace volren::io_detail

namespace volren::io_detail {

/// Reverses the bytes of each of `count` samples of `size` bytes at `data`.
void swap_bytes(void* data, std::size_t count, std::size_t size);

}  // namespace volren::io_detail
