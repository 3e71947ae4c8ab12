// Write-then-rename output files (see atomic_file.hpp).
#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>

#include "volren/error.hpp"
#include "volren/io.hpp"

namespace volren::io_detail {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail_target(const fs::path& target, const std::string& rule, int error_number) {
  throw Error(ErrorCategory::io, target.string(),
              error_number == 0 ? rule : rule + " (" + std::strerror(error_number) + ")");
}

/// The permission bits of `path` when it is an existing file.
std::optional<mode_t> permissions_of(const fs::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return std::nullopt;
  return st.st_mode & 07777;
}

/// Digits only, as a pid: > 0 and within pid_t (kill(0) or kill(-1) would mean other things).
std::optional<pid_t> parse_pid(const std::string& digits) {
  if (digits.empty() || digits.size() > 9) return std::nullopt;
  long value = 0;
  for (char c : digits) {
    if (c < '0' || c > '9') return std::nullopt;
    value = value * 10 + (c - '0');
  }
  if (value <= 0) return std::nullopt;
  return static_cast<pid_t>(value);
}

bool all_digits(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

/// A temporary's name split into the target's file name and the pid of its writer.
struct ParsedTemporary {
  std::string target;
  pid_t pid = 0;
};

/// `<target>.tmp-<pid>.<n>` or `<target>.tmp-<pid>` (earlier versions).
std::optional<ParsedTemporary> parse_suffix_form(const std::string& name) {
  const std::size_t at = name.rfind(".tmp-");
  if (at == std::string::npos || at == 0) return std::nullopt;
  const std::string tag = name.substr(at + 5);
  const std::size_t dot = tag.find('.');
  const std::string pid = tag.substr(0, dot);
  if (dot != std::string::npos && !all_digits(tag.substr(dot + 1))) return std::nullopt;
  const std::optional<pid_t> p = parse_pid(pid);
  if (!p) return std::nullopt;
  return ParsedTemporary{name.substr(0, at), *p};
}

/// `.tmp-<pid>.<n>-<target>` or `.tmp-<pid>-<target>` (earlier versions).
std::optional<ParsedTemporary> parse_prefix_form(const std::string& name) {
  if (name.rfind(".tmp-", 0) != 0) return std::nullopt;
  std::size_t i = 5;
  const std::size_t pid_begin = i;
  while (i < name.size() && name[i] >= '0' && name[i] <= '9') ++i;
  const std::optional<pid_t> p = parse_pid(name.substr(pid_begin, i - pid_begin));
  if (!p) return std::nullopt;
  if (i < name.size() && name[i] == '.') {
    const std::size_t n_begin = ++i;
    while (i < name.size() && name[i] >= '0' && name[i] <= '9') ++i;
    if (i == n_begin) return std::nullopt;
  }
  if (i >= name.size() - 1 || name[i] != '-') return std::nullopt;
  return ParsedTemporary{name.substr(i + 1), *p};
}

/// False only when no process `pid` exists on this machine; a process of another user (EPERM)
/// exists.
bool process_exists(pid_t pid) { return ::kill(pid, 0) == 0 || errno != ESRCH; }

std::atomic<unsigned long> g_temporaries{0};

}  // namespace

void check_output_target(const fs::path& target) {
  if (target.empty()) throw Error(ErrorCategory::io, "path", "output file name is empty");
  std::error_code ec;
  if (fs::is_directory(target, ec)) {
    throw Error(ErrorCategory::io, target.string(), "is a directory, not a file");
  }
  const fs::path dir = target.parent_path();
  if (!dir.empty() && !fs::is_directory(dir, ec)) {
    const bool exists = fs::exists(dir, ec);
    throw Error(
        ErrorCategory::io, target.string(),
        "cannot write: " + dir.string() + (exists ? " is not a directory" : " does not exist"));
  }
  // access() asks with the real ids, which a setuid program does not run with; volren is not one.
  const fs::path where = dir.empty() ? fs::path(".") : dir;
  if (::access(where.c_str(), W_OK | X_OK) != 0) {
    fail_target(target, "cannot write in directory " + where.string(), errno);
  }
}

std::size_t remove_stale_temporaries(const fs::path& dir,
                                     const std::function<bool(const std::string&)>& is_target) {
  const fs::path where = dir.empty() ? fs::path(".") : dir;
  const pid_t self = ::getpid();
  std::size_t removed = 0;
  std::error_code ec;
  fs::directory_iterator it(where, ec);
  for (; !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.find(".tmp-") == std::string::npos) continue;
    // A name may parse both ways (".tmp-1-a.tmp-2"); either makes it a temporary of its target.
    for (const auto& parsed : {parse_suffix_form(name), parse_prefix_form(name)}) {
      if (!parsed || parsed->pid == self || !is_target(parsed->target)) continue;
      std::error_code status_ec;
      if (!it->is_regular_file(status_ec) || it->is_symlink(status_ec)) break;
      if (process_exists(parsed->pid)) break;
      std::error_code remove_ec;
      if (fs::remove(it->path(), remove_ec)) ++removed;
      break;
    }
  }
  return removed;
}

