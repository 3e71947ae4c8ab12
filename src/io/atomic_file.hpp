// Write-then-rename output files shared by the writers in src/io/.
//
// Data goes to a temporary next to the target, `<dir>/<name>.tmp-<pid>.<n>`, where n counts the
// temporaries this process has made, so two writers of one target (two movie writers in one
// MATLAB session) never share one; the file is created exclusively, so no other process shares
// it either. commit() flushes, closes and renames it over the target. Until commit() succeeds
// the target is untouched, and a destroyed uncommitted file removes its temporary, so a failed
// write never leaves a truncated or clobbered file.
//
// A process that is killed (SIGKILL, a crash, a power cut) leaves its temporaries behind. Their
// names carry the pid, so the next writer of the same target removes those whose process no
// longer exists -- only files named exactly like a temporary of that target.
//
// A temporary is created with the target's permission bits when the target exists (else as any
// new file: 0666 less the umask), and the rename keeps them, so replacing a mode-600 file never
// makes its contents readable by others, not even while they are being written.
//
// The target checks, the temporaries and the rename below are also used by the writers that let
// a library write the file by name (TemporaryOutput, the MP4 writer).
#pragma once

#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>

namespace volren::io_detail {

class AtomicFile {
 public:
  /// Creates the temporary file; throws Error(io) naming `target` if that is impossible. With
  /// `remove_stale`, first removes stale temporaries of `target` (remove_stale_temporaries);
  /// writers of many files that do it once for all of them pass false.
  explicit AtomicFile(std::filesystem::path target, bool remove_stale = true);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Appends bytes; throws Error(io) naming the target on failure.
  void write(const void* data, std::size_t bytes);
  /// Flushes and closes the temporary: the data is complete and waits for commit() without
  /// holding a file descriptor (a PNG sequence keeps every frame so until the sequence is
  /// closed). Throws Error(io) on failure.
  void finish();
  /// Makes the written bytes the target's contents (finishing first); throws Error(io) on
  /// failure.
  void commit();

  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& temporary() const { return temporary_; }

 private:
  [[noreturn]] void fail(const char* what, int error_number);

  std::filesystem::path target_;
  std::filesystem::path temporary_;
  std::FILE* file_ = nullptr;
  bool finished_ = false;
  bool committed_ = false;
};

/// Throws Error(io) naming `target` unless it can name an output file: not a directory, in a
/// directory that exists and that this process may create files in. An empty name throws
/// Error(io) for the argument "path". Front ends call it before a long render.
void check_output_target(const std::filesystem::path& target);

/// Creates an empty temporary file for `target` in the target's directory and returns its
/// name: `<target>.tmp-<pid>.<n>`, or with `keep_extension` `<dir>/.tmp-<pid>.<n>-<name>` (for
/// libraries that pick the format or the compression by the name's extension, e.g. ".nii.gz").
/// Its permission bits are the target's when the target exists. With `fd`, the file is left
/// open for writing there; otherwise it is closed (a library opens it again by name and
/// truncates it, which keeps the permissions). With `remove_stale`, stale temporaries of
/// `target` are removed first. Throws Error(io) naming `target`.
std::filesystem::path create_temporary(const std::filesystem::path& target,
                                       bool keep_extension = false, int* fd = nullptr,
                                       bool remove_stale = true);

/// Removes the files in `dir` that are named as a temporary of a file name for which
/// `is_target` holds (either form above, or the forms of earlier versions,
/// `<name>.tmp-<pid>` and `.tmp-<pid>-<name>`) and whose process no longer exists on this
/// machine. Temporaries of this process and of live processes are kept, as is anything that is
/// not a regular file. Errors are ignored (the directory may be shared or unreadable); returns
/// how many files were removed.
std::size_t remove_stale_temporaries(const std::filesystem::path& dir,
                                     const std::function<bool(const std::string&)>& is_target);

/// Renames `temporary` over `target`, giving it the permission bits `target` has at that
/// moment; throws Error(io) naming `target` on failure (the temporary is left for the caller
/// to remove).
void rename_over(const std::filesystem::path& temporary, const std::filesystem::path& target);

/// Throws Error(io) naming `path` unless it names a regular file that can be read.
void require_readable_file(const std::filesystem::path& path);

}  // namespace volren::io_detail

namespace volren::io_detail {

/// Reverses the bytes of each of `count` samples of `size` bytes at `data`.
void swap_bytes(void* data, std::size_t count, std::size_t size);

}  // namespace volren::io_detail