fs::path create_temporary(const fs::path& target, bool keep_extension, int* fd, bool remove_stale) {
  check_output_target(target);
  const std::string name = target.filename().string();
  if (remove_stale) {
    remove_stale_temporaries(target.parent_path(),
                             [&](const std::string& other) { return other == name; });
  }
  const std::optional<mode_t> mode = permissions_of(target);
  const std::string pid = std::to_string(static_cast<long long>(::getpid()));
  int error_number = 0;
  // Another writer may hold a name already (a process of the same pid on another machine
  // sharing the directory): the next number is tried.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string tag = ".tmp-" + pid + "." + std::to_string(++g_temporaries);
    fs::path temporary = keep_extension ? target.parent_path() / (tag + "-" + name)
                                        : fs::path(target.string() + tag);
    // Created private and widened below, so the data is never readable by more users than the
    // target's.
    const int handle =
        ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode ? 0600 : 0666);
    if (handle < 0) {
      error_number = errno;
      if (error_number == EEXIST) continue;
      break;
    }
    if (mode && ::fchmod(handle, *mode) != 0) {
      error_number = errno;
      ::close(handle);
      ::unlink(temporary.c_str());
      fail_target(target, "cannot set the permissions of " + temporary.string(), error_number);
    }
    if (fd != nullptr) {
      *fd = handle;
    } else {
      ::close(handle);
    }
    return temporary;
  }
  fail_target(target, "cannot create a temporary file next to it", error_number);
}

void rename_over(const fs::path& temporary, const fs::path& target) {
  // A library may have made the file anew (or the target's mode changed during the write): the
  // result gets the target's permissions as they are now.
  if (const std::optional<mode_t> mode = permissions_of(target)) {
    if (::chmod(temporary.c_str(), *mode) != 0) {
      fail_target(target, "cannot set the permissions of " + temporary.string(), errno);
    }
  }
  std::error_code ec;
  fs::rename(temporary, target, ec);
  if (ec) {
    throw Error(ErrorCategory::io, target.string(),
                "cannot rename " + temporary.string() + " over it (" + ec.message() + ")");
  }
}

AtomicFile::AtomicFile(fs::path target, bool remove_stale) : target_(std::move(target)) {
  int fd = -1;
  temporary_ = create_temporary(target_, false, &fd, remove_stale);
  file_ = ::fdopen(fd, "wb");
  if (file_ == nullptr) {
    const int error_number = errno;
    ::close(fd);
    fail("cannot create file", error_number);
  }
}

AtomicFile::~AtomicFile() {
  if (file_ != nullptr) std::fclose(file_);
  if (!committed_) {
    std::error_code ignored;
    fs::remove(temporary_, ignored);
  }
}

void AtomicFile::fail(const char* what, int error_number) {
  if (file_ != nullptr) {
    std::fclose(file_);
    file_ = nullptr;
  }
  std::error_code ignored;
  fs::remove(temporary_, ignored);
  fail_target(target_, what, error_number);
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

void AtomicFile::finish() {
  if (finished_) return;
  if (file_ == nullptr) fail("file is closed", 0);
  errno = 0;
  if (std::fflush(file_) != 0) fail("write failed", errno);
  std::FILE* f = file_;
  file_ = nullptr;
  errno = 0;
  if (std::fclose(f) != 0) fail("write failed", errno);
  finished_ = true;
}

void AtomicFile::commit() {
  finish();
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
